// Test page for octosort/three (three.html): real three.js (WebGLRenderer r187) drawing the
// project's scenes, with octosort or with three's own transparency, driven by the browser
// tests through `window.octosortThree` (app/three-api.ts).
import * as THREE from 'three';
import { flipRows } from '../src/core/image';
import type { Scene } from '../src/core/scene';
import { cameraForView, type ViewSpec } from '../src/core/view';
import { loadScene } from '../src/io/scenes';
import { octosort, octosortGLTFPlugin, type OctosortGLTFResult, type OctosortMesh } from '../src/three/index';
import { base64ToBytes, bytesToBase64 } from './base64';
import type { BakedOrders } from '../src/io/baked/extension';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { createDefaultWorker } from '../src/three/default-worker';
import { OctosortWorker } from '../src/worker/client';
import { positionColours, positionMaterial, setCameraMatrices, threeMeshOf } from './three-scene';
import { sceneCheck } from './three-scene-check';
import type { GltfCheckRequest, GltfCheckResult, ShadowCheckResult, ThreePageApi, ThreeRenderRequest, ThreeRenderResult } from './three-api';

const canvas = document.createElement('canvas');
canvas.width = canvas.height = 1;
document.body.appendChild(canvas);
const renderer = new THREE.WebGLRenderer({ canvas, antialias: false, preserveDrawingBuffer: true, alpha: false });
// The project's frames are linear (no sRGB encoding, no tone mapping).
renderer.outputColorSpace = THREE.LinearSRGBColorSpace;
renderer.setClearColor(0x000000, 1);
const gl = renderer.getContext() as WebGL2RenderingContext;

interface Built {
  scene: THREE.Scene;
  meshes: THREE.Mesh[];
  octosort: OctosortMesh[];
}
const built = new Map<string, Promise<Built>>();
const scenes = new Map<string, Promise<Scene>>();

function projectScene(name: string, prepare: ThreeRenderRequest['prepare']): Promise<Scene> {
  const key = `${name}|${prepare ?? 'none'}`;
  let s = scenes.get(key);
  if (!s) scenes.set(key, (s = loadScene(name, undefined, { prepare: prepare ?? 'none' })));
  return s;
}

function positionMaterialFor(alpha: number, mode: ThreeRenderRequest['mode']): THREE.Material {
  return positionMaterial(alpha, THREE.DoubleSide, mode === 'plain');
}

function standardMaterial(alpha: number, mode: ThreeRenderRequest['mode']): THREE.Material {
  return new THREE.MeshStandardMaterial({ color: 0x66aaff, roughness: 0.4, metalness: 0.1, transparent: true, opacity: alpha, depthWrite: false, side: THREE.DoubleSide, forceSinglePass: mode === 'plain' });
}

/** Adds 1/255 to red per fragment: an RGBA8 frame's red channel counts the fragments drawn on each pixel. */
function countMaterial(): THREE.Material {
  return new THREE.ShaderMaterial({
    vertexShader: 'void main() { gl_Position = projectionMatrix * modelViewMatrix * vec4(position, 1.0); }',
    fragmentShader: 'void main() { gl_FragColor = vec4(1.0 / 255.0, 0.0, 0.0, 0.0); }',
    transparent: true, depthTest: false, depthWrite: false, side: THREE.DoubleSide, forceSinglePass: true,
    blending: THREE.CustomBlending, blendSrc: THREE.OneFactor, blendDst: THREE.OneFactor, blendEquation: THREE.AddEquation,
  });
}

