// In-page half of test/webgl/clip-distance-state.browser.test.ts (loaded by the render page
// from the Vite dev server): frames of SceneDrawer (pieceClip, plain and clipped cells), of
// OctosortDrawer's clipped passes and of octosort/three's OctosortMesh (pieceClip around
// clipped passes), on contexts whose `isEnabled` is wrapped to count the queries on
// CLIP_DISTANCE0..7. The real state is read through the prototype's isEnabled (not counted).
import { mat4 } from 'gl-matrix';
import * as THREE from 'three';
import { buildMeshOrders, buildSceneTree, computeVertexNormals, scenePieceLayout } from '../../src/index';
import { OCTOSORT_FRAGMENT_CHUNK, OCTOSORT_VERTEX_CHUNK, OctosortDrawer, SCENE_PIECE_VERTEX_LAYOUT, SceneDrawer, clipDistanceStateChanged, scenePieceVertexData } from '../../src/webgl/index';
import { octosort } from '../../src/three/index';

const CLIP0 = 0x3000;
const realIsEnabled = WebGL2RenderingContext.prototype.isEnabled;

/** Counts isEnabled(CLIP_DISTANCE0..7) on this context only; `state()` reads CLIP_DISTANCE0..5 uncounted. */
function countClipQueries(gl: WebGL2RenderingContext) {
  let n = 0;
  (gl as { isEnabled: (cap: number) => boolean }).isEnabled = (cap: number) => {
    if (cap >= CLIP0 && cap < CLIP0 + 8) n++;
    return realIsEnabled.call(gl, cap);
  };
  return {
    take(): number { const k = n; n = 0; return k; },
    on(i: number): boolean { return realIsEnabled.call(gl, CLIP0 + i); },
    state(): boolean[] { return [0, 1, 2, 3, 4, 5].map((i) => realIsEnabled.call(gl, CLIP0 + i)); },
  };
}

function box(c: readonly number[], h: number) {
  const p: number[] = [];
  for (let i = 0; i < 8; i++) p.push(c[0] + (i & 1 ? h : -h), c[1] + (i & 2 ? h : -h), c[2] + (i & 4 ? h : -h));
  const positions = new Float32Array(p);
  const indices = new Uint32Array([0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5]);
  return { positions, indices, normals: computeVertexNormals(positions, indices) };
}

function link(gl: WebGL2RenderingContext, vs: string, fs: string): WebGLProgram {
  const p = gl.createProgram();
  for (const [t, s] of [[gl.VERTEX_SHADER, vs], [gl.FRAGMENT_SHADER, fs]] as const) {
    const sh = gl.createShader(t);
    if (!sh) throw new Error('createShader failed');
    gl.shaderSource(sh, s);
    gl.compileShader(sh);
    if (!gl.getShaderParameter(sh, gl.COMPILE_STATUS)) throw new Error(String(gl.getShaderInfoLog(sh)));
    gl.attachShader(p, sh);
  }
  gl.linkProgram(p);
  if (!gl.getProgramParameter(p, gl.LINK_STATUS)) throw new Error(String(gl.getProgramInfoLog(p)));
  return p;
}

/** An app program with both octosort chunks; gl_ClipDistance[3..5] = 1 (pieceClip's planes, never clipping). */
function appProgram(gl: WebGL2RenderingContext, prelude: string): WebGLProgram {
  const vs = `#version 300 es\n${prelude}\n${OCTOSORT_VERTEX_CHUNK}\nlayout(location=0) in vec3 aPosition; uniform mat4 uMvp;
void main() {
  gl_Position = uMvp * vec4(aPosition, 1.0);
  octosortVertex(aPosition, gl_Position);
#ifdef OCTOSORT_CLIP_DISTANCE
  gl_ClipDistance[3] = 1.0; gl_ClipDistance[4] = 1.0; gl_ClipDistance[5] = 1.0;
#endif
}`;
  const fs = `#version 300 es\nprecision highp float;\nprecision highp int;\n${OCTOSORT_FRAGMENT_CHUNK}\nout vec4 o; void main() { if (!octosortKeepFragment()) discard; o = vec4(0.5); }`;
  return link(gl, vs, fs);
}

const SIZE = 32;
const projection = mat4.perspective(mat4.create(), 1, 1, 0.01, 100) as Float32Array;
const look = (eye: [number, number, number]) => mat4.lookAt(mat4.create(), eye, [0.3, 0.2, 0.1], [0, 1, 0]) as Float32Array;
const OUTSIDE = look([6, 4, 5]);
const INSIDE = look([0.1, 0.05, 0.02]);

