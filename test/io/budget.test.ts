// The memory budget: each reader computes what a load will need from the counts the file
// declares, before allocating for them, and refuses when that is over LoadOptions.memoryBudget.
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { checkBudget, DEFAULT_MEMORY_BUDGET, meshLoadBytes, weldBytes } from '../../src/io/budget';
import { loadModelFile } from '../../src/io/load';
import { glbBytes } from '../fuzz/seeds';
import { Bytes, expectLoadError, text } from './helpers';

const ADVICE = 'simplify or split the model, or raise LoadOptions.memoryBudget if this device has the memory';
const triangleGltf = () => readFileSync(new URL('../fixtures/gltf/triangle.gltf', import.meta.url));

function binaryStl(triangles: number): Uint8Array {
  const b = new Bytes();
  for (let i = 0; i < 80; i++) b.u8(0);
  b.u32(triangles);
  for (let t = 0; t < triangles; t++) {
    for (let k = 0; k < 3; k++) b.f32(0);
    for (const x of [t, 0, 0, t + 1, 0, 0, t, 1, 0]) b.f32(x);
    b.u16(0);
  }
  return b.done();
}

describe('memory budget', () => {
  it('estimates a loaded mesh as the reader arrays plus prepareModel copies', () => {
    expect(meshLoadBytes(3, 1)).toBe(2 * (3 * 24 + 12));
    expect(weldBytes(10)).toBe(1080);
    expect(DEFAULT_MEMORY_BUDGET).toBe(2 ** 32);
    expect(() => checkBudget('f', 100, 100, { vertices: 1, triangles: 1 })).not.toThrow();
  });

  it('glTF: refuses over the budget with the need, the budget and what to do; loads under it', async () => {
    // 36 bytes of POSITION accessor, then 3 vertices and 1 triangle: 2 * (72 + 12) = 168.
    const e = await expectLoadError(loadModelFile('tri.gltf', triangleGltf(), { memoryBudget: 203 }),
      `tri.gltf: 3 vertices and 1 triangle need about 204 bytes to load, over the 203 bytes memory budget; ${ADVICE}`);
    expect(e.message.length).toBeLessThan(300);
    expect((await loadModelFile('tri.gltf', triangleGltf(), { memoryBudget: 204 })).mesh.indices.length).toBe(3);
  });

  it('glTF: counts every instance, so a small file that instantiates a mesh 20,000 times is refused from its counts', async () => {
    const bin = new Uint8Array(new Float32Array([0, 0, 0, 1, 0, 0, 0, 1, 0]).buffer);
    const n = 20000;
    const json = {
      asset: { version: '2.0' }, scenes: [{ nodes: Array.from({ length: n }, (_, i) => i) }],
      nodes: Array.from({ length: n }, (_, i) => ({ mesh: 0, translation: [i, 0, 0] })),
      meshes: [{ primitives: [{ attributes: { POSITION: 0 } }] }], buffers: [{ byteLength: 36 }],
      bufferViews: [{ buffer: 0, byteLength: 36 }], accessors: [{ bufferView: 0, componentType: 5126, type: 'VEC3', count: 3 }],
    };
    const file = glbBytes(json, bin);
    // 60,000 vertices and 20,000 triangles: 2 * (60000 * 24 + 20000 * 12) + 36 = 3,360,036 bytes.
    await expectLoadError(loadModelFile('many.glb', file, { memoryBudget: 2 ** 20 }),
      `many.glb: 60k vertices and 20k triangles need about 3.2 MiB to load, over the 1 MiB memory budget; ${ADVICE}`);
    expect((await loadModelFile('many.glb', file)).mesh.indices.length).toBe(3 * n);
  });

  it('binary STL: refused from its header count before the soup is read; loads under the budget', async () => {
    const file = binaryStl(100);
    // 100 triangles, about 50 vertices: 3600 soup + 10800 weld + 2 * (50 * 24 + 100 * 12) = 19200.
    await expectLoadError(loadModelFile('s.stl', file, { memoryBudget: 16384 }),
      `s.stl: 50 vertices and 100 triangles need about 18.75 KiB to load, over the 16 KiB memory budget; ${ADVICE}`);
    expect((await loadModelFile('s.stl', file, { memoryBudget: 19200 })).mesh.indices.length).toBe(300);
  });

  it('PLY: refused from its header counts; OBJ: after reading, before building the indexed mesh', async () => {
    const ply = text('ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n');
    await expectLoadError(loadModelFile('p.ply', ply, { memoryBudget: 100 }),
      `p.ply: 3 vertices and 1 triangle need about 168 bytes to load, over the 100 bytes memory budget; ${ADVICE}`);
    expect((await loadModelFile('p.ply', ply, { memoryBudget: 168 })).mesh.indices.length).toBe(3);
    const obj = text('v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n');
    await expectLoadError(loadModelFile('o.obj', obj, { memoryBudget: 100 }),
      `o.obj: 4 vertices and 2 triangles need about 240 bytes to load, over the 100 bytes memory budget; ${ADVICE}`);
    expect((await loadModelFile('o.obj', obj, { memoryBudget: 240 })).mesh.indices.length).toBe(6);
  });
});