async function build(req: ThreeRenderRequest): Promise<Built> {
  // The models exactly as render.html draws them (the scene's files and normalisation), the
  // same model matrices: their pixels are comparable with the project's own methods.
  const ps = await projectScene(req.scene, req.prepare);
  const scene = new THREE.Scene();
  if (req.material === 'standard') {
    scene.add(new THREE.AmbientLight(0xffffff, 0.4));
    const sun = new THREE.DirectionalLight(0xffffff, 2);
    sun.position.set(-1, 3, 1);
    scene.add(sun);
  }
  const meshes: THREE.Mesh[] = [];
  for (const o of ps.objects) {
    const material = req.material === 'standard' ? standardMaterial(req.alpha, req.mode) : req.material === 'count' ? countMaterial() : positionMaterialFor(req.alpha, req.mode);
    const mesh = threeMeshOf(o, material);
    scene.add(mesh);
    meshes.push(mesh);
  }
  // The prepare option of the page's scene already split the models (render.html's path):
  // octosort itself gets prepare 'none' here, the split has its own tests.
  const options = { clip: req.clip, multiDraw: req.multiDraw, prepare: req.adapterPrepare ?? 'none', rayTest: req.rayTest, ...(req.raster ? { raster: req.raster } : {}), ...(req.pieceClip !== undefined ? { pieceClip: req.pieceClip } : {}) } as const;
  const os = req.mode === 'octosort' ? await Promise.all(meshes.map((m) => octosort(m, options))) : [];
  return { scene, meshes, octosort: os };
}

function builtFor(req: ThreeRenderRequest): Promise<Built> {
  const key = [req.scene, req.mode, req.material, req.alpha, req.prepare ?? 'none', req.adapterPrepare ?? 'none', req.clip ?? 'auto', req.multiDraw ?? 'auto', req.rayTest ?? true, req.raster ?? 'neutral', req.pieceClip ?? 'default'].join('|');
  let b = built.get(key);
  if (!b) {
    built.set(key, (b = build(req)));
    b.catch(() => built.delete(key));
  }
  return b;
}

const camera = new THREE.PerspectiveCamera();

/** The project's camera for a view (core/view.ts), set on three's camera as matrices. */
function setCamera(view: ViewSpec, radius: number, width: number, height: number): void {
  setCameraMatrices(camera, cameraForView(view, radius, width / height));
}

async function renderFrame(req: ThreeRenderRequest, view: ViewSpec): Promise<Built> {
  const b = await builtFor(req);
  const ps = await projectScene(req.scene, req.prepare);
  if (canvas.width !== req.width || canvas.height !== req.height) renderer.setSize(req.width, req.height, false);
  setCamera(view, ps.radius, req.width, req.height);
  renderer.render(b.scene, camera);
  return b;
}

function clipState(): boolean[] | null {
  const ext = gl.getExtension('WEBGL_clip_cull_distance');
  if (!ext) return null;
  return [0, 1, 2, 3, 4, 5].map((i) => gl.isEnabled(ext.CLIP_DISTANCE0_WEBGL + i));
}