function covered(gl: WebGL2RenderingContext): number {
  const px = new Uint8Array(SIZE * SIZE * 4);
  gl.readPixels(0, 0, SIZE, SIZE, gl.RGBA, gl.UNSIGNED_BYTE, px);
  let n = 0;
  for (let i = 0; i < px.length; i += 4) if (px[i]) n++;
  return n;
}

export interface SceneProbeReport {
  extension: boolean;
  pieceClip: boolean;
  firstQueries: number;
  firstPlainCells: number;
  firstClippedCells: number;
  steadyQueries: number;
  steadyAfter: boolean[];
  /** Whether CLIP_DISTANCE3..5 were on before every plain run and clipped cell of the steady frames. */
  steadyPieceClipOn: boolean;
  toldOnQueries: number;
  toldOnAfter: boolean[];
  toldOnSteadyQueries: number;
  toldOnSteadyAfter: boolean[];
  untoldOffQueries: number;
  untoldOffPieceClipOn: boolean;
  untoldOffAfter: boolean[];
  toldOffAfter: boolean[];
  untoldOnQueries: number;
  untoldOnAfter: boolean[];
  restoredQueries: number;
  restoredPieceClipOn: boolean;
  restoredAfter: boolean[];
  restoredCovered: number;
  glError: number;
}

