// three.html's scene-scope checks (octosort/three's OctosortScene): the assembly as a THREE.Group
// of meshes, drawn as one scene-scale octosort object, or per mesh with octosort(mesh) (three
// orders the meshes by their centres), or by three alone; the pixels go back to the test.
import * as THREE from 'three';
import { flipRows } from '../src/core/image';
import type { Scene } from '../src/core/scene';
import { cameraForView, type ViewSpec } from '../src/core/view';
import { loadScene } from '../src/io/scenes';
import { octosort, octosortScene, type OctosortMesh, type OctosortScene } from '../src/three/index';
import { bytesToBase64 } from './base64';
import { positionMaterial, setCameraMatrices, threeMeshOf } from './three-scene';
import type { OctosortWorker } from '../src/worker/client';
import type { SceneTree } from '../src/core/scene-tree/build';
import { mainThreadSceneBuilder, workerSceneBuilder, type SceneTreeBuilder } from '../src/worker/scene-builder';
import { createDefaultWorker } from '../src/three/default-worker';
import type { SceneCheckRequest, SceneCheckResult, SceneShot } from './three-api';

/** The project's `position` shading as a scene material: clamp(p * 0.5 + 0.5) of the model-space position, premultiplied. */
function positionSceneMaterial(alpha: number): THREE.ShaderMaterial {
  return new THREE.ShaderMaterial({
    glslVersion: THREE.GLSL3,
    uniforms: { alpha: { value: alpha } },
    vertexShader: 'out vec3 vBase;\nvoid main() {\n  vBase = clamp(position * 0.5 + 0.5, 0.0, 1.0);\n  gl_Position = octosortClipPosition();\n}',
    fragmentShader: 'in vec3 vBase;\nuniform float alpha;\nout highp vec4 fragColor;\nvoid main() {\n  fragColor = vec4(vBase * alpha, alpha);\n}',
    transparent: true, premultipliedAlpha: true, blending: THREE.NormalBlending, depthTest: false, depthWrite: false, side: THREE.DoubleSide, forceSinglePass: true,
  });
}

const COLOURS = [0xff4040, 0x40ff40, 0x4060ff, 0xffff40, 0xff40ff, 0x40ffff];

/**
 * The trees built by this page's checks, by scene, where built and build options: every
 * OctosortScene made by a later check of the same scene and options takes the tree already
 * built (a builder handing it back), so the suite builds each tree once (the rasters of one
 * check, the pieceClip and wholeOutside checks, the default material's). The first build of each
 * runs where the check asks (octosort/three's default: a module worker; worker: false this thread).
 */
const builtTrees = new Map<string, Promise<SceneTree>>();
// The adapter's own default: one module worker (createDefaultWorker), this thread only if it fails to load.
const pageWorker = workerSceneBuilder(createDefaultWorker, 'octosort/three (three.html)');
function sharedTrees(scene: string, onThread: boolean): OctosortWorker {
  const build: SceneTreeBuilder = onThread ? mainThreadSceneBuilder : pageWorker;
  const buildScene: SceneTreeBuilder = (objects, options) => {
    const { onProgress: _progress, ...rest } = options;
    const key = `${scene}|${onThread ? 'thread' : 'worker'}|${JSON.stringify(rest)}`;
    let tree = builtTrees.get(key);
    if (!tree) {
      tree = build(objects, options);
      builtTrees.set(key, tree);
      tree.catch(() => builtTrees.delete(key));
    }
    return tree;
  };
  return { buildScene } as unknown as OctosortWorker;
}

