// The close-layer split (src/core/split/close-layers.ts) and the triangle distance it uses.
import { describe, expect, it } from 'vitest';
import { mat4 } from 'gl-matrix';
import { orbitCamera } from '../../src/core/camera';
import { compareImages } from '../../src/core/metrics';
import { computeBounds, computeVertexNormals, type Mesh } from '../../src/core/mesh';
import { buildFixedOrders, octantOf } from '../../src/core/orders';
import { renderInOrder, renderReference } from '../../src/core/reference/render';
import { weldByPosition } from '../../src/core/split/bvh';
import { flagCloseLayers, splitCloseLayers } from '../../src/core/split/close-layers';
import { prepareMesh, totalArea } from '../../src/core/split/index';
import { closest, triangleDistance } from '../../src/core/split/triangle-distance';
import { seededRandom } from '../../src/core/view';

function mesh(positions: number[], indices?: number[]): Mesh {
  const p = Float32Array.from(positions);
  const i = Uint32Array.from(indices ?? Array.from({ length: p.length / 3 }, (_, k) => k));
  return { positions: p, normals: computeVertexNormals(p, i), indices: i, bounds: computeBounds(p) };
}

/** Min distance between points sampled on a barycentric grid of each triangle (an upper bound of the exact one). */
function sampledDistance(p: Float32Array, t: number[], u: number[], n: number): number {
  const pts = (tri: number[]) => {
    const out: number[][] = [];
    for (let i = 0; i <= n; i++) {
      for (let j = 0; i + j <= n; j++) {
        const a = i / n, b = j / n, c = 1 - a - b;
        out.push([0, 1, 2].map((k) => a * p[tri[0] * 3 + k] + b * p[tri[1] * 3 + k] + c * p[tri[2] * 3 + k]));
      }
    }
    return out;
  };
  const A = pts(t), B = pts(u);
  let best = Infinity;
  for (const x of A) for (const y of B) best = Math.min(best, Math.hypot(x[0] - y[0], x[1] - y[1], x[2] - y[2]));
  return best;
}

describe('triangleDistance', () => {
  it('is the offset of two parallel triangles, with closest points one offset apart', () => {
    const m = mesh([0, 0, 0, 1, 0, 0, 0, 1, 0, 0.2, 0.2, 0.3, 1.2, 0.2, 0.3, 0.2, 1.2, 0.3]);
    expect(triangleDistance(m.positions, m.indices, 0, 1)).toBeCloseTo(0.3, 6);
    expect(closest.b[2] - closest.a[2]).toBeCloseTo(0.3, 6);
    expect(Math.hypot(closest.b[0] - closest.a[0], closest.b[1] - closest.a[1])).toBeLessThan(1e-6);
  });

  it('matches dense sampling on random separated pairs (vertex-face and edge-edge cases alike)', () => {
    const r = seededRandom(5);
    for (let k = 0; k < 40; k++) {
      const pos: number[] = [];
      for (let v = 0; v < 3; v++) pos.push(r(), r(), r());
      const off = [r() * 2 - 1, r() * 2 - 1, r() * 2 - 1].map((x) => x * 1.5);
      for (let v = 0; v < 3; v++) pos.push(r() + off[0], r() + off[1], r() + off[2]);
      const m = mesh(pos);
      const exact = triangleDistance(m.positions, m.indices, 0, 1);
      const sampled = sampledDistance(m.positions, [0, 1, 2], [3, 4, 5], 40);
      if (sampled < 0.05) continue; // probably intersecting: the function's contract excludes it
      expect(exact).toBeLessThanOrEqual(sampled + 1e-9);
      expect(sampled - exact).toBeLessThan(0.04); // grid spacing on triangles of size ~1
      // The closest points are that far apart.
      expect(Math.hypot(closest.b[0] - closest.a[0], closest.b[1] - closest.a[1], closest.b[2] - closest.a[2])).toBeCloseTo(exact, 9);
    }
  });
});

describe('flagCloseLayers', () => {
  // Two 2x2 squares (2 triangles each, longest edge 2.83) stacked at a gap h, offset sideways.
  const stacked = (h: number) => mesh(
    [0, 0, 0, 2, 0, 0, 2, 2, 0, 0, 2, 0, 0.5, 0.5, h, 2.5, 0.5, h, 2.5, 2.5, h, 0.5, 2.5, h],
    [0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7],
  );

  it('flags both layers of a stack closer than a quarter of their size, none further apart', () => {
    const close = stacked(0.2);
    expect(flagCloseLayers(close.positions, close.indices, 4, 1, 0.5).flagged).toBe(4);
    const far = stacked(0.8);
    expect(flagCloseLayers(far.positions, far.indices, 4, 1, 0.5).flagged).toBe(0);
  });

  it('leaves side-by-side, touching, small and zero-area neighbours alone', () => {
    // Coplanar, 0.1 apart sideways: the gap runs along the plane.
    const side = mesh([0, 0, 0, 2, 0, 0, 0, 2, 0, 2.1, 0, 0, 4.1, 0, 0, 2.1, 2, 0]);
    expect(flagCloseLayers(side.positions, side.indices, 4, 1, 0.5).flagged).toBe(0);
    // Bent 30 degrees out of the plane, still beside each other: facing below 0.5.
    const s = Math.sin(Math.PI / 6), c = Math.cos(Math.PI / 6);
    const bent = mesh([0, 0, 0, 2, 0, 0, 0, 2, 0, 2.1, 0, 0, 2.1 + 2 * c, 0, 2 * s, 2.1, 2, 0]);
    expect(flagCloseLayers(bent.positions, bent.indices, 4, 1, 0.5).flagged).toBe(0);
    // Sharing a corner, folded over each other.
    const fold = mesh([0, 0, 0, 2, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0.1, 0.2, 0.1, 2, 0.2]);
    expect(flagCloseLayers(fold.positions, fold.indices, 4, 1, 0.5).flagged).toBe(0);
    // A small triangle (below minEdge) 0.1 over a big one: only the big one.
    const small = mesh([0, 0, 0, 2, 0, 0, 0, 2, 0, 0.3, 0.3, 0.1, 0.8, 0.3, 0.1, 0.3, 0.8, 0.1]);
    const f = flagCloseLayers(small.positions, small.indices, 4, 1, 0.5);
    expect(Array.from(f.flags)).toEqual([1, 0]);
    // A zero-area triangle draws nothing: no partner, never flagged.
    const flat = mesh([0, 0, 0, 2, 0, 0, 0, 2, 0, 0.3, 0.3, 0.1, 1.3, 0.3, 0.1, 2.3, 0.3, 0.1]);
    expect(flagCloseLayers(flat.positions, flat.indices, 4, 0.1, 0.5).flagged).toBe(0);
  });
});

