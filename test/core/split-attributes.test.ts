import { describe, expect, it } from 'vitest';
import { prepareOrders } from '../../src/core/prepare-orders';
import { interpolateSplitAttributes } from '../../src/core/split-attributes';

/** An attribute that is an affine function of position: interpolation must reproduce it exactly. */
const linear = (x: number, y: number, z: number): [number, number] => [0.25 + 0.5 * x - 0.3 * y, 2 * z + y];

function attributeOf(positions: Float32Array): Float32Array {
  const out = new Float32Array((positions.length / 3) * 2);
  for (let v = 0; v < positions.length / 3; v++) out.set(linear(positions[3 * v], positions[3 * v + 1], positions[3 * v + 2]), 2 * v);
  return out;
}

describe('interpolateSplitAttributes', () => {
  it('reproduces an affine attribute at every vertex of a real long-edge split', () => {
    // A 6x6 grid of small quads (the median edge) and one long triangle above it.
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
    const positions = new Float32Array(pos), indices = new Uint32Array(idx);
    const prepared = prepareOrders({ positions, indices }, { prepare: 'long' });
    expect(prepared.sourceTriangles).not.toBeNull();
    expect(prepared.indices.length).toBeGreaterThan(indices.length);
    const r = interpolateSplitAttributes({ positions, indices }, { positions: prepared.positions, indices: prepared.indices, sourceTriangles: prepared.sourceTriangles! }, [{ values: attributeOf(positions), itemSize: 2 }]);
    expect(r.duplicated).toBe(0);
    expect(Array.from(r.indices)).toEqual(Array.from(prepared.indices));
    const q = prepared.positions;
    for (let v = 0; v < r.vertexOf.length; v++) {
      const w = r.vertexOf[v];
      const want = linear(q[3 * w], q[3 * w + 1], q[3 * w + 2]);
      expect(r.values[0][2 * v]).toBeCloseTo(want[0], 4);
      expect(r.values[0][2 * v + 1]).toBeCloseTo(want[1], 4);
    }
  });

  it('duplicates a shared split vertex where the input has a seam (same position, different values)', () => {
    // Two input triangles sharing the edge (1,0,0)-(0,1,0) by position only: vertices 1,2 and 3,4
    // sit at the same points with different uvs (a seam).
    const positions = new Float32Array([0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0]);
    const indices = new Uint32Array([0, 1, 2, 3, 5, 4]);
    const uv = new Float32Array([0, 0, 1, 0, 0, 1, 5, 5, 6, 6, 7, 7]);
    // A split that put one new vertex (6) at the seam edge's midpoint, shared by both sides.
    const split = {
      positions: new Float32Array([...positions, 0.5, 0.5, 0]),
      indices: new Uint32Array([0, 1, 6, 0, 6, 2, 3, 5, 6, 6, 5, 4]),
      sourceTriangles: new Uint32Array([0, 0, 1, 1]),
    };
    const r = interpolateSplitAttributes({ positions, indices }, split, [{ values: uv, itemSize: 2 }]);
    expect(r.duplicated).toBe(1);
    expect(r.vertexOf.length).toBe(8);
    expect(r.vertexOf[7]).toBe(6);
    const at = (v: number) => [r.values[0][2 * v], r.values[0][2 * v + 1]];
    // Side 0: midpoint of uvs (1,0) and (0,1); side 1: midpoint of (5,5) and (6,6).
    const first = at(r.indices[2]), second = at(r.indices[8]);
    expect(first[0]).toBeCloseTo(0.5, 6);
    expect(first[1]).toBeCloseTo(0.5, 6);
    expect(second[0]).toBeCloseTo(5.5, 6);
    expect(second[1]).toBeCloseTo(5.5, 6);
    expect(r.indices[2]).not.toBe(r.indices[8]);
    expect(r.indices[9]).toBe(r.indices[8]);
  });
});