async function render(req: ThreeRenderRequest): Promise<ThreeRenderResult> {
  const b = await renderFrame(req, req.view);
  const pixels = new Uint8Array(req.width * req.height * 4);
  gl.readPixels(0, 0, req.width, req.height, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
  flipRows(pixels, req.width, req.height);
  return {
    pixels: bytesToBase64(pixels),
    calls: renderer.info.render.calls,
    triangles: renderer.info.render.triangles,
    programs: renderer.info.programs?.length ?? 0,
    frameModes: b.octosort.map((o) => o.frame.mode),
    rasterNeutral: b.octosort.map((o) => o.rasterNeutral),
    pieceClip: b.octosort.map((o) => o.pieceClip),
    meshTriangles: b.meshes.reduce((n, m) => n + (m.geometry.index ? m.geometry.drawRange.count : 0) / 3, 0),
    glError: gl.getError(),
    clipEnabled: clipState(),
  };
}

async function programsOver(req: ThreeRenderRequest, views: ViewSpec[]): Promise<{ programs: number[]; glError: number; modes: string[] }> {
  const programs: number[] = [], modes = new Set<string>();
  let glError = 0;
  for (const v of views) {
    const b = await renderFrame(req, v);
    programs.push(renderer.info.programs?.length ?? 0);
    for (const o of b.octosort) modes.add(o.frame.mode);
    glError ||= gl.getError();
  }
  return { programs, glError, modes: [...modes] };
}

/** Meshes octosort must refuse (or, for 'nonindexed', accept): the message it gives. */
async function badInput(kind: string): Promise<string | null> {
  const g = new THREE.BoxGeometry();
  const m = new THREE.MeshBasicMaterial({ transparent: true, opacity: 0.5 });
  let mesh: THREE.Object3D;
  switch (kind) {
    case 'nonindexed': mesh = new THREE.Mesh(g.toNonIndexed(), m); break;
    case 'noposition': { const e = new THREE.BufferGeometry(); e.setAttribute('normal', new THREE.BufferAttribute(new Float32Array(9), 3)); mesh = new THREE.Mesh(e, m); break; }
    case 'points': mesh = new THREE.Points(g, new THREE.PointsMaterial()); break;
    case 'skinned': mesh = new THREE.SkinnedMesh(g, m); break;
    case 'instanced': mesh = new THREE.InstancedMesh(g, m, 4); break;
    case 'morph': g.morphAttributes.position = [g.getAttribute('position').clone()]; mesh = new THREE.Mesh(g, m); break;
    case 'transmission': mesh = new THREE.Mesh(g, new THREE.MeshPhysicalMaterial({ transmission: 1, transparent: true })); break;
    case 'multimaterial': mesh = new THREE.Mesh(g, [m, m]); break;
    case 'wireframe': mesh = new THREE.Mesh(g, new THREE.MeshBasicMaterial({ wireframe: true })); break;
    case 'raw-glsl1': mesh = new THREE.Mesh(g, new THREE.RawShaderMaterial({ vertexShader: 'void main(){}', fragmentShader: 'void main(){}' })); break;
    default: throw new Error(`unknown bad input ${kind}`);
  }
  try {
    const o = await octosort(mesh as THREE.Mesh, { worker: false });
    o.dispose();
    return null;
  } catch (e) {
    return e instanceof Error ? e.message : String(e);
  }
}

function loseAndRestoreContext(): Promise<void> {
  const ext = gl.getExtension('WEBGL_lose_context');
  if (!ext) return Promise.reject(new Error('WEBGL_lose_context is not available'));
  return new Promise((resolve) => {
    canvas.addEventListener('webglcontextlost', () => setTimeout(() => ext.restoreContext(), 10), { once: true });
    canvas.addEventListener('webglcontextrestored', () => setTimeout(resolve, 0), { once: true });
    ext.loseContext();
  });
}

async function timeFrames(req: ThreeRenderRequest, frames: number, warmup: number): Promise<{ medianMs: number; cpuMs: number; calls: number; triangles: number; modes: string[] }> {
  const one = new Uint8Array(4);
  const times: number[] = [], cpu: number[] = [];
  let b: Built | null = null;
  for (let i = 0; i < warmup + frames; i++) {
    const t0 = performance.now();
    b = await renderFrame(req, req.view);
    const t1 = performance.now();
    gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, one);
    if (i >= warmup) {
      times.push(performance.now() - t0);
      cpu.push(t1 - t0);
    }
  }
  times.sort((x, y) => x - y);
  cpu.sort((x, y) => x - y);
  return { medianMs: times[times.length >> 1], cpuMs: cpu[cpu.length >> 1], calls: renderer.info.render.calls, triangles: renderer.info.render.triangles, modes: b ? b.octosort.map((o) => o.frame.mode) : [] };
}

const RAW_VERTEX = `
in vec3 position;
uniform mat4 modelViewMatrix;
uniform mat4 projectionMatrix;
out vec3 vPos;
void main() {
  vPos = position;
  gl_Position = projectionMatrix * modelViewMatrix * vec4(position, 1.0);
}`;
const RAW_FRAGMENT = `
precision highp float;
in vec3 vPos;
out vec4 colour;
void main() {
  colour = vec4(clamp(vPos * 0.5 + 0.5, 0.0, 1.0) * 0.5, 0.5);
}`;

