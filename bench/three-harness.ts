// The three.js rows of the benchmark (issue 12): the same scenes, camera path, loads and
// timing as harness.ts, drawn by three.js r187's WebGLRenderer in three ways:
//   three:single    the unit: each mesh drawn once by three, FrontSide, triangles in file order
//   three:unsorted  DoubleSide in one pass (forceSinglePass), file order: the fragment work of
//                   octosort's draw without its order (what the order itself costs)
//   three:double    three's DoubleSide: back faces, then front faces (two draws per mesh)
//   three:octosort  the same DoubleSide material through octosort/three (one draw outside the box)
// A load of N draws the whole scene N times per frame over one clear, as renderScene does
// (harness.ts): three's renderer.render N times with autoClear off, so three orders the
// objects by centre and octosort plans each mesh on every draw, as it would for N cameras.
// Each row also gets its image error against the project's WebGL2 `peel` (exact, the
// reference of every quality figure) of the same geometry and camera, with the project's
// `position` shading on both sides (three: vertex colours, see app/three-scene.ts).
import * as THREE from 'three';
import { orbitCamera, testPathOrbit, type CameraState } from '../src/core/camera';
import type { RgbaImage } from '../src/core/image';
import { coverageMask, percentOver } from '../src/core/metrics';
import type { Scene } from '../src/core/scene';
import { cameraForView, fitDistance, testPathViews, type ViewSpec } from '../src/core/view';
import type { GlContext } from '../src/gl/context';
import { GpuScene } from '../src/methods/gpu-scene';
import { createMethod } from '../src/methods/registry';
import { renderScene } from '../src/methods/render-scene';
import { octosort, type OctosortMesh } from '../src/three/index';
import { positionMaterial, setCameraMatrices, threeMeshOf } from '../app/three-scene';
import { summarise } from './stats';
import { THREE_METHODS, THREE_UNIT, type ThreeMethod } from './three-methods';
import type { BenchConfig, BenchReport, BenchResult } from './types';


export interface ThreeBenchOptions {
  /** Views on the Test path where the image error against peel is measured (load 1). Default 3. */
  errorViews?: number;
}

interface Variant {
  method: ThreeMethod;
  scene: THREE.Scene;
  meshes: THREE.Mesh[];
  handles: OctosortMesh[];
  prepare: BenchResult['prepare'];
  methodBytes: number;
  geometryBytes: number;
}

interface Cell {
  wall: number[];
  cpu: number[];
  passes: number;
  calls: number;
  triangles: number;
  frames: number;
}

const yieldToBrowser = () => new Promise<void>((r) => setTimeout(r, 0));

function geometryBytes(meshes: readonly THREE.Mesh[], indexToo: boolean): number {
  let n = 0;
  for (const m of meshes) {
    for (const a of Object.values(m.geometry.attributes)) n += (a as THREE.BufferAttribute).array.byteLength;
    if (indexToo && m.geometry.index) n += m.geometry.index.array.byteLength;
  }
  return n;
}

async function buildVariant(method: ThreeMethod, project: Scene, alpha: number): Promise<Variant> {
  const scene = new THREE.Scene();
  const material = () => method === 'three:single' ? positionMaterial(alpha, THREE.FrontSide, false) : positionMaterial(alpha, THREE.DoubleSide, method === 'three:unsorted');
  const meshes = project.objects.map((o) => threeMeshOf(o, material()));
  for (const m of meshes) scene.add(m);
  const handles: OctosortMesh[] = [];
  const prepare: BenchResult['prepare'] = [];
  const plainBytes = geometryBytes(meshes, true);
  if (method !== 'three:octosort') return { method, scene, meshes, handles, prepare, methodBytes: 0, geometryBytes: plainBytes };
  for (let i = 0; i < meshes.length; i++) {
    const t0 = performance.now();
    handles.push(await octosort(meshes[i], { prepare: 'none' }));
    prepare.push({ mesh: meshes[i].name, triangles: project.objects[i].model.mesh.indices.length / 3, ms: performance.now() - t0 });
  }
  // octosort's index holds every order (26 of them: 8 octant + 18 outside, when they fit):
  // its own bytes; the attributes are the user's, shared.
  const methodBytes = meshes.reduce((n, m) => n + m.geometry.index!.array.byteLength, 0);
  return { method, scene, meshes, handles, prepare, methodBytes, geometryBytes: geometryBytes(meshes, false) + methodBytes };
}

