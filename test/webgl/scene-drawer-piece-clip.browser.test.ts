// SceneDrawer's pieceClip (octosort/webgl) leaves the app's GL state as it found it: the
// clip-distance enables CLIP_DISTANCE3..5 it turns on for the draw are off again afterwards,
// one the app had switched on (and told octosort, clipDistanceStateChanged) stays on, the element buffer binding is the app's, also when a
// clipped cell's draw throws (a program without the octosort chunks). pieceClip without
// raster 'neutral' is a clear error, and so is a negative pieceClipMarginPx; the band follows
// pieceClipMarginPx; on a context without WEBGL_clip_cull_distance pieceClip is off and the
// drawer draws without it. (The images and counts: test/browser/octosort-scene.)
import { describe, expect, it } from 'vitest';
import { mat4 } from 'gl-matrix';
import { useRenderPage } from '../support/browser';

interface Report {
  extension: boolean;
  pieceClip: boolean;
  pieces: number;
  calls: number;
  afterPlain: boolean[];
  appKept: boolean[];
  afterError: boolean[];
  errorMessage: string;
  elementsKept: boolean;
  glError: number;
  retessError: string;
  marginError: string;
  withMargin: number;
  withHalfMargin: number;
  fallback: { pieceClip: boolean; margin: number; calls: number; glError: number };
}

const SCRIPT = `async (m) => {
  const core = await import('/src/index.ts');
  const webgl = await import('/src/webgl/index.ts');
  const canvas = document.createElement('canvas');
  canvas.width = 32; canvas.height = 32;
  const gl = canvas.getContext('webgl2', { antialias: false });
  const ext = gl.getExtension('WEBGL_clip_cull_distance');
  const box = (c, h) => {
    const p = [];
    for (let i = 0; i < 8; i++) p.push(c[0] + (i & 1 ? h : -h), c[1] + (i & 2 ? h : -h), c[2] + (i & 4 ? h : -h));
    const positions = new Float32Array(p);
    const indices = new Uint32Array([0,2,1, 1,2,3, 4,5,6, 5,7,6, 0,1,4, 1,5,4, 2,6,3, 3,6,7, 0,4,2, 2,4,6, 1,3,5, 3,7,5]);
    return { positions, indices, normals: core.computeVertexNormals(positions, indices) };
  };
  const I = [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1];
  // Two interpenetrating boxes: the intersection cut makes pieces.
  const tree = core.buildSceneTree([{ mesh: box([0, 0, 0], 1), modelMatrix: I }, { mesh: box([0.7, 0.5, 0.3], 0.8), modelMatrix: I }], { leafTriangles: 16 });
  const layout = core.scenePieceLayout(tree);
  const drawer = new webgl.SceneDrawer(gl, tree, { raster: 'neutral', pieceLayout: layout, pieceClip: true });
  const bare = (() => {
    const p = gl.createProgram();
    for (const [t, s] of [[gl.VERTEX_SHADER, '#version 300 es\\nlayout(location=0) in vec3 aPosition; void main() { gl_Position = vec4(aPosition * 0.1, 1.0); }'],
      [gl.FRAGMENT_SHADER, '#version 300 es\\nprecision highp float; out vec4 o; void main() { o = vec4(1.0); }']]) {
      const sh = gl.createShader(t); gl.shaderSource(sh, s); gl.compileShader(sh); gl.attachShader(p, sh);
    }
    gl.linkProgram(p);
    return p;
  })();
  const vao = gl.createVertexArray();
  gl.bindVertexArray(vao);
  const vb = gl.createBuffer();
  gl.bindBuffer(gl.ARRAY_BUFFER, vb);
  gl.bufferData(gl.ARRAY_BUFFER, webgl.scenePieceVertexData(tree, layout), gl.STATIC_DRAW);
  gl.enableVertexAttribArray(0);
  gl.vertexAttribPointer(0, 3, gl.FLOAT, false, webgl.SCENE_PIECE_VERTEX_LAYOUT.floats * 4, 0);
  const appElements = gl.createBuffer();
  gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, appElements);
  gl.useProgram(bare);
  const c0 = ext ? ext.CLIP_DISTANCE0_WEBGL : 0;
  const enables = () => ext ? [3, 4, 5].map((i) => gl.isEnabled(c0 + i)) : [];
  const frame = (viewMatrix) => ({ viewMatrix: new Float32Array(viewMatrix), projectionMatrix: new Float32Array(m.projection), viewport: new Int32Array([0, 0, 32, 32]) });
  const plan = drawer.plan(frame(m.outside));
  const calls = drawer.draw(plan);
  const afterPlain = enables();
  let appKept = [];
  if (ext) { gl.enable(c0 + 4); webgl.clipDistanceStateChanged(gl); drawer.draw(plan); appKept = enables(); gl.disable(c0 + 4); webgl.clipDistanceStateChanged(gl); }
  let errorMessage = '';
  const inside = drawer.plan(frame(m.inside));
  try { drawer.draw(inside); } catch (e) { errorMessage = String(e.message); }
  const afterError = enables();
  const elementsKept = gl.getParameter(gl.ELEMENT_ARRAY_BUFFER_BINDING) === appElements;
  const glError = gl.getError();
  let retessError = '';
  try { new webgl.SceneDrawer(gl, tree, { pieceClip: true }); } catch (e) { retessError = String(e.message); }
  let marginError = '';
  try { new webgl.SceneDrawer(gl, tree, { raster: 'neutral', pieceLayout: layout, pieceClip: true, pieceClipMarginPx: -1 }); } catch (e) { marginError = String(e.message); }
  // The band per clip w follows pieceClipMarginPx (default 1/16 px).
  const withMargin = drawer.plan(frame(m.outside)).pieceMarginPerW;
  const half = new webgl.SceneDrawer(gl, tree, { raster: 'neutral', pieceLayout: layout, pieceClip: true, pieceClipMarginPx: 1 / 32 });
  const withHalfMargin = half.plan(frame(m.outside)).pieceMarginPerW;
  half.dispose();
  drawer.dispose();
  // The fallback: a context without WEBGL_clip_cull_distance (getExtension hides it). pieceClip is
  // asked for but off, the margin 0, and the draw works with the app's plain program.
  const canvas2 = document.createElement('canvas');
  canvas2.width = 32; canvas2.height = 32;
  const gl2 = canvas2.getContext('webgl2', { antialias: false });
  const own = gl2.getExtension.bind(gl2);
  gl2.getExtension = (name) => name === 'WEBGL_clip_cull_distance' ? null : own(name);
  const d2 = new webgl.SceneDrawer(gl2, tree, { raster: 'neutral', pieceLayout: layout, pieceClip: true });
  const p2 = gl2.createProgram();
  for (const [t, src] of [[gl2.VERTEX_SHADER, '#version 300 es\\nlayout(location=0) in vec3 aPosition; void main() { gl_Position = vec4(aPosition * 0.1, 1.0); }'],
    [gl2.FRAGMENT_SHADER, '#version 300 es\\nprecision highp float; out vec4 o; void main() { o = vec4(1.0); }']]) {
    const sh = gl2.createShader(t); gl2.shaderSource(sh, src); gl2.compileShader(sh); gl2.attachShader(p2, sh);
  }
  gl2.linkProgram(p2);
  gl2.useProgram(p2);
  const vao2 = gl2.createVertexArray();
  gl2.bindVertexArray(vao2);
  const vb2 = gl2.createBuffer();
  gl2.bindBuffer(gl2.ARRAY_BUFFER, vb2);
  gl2.bufferData(gl2.ARRAY_BUFFER, webgl.scenePieceVertexData(tree, layout), gl2.STATIC_DRAW);
  gl2.enableVertexAttribArray(0);
  gl2.vertexAttribPointer(0, 3, gl2.FLOAT, false, webgl.SCENE_PIECE_VERTEX_LAYOUT.floats * 4, 0);
  const plan2 = d2.plan(frame(m.outside));
  const fallback = { pieceClip: d2.pieceClip, margin: plan2.pieceMarginPerW, calls: d2.draw(plan2), glError: gl2.getError() };
  d2.dispose();
  return { extension: !!ext, pieceClip: drawer.pieceClip, pieces: layout.pieceCount, calls, afterPlain, appKept, afterError, errorMessage, elementsKept, glError, retessError, marginError, withMargin, withHalfMargin, fallback };
}`;