function checkMaterial(kind: string): THREE.Material {
  const common = { transparent: true, opacity: 0.5, depthWrite: false, side: THREE.DoubleSide };
  const texture = new THREE.DataTexture(new Uint8Array([255, 64, 64, 255, 64, 255, 64, 255, 64, 64, 255, 255, 255, 255, 64, 255]), 2, 2);
  texture.needsUpdate = true;
  switch (kind) {
    case 'lambert': return new THREE.MeshLambertMaterial({ ...common, color: 0xff8844 });
    case 'phong+map+fog': return new THREE.MeshPhongMaterial({ ...common, map: texture, shininess: 60 });
    case 'physical': return new THREE.MeshPhysicalMaterial({ ...common, color: 0x88ccff, clearcoat: 1, roughness: 0.3 });
    case 'shader': return new THREE.ShaderMaterial({ ...common, vertexShader: 'varying vec3 vN; void main() { vN = normal; gl_Position = projectionMatrix * modelViewMatrix * vec4(position, 1.0); }', fragmentShader: 'varying vec3 vN; void main() { gl_FragColor = vec4(abs(vN) * 0.5, 0.5); }' });
    case 'raw':
    case 'orthographic': return new THREE.RawShaderMaterial({ ...common, glslVersion: THREE.GLSL3, vertexShader: RAW_VERTEX, fragmentShader: RAW_FRAGMENT });
    default: throw new Error(`unknown material kind ${kind}`);
  }
}

async function materialsCheck(size: number): Promise<Array<{ kind: string; modes: string[]; covered: number[]; glError: number; programs: number }>> {
  const ps = await projectScene('teapot', 'none');
  const o = ps.objects[0];
  const m = o.model.mesh;
  const out = [];
  renderer.setSize(size, size, false);
  for (const kind of ['lambert', 'phong+map+fog', 'physical', 'shader', 'raw', 'orthographic']) {
    const scene = new THREE.Scene();
    scene.add(new THREE.AmbientLight(0xffffff, 0.3));
    const light = new THREE.PointLight(0xffffff, 30);
    light.position.set(2, 3, 2);
    scene.add(light);
    if (kind.includes('fog')) scene.fog = new THREE.Fog(0x000000, 0.5, 6);
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(m.positions, 3));
    g.setAttribute('normal', new THREE.BufferAttribute(m.normals, 3));
    const uv = new Float32Array((m.positions.length / 3) * 2);
    for (let v = 0; v < uv.length / 2; v++) { uv[2 * v] = m.positions[3 * v] * 2; uv[2 * v + 1] = m.positions[3 * v + 1] * 2; }
    g.setAttribute('uv', new THREE.BufferAttribute(uv, 2));
    g.setIndex(new THREE.BufferAttribute(m.indices, 1));
    const mesh = new THREE.Mesh(g, checkMaterial(kind));
    mesh.matrixAutoUpdate = false;
    mesh.matrix.fromArray(o.modelMatrix);
    scene.add(mesh);
    const handle = await octosort(mesh);
    const mm = o.modelMatrix;
    const views: ViewSpec[] = [
      { kind: 'look', eye: [mm[12] + 0.1 * mm[0], mm[13] + 0.05 * mm[5], mm[14] + 0.1 * mm[10]], target: [mm[12] + mm[0], mm[13] + 0.2 * mm[5], mm[14] + 0.3 * mm[10]] },
      { kind: 'test', frame: 90 },
    ];
    const modes: string[] = [], covered: number[] = [];
    let glError = 0;
    const pixels = new Uint8Array(size * size * 4);
    for (const v of views) {
      let cam: THREE.Camera = camera;
      setCamera(v, ps.radius, size, size);
      if (kind === 'orthographic') {
        const ortho = new THREE.OrthographicCamera(-1.5, 1.5, 1.5, -1.5, 0.01, 20);
        ortho.matrixAutoUpdate = false;
        ortho.matrixWorldAutoUpdate = false;
        ortho.matrixWorld.copy(camera.matrixWorld);
        ortho.matrixWorldInverse.copy(camera.matrixWorldInverse);
        cam = ortho;
      }
      renderer.render(scene, cam);
      gl.readPixels(0, 0, size, size, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
      let n = 0;
      for (let i = 0; i < pixels.length; i += 4) if (pixels[i] || pixels[i + 1] || pixels[i + 2]) n++;
      covered.push(n);
      modes.push(handle.frame.mode);
      glError ||= gl.getError();
    }
    out.push({ kind, modes, covered, glError, programs: renderer.info.programs?.length ?? 0 });
    handle.dispose();
  }
  return out;
}

