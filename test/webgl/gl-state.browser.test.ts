// The raw WebGL2 API (octosort/webgl) leaves the app's GL state as it found it: the app's
// program, vertex array and that vertex array's element buffer, the array buffer binding, and
// the clip-distance enables (off again after octosort's clipped passes, still on where the app
// had switched one on and told octosort, clipDistanceStateChanged). Checked with getParameter / isEnabled in Chromium, in every clip and
// draw mode, with a camera inside the mesh so the plan is clipped octant passes.
import { describe, expect, it } from 'vitest';
import { useRenderPage } from '../support/browser';

interface StateReport {
  mode: string;
  clipped: boolean;
  passes: number;
  calls: number;
  features: { clipDistance: boolean; multiDraw: boolean };
  programKept: boolean;
  vaoKept: boolean;
  elementsKept: boolean;
  arrayBufferKept: boolean;
  clipEnabledAfter: boolean[];
  appClipKept: boolean;
  elementsKeptByConstructor: boolean;
  glError: number;
  coloured: number;
  checksum: number;
  missingChunkError: string;
  stateAfterError: boolean;
}

// Runs in the page, served by the repo's Vite dev server, importing the library from source.
const SCRIPT = `async (mode) => {
  const core = await import('/src/index.ts');
  const webgl = await import('/src/webgl/index.ts');
  const canvas = document.createElement('canvas');
  canvas.width = 48; canvas.height = 40;
  const gl = canvas.getContext('webgl2', { antialias: false, preserveDrawingBuffer: true });
  const options = { clip: mode.clip, multiDraw: mode.multiDraw };
  const features = webgl.octosortFeatures(gl, options);
  const link = (vs, fs) => {
    const p = gl.createProgram();
    for (const [t, s] of [[gl.VERTEX_SHADER, vs], [gl.FRAGMENT_SHADER, fs]]) {
      const sh = gl.createShader(t); gl.shaderSource(sh, s); gl.compileShader(sh);
      if (!gl.getShaderParameter(sh, gl.COMPILE_STATUS)) throw new Error(gl.getShaderInfoLog(sh));
      gl.attachShader(p, sh);
    }
    gl.linkProgram(p);
    if (!gl.getProgramParameter(p, gl.LINK_STATUS)) throw new Error(gl.getProgramInfoLog(p));
    return p;
  };
  const vs = '#version 300 es\\n' + features.vertexPrelude + '\\n' + webgl.OCTOSORT_VERTEX_CHUNK +
    '\\nlayout(location=0) in vec3 aPosition; uniform mat4 uMvp; out vec3 vP;' +
    '\\nvoid main() { vP = aPosition; gl_Position = uMvp * vec4(aPosition, 1.0); octosortVertex(aPosition, gl_Position); }';
  const fs = '#version 300 es\\nprecision highp float;\\nprecision highp int;\\n' + webgl.OCTOSORT_FRAGMENT_CHUNK +
    '\\nin vec3 vP; out vec4 o; void main() { if (!octosortKeepFragment()) discard; o = vec4(clamp(vP * 0.5 + 0.5, 0.0, 1.0) * 0.5, 0.5); }';
  const program = link(vs, fs);
  const bare = link('#version 300 es\\nlayout(location=0) in vec3 aPosition; uniform mat4 uMvp; void main() { gl_Position = uMvp * vec4(aPosition, 1.0); }',
    '#version 300 es\\nprecision highp float; out vec4 o; void main() { o = vec4(1.0); }');

  // A box of 12 triangles, 6 faces, seen from inside: every octant pass has something.
  const positions = new Float32Array([-1,-1,-1, 1,-1,-1, 1,1,-1, -1,1,-1, -1,-1,1, 1,-1,1, 1,1,1, -1,1,1]);
  const indices = new Uint32Array([0,1,2, 0,2,3, 4,6,5, 4,7,6, 0,4,5, 0,5,1, 3,2,6, 3,6,7, 0,3,7, 0,7,4, 1,5,6, 1,6,2]);
  const vao = gl.createVertexArray();
  gl.bindVertexArray(vao);
  const vertices = gl.createBuffer();
  gl.bindBuffer(gl.ARRAY_BUFFER, vertices);
  gl.bufferData(gl.ARRAY_BUFFER, positions, gl.STATIC_DRAW);
  gl.enableVertexAttribArray(0);
  gl.vertexAttribPointer(0, 3, gl.FLOAT, false, 0, 0);
  const appElements = gl.createBuffer();
  gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, appElements);
  gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, new Uint16Array(indices), gl.STATIC_DRAW);
  const otherArray = gl.createBuffer();
  gl.bindBuffer(gl.ARRAY_BUFFER, otherArray);
  gl.useProgram(program);

  // Made while the app's vertex array is bound: must not rewire it.
  const drawer = new webgl.OctosortDrawer(gl, core.buildMeshOrders({ positions, indices }), options);
  const elementsKeptByConstructor = gl.getParameter(gl.ELEMENT_ARRAY_BUFFER_BINDING) === appElements && gl.getParameter(gl.VERTEX_ARRAY_BINDING) === vao;

  const view = new Float32Array(16), projection = new Float32Array(16), model = new Float32Array([1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]);
  // Eye inside the box at (0.2, 0.1, 0.3) looking towards (1, 0.5, -0.2), 60 degree fov.
  const eye = [0.2, 0.1, 0.3], target = [1, 0.5, -0.2];
  const f = [target[0]-eye[0], target[1]-eye[1], target[2]-eye[2]]; const fl = Math.hypot(...f); f.forEach((v,i)=>f[i]=v/fl);
  const up = [0,1,0]; const s = [f[1]*up[2]-f[2]*up[1], f[2]*up[0]-f[0]*up[2], f[0]*up[1]-f[1]*up[0]]; const sl = Math.hypot(...s); s.forEach((v,i)=>s[i]=v/sl);
  const u = [s[1]*f[2]-s[2]*f[1], s[2]*f[0]-s[0]*f[2], s[0]*f[1]-s[1]*f[0]];
  view.set([s[0],u[0],-f[0],0, s[1],u[1],-f[1],0, s[2],u[2],-f[2],0, -(s[0]*eye[0]+s[1]*eye[1]+s[2]*eye[2]), -(u[0]*eye[0]+u[1]*eye[1]+u[2]*eye[2]), f[0]*eye[0]+f[1]*eye[1]+f[2]*eye[2], 1]);
  const t = 1 / Math.tan(Math.PI / 6), aspect = canvas.width / canvas.height, n = 0.01, fa = 10;
  projection.set([t/aspect,0,0,0, 0,t,0,0, 0,0,(fa+n)/(n-fa),-1, 0,0,2*fa*n/(n-fa),0]);
  const mvp = new Float32Array(16);
  for (let c = 0; c < 4; c++) for (let r = 0; r < 4; r++) { let v = 0; for (let k = 0; k < 4; k++) v += projection[k*4+r] * view[c*4+k]; mvp[c*4+r] = v; }

  gl.viewport(0, 0, canvas.width, canvas.height);
  gl.clearColor(0, 0, 0, 1); gl.clear(gl.COLOR_BUFFER_BIT);
  gl.enable(gl.BLEND); gl.blendFunc(gl.ONE, gl.ONE_MINUS_SRC_ALPHA);
  gl.uniformMatrix4fv(gl.getUniformLocation(program, 'uMvp'), false, mvp);
  const clip0 = features.clipDistance0;
  const plan = drawer.plan({ modelMatrix: model, viewMatrix: view, projectionMatrix: projection, viewport: [0, 0, canvas.width, canvas.height] });
  const calls = drawer.draw(plan);
  const clipEnabledAfter = clip0 === null ? [false, false, false] : [0, 1, 2].map((i) => gl.isEnabled(clip0 + i));
  const programKept = gl.getParameter(gl.CURRENT_PROGRAM) === program;
  const vaoKept = gl.getParameter(gl.VERTEX_ARRAY_BINDING) === vao;
  const elementsKept = gl.getParameter(gl.ELEMENT_ARRAY_BUFFER_BINDING) === appElements;
  const arrayBufferKept = gl.getParameter(gl.ARRAY_BUFFER_BINDING) === otherArray;
  const glError = gl.getError();
  const pixels = new Uint8Array(canvas.width * canvas.height * 4);
  gl.readPixels(0, 0, canvas.width, canvas.height, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
  let coloured = 0, checksum = 0;
  for (let i = 0; i < pixels.length; i += 4) { if (pixels[i] || pixels[i+1] || pixels[i+2]) coloured++; checksum = (checksum * 31 + pixels[i] + 7 * pixels[i+1] + 13 * pixels[i+2]) >>> 0; }

  // An app that enabled a clip distance itself (and told octosort) keeps it enabled.
  let appClipKept = true;
  if (clip0 !== null) { gl.enable(clip0 + 1); webgl.clipDistanceStateChanged(gl); drawer.draw(plan); appClipKept = gl.isEnabled(clip0 + 1) && !gl.isEnabled(clip0) && !gl.isEnabled(clip0 + 2); gl.disable(clip0 + 1); webgl.clipDistanceStateChanged(gl); }

  // A clipped plan with a program that lacks the chunks: a clear error, state still the app's.
  gl.useProgram(bare);
  let missingChunkError = '';
  try { drawer.draw(plan); } catch (e) { missingChunkError = String(e.message); }
  const stateAfterError = gl.getParameter(gl.ELEMENT_ARRAY_BUFFER_BINDING) === appElements && gl.getParameter(gl.CURRENT_PROGRAM) === bare && (clip0 === null || !gl.isEnabled(clip0));
  drawer.dispose();
  return { mode: JSON.stringify(mode), clipped: plan.clipped, passes: plan.passes.passes.length, calls, features: { clipDistance: features.clipDistance, multiDraw: features.multiDraw },
    programKept, vaoKept, elementsKept, arrayBufferKept, clipEnabledAfter, appClipKept, elementsKeptByConstructor, glError: glError + gl.getError(), coloured, checksum, missingChunkError, stateAfterError };
}`;

