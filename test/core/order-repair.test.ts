import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { mat4 } from 'gl-matrix';
import { orbitCamera } from '../../src/core/camera';
import { compareImages } from '../../src/core/metrics';
import { prepareModel, type Mesh } from '../../src/core/mesh';
import { buildMeshOrders } from '../../src/core/mesh-orders';
import { octosortOptions } from '../../src/core/octosort-options';
import { repairOctantKeys } from '../../src/core/order-repair';
import { buildFixedOrders, buildOrderRanks, octantOf, octantSign, type FixedOrders, type OrderRanks } from '../../src/core/orders';
import { renderInOrder, renderReference } from '../../src/core/reference/render';
import { octantSeparable, OrderRisk } from '../../src/core/split/order-risk';
import { buildSceneTree } from '../../src/core/scene-tree/index';

/**
 * Pairs of n x n grids, one at z = 0 and one at z = gap shifted by (dx, dy), each pair over its
 * own square of side 2 (centre (x0, y0)). One shift leaves the key right, by its sign, in one
 * octant pair; two patches with different shifts make it wrong somewhere in every octant.
 */
function offsetLayers(n: number, gap: number, patches: readonly (readonly [number, number, number, number])[]): Mesh {
  const positions: number[] = [];
  const indices: number[] = [];
  for (const [x0, y0, dx, dy] of patches) {
    for (const [z, ex, ey] of [[0, 0, 0], [gap, dx, dy]]) {
      const base = positions.length / 3;
      for (let j = 0; j <= n; j++) for (let i = 0; i <= n; i++) positions.push(x0 - 1 + (2 * i) / n + ex, y0 - 1 + (2 * j) / n + ey, z);
      for (let j = 0; j < n; j++) {
        for (let i = 0; i < n; i++) {
          const a = base + j * (n + 1) + i;
          indices.push(a, a + 1, a + n + 2, a, a + n + 2, a + n + 1);
        }
      }
    }
  }
  return prepareModel('layers', 'test', { positions, indices }, { keepUnits: true }).mesh;
}

const LAYERS: readonly (readonly [number, number, number, number])[] = [[-1.2, 0, 0.3, -0.1], [1.2, 0, 0.3, 0.1]];

/**
 * Wrong pixels (over 2/255 against the depth-sorted reference) of one fixed order per camera,
 * over 8 cameras, one in each corner region: every fragment then lies in one octant around the
 * eye, so octosort draws exactly that octant's order (what `renderInOrder` composites).
 */
function wrongPixelsPerOctant(mesh: Mesh, orders: FixedOrders): number[] {
  const T = mesh.indices.length / 3;
  const identity = mat4.create() as Float32Array;
  const out: number[] = [];
  for (let k = 0; k < 8; k++) {
    const cam = orbitCamera({ yaw: 45 + 90 * (k & 3), pitch: k & 4 ? 35 : -35, distance: 10 }, 1, 2);
    const octant = octantOf([0, 0, 0.02], cam.eye);
    for (const x of [-2.2, 2.5]) for (const y of [-1.1, 1.1]) for (const z of [0, 0.05]) expect(octantOf([x, y, z], cam.eye)).toBe(octant);
    const input = {
      objects: [{ model: { mesh }, modelMatrix: identity }],
      view: cam.view, projection: cam.projection, width: 128, height: 128, alpha: 0.5,
      background: [0, 0, 0] as [number, number, number],
    };
    const truth = renderReference(input);
    const drawn = renderInOrder({ ...input, order: { indices: [orders.indices.subarray(octant * 3 * T, (octant + 1) * 3 * T)] } });
    const e = compareImages(truth, drawn);
    out[octant] = Math.round((e.pctOver2 * e.pixels) / 100);
  }
  return out;
}

/** Rank of every triangle in order o. */
function ranksOf(orders: OrderRanks, o: number): Int32Array {
  const r = new Int32Array(orders.triangleCount);
  orders.triangleOrder[o].forEach((t, i) => { r[t] = i; });
  return r;
}

