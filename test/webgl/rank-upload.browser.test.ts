// In Chromium (SwiftShader): an OctosortDrawer made from rank tables (MeshOrders' default form)
// holds, read back with getBufferSubData, the very bytes of the expanded index data
// (orderIndexData of the expanded form, what the drawer uploaded in 0.2.0), and draws
// the same pixels as one made from the expanded form, with clipped octant passes (camera inside)
// and one plain pass (camera outside), at 16- and 32-bit indices.
import { describe, expect, it } from 'vitest';
import { useRenderPage } from '../support/browser';

interface Report {
  case: string;
  sameBuffer: boolean;
  bufferBytes: number;
  triangles: number;
  samePixels: boolean[];
  clipped: boolean[];
  coloured: number[];
  glError: number;
}

const SCRIPT = `async (padVertices) => {
  const core = await import('/src/index.ts');
  const webgl = await import('/src/webgl/index.ts');
  const { sphereGeometry } = await import('/src/core/scenes/sphere.ts');
  const canvas = document.createElement('canvas');
  canvas.width = 64; canvas.height = 64;
  const gl = canvas.getContext('webgl2', { antialias: false, preserveDrawingBuffer: true });
  const features = webgl.octosortFeatures(gl);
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
  const program = link('#version 300 es\\n' + features.vertexPrelude + '\\n' + webgl.OCTOSORT_VERTEX_CHUNK +
    '\\nlayout(location=0) in vec3 aPosition; uniform mat4 uMvp; out vec3 vP;' +
    '\\nvoid main() { vP = aPosition; gl_Position = uMvp * vec4(aPosition, 1.0); octosortVertex(aPosition, gl_Position); }',
    '#version 300 es\\nprecision highp float;\\nprecision highp int;\\n' + webgl.OCTOSORT_FRAGMENT_CHUNK +
    '\\nin vec3 vP; out vec4 o; void main() { if (!octosortKeepFragment()) discard; o = vec4(clamp(vP * 0.5 + 0.5, 0.0, 1.0) * 0.4, 0.4); }');

  // Two nested spheres (transparent layers whose order matters), optionally with unused
  // vertices at the centre so the vertex ids need 32 bits.
  const a = sphereGeometry(40, 20), b = sphereGeometry(30, 16);
  const va = a.positions.length / 3, vb = b.positions.length / 3;
  const positions = new Float32Array((va + vb + padVertices) * 3);
  positions.set(a.positions);
  for (let i = 0; i < b.positions.length; i++) positions[a.positions.length + i] = b.positions[i] * 0.6 + (i % 3 === 0 ? 0.2 : 0);
  const indices = new Uint32Array(a.indices.length + b.indices.length);
  indices.set(a.indices);
  for (let i = 0; i < b.indices.length; i++) indices[a.indices.length + i] = b.indices[i] + va;

  const vao = gl.createVertexArray();
  gl.bindVertexArray(vao);
  gl.bindBuffer(gl.ARRAY_BUFFER, gl.createBuffer());
  gl.bufferData(gl.ARRAY_BUFFER, positions, gl.STATIC_DRAW);
  gl.enableVertexAttribArray(0);
  gl.vertexAttribPointer(0, 3, gl.FLOAT, false, 0, 0);
  gl.bindVertexArray(null);

  const lookAt = (eye, target) => {
    const f = [target[0]-eye[0], target[1]-eye[1], target[2]-eye[2]]; const fl = Math.hypot(...f); f.forEach((v,i)=>f[i]=v/fl);
    const up = [0,1,0]; const s = [f[1]*up[2]-f[2]*up[1], f[2]*up[0]-f[0]*up[2], f[0]*up[1]-f[1]*up[0]]; const sl = Math.hypot(...s); s.forEach((v,i)=>s[i]=v/sl);
    const u = [s[1]*f[2]-s[2]*f[1], s[2]*f[0]-s[0]*f[2], s[0]*f[1]-s[1]*f[0]];
    return new Float32Array([s[0],u[0],-f[0],0, s[1],u[1],-f[1],0, s[2],u[2],-f[2],0, -(s[0]*eye[0]+s[1]*eye[1]+s[2]*eye[2]), -(u[0]*eye[0]+u[1]*eye[1]+u[2]*eye[2]), f[0]*eye[0]+f[1]*eye[1]+f[2]*eye[2], 1]);
  };
  const t = 1 / Math.tan(Math.PI / 6), n = 0.01, fa = 20;
  const projection = new Float32Array([t,0,0,0, 0,t,0,0, 0,0,(fa+n)/(n-fa),-1, 0,0,2*fa*n/(n-fa),0]);
  const model = new Float32Array([1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]);
  const views = [lookAt([0.1, 0.15, 0.2], [1, 0.4, -0.3]), lookAt([2.6, 0.4, 0.3], [0, 0, 0])];

  const render = (drawer) => {
    const out = [];
    for (const view of views) {
      const mvp = new Float32Array(16);
      for (let c = 0; c < 4; c++) for (let r = 0; r < 4; r++) { let v = 0; for (let k = 0; k < 4; k++) v += projection[k*4+r] * view[c*4+k]; mvp[c*4+r] = v; }
      gl.viewport(0, 0, 64, 64);
      gl.clearColor(0, 0, 0, 1); gl.clear(gl.COLOR_BUFFER_BIT);
      gl.enable(gl.BLEND); gl.blendFunc(gl.ONE, gl.ONE_MINUS_SRC_ALPHA);
      gl.useProgram(program);
      gl.uniformMatrix4fv(gl.getUniformLocation(program, 'uMvp'), false, mvp);
      gl.bindVertexArray(vao);
      const plan = drawer.plan({ modelMatrix: model, viewMatrix: view, projectionMatrix: projection, viewport: [0, 0, 64, 64] });
      drawer.draw(plan);
      gl.bindVertexArray(null);
      const pixels = new Uint8Array(64 * 64 * 4);
      gl.readPixels(0, 0, 64, 64, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
      out.push({ pixels, clipped: plan.clipped });
    }
    return out;
  };
  const readBack = (drawer) => {
    const data = new Uint8Array(drawer.byteLength);
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, drawer['buffer']);
    gl.getBufferSubData(gl.ELEMENT_ARRAY_BUFFER, 0, data);
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, null);
    return data;
  };
  const equal = (x, y) => x.length === y.length && x.every((v, i) => v === y[i]);

  const mesh = { positions, indices };
  const ranks = new webgl.OctosortDrawer(gl, core.buildMeshOrders(mesh, { outside: 'all' }));
  const expandedOrders = core.buildMeshOrders(mesh, { outside: 'all', indexData: 'expanded' });
  const expanded = new webgl.OctosortDrawer(gl, expandedOrders);
  const legacy = core.orderIndexData(expandedOrders);
  const bytes = readBack(ranks);
  const sameBuffer = equal(bytes, new Uint8Array(legacy.buffer)) && equal(readBack(expanded), bytes);
  const r1 = render(ranks), r2 = render(expanded);
  ranks.dispose(); expanded.dispose();
  return {
    case: padVertices ? '32-bit' : '16-bit',
    sameBuffer,
    bufferBytes: bytes.length,
    triangles: indices.length / 3,
    samePixels: r1.map((r, i) => equal(r.pixels, r2[i].pixels)),
    clipped: r1.map((r) => r.clipped),
    coloured: r1.map((r) => { let c = 0; for (let i = 0; i < r.pixels.length; i += 4) if (r.pixels[i] || r.pixels[i + 1] || r.pixels[i + 2]) c++; return c; }),
    glError: gl.getError(),
  };
}`;

describe('octosort/webgl: orders uploaded from rank tables', () => {
  const page = useRenderPage();

  it('hold the bytes of the expanded index data on the GPU and draw the same pixels', async () => {
    for (const pad of [0, 70000]) {
      const r = (await page.session().page.evaluate(`(${SCRIPT})(${pad})`)) as Report;
      expect(r.sameBuffer, r.case).toBe(true);
      expect(r.bufferBytes, r.case).toBe(26 * 3 * r.triangles * (pad ? 4 : 2));
      expect(r.samePixels, r.case).toEqual([true, true]);
      // Inside: clipped octant passes; outside: one plain pass. Both views show the spheres.
      expect(r.clipped, r.case).toEqual([true, false]);
      for (const c of r.coloured) expect(c, r.case).toBeGreaterThan(500);
      expect(r.glError, r.case).toBe(0);
    }
    expect(page.session().errors).toEqual([]);
  });
});