describe('octosort/webgl: the app\'s GL state', () => {
  const page = useRenderPage();
  const modes = [
    { clip: 'distance', multiDraw: 'on' },
    { clip: 'distance', multiDraw: 'off' },
    { clip: 'discard', multiDraw: 'on' },
    { clip: 'discard', multiDraw: 'off' },
  ];

  it('is left as found after clipped octant passes, in every clip and draw mode, with the same image', async () => {
    const reports: StateReport[] = [];
    for (const mode of modes) reports.push(await page.session().page.evaluate(`(${SCRIPT})(${JSON.stringify(mode)})`) as StateReport);
    for (const r of reports) {
      expect(r.clipped, r.mode).toBe(true);
      expect(r.passes, r.mode).toBeGreaterThanOrEqual(2);
      expect(r.calls, r.mode).toBe(r.features.multiDraw ? 1 : r.passes);
      expect(r.features.clipDistance, r.mode).toBe(r.mode.includes('distance'));
      expect(r.programKept && r.vaoKept && r.elementsKept && r.arrayBufferKept, r.mode).toBe(true);
      expect(r.elementsKeptByConstructor, r.mode).toBe(true);
      expect(r.clipEnabledAfter, r.mode).toEqual([false, false, false]);
      expect(r.appClipKept, r.mode).toBe(true);
      expect(r.glError, r.mode).toBe(0);
      expect(r.missingChunkError, r.mode).toMatch(/octosort_windowToRay|OCTOSORT_VERTEX_CHUNK/);
      expect(r.stateAfterError, r.mode).toBe(true);
      // Seen from inside, the box covers the whole view.
      expect(r.coloured, r.mode).toBe(48 * 40);
    }
    expect(new Set(reports.map((r) => r.checksum)).size).toBe(1);
    expect(page.session().errors).toEqual([]);
  });
});