/** SceneDrawer with pieceClip on two interpenetrating boxes: outside (plain cells) and inside (a clipped cell) each frame. */
export async function probeSceneDrawer(): Promise<SceneProbeReport> {
  const canvas = document.createElement('canvas');
  canvas.width = SIZE; canvas.height = SIZE;
  const maybeGl = canvas.getContext('webgl2', { antialias: false });
  if (!maybeGl) throw new Error('no WebGL2');
  const gl: WebGL2RenderingContext = maybeGl;
  // The app's own loss handler, first: lets the context be restored.
  canvas.addEventListener('webglcontextlost', (e) => e.preventDefault());
  const q = countClipQueries(gl);
  const extension = gl.getExtension('WEBGL_clip_cull_distance') !== null;
  const I = [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1];
  const tree = buildSceneTree([{ mesh: box([0, 0, 0], 1), modelMatrix: I }, { mesh: box([0.7, 0.5, 0.3], 0.8), modelMatrix: I }], { leafTriangles: 16 });
  const layout = scenePieceLayout(tree);
  const drawer = new SceneDrawer(gl, tree, { raster: 'neutral', pieceLayout: layout, pieceClip: true });
  // The app's resources, made again after a context restore.
  let program!: WebGLProgram, vao!: WebGLVertexArrayObject;
  const setUp = () => {
    program = appProgram(gl, drawer.vertexPrelude);
    vao = gl.createVertexArray();
    gl.bindVertexArray(vao);
    gl.bindBuffer(gl.ARRAY_BUFFER, gl.createBuffer());
    gl.bufferData(gl.ARRAY_BUFFER, scenePieceVertexData(tree, layout), gl.STATIC_DRAW);
    gl.enableVertexAttribArray(0);
    gl.vertexAttribPointer(0, 3, gl.FLOAT, false, SCENE_PIECE_VERTEX_LAYOUT.floats * 4, 0);
  };
  setUp();
  let pieceOn = true;
  const checkPieceClip = () => { pieceOn &&= q.on(3) && q.on(4) && q.on(5); };
  const frame = (view: Float32Array) => {
    gl.viewport(0, 0, SIZE, SIZE);
    gl.useProgram(program);
    gl.bindVertexArray(vao);
    gl.uniformMatrix4fv(gl.getUniformLocation(program, 'uMvp'), false, mat4.multiply(mat4.create(), projection, view));
    const plan = drawer.plan({ viewMatrix: view, projectionMatrix: projection, viewport: new Int32Array([0, 0, SIZE, SIZE]) });
    drawer.draw(plan, { beforePlain: checkPieceClip, beforeClipped: checkPieceClip });
    return { plain: plan.scene.count - plan.scene.clippedCells, clipped: plan.scene.clippedCells };
  };
  const both = () => { frame(OUTSIDE); frame(INSIDE); };
  const a = frame(OUTSIDE), b = frame(INSIDE);
  const firstQueries = q.take();
  pieceOn = true;
  for (let k = 0; k < 3; k++) both();
  const steadyQueries = q.take(), steadyAfter = q.state(), steadyPieceClipOn = pieceOn;
  // The app had CLIP_DISTANCE4 on and told octosort.
  gl.enable(CLIP0 + 4);
  clipDistanceStateChanged(gl);
  both();
  const toldOnQueries = q.take(), toldOnAfter = q.state();
  both();
  const toldOnSteadyQueries = q.take(), toldOnSteadyAfter = q.state();
  // Then turns it off without telling: the documented failure mode (octosort's draw is right, CLIP_DISTANCE4 stays on).
  gl.disable(CLIP0 + 4);
  pieceOn = true;
  both();
  const untoldOffQueries = q.take(), untoldOffPieceClipOn = pieceOn, untoldOffAfter = q.state();
  gl.disable(CLIP0 + 4);
  clipDistanceStateChanged(gl);
  both();
  const toldOffAfter = q.state();
  q.take();
  // Turns one on without telling: off again after octosort's draw.
  gl.enable(CLIP0 + 4);
  both();
  const untoldOnQueries = q.take(), untoldOnAfter = q.state();
  // Lost and restored with CLIP_DISTANCE4 on and told: the restored context has every enable off.
  gl.enable(CLIP0 + 4);
  clipDistanceStateChanged(gl);
  both();
  const lose = gl.getExtension('WEBGL_lose_context');
  if (!lose) throw new Error('no WEBGL_lose_context');
  const event = (name: string) => new Promise<void>((resolve) => canvas.addEventListener(name, () => resolve(), { once: true }));
  const lost = event('webglcontextlost');
  lose.loseContext();
  await lost;
  // restoreContext only once the lost event's dispatch is over (a microtask after its first
  // listener is too early: Chrome has not yet seen preventDefault and ignores the call).
  await new Promise((resolve) => setTimeout(resolve, 20));
  const restored = event('webglcontextrestored');
  lose.restoreContext();
  await restored;
  // The loss is reported once by getError (CONTEXT_LOST_WEBGL): read it away.
  gl.getError();
  // The drawer first: it asks for the extensions again, which the app's shaders need.
  drawer.restore();
  setUp();
  q.take();
  pieceOn = true;
  frame(INSIDE);
  gl.clearColor(0, 0, 0, 1);
  gl.clear(gl.COLOR_BUFFER_BIT);
  frame(OUTSIDE);
  const restoredCovered = covered(gl);
  const restoredQueries = q.take(), restoredPieceClipOn = pieceOn, restoredAfter = q.state();
  const glError = gl.getError();
  drawer.dispose();
  return {
    extension, pieceClip: drawer.pieceClip, firstQueries, firstPlainCells: a.plain, firstClippedCells: b.clipped,
    steadyQueries, steadyAfter, steadyPieceClipOn, toldOnQueries, toldOnAfter, toldOnSteadyQueries, toldOnSteadyAfter,
    untoldOffQueries, untoldOffPieceClipOn, untoldOffAfter, toldOffAfter, untoldOnQueries, untoldOnAfter,
    restoredQueries, restoredPieceClipOn, restoredAfter, restoredCovered, glError,
  };
}

export interface DrawerProbeReport {
  clipped: boolean;
  firstQueries: number;
  steadyQueries: number;
  steadyAfter: boolean[];
  toldQueries: number;
  toldAfter: boolean[];
  toldSteadyQueries: number;
  toldSteadyAfter: boolean[];
  covered: number;
  glError: number;
}

