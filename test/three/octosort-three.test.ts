// octosort/three without a GPU (Node, real three.js objects): what the adapter changes on a
// mesh and gives back, the shader injection on three's own shaders, the split's attributes,
// and that raycasting sees every triangle exactly once.
import * as THREE from 'three';
import { describe, expect, it } from 'vitest';
import { OCTANTS, OUTSIDE_ORDER_COUNT } from '../../src/core/orders';
import { octosort, OctosortMesh, OctosortThreeError } from '../../src/three/index';

function knot(): THREE.Mesh<THREE.BufferGeometry, THREE.MeshStandardMaterial> {
  const g = new THREE.TorusKnotGeometry(1, 0.3, 48, 8);
  return new THREE.Mesh(g, new THREE.MeshStandardMaterial({ transparent: true, opacity: 0.5, side: THREE.DoubleSide }));
}

/** A renderer stand-in for onBeforeCompile: a context with no extensions (the discard path). */
const fakeRenderer = { domElement: new EventTarget(), getContext: () => ({ getExtension: () => null, getParameter: () => 0 }) } as unknown as THREE.WebGLRenderer;

describe('octosort/three on a mesh', () => {
  it('puts all 26 orders in an index of its own geometry, shares the attributes, and dispose() gives everything back', async () => {
    const mesh = knot();
    const original = mesh.geometry, material = mesh.material;
    const T = original.index!.count / 3;
    const o = await octosort(mesh, { worker: false });
    const g = mesh.geometry;
    expect(g).not.toBe(original);
    expect(g.index!.count).toBe((OCTANTS + OUTSIDE_ORDER_COUNT) * 3 * T);
    expect(g.index!.array).toBeInstanceOf(Uint16Array);
    expect([g.drawRange.start, g.drawRange.count]).toEqual([0, 3 * T]);
    for (const name of Object.keys(original.attributes)) expect(g.attributes[name]).toBe(original.attributes[name]);
    expect(Object.prototype.hasOwnProperty.call(material, 'onBeforeCompile')).toBe(true);
    expect((material as unknown as { extensions: object }).extensions).toEqual({ clipCullDistance: true, multiDraw: true });
    expect(material.forceSinglePass).toBe(true);
    expect(Object.prototype.hasOwnProperty.call(mesh, 'onBeforeRender')).toBe(true);
    o.dispose();
    o.dispose();
    expect(mesh.geometry).toBe(original);
    expect(original.index!.count).toBe(3 * T);
    for (const k of ['onBeforeCompile', 'customProgramCacheKey', 'extensions']) expect(Object.prototype.hasOwnProperty.call(material, k)).toBe(false);
    for (const k of ['onBeforeRender', 'onAfterRender']) expect(Object.prototype.hasOwnProperty.call(mesh, k)).toBe(false);
    expect(material.forceSinglePass).toBe(false);
    // The user's attributes were taken out of octosort's geometry before it was disposed.
    expect(Object.keys(g.attributes)).toEqual([]);
  });

  it('refuses a second octosort on the same mesh until the first is disposed', async () => {
    const mesh = knot();
    const o = await octosort(mesh, { worker: false });
    expect(() => new OctosortMesh(mesh, { worker: false })).toThrow(/already drawn by octosort/);
    o.dispose();
    (await octosort(mesh, { worker: false })).dispose();
  });

  it('leaves the mesh untouched when it is disposed before its orders arrive', async () => {
    const mesh = knot();
    const original = mesh.geometry;
    const o = new OctosortMesh(mesh, { worker: false });
    o.dispose();
    await o.ready;
    expect(mesh.geometry).toBe(original);
    expect(Object.prototype.hasOwnProperty.call(mesh.material, 'onBeforeCompile')).toBe(false);
  });

  it('raycasts exactly as before (the draw range is one whole order outside rendering)', async () => {
    const mesh = knot();
    const ray = new THREE.Raycaster(new THREE.Vector3(-5, 0.1, 0.05), new THREE.Vector3(1, 0, 0));
    const before = ray.intersectObject(mesh).map((h) => h.distance.toFixed(6));
    const o = await octosort(mesh, { worker: false });
    const after = ray.intersectObject(mesh).map((h) => h.distance.toFixed(6));
    o.dispose();
    expect(before.length).toBeGreaterThan(1);
    expect(after).toEqual(before);
  });

  it('injects the chunks into three\'s own shaders after the material\'s own onBeforeCompile, and extends its program key', async () => {
    const mesh = knot();
    const calls: string[] = [];
    mesh.material.onBeforeCompile = (shader) => { calls.push('user'); shader.vertexShader = `// user\n${shader.vertexShader}`; };
    mesh.material.customProgramCacheKey = () => 'user-key';
    const o = await octosort(mesh, { worker: false });
    const shader = { vertexShader: THREE.ShaderLib.standard.vertexShader, fragmentShader: THREE.ShaderLib.standard.fragmentShader } as THREE.WebGLProgramParametersWithUniforms;
    mesh.material.onBeforeCompile(shader, fakeRenderer);
    expect(calls).toEqual(['user']);
    expect(shader.vertexShader.startsWith('// user')).toBe(true);
    for (const s of [shader.vertexShader, shader.fragmentShader]) {
      expect(s.match(/void\s+main\s*\(\s*\)/g)?.length).toBe(1);
      expect(s).toContain('void octosort_userMain()');
    }
    expect(shader.vertexShader).toContain('octosortVertex(position, gl_Position);');
    expect(shader.fragmentShader).toMatch(/if \(!octosortKeepFragment\(\)\) discard;\s*octosort_userMain\(\);/);
    expect(mesh.material.customProgramCacheKey()).toBe('user-key|octosort:auto:auto');
    o.dispose();
    expect(mesh.material.customProgramCacheKey()).toBe('user-key');
  });

  it('refuses a shader without one main() with a clear message', async () => {
    const material = new THREE.ShaderMaterial({ vertexShader: 'void notMain() {}', fragmentShader: 'void main() {}', transparent: true });
    const o = await octosort(new THREE.Mesh(new THREE.TorusKnotGeometry(), material), { worker: false });
    const shader = { vertexShader: material.vertexShader, fragmentShader: material.fragmentShader } as THREE.WebGLProgramParametersWithUniforms;
    expect(() => material.onBeforeCompile(shader, fakeRenderer)).toThrow(/expected one 'void main\(\)' in the material's vertex shader, found 0/);
    o.dispose();
  });

  it('keeps the bounding volumes, so frustum culling and three\'s centre sort see the same mesh', async () => {
    const mesh = knot();
    mesh.position.set(3, -1, 2);
    mesh.scale.setScalar(2);
    mesh.updateMatrixWorld(true);
    mesh.geometry.computeBoundingBox();
    mesh.geometry.computeBoundingSphere();
    const box = mesh.geometry.boundingBox!.clone(), sphere = mesh.geometry.boundingSphere!.clone();
    const o = await octosort(mesh, { worker: false });
    expect(mesh.geometry.boundingBox!.equals(box)).toBe(true);
    expect(mesh.geometry.boundingSphere!.equals(sphere)).toBe(true);
    // A camera looking at the mesh keeps it in its frustum, one looking away culls it, as before.
    const camera = new THREE.PerspectiveCamera(50, 1, 0.1, 100);
    const frustum = (target: THREE.Vector3) => {
      camera.position.set(3, -1, 12);
      camera.lookAt(target);
      camera.updateMatrixWorld(true);
      return new THREE.Frustum().setFromProjectionMatrix(new THREE.Matrix4().multiplyMatrices(camera.projectionMatrix, camera.matrixWorldInverse));
    };
    expect(frustum(new THREE.Vector3(3, -1, 2)).intersectsObject(mesh)).toBe(true);
    expect(frustum(new THREE.Vector3(3, -1, 30)).intersectsObject(mesh)).toBe(false);
    o.dispose();
  });

  it('refuses bad meshes before changing anything', () => {
    const m = new THREE.MeshBasicMaterial({ transparent: true });
    const box = () => new THREE.BoxGeometry();
    expect(() => new OctosortMesh(new THREE.InstancedMesh(box(), m, 2))).toThrow(OctosortThreeError);
    expect(() => new OctosortMesh(new THREE.SkinnedMesh(box(), m))).toThrow(/SkinnedMesh/);
    const ranged = box();
    ranged.setDrawRange(0, 6);
    expect(() => new OctosortMesh(new THREE.Mesh(ranged, m))).toThrow(/draw range/);
    const lines = new THREE.BufferGeometry().setAttribute('position', new THREE.BufferAttribute(new Float32Array(12), 3));
    expect(() => new OctosortMesh(new THREE.Mesh(lines, m))).toThrow(/not whole triangles/);
    expect(() => new OctosortMesh(new THREE.Mesh(box(), new THREE.MeshPhysicalMaterial({ transmission: 0.5 })))).toThrow(/transmission/);
  });

  it('indexes a non-indexed geometry 0..n-1', async () => {
    const mesh = new THREE.Mesh(new THREE.BoxGeometry().toNonIndexed(), new THREE.MeshBasicMaterial({ transparent: true }));
    const o = await octosort(mesh, { worker: false });
    expect(mesh.geometry.index!.count).toBe(26 * 36);
    o.dispose();
    expect(mesh.geometry.index).toBeNull();
  });
});

describe('octosort/three prepare (split)', () => {
  /** A grid of small quads and one long triangle, with uv and colour affine in position (so interpolation is exact). */
  function stripWithLongTriangle(): THREE.Mesh {
    const pos: number[] = [], idx: number[] = [];
    const n = 6;
    for (let j = 0; j <= n; j++) for (let i = 0; i <= n; i++) pos.push(i * 0.1, j * 0.1, 0.01 * i * j);
    for (let j = 0; j < n; j++) for (let i = 0; i < n; i++) {
      const a = j * (n + 1) + i;
      idx.push(a, a + 1, a + n + 2, a, a + n + 2, a + n + 1);
    }
    const base = pos.length / 3;
    pos.push(0, 0, 1, 5, 0.3, 1.2, 0.2, 2, 1.5);
    idx.push(base, base + 1, base + 2);
    const g = new THREE.BufferGeometry();
    const p = new Float32Array(pos);
    g.setAttribute('position', new THREE.BufferAttribute(p, 3));
    const uv = new Float32Array((p.length / 3) * 2), colour = new Uint8Array(p.length);
    for (let v = 0; v < p.length / 3; v++) {
      uv[2 * v] = 0.5 * p[3 * v] - p[3 * v + 2];
      uv[2 * v + 1] = p[3 * v + 1];
      colour[3 * v] = Math.round(40 * p[3 * v]);
    }
    g.setAttribute('uv', new THREE.BufferAttribute(uv, 2));
    g.setAttribute('color', new THREE.BufferAttribute(colour, 3, true));
    g.setIndex(idx);
    return new THREE.Mesh(g, new THREE.MeshBasicMaterial({ transparent: true, vertexColors: true }));
  }

  it('splits, interpolates uv and normalised colours for the new vertices, and orders the final mesh', async () => {
    const mesh = stripWithLongTriangle();
    const original = mesh.geometry;
    const o = await octosort(mesh, { worker: false, prepare: 'long' });
    const g = mesh.geometry;
    const p = g.getAttribute('position'), uv = g.getAttribute('uv'), colour = g.getAttribute('color');
    expect(p.count).toBeGreaterThan(original.getAttribute('position').count);
    expect(uv.count).toBe(p.count);
    const T = g.drawRange.count / 3;
    expect(T).toBeGreaterThan(original.index!.count / 3);
    expect(g.index!.count).toBe(26 * 3 * T);
    for (let i = 0; i < g.index!.count; i++) expect(g.index!.getX(i)).toBeLessThan(p.count);
    for (let v = 0; v < p.count; v++) {
      expect(uv.getX(v)).toBeCloseTo(0.5 * p.getX(v) - p.getZ(v), 4);
      expect(uv.getY(v)).toBeCloseTo(p.getY(v), 4);
    }
    // Red is 40 x / 255 at every input vertex (whole bytes there), so affine: exact at the new ones too.
    expect(colour.normalized).toBe(false);
    for (let v = 0; v < colour.count; v++) expect(colour.getX(v)).toBeCloseTo((40 * p.getX(v)) / 255, 4);
    o.dispose();
    expect(mesh.geometry).toBe(original);
  });
});