/**
 * A closed box with two triangles per face (corner i at x = bit 0, y = bit 1, z = bit 2). The
 * top (+y) face is split along the other diagonal than the bottom one, so a top triangle's
 * centroid is not above a bottom one's: the case the centroid key gets wrong on a thin slab.
 */
function box(sx: number, sy: number, sz: number): Mesh {
  const p: number[] = [];
  for (let i = 0; i < 8; i++) p.push((i & 1 ? 1 : -1) * sx / 2, (i & 2 ? 1 : -1) * sy / 2, (i & 4 ? 1 : -1) * sz / 2);
  const quads = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [6, 7, 3, 2], [0, 4, 6, 2], [1, 3, 7, 5]];
  return mesh(p, quads.flatMap(([a, b, c, d]) => [a, b, c, a, c, d]));
}

/** Every geometric edge used by exactly two triangles: closed and conforming (no T-junction). */
function closedAndConforming(m: Mesh): boolean {
  const canon = weldByPosition(m.positions);
  const uses = new Map<string, number>();
  for (let t = 0; t < m.indices.length; t += 3) {
    for (let k = 0; k < 3; k++) {
      const a = canon[m.indices[t + k]], b = canon[m.indices[t + (k + 1) % 3]];
      const key = a < b ? `${a},${b}` : `${b},${a}`;
      uses.set(key, (uses.get(key) ?? 0) + 1);
    }
  }
  return [...uses.values()].every((n) => n === 2);
}

describe('splitCloseLayers', () => {
  it('refines the two big faces of a thin slab, keeping it closed, conforming and of the same area', () => {
    const slab = box(2, 0.1, 2);
    const r = splitCloseLayers(slab.positions, slab.normals, slab.indices, { factor: 4, minEdge: 0.3, maxRounds: 3, minFacing: 0.5 });
    const out = mesh(Array.from(r.positions), Array.from(r.indices));
    expect(r.rounds).toBe(3);
    expect(r.indices.length / 3).toBeGreaterThan(12 * 2);
    expect(closedAndConforming(slab)).toBe(true);
    expect(closedAndConforming(out)).toBe(true);
    expect(Math.abs(totalArea(out.positions, out.indices) - totalArea(slab.positions, slab.indices))).toBeLessThan(1e-5);
    expect(r.origin.length).toBe(r.indices.length / 3);
    expect(Math.max(...r.origin)).toBeLessThan(12);
  });

  // Seen from below a corner of the slab (one octant holds it all, so the fixed-order method
  // draws one order), the centroid key of the coarse top and bottom triangles puts a top
  // triangle over a bottom one that is nearer; the split shrinks the triangles against the gap.
  function fixedOrderError(m: Mesh): number {
    const cam = orbitCamera({ yaw: 20, pitch: -40, distance: 5 }, 1, 2);
    const octant = octantOf([0, 0, 0], cam.eye);
    for (let i = 0; i < 8; i++) expect(octantOf([(i & 1 ? 1 : -1), (i & 2 ? 0.05 : -0.05), (i & 4 ? 1 : -1)], cam.eye)).toBe(octant);
    const T = m.indices.length / 3;
    const orders = buildFixedOrders(m);
    const input = { objects: [{ model: { mesh: m }, modelMatrix: mat4.create() as Float32Array }], view: cam.view, projection: cam.projection, width: 128, height: 128, alpha: 1, background: [0, 0, 0] as [number, number, number] };
    const truth = renderReference(input);
    const fixed = renderInOrder({ ...input, order: { indices: [orders.indices.subarray(octant * 3 * T, (octant + 1) * 3 * T)] } });
    const e = compareImages(truth, fixed);
    return Math.round((e.pctOver2 * e.pixels) / 100);
  }

  it('makes the fixed order of a coarse thin slab right where it was wrong (mode all)', () => {
    const slab = box(2, 0.1, 2);
    const before = fixedOrderError(slab);
    expect(before).toBeGreaterThan(100);
    const off = prepareMesh(slab, { mode: 'all', closeLayers: null });
    expect(off.mesh).toBe(slab);
    const { mesh: split, report } = prepareMesh(slab, { mode: 'all', closeLayers: { factor: 4, rounds: 4, minEdgeOfMedian: 0.5, minFacing: 0.5 } });
    expect(report.closeRounds).toBeGreaterThan(0);
    expect(report.closeSplit).toBeGreaterThan(0);
    const after = fixedOrderError(split);
    console.log(`[close-layers] slab: ${before} px over 2/255 before, ${after} after (${report.trianglesOut} triangles)`);
    expect(after * 10).toBeLessThan(before);
  });
});