/** The number of triangles each stored order holds, from the mesh's original index. */
function trianglesOf(project: Scene): number {
  return project.objects.reduce((n, o) => n + o.model.mesh.indices.length / 3, 0);
}

function disposeVariant(v: Variant): void {
  for (const h of v.handles) h.dispose();
  for (const m of v.meshes) {
    m.geometry.dispose();
    (m.material as THREE.Material).dispose();
  }
}

/**
 * Reads the whole drawing buffer (bottom-up rows: both sides of a comparison read the same
 * way, so no flip is needed).
 */
function readImage(gl: WebGL2RenderingContext, width: number, height: number): RgbaImage {
  const data = new Uint8Array(width * height * 4);
  gl.readPixels(0, 0, width, height, gl.RGBA, gl.UNSIGNED_BYTE, data);
  return { width, height, data } as RgbaImage;
}

/**
 * The three.js benchmark: every three.js method and load on one scene (already loaded, so the
 * caller chooses built-in or file), frames uncapped and each waited for with a 1-pixel read,
 * interleaved in rounds as harness.ts does. `peel` draws the references on its own context.
 */
export async function runThreeBenchmark(
  renderer: THREE.WebGLRenderer, peelCtx: GlContext, project: Scene, config: BenchConfig,
  options: ThreeBenchOptions = {}, progress: (s: string) => void = () => {},
): Promise<BenchReport> {
  const methods = config.methods.length ? config.methods : [...THREE_METHODS];
  for (const m of methods) {
    if (!(THREE_METHODS as readonly string[]).includes(m)) throw new Error(`the three.js benchmark has no method '${m}' (it measures ${THREE_METHODS.join(', ')})`);
  }
  if (!methods.includes(THREE_UNIT)) methods.unshift(THREE_UNIT); // every ratio is to three's single draw, in the same run
  const { width, height } = config;
  renderer.setPixelRatio(1);
  renderer.setSize(width, height, false);
  renderer.autoClear = false;
  renderer.info.autoReset = false;
  const gl = renderer.getContext() as WebGL2RenderingContext;
  const camera = new THREE.PerspectiveCamera();
  const variants: Variant[] = [];
  const peelScene = new GpuScene(peelCtx, project);
  const peel = createMethod('peel', peelCtx, {});
  try {
    for (const m of methods) {
      progress(`preparing ${m}`);
      variants.push(await buildVariant(m as ThreeMethod, project, config.alpha));
    }
    const distance = fitDistance(project.radius);
    const pixel = new Uint8Array(4);
    const framesPerRound = Math.max(1, Math.ceil(config.frames / config.rounds));
    const draw = (v: Variant, cam: CameraState, load: number): void => {
      setCameraMatrices(camera, cam);
      renderer.info.reset();
      renderer.setRenderTarget(null);
      renderer.clear(true, true, false);
      for (let i = 0; i < load; i++) renderer.render(v.scene, camera);
    };
    const passesOf = (v: Variant): number =>
      v.method === 'three:octosort' ? v.handles.reduce((n, h) => n + h.frame.passes, 0) : v.meshes.length * (v.method === 'three:double' ? 2 : 1);
    const cells = new Map<string, Cell>();
    for (const load of config.loads) {
      for (let round = 0; round < config.rounds; round++) {
        for (const v of variants) {
          const key = `${v.method}@${load}`;
          let cell = cells.get(key);
          if (!cell) cells.set(key, (cell = { wall: [], cpu: [], passes: 0, calls: 0, triangles: 0, frames: 0 }));
          const first = round * framesPerRound;
          const last = Math.min(config.frames, first + framesPerRound);
          const camAt = (f: number) => orbitCamera(testPathOrbit(f, distance), width / height, project.radius);
          for (let w = 0; w < config.warmup; w++) {
            draw(v, camAt(first + w), load);
            gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);
          }
          for (let f = first; f < last; f++) {
            const cam = camAt(f);
            const t0 = performance.now();
            draw(v, cam, load);
            const t1 = performance.now();
            gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);
            const t2 = performance.now();
            cell.cpu.push(t1 - t0);
            cell.wall.push(t2 - t0);
            cell.passes += passesOf(v) * load;
            cell.calls += renderer.info.render.calls;
            cell.triangles += renderer.info.render.triangles;
            cell.frames++;
          }
          await yieldToBrowser();
          const err = gl.getError();
          if (err) throw new Error(`three.js benchmark ${v.method} load ${load}: GL error 0x${err.toString(16)}`);
          progress(`${v.method} load ${load} round ${round + 1}/${config.rounds}: median ${summarise(cell.wall).median.toFixed(2)} ms`);
        }
      }
    }

    // Image error against peel, at load 1, on views spread over the Test path.
    progress('image error against peel');
    const views: ViewSpec[] = testPathViews(Math.max(1, options.errorViews ?? 3));
    const errors = new Map<ThreeMethod, { over1: number[]; over2: number[] }>(variants.map((v) => [v.method, { over1: [], over2: [] }]));
    peel.resize(width, height);
    peelScene.prepare(peel);
    if (peelCtx.canvas.width !== width || peelCtx.canvas.height !== height) {
      peelCtx.canvas.width = width;
      peelCtx.canvas.height = height;
    }
    for (const view of views) {
      const cam = cameraForView(view, project.radius, width / height);
      const frame = { view: cam.view, projection: cam.projection, eye: cam.eye, alpha: config.alpha, shading: 'position' as const, background: [0, 0, 0] as [number, number, number] };
      renderScene(peelCtx, peel, frame, peelScene.objects, { framebuffer: null, width, height });
      peelCtx.gl.bindFramebuffer(peelCtx.gl.FRAMEBUFFER, null);
      const reference = readImage(peelCtx.gl, width, height);
      peelCtx.checkError('three.js benchmark: peel reference');
      for (const v of variants) {
        draw(v, cam, 1);
        const test = readImage(gl, width, height);
        const mask = coverageMask([reference, test], [0, 0, 0]);
        const e = errors.get(v.method)!;
        e.over1.push(percentOver(reference, test, 1, mask));
        e.over2.push(percentOver(reference, test, 2, mask));
      }
    }

    const results: BenchResult[] = [];
    for (const v of variants) {
      const e = errors.get(v.method)!;
      const mean = (xs: number[]) => xs.reduce((a, b) => a + b, 0) / xs.length;
      for (const load of config.loads) {
        const cell = cells.get(`${v.method}@${load}`)!;
        const wall = summarise(cell.wall), cpu = summarise(cell.cpu);
        const prepareMs = v.prepare.reduce((s, p) => s + p.ms, 0);
        const prepareTriangles = v.prepare.reduce((s, p) => s + p.triangles, 0);
        results.push({
          method: v.method,
          scene: config.scene,
          load,
          frames: cell.frames,
          wallMs: { median: wall.median, p95: wall.p95 },
          cpuMs: { median: cpu.median, p95: cpu.p95 },
          gpuMs: null,
          fps: 1000 / wall.median,
          ratioToNone: null,
          counters: { passes: cell.passes / cell.frames, drawCalls: cell.calls / cell.frames, triangles: cell.triangles / cell.frames },
          memoryBytes: v.geometryBytes,
          methodBytes: v.methodBytes,
          prepareMs,
          prepareTrianglesPerSecond: prepareMs > 0.5 ? (prepareTriangles / prepareMs) * 1000 : null,
          prepare: v.prepare,
          split: null,
          // The adapter builds its orders from three's geometry (the GLTFLoader plugin, not used here, reads baked ones).
          orders: 'built',
          ratioToUnit: null,
          unit: THREE_UNIT,
          imageError: { reference: 'peel', views: views.length, pctOver1: mean(e.over1), pctOver2: mean(e.over2) },
        });
      }
    }
    for (const r of results) {
      const unit = results.find((x) => x.method === THREE_UNIT && x.load === r.load)!;
      r.ratioToUnit = r.wallMs.median / unit.wallMs.median;
    }
    return {
      env: {
        renderer: peelCtx.caps.renderer,
        vendor: peelCtx.caps.vendor,
        browser: navigator.userAgent,
        size: [width, height],
        devicePixelRatio: window.devicePixelRatio || 1,
        date: new Date().toISOString(),
        scene: config.scene,
        sceneTriangles: trianglesOf(project),
        frames: config.frames,
        warmup: config.warmup,
        rounds: config.rounds,
        timerQuery: false,
        sync: 'readPixels',
        backend: 'three',
        threeRevision: THREE.REVISION,
      },
      results,
    };
  } finally {
    for (const v of variants) disposeVariant(v);
    peel.dispose();
    peelScene.dispose();
    renderer.autoClear = true;
    renderer.info.autoReset = true;
  }
}