/**
 * The teapot (MeshStandardMaterial, transparent, DoubleSide, castShadow) above an opaque
 * receiver, lit by a DirectionalLight with a shadow map, from a camera outside the teapot's
 * box: three's own mesh, the same mesh through octosort, the scene with castShadow off, and
 * the teapot alone (its screen footprint, which the comparisons leave out).
 */
async function shadowCheck(size: number): Promise<ShadowCheckResult> {
  const ps = await projectScene('teapot', 'none');
  const o = ps.objects[0];
  const scene = new THREE.Scene();
  scene.add(new THREE.AmbientLight(0xffffff, 0.3));
  const sun = new THREE.DirectionalLight(0xffffff, 2.5);
  // From the side and above: the shadow falls beside the teapot, mostly off its footprint.
  sun.position.set(o.modelMatrix[12] + 3, o.modelMatrix[13] + 4, o.modelMatrix[14] + 0.5);
  sun.target.position.set(o.modelMatrix[12], o.modelMatrix[13], o.modelMatrix[14]);
  sun.castShadow = true;
  sun.shadow.mapSize.set(512, 512);
  Object.assign(sun.shadow.camera, { left: -4, right: 4, top: 4, bottom: -4, near: 0.1, far: 20 });
  sun.shadow.camera.updateProjectionMatrix();
  scene.add(sun, sun.target);
  const floor = new THREE.Mesh(new THREE.PlaneGeometry(10, 10), new THREE.MeshLambertMaterial({ color: 0xbbbbbb }));
  floor.rotation.x = -Math.PI / 2;
  // The model's box is [-1, 1]^3 in model space: the floor a little below it.
  floor.position.set(o.modelMatrix[12], o.modelMatrix[13] - 1.2 * Math.abs(o.modelMatrix[5]), o.modelMatrix[14]);
  floor.receiveShadow = true;
  scene.add(floor);
  const material = new THREE.MeshStandardMaterial({ color: 0x66aaff, roughness: 0.4, metalness: 0.1, transparent: true, opacity: 0.6, depthWrite: false, side: THREE.DoubleSide });
  const teapot = threeMeshOf(o, material);
  teapot.castShadow = true;
  scene.add(teapot);
  renderer.setSize(size, size, false);
  const wasEnabled = renderer.shadowMap.enabled;
  renderer.shadowMap.enabled = true;
  const view: ViewSpec = { kind: 'look', eye: [o.modelMatrix[12] - 1.5, o.modelMatrix[13] + 4, o.modelMatrix[14] + 4], target: [o.modelMatrix[12] - 1, o.modelMatrix[13] - 1, o.modelMatrix[14]] };
  setCamera(view, ps.radius * 3, size, size);
  const shot = (): string => {
    renderer.render(scene, camera);
    const pixels = new Uint8Array(size * size * 4);
    gl.readPixels(0, 0, size, size, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
    return bytesToBase64(pixels);
  };
  try {
    const three = shot();
    const handle = await octosort(teapot);
    const withOctosort = shot();
    const mode = handle.frame.mode;
    const calls = renderer.info.render.calls;
    teapot.castShadow = false;
    const noShadow = shot();
    teapot.castShadow = true;
    floor.visible = false;
    const footprint = shot();
    floor.visible = true;
    handle.dispose();
    return { three, octosort: withOctosort, noShadow, footprint, mode, calls, glError: gl.getError() };
  } finally {
    renderer.shadowMap.enabled = wasEnabled;
    teapot.geometry.dispose();
    material.dispose();
    floor.geometry.dispose();
    (floor.material as THREE.Material).dispose();
    sun.shadow.dispose();
  }
}

/**
 * A GLB baked in the page (octosort bake's code, src/io/baked/write.ts) from the teapot, with
 * position colours (COLOR_0) and an unlit blended double-sided material, so that three's
 * GLTFLoader gives it the project's `position` shading. `corrupt` damages one stored order
 * before writing. The same bytes are loaded with the plugin and without; the plain mesh is
 * drawn, then octosort()-ed from its own geometry (the adapter's reference). Every build of
 * orders goes through one counted worker.
 */
async function gltfCheck(req: GltfCheckRequest): Promise<GltfCheckResult> {
  const ps = await projectScene('teapot', 'none');
  const o = ps.objects[0];
  const m = o.model.mesh;
  const { documentFromGeometry, writeBakedGlb } = await import('../src/io/baked/write');
  const { OCTOSORT_FIXED_ORDERS } = await import('../src/io/baked/extension');
  const { getMeshoptDecoder } = await import('../src/io/baked/meshopt');
  const { KHRMaterialsUnlit } = await import('@gltf-transform/extensions');
  const { document } = documentFromGeometry('teapot.obj', { positions: m.positions, indices: m.indices, normals: m.normals }, { prepare: req.prepare ?? 'none' });
  const primitive = document.getRoot().listMeshes()[0].listPrimitives()[0];
  const positions = primitive.getAttribute('POSITION')!.getArray() as Float32Array;
  primitive.setAttribute('COLOR_0', document.createAccessor().setType('VEC3').setArray(positionColours(positions) as Float32Array<ArrayBuffer>).setBuffer(document.getRoot().listBuffers()[0]));
  const unlit = document.createExtension(KHRMaterialsUnlit).createUnlit();
  primitive.setMaterial(document.createMaterial('glass').setAlphaMode('BLEND').setBaseColorFactor([1, 1, 1, req.alpha]).setDoubleSided(true).setExtension('KHR_materials_unlit', unlit));
  const stored = primitive.getExtension<BakedOrders>(OCTOSORT_FIXED_ORDERS)!;
  if (req.corrupt !== 'none') {
    const order = (req.corrupt === 'octant' ? stored.listOctants()[1] : stored.listOutside()[2]).getArray() as Uint16Array | Uint32Array;
    // Triangle order[7] drawn twice, order[6] never: not a permutation.
    order[6] = order[7];
  }
  const glb = await writeBakedGlb(document, req.compress ?? 'none');
  const bytes = glb.buffer.slice(glb.byteOffset, glb.byteOffset + glb.byteLength) as ArrayBuffer;

  const worker = new OctosortWorker(createDefaultWorker());
  let builds = 0;
  const build = worker.build.bind(worker);
  worker.build = (...args: Parameters<typeof build>) => { builds++; return build(...args); };
  const notices: string[] = [];
  const loader = async () => {
    const l = new GLTFLoader();
    if (req.compress === 'meshopt') l.setMeshoptDecoder(await getMeshoptDecoder());
    return l;
  };
  const withPlugin = (await loader()).register(octosortGLTFPlugin({ worker, onNotice: (n) => notices.push(n) }));
  const baked = await withPlugin.parseAsync(bytes, '');
  const buildsByPlugin = builds;
  const plain = await (await loader()).parseAsync(bytes, '');
  const place = (g: THREE.Group): THREE.Scene => {
    const scene = new THREE.Scene();
    g.matrixAutoUpdate = false;
    g.matrix.fromArray(o.modelMatrix);
    scene.add(g);
    scene.updateMatrixWorld(true);
    return scene;
  };
  const bakedScene = place(baked.scene), plainScene = place(plain.scene);
  const meshOf = (g: THREE.Object3D): THREE.Mesh => {
    let found: THREE.Mesh | null = null;
    g.traverse((x) => { if ((x as THREE.Mesh).isMesh) found = x as THREE.Mesh; });
    if (!found) throw new Error('no mesh in the loaded file');
    return found;
  };
  const plainMesh = meshOf(plain.scene);
  const result = (baked.userData.octosort ?? null) as OctosortGLTFResult | null;
  const out: GltfCheckResult = {
    notices, buildsByPlugin, buildsByAdapter: 0,
    fromFile: result ? result.fromFile : -1, octosortMeshes: result ? result.meshes.length : -1,
    pluginRasterNeutral: result ? result.meshes.map((h) => h.rasterNeutral) : [],
    pluginPieceClip: [],
    plainHasOctosort: plain.userData.octosort !== undefined,
    plainIndexCount: plainMesh.geometry.index?.count ?? -1,
    plainTriangles: m.indices.length / 3,
    plainMaterial: (plainMesh.material as THREE.Material).type,
    views: [], glError: 0,
  };
  renderer.setSize(req.size, req.size, false);
  const shot = (scene: THREE.Scene, view: ViewSpec) => {
    setCamera(view, ps.radius, req.size, req.size);
    renderer.render(scene, camera);
    const pixels = new Uint8Array(req.size * req.size * 4);
    gl.readPixels(0, 0, req.size, req.size, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
    flipRows(pixels, req.size, req.size);
    return { pixels: bytesToBase64(pixels), calls: renderer.info.render.calls };
  };
  const plainShots = req.views.map((v) => shot(plainScene, v).pixels);
  const before = builds;
  const adapter = await octosort(plainMesh, { worker });
  out.buildsByAdapter = builds - before;
  req.views.forEach((v, i) => {
    const p = shot(bakedScene, v);
    const a = shot(plainScene, v);
    out.views.push({ plugin: p.pixels, pluginCalls: p.calls, pluginMode: result?.meshes[0]?.frame.mode ?? 'none', adapter: a.pixels, plain: plainShots[i] });
  });
  out.glError = gl.getError();
  out.pluginPieceClip = result ? result.meshes.map((h) => h.pieceClip) : [];
  adapter.dispose();
  for (const h of result?.meshes ?? []) h.dispose();
  worker.terminate();
  return out;
}

/** A caller's GLB through GLTFLoader with the plugin (ThreePageApi.gltfStoredCheck). */
async function gltfStoredCheck(glb: string): Promise<{ notices: string[]; octosortMeshes: number; fromFile: number; builds: number }> {
  const bytes = base64ToBytes(glb);
  const worker = new OctosortWorker(createDefaultWorker());
  let builds = 0;
  const build = worker.build.bind(worker);
  worker.build = (...args: Parameters<typeof build>) => { builds++; return build(...args); };
  const notices: string[] = [];
  try {
    const loader = new GLTFLoader().register(octosortGLTFPlugin({ worker, onNotice: (n) => notices.push(n) }));
    const gltf = await loader.parseAsync(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength) as ArrayBuffer, '');
    const result = (gltf.userData.octosort ?? null) as OctosortGLTFResult | null;
    for (const h of result?.meshes ?? []) h.dispose();
    return { notices, octosortMeshes: result ? result.meshes.length : -1, fromFile: result ? result.fromFile : -1, builds };
  } finally {
    worker.terminate();
  }
}

const api: ThreePageApi = { render, programsOver, badInput, loseAndRestoreContext, timeFrames, materialsCheck, shadowCheck, gltfCheck, gltfStoredCheck, sceneCheck: (req) => sceneCheck(renderer, req) };
(window as unknown as { octosortThree: ThreePageApi }).octosortThree = api;
document.title = 'octosort three: ready';