describe('octosort/webgl SceneDrawer pieceClip: the app\'s GL state', () => {
  const page = useRenderPage();
  it('puts CLIP_DISTANCE3..5 back as found, after plain cells and after a failing clipped cell', async () => {
    const look = (eye: [number, number, number]): number[] => Array.from(mat4.lookAt(mat4.create(), eye, [0.3, 0.2, 0.1], [0, 1, 0]));
    // Outside both boxes (every cell plain) and inside them (the camera's cell clipped).
    const m = { projection: Array.from(mat4.perspective(mat4.create(), 1, 1, 0.01, 100)), outside: look([6, 4, 5]), inside: look([0.1, 0.05, 0.02]) };
    const r = await page.session().page.evaluate(`(${SCRIPT})(${JSON.stringify(m)})`) as Report;
    expect(r.extension).toBe(true);
    expect(r.pieceClip).toBe(true);
    expect(r.pieces).toBeGreaterThan(0);
    expect(r.calls).toBeGreaterThan(0);
    expect(r.afterPlain).toEqual([false, false, false]);
    expect(r.appKept).toEqual([false, true, false]);
    expect(r.errorMessage).toMatch(/octosort_windowToRay|OCTOSORT_VERTEX_CHUNK/);
    expect(r.afterError).toEqual([false, false, false]);
    expect(r.elementsKept).toBe(true);
    expect(r.glError).toBe(0);
    expect(r.retessError).toMatch(/pieceClip needs raster 'neutral'/);
    expect(r.marginError).toMatch(/pieceClipMarginPx=-1 is not a number >= 0/);
    expect(r.withMargin).toBeGreaterThan(0);
    expect(r.withHalfMargin / r.withMargin).toBeCloseTo(0.5, 6);
    // Without the extension: no piece clip, no margin, the draw still issued without a GL error.
    expect(r.fallback).toMatchObject({ pieceClip: false, margin: 0, glError: 0 });
    expect(r.fallback.calls).toBeGreaterThan(0);
    expect(page.session().errors).toEqual([]);
  });
});