export async function sceneCheck(renderer: THREE.WebGLRenderer, req: SceneCheckRequest): Promise<SceneCheckResult> {
  const gl = renderer.getContext() as WebGL2RenderingContext;
  const ps: Scene = await loadScene(req.scene);
  const scene = new THREE.Scene();
  const group = new THREE.Group();
  group.name = req.scene;
  scene.add(group);
  const meshes = ps.objects.map((o, k) => {
    const material = req.mode === 'basic' || req.mode === 'opaque'
      ? new THREE.MeshBasicMaterial({ color: COLOURS[k % COLOURS.length], transparent: req.mode === 'basic', opacity: req.mode === 'basic' ? req.alpha : 1, depthTest: req.mode === 'opaque', depthWrite: req.mode === 'opaque', side: THREE.DoubleSide })
      : positionMaterial(req.alpha, THREE.DoubleSide, false);
    const mesh = threeMeshOf(o, material);
    group.add(mesh);
    return mesh;
  });
  renderer.setSize(req.size, req.size, false);
  const camera = new THREE.PerspectiveCamera();
  const shoot = (sceneObject: OctosortScene | null): SceneShot[] => req.views.map((view) => {
    setCameraMatrices(camera, cameraForView(view, ps.radius, 1));
    renderer.render(scene, camera);
    const pixels = new Uint8Array(req.size * req.size * 4);
    gl.readPixels(0, 0, req.size, req.size, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
    flipRows(pixels, req.size, req.size);
    const f = sceneObject?.frame;
    return { pixels: bytesToBase64(pixels), calls: renderer.info.render.calls, cellsDrawn: f?.cellsDrawn ?? 0, clippedCells: f?.clippedCells ?? 0, triangles: renderer.info.render.triangles, wholeCell: f?.wholeCell ?? false };
  });
  let sceneObject: OctosortScene | null = null;
  let perMesh: OctosortMesh[] = [];
  const rasterShots: SceneCheckResult['rasterShots'] = {};
  let shots: SceneShot[] = [];
  const t0 = performance.now();
  let buildMs = 0, pieceClip = false;
  if (req.mode === 'scene' || req.mode === 'basic') {
    // One tree for every raster (their build options are the same): the later scenes take the
    // first one's (sharedTrees), so a check of both rasters costs one build. Each scene is
    // disposed before the next is made (a live one's object would be a mesh of the group).
    const rasters = req.rasters ?? ['neutral'];
    const worker = { worker: sharedTrees(req.scene, req.worker === false) };
    for (const [i, raster] of rasters.entries()) {
      sceneObject?.dispose();
      sceneObject = await octosortScene(group, { ...(req.mode === 'scene' ? { material: positionSceneMaterial(req.alpha) } : {}), raster, ...(req.pieceClip !== undefined ? { pieceClip: req.pieceClip } : {}), ...(req.wholeOutside ? { wholeOutside: req.wholeOutside } : {}), ...worker });
      if (i === 0) buildMs = performance.now() - t0;
      rasterShots[raster] = shoot(sceneObject);
      if (i === 0) pieceClip = sceneObject.pieceClip;
      if (i === 0) shots = rasterShots[raster];
    }
  } else {
    if (req.mode === 'objects') perMesh = await Promise.all(meshes.map((m) => octosort(m)));
    buildMs = performance.now() - t0;
    shots = shoot(null);
  }
  const ext = gl.getExtension('WEBGL_clip_cull_distance');
  const result: SceneCheckResult = {
    shots,
    rasterShots,
    glError: gl.getError(),
    clipEnabled: ext ? [0, 1, 2, 3, 4, 5].map((i) => gl.isEnabled(ext.CLIP_DISTANCE0_WEBGL + i)) : null,
    pieceClip,
    elementBufferAfter: gl.getParameter(gl.ELEMENT_ARRAY_BUFFER_BINDING) !== null,
    cells: sceneObject?.sceneTree?.cells.length ?? 0,
    sceneTriangles: sceneObject?.sceneTree?.triangleCount ?? 0,
    hiddenMeshes: meshes.filter((m) => !m.visible).length,
    buildMs,
  };
  sceneObject?.dispose();
  for (const p of perMesh) p.dispose();
  result.visibleAfterDispose = meshes.filter((m) => m.visible).length;
  result.childrenAfterDispose = group.children.length;
  return result;
}