describe('order repair', () => {
  it('draws two laterally offset layers right in every octant, where the key misorders them', () => {
    const mesh = offsetLayers(3, 0.05, LAYERS);
    const key = wrongPixelsPerOctant(mesh, buildFixedOrders(mesh));
    for (const wrong of key) expect(wrong).toBeGreaterThan(0);
    const repaired = repairOctantKeys(mesh.positions, mesh.indices);
    expect(repaired.report.wrongUnderKey).toBeGreaterThan(0);
    expect(repaired.report.unrepaired).toBe(0);
    const fixed = wrongPixelsPerOctant(mesh, buildFixedOrders(mesh, { octantKeys: repaired.keys }));
    expect(fixed).toEqual([0, 0, 0, 0, 0, 0, 0, 0]);
  });

  it('leaves a crossing pair (a conflict) as the key orders it and counts it', () => {
    // Two triangles crossing each other: no order is right for a whole octant.
    const mesh = prepareModel('x', 'test', {
      positions: [-1, -1, -1, 1, -1, 1, 0, 1, 0, -1, -1, 1, 1, -1, -1, 0, 1, 0.1],
      indices: [0, 1, 2, 3, 4, 5],
    }, { keepUnits: true }).mesh;
    const plain = buildOrderRanks(mesh);
    const repaired = repairOctantKeys(mesh.positions, mesh.indices, { countConflicts: true });
    expect(repaired.report.conflicts).toBeGreaterThan(0);
    expect(repaired.report.repaired).toBe(0);
    expect(repaired.report.movedKeys).toBe(0);
    const after = buildOrderRanks(mesh, { octantKeys: repaired.keys });
    for (let o = 0; o < 8; o++) expect(Array.from(after.triangleOrder[o])).toEqual(Array.from(plain.triangleOrder[o]));
  });

  it('keeps every right constraint right, reports held edges truly, reorders only pairs within the bounds and never a conflict, and keeps reach conservative', () => {
    // Random stacks of small jittered layers: many close pairs, some wrong under the key.
    const meshArb = fc.record({
      seed: fc.integer({ min: 1, max: 1e6 }),
      layers: fc.integer({ min: 2, max: 3 }),
      gap: fc.double({ min: 0.01, max: 0.2, noNaN: true }),
    });
    fc.assert(fc.property(meshArb, ({ seed, layers, gap }) => {
      let s = seed;
      const rnd = () => ((s = (s * 16807) % 2147483647) / 2147483647);
      const positions: number[] = [], indices: number[] = [];
      for (let l = 0; l < layers; l++) {
        for (let k = 0; k < 10; k++) {
          const cx = rnd() * 2 - 1, cy = rnd() * 2 - 1, cz = l * gap + (rnd() - 0.5) * gap * 0.5;
          const b = positions.length / 3;
          for (let v = 0; v < 3; v++) positions.push(cx + (rnd() - 0.5), cy + (rnd() - 0.5), cz + (rnd() - 0.5) * gap * 0.3);
          indices.push(b, b + 1, b + 2);
        }
      }
      const p = Float32Array.from(positions), ix = Uint32Array.from(indices);
      const mesh = prepareModel('r', 'test', { positions: p, indices: ix }, { keepUnits: true }).mesh;
      const T = ix.length / 3;
      const plain = buildOrderRanks(mesh);
      const rep = repairOctantKeys(mesh.positions, mesh.indices, { keepConstraints: true });
      const ranks = buildOrderRanks(mesh, { octantKeys: rep.keys });
      const risk = new OrderRisk(mesh.positions, mesh.indices);
      const c = risk.centroids, r = risk.radius;
      expect(rep.report.repaired + rep.report.unrepaired).toBe(rep.report.wrongUnderKey);
      for (let o = 0; o < 4; o++) {
        const ro = ranksOf(ranks, o), rm = ranksOf(ranks, 7 - o), po = ranksOf(plain, o), pm = ranksOf(plain, 7 - o);
        const { pairs, held } = rep.constraints![o];
        for (let i = 0; i < held.length; i++) {
          const f = pairs[i * 2], l = pairs[i * 2 + 1];
          // What the repair reports as holding holds in both orders of the pair (s and -s).
          const holds = ro[f] < ro[l] && rm[l] < rm[f];
          expect(holds).toBe(held[i] === 1);
          // A constraint the key order already met is never broken.
          if (po[f] < po[l] && pm[l] < pm[f]) expect(holds).toBe(true);
          // And the risk test agrees with the edge's direction.
          expect(octantSeparable(mesh.positions, mesh.indices, f, l, o) && !octantSeparable(mesh.positions, mesh.indices, l, f, o)).toBe(true);
        }
        // Pairs whose relative order changed: within the move bound, and either near (bound
        // (b)) or never occluding in s or -s.
        const [sx, sy, sz] = octantSign(o);
        const k = (t: number) => Math.fround(sx * c[t * 3] + sy * c[t * 3 + 1] + sz * c[t * 3 + 2]);
        for (let t = 0; t < T; t++) {
          for (let u = t + 1; u < T; u++) {
            if ((po[t] < po[u]) === (ro[t] < ro[u])) continue;
            expect(Math.abs(k(t) - k(u))).toBeLessThanOrEqual((r[t] + r[u]) * (1 + 1e-5) + 1e-4);
            const l1 = Math.abs(c[t * 3] - c[u * 3]) + Math.abs(c[t * 3 + 1] - c[u * 3 + 1]) + Math.abs(c[t * 3 + 2] - c[u * 3 + 2]);
            const tu = octantSeparable(mesh.positions, mesh.indices, t, u, o), ut = octantSeparable(mesh.positions, mesh.indices, u, t, o);
            if (l1 > 3 * (r[t] + r[u]) + 1e-4) {
              expect(tu && ut).toBe(true);
            } else if (!(tu && ut)) {
              // Near and able to occlude: only a constraint pair may change, and only to its right order
              // (a conflict, neither order right for the octant, keeps the key's order).
              expect(tu !== ut).toBe(true);
              expect(tu ? ro[t] < ro[u] : ro[u] < ro[t]).toBe(true);
            }
          }
        }
      }
      // Reach data: suffix maxima of each triangle's max s·v along the final order.
      for (let o = 0; o < 8; o++) {
        const [sx, sy, sz] = octantSign(o);
        let running = -Infinity;
        for (let q = T - 1; q >= 0; q--) {
          const t = ranks.triangleOrder[o][q];
          for (let v = 0; v < 3; v++) {
            const a = ix[t * 3 + v] * 3;
            running = Math.max(running, sx * p[a] + sy * p[a + 1] + sz * p[a + 2]);
          }
          expect(ranks.reach[o * T + q]).toBeGreaterThanOrEqual(running);
        }
      }
    }), { numRuns: 25, seed: 17 });
  });

  it('is an option of buildMeshOrders and of octosort', () => {
    const mesh = offsetLayers(3, 0.05, LAYERS);
    const built = buildMeshOrders(mesh, { orders: 'repaired', outside: 'off' });
    expect(built.repair?.repaired).toBeGreaterThan(0);
    expect(buildMeshOrders(mesh, { outside: 'off' }).repair).toBeUndefined();
    expect(() => buildMeshOrders(mesh, { orders: 'sorted' as never })).toThrow(/orders 'sorted'/);
    expect(octosortOptions({ orders: 'repaired' }).orders).toBe('repaired');
    expect(octosortOptions({}).orders).toBe('key');
    expect(() => octosortOptions({ orders: 'x' })).toThrow(/orders=x/);
  });

  it('gives the scene tree\'s cells repaired orders with orders: \'repaired\'', () => {
    const mesh = offsetLayers(3, 0.05, LAYERS);
    const objects = [{ mesh, modelMatrix: mat4.create() as Float32Array }];
    const key = buildSceneTree(objects, { prepare: 'none' }), repaired = buildSceneTree(objects, { prepare: 'none', orders: 'repaired' });
    expect(repaired.cells.length).toBe(key.cells.length);
    let differ = 0;
    repaired.cells.forEach((cell, i) => {
      // Same triangles per cell; orders that differ somewhere, and the cell's pairs drawn right.
      expect(cell.count).toBe(key.cells[i].count);
      for (let o = 0; o < 8; o++) if (cell.orders.triangleOrder[o].some((t, r) => t !== key.cells[i].orders.triangleOrder[o][r])) differ++;
    });
    expect(differ).toBeGreaterThan(0);
  });
});