/** OctosortDrawer, camera inside a box: clipped octant passes (CLIP_DISTANCE0..2) every frame. */
export function probeDrawer(): DrawerProbeReport {
  const canvas = document.createElement('canvas');
  canvas.width = SIZE; canvas.height = SIZE;
  const maybeGl = canvas.getContext('webgl2', { antialias: false });
  if (!maybeGl) throw new Error('no WebGL2');
  const gl: WebGL2RenderingContext = maybeGl;
  const q = countClipQueries(gl);
  const mesh = box([0.3, 0.2, 0.1], 1);
  const drawer = new OctosortDrawer(gl, buildMeshOrders(mesh), { clip: 'distance' });
  const program = appProgram(gl, drawer.vertexPrelude);
  const vao = gl.createVertexArray();
  gl.bindVertexArray(vao);
  gl.bindBuffer(gl.ARRAY_BUFFER, gl.createBuffer());
  gl.bufferData(gl.ARRAY_BUFFER, mesh.positions, gl.STATIC_DRAW);
  gl.enableVertexAttribArray(0);
  gl.vertexAttribPointer(0, 3, gl.FLOAT, false, 0, 0);
  gl.useProgram(program);
  gl.uniformMatrix4fv(gl.getUniformLocation(program, 'uMvp'), false, mat4.multiply(mat4.create(), projection, INSIDE));
  const model = new Float32Array([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]);
  const frame = () => drawer.planAndDraw({ modelMatrix: model, viewMatrix: INSIDE, projectionMatrix: projection, viewport: [0, 0, SIZE, SIZE] });
  const clipped = frame().clipped;
  const firstQueries = q.take();
  for (let k = 0; k < 3; k++) frame();
  const steadyQueries = q.take(), steadyAfter = q.state();
  gl.enable(CLIP0 + 1);
  clipDistanceStateChanged(gl);
  frame();
  const toldQueries = q.take(), toldAfter = q.state();
  gl.clearColor(0, 0, 0, 1);
  gl.clear(gl.COLOR_BUFFER_BIT);
  frame();
  const cov = covered(gl);
  const toldSteadyQueries = q.take(), toldSteadyAfter = q.state();
  gl.disable(CLIP0 + 1);
  clipDistanceStateChanged(gl);
  const glError = gl.getError();
  drawer.dispose();
  return { clipped, firstQueries, steadyQueries, steadyAfter, toldQueries, toldAfter, toldSteadyQueries, toldSteadyAfter, covered: cov, glError };
}

export interface ThreeProbeReport {
  mode: string;
  pieceClip: boolean;
  firstQueries: number;
  steadyQueries: number;
  steadyModes: string[];
  steadyAfter: boolean[];
  toldQueries: number;
  toldAfter: boolean[];
  toldSteadyQueries: number;
  toldSteadyAfter: boolean[];
  glError: number;
}

/** octosort/three: a split (prepare 'all') of two interpenetrating boxes, seen from inside: pieceClip around clipped passes. */
export async function probeThree(): Promise<ThreeProbeReport> {
  const canvas = document.createElement('canvas');
  canvas.width = SIZE; canvas.height = SIZE;
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: false });
  renderer.setSize(SIZE, SIZE, false);
  const gl = renderer.getContext() as WebGL2RenderingContext;
  const q = countClipQueries(gl);
  const a = box([0, 0, 0], 1), b = box([0.7, 0.5, 0.3], 0.8);
  const positions = new Float32Array([...a.positions, ...b.positions]);
  const indices = new Uint32Array([...a.indices, ...Array.from(b.indices, (i) => i + 8)]);
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
  geometry.setIndex(new THREE.BufferAttribute(indices, 1));
  geometry.computeVertexNormals();
  const mesh = new THREE.Mesh(geometry, new THREE.MeshBasicMaterial({ color: 0xffffff, transparent: true, opacity: 0.5, side: THREE.DoubleSide }));
  const scene = new THREE.Scene();
  scene.add(mesh);
  const om = await octosort(mesh, { prepare: 'all', worker: false, pieceClip: true });
  const camera = new THREE.PerspectiveCamera(60, 1, 0.01, 100);
  camera.position.set(0.1, 0.05, 0.02);
  camera.lookAt(0.3, 0.2, 0.1);
  camera.updateMatrixWorld();
  renderer.render(scene, camera);
  const mode = om.frame.mode, pieceClip = om.pieceClip;
  const firstQueries = q.take();
  const steadyModes: string[] = [];
  for (let k = 0; k < 3; k++) { renderer.render(scene, camera); steadyModes.push(om.frame.mode); }
  const steadyQueries = q.take(), steadyAfter = q.state();
  gl.enable(CLIP0 + 4);
  clipDistanceStateChanged(gl);
  renderer.render(scene, camera);
  const toldQueries = q.take(), toldAfter = q.state();
  renderer.render(scene, camera);
  const toldSteadyQueries = q.take(), toldSteadyAfter = q.state();
  gl.disable(CLIP0 + 4);
  clipDistanceStateChanged(gl);
  const glError = gl.getError();
  renderer.dispose();
  return { mode, pieceClip, firstQueries, steadyQueries, steadyModes, steadyAfter, toldQueries, toldAfter, toldSteadyQueries, toldSteadyAfter, glError };
}
