// Order repair of the 18 outside orders (core/order-repair.ts, "Outside orders"): tilted layer
// pairs that an outside key misorders for every camera of its face or edge region, drawn right
// after repair (CPU reference), and the property test's invariants over the 9 outside pairs.
import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { mat4 } from 'gl-matrix';
import { compareImages } from '../../src/core/metrics';
import { prepareModel, type Mesh } from '../../src/core/mesh';
import { buildMeshOrders } from '../../src/core/mesh-orders';
import { outsideTriangleOrderFromKeys, repairOutsideKeys } from '../../src/core/order-repair';
import { OUTSIDE_DIRECTIONS, OUTSIDE_MIN_RAY_COSINE, OUTSIDE_ORDER_COUNT, outsideDirection, outsideRayCosine, outsideTriangleOrder, type OutsideOrders } from '../../src/core/orders';
import { renderInOrder, renderReference } from '../../src/core/reference/render';
import { RadixSorter } from '../../src/core/sort/radix';
import { OrderRisk, OUTSIDE_PAIR_KEYS, OUTSIDE_REACH_FACTOR, outsideSeparable } from '../../src/core/split/order-risk';

type V3 = [number, number, number];
const norm = (v: V3): V3 => { const l = Math.hypot(...v); return [v[0] / l, v[1] / l, v[2] / l]; };
const cross = (a: V3, b: V3): V3 => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const dot = (a: V3, b: V3) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];

/**
 * Two parallel n x n grids of side 2 with unit normal `normal`, the second `gap` along the
 * normal and shifted by `shift` along the in-plane direction that lowers the key s·c most: the
 * key then puts the second layer before the first in order s (and after it in -s), while the
 * normal lies in the dual of the region's cone, so the true order (second first in s) is the
 * same for every view direction the region serves: wrong in both orders of the pair.
 */
function tiltedLayers(normal: V3, s: V3, gap: number, shift: number, n = 3): Mesh {
  const nn = norm(normal);
  const proj = dot(s, nn);
  const t = norm([-(s[0] - proj * nn[0]), -(s[1] - proj * nn[1]), -(s[2] - proj * nn[2])]);
  const b = cross(nn, t);
  const positions: number[] = [], indices: number[] = [];
  for (const [g, l] of [[0, 0], [gap, shift]]) {
    const base = positions.length / 3;
    for (let j = 0; j <= n; j++) {
      for (let i = 0; i <= n; i++) {
        const u = -1 + (2 * i) / n + l, v = -1 + (2 * j) / n;
        for (let k = 0; k < 3; k++) positions.push(g * nn[k] + u * t[k] + v * b[k]);
      }
    }
    for (let j = 0; j < n; j++) {
      for (let i = 0; i < n; i++) {
        const a = base + j * (n + 1) + i;
        indices.push(a, a + 1, a + n + 2, a, a + n + 2, a + n + 1);
      }
    }
  }
  // Sanity of the construction: the key really puts the far layer (offset +gap along n) later.
  expect(gap * proj - shift * Math.hypot(...cross(s, nn))).toBeLessThan(0);
  return prepareModel('tilted', 'test', { positions, indices }, { keepUnits: true }).mesh;
}

/**
 * Wrong pixels (over 2/255 against the depth-sorted reference) of outside order k for cameras
 * sampled around `centre` +- `spread`, kept only where the plan draws order k
 * (outsideDirection, outsideRayCosine >= OUTSIDE_MIN_RAY_COSINE). Returns one count per camera.
 */
function wrongPixels(mesh: Mesh, outside: OutsideOrders, k: number, centre: V3, spread: number, cameras: number): number[] {
  const T = mesh.indices.length / 3, identity = mat4.create() as Float32Array;
  let seed = 7 + k;
  const rnd = () => ((seed = (seed * 16807) % 2147483647) / 2147483647);
  const out: number[] = [];
  for (let tries = 0; out.length < cameras && tries < 50 * cameras; tries++) {
    const eye: V3 = [centre[0] + (rnd() - 0.5) * spread, centre[1] + (rnd() - 0.5) * spread, centre[2] + (rnd() - 0.5) * spread];
    if (outsideDirection(mesh.bounds, eye) !== k || outsideRayCosine(mesh.bounds, eye, k) < OUTSIDE_MIN_RAY_COSINE) continue;
    const view = mat4.lookAt(mat4.create(), eye, [0, 0, 0], Math.abs(eye[2]) > 0.9 * Math.hypot(...eye) ? [0, 1, 0] : [0, 0, 1]) as Float32Array;
    const projection = mat4.perspective(mat4.create(), (40 * Math.PI) / 180, 1, 0.1, 100) as Float32Array;
    const input = { objects: [{ model: { mesh }, modelMatrix: identity }], view, projection, width: 96, height: 96, alpha: 0.5, background: [0, 0, 0] as V3 };
    const drawn = renderInOrder({ ...input, order: { indices: [outside.indices.subarray(k * 3 * T, (k + 1) * 3 * T)] } });
    const e = compareImages(renderReference(input), drawn);
    out.push(Math.round((e.pctOver2 * e.pixels) / 100));
  }
  expect(out.length).toBe(cameras);
  return out;
}

const directionIndex = (s: readonly number[]): number => OUTSIDE_DIRECTIONS.findIndex((d) => d[0] === s[0] && d[1] === s[1] && d[2] === s[2]);

describe('order repair of the outside orders', () => {
  // Face e_x: its cone's dual holds normals within ~22 degrees of x (the cone reaches 67.8
  // degrees on its diagonals); edge e_x + e_y: w_x, w_y >= b |w_z|, b = sqrt 3.5.
  const cases: { name: string; s: V3; normal: V3 }[] = [
    { name: 'a face region', s: [1, 0, 0], normal: [Math.cos(0.26), 0, Math.sin(0.26)] },
    { name: 'an edge region', s: [1, 1, 0], normal: [1, 1, 0.3] },
  ];
  for (const { name, s, normal } of cases) {
    it(`draws a laterally offset layer pair right from ${name}, where the outside key misorders it`, () => {
      const mesh = tiltedLayers(normal, s, 0.05, 0.4);
      const key = buildMeshOrders(mesh, { outside: 'all', indexData: 'expanded' });
      const repaired = buildMeshOrders(mesh, { outside: 'all', indexData: 'expanded', orders: 'repaired' });
      expect(repaired.outsideRepair!.wrongUnderKey).toBeGreaterThan(0);
      // Both orders of the pair: cameras on the -s side (order s) and on the +s side (order -s).
      for (const sign of [1, -1]) {
        const k = directionIndex(s.map((x) => sign * x));
        const centre: V3 = [-sign * 6 * s[0], -sign * 6 * s[1], -sign * 6 * s[2]];
        const before = wrongPixels(mesh, key.outside as OutsideOrders, k, centre, 1.5, 3);
        const after = wrongPixels(mesh, repaired.outside as OutsideOrders, k, centre, 1.5, 3);
        for (const w of before) expect(w).toBeGreaterThan(0);
        expect(after).toEqual([0, 0, 0]);
      }
    });
  }

  it('keeps every right constraint right, reports held edges truly, and reorders only pairs within the bounds and never a conflict', () => {
    const meshArb = fc.record({
      seed: fc.integer({ min: 1, max: 1e6 }),
      layers: fc.integer({ min: 2, max: 3 }),
      gap: fc.double({ min: 0.01, max: 0.2, noNaN: true }),
    });
    const P = OUTSIDE_PAIR_KEYS.length;
    let wrongSeen = 0, repairedSeen = 0;
    fc.assert(fc.property(meshArb, ({ seed, layers, gap }) => {
      let s = seed;
      const rnd = () => ((s = (s * 16807) % 2147483647) / 2147483647);
      const positions: number[] = [], indices: number[] = [];
      for (let l = 0; l < layers; l++) {
        for (let k = 0; k < 8; k++) {
          const cx = rnd() * 2 - 1, cy = rnd() * 2 - 1, cz = l * gap + (rnd() - 0.5) * gap * 0.5;
          const b = positions.length / 3;
          for (let v = 0; v < 3; v++) positions.push(cx + (rnd() - 0.5), cy + (rnd() - 0.5), cz + (rnd() - 0.5) * gap * 0.3);
          indices.push(b, b + 1, b + 2);
        }
      }
      const mesh = prepareModel('r', 'test', { positions: Float32Array.from(positions), indices: Uint32Array.from(indices) }, { keepUnits: true }).mesh;
      const p = mesh.positions, ix = mesh.indices, T = ix.length / 3;
      const rep = repairOutsideKeys(p, ix, { keepConstraints: true });
      expect(rep.report.repaired + rep.report.unrepaired).toBe(rep.report.wrongUnderKey);
      wrongSeen += rep.report.wrongUnderKey; repairedSeen += rep.report.repaired;
      const risk = new OrderRisk(p, ix);
      const c = risk.centroids, r = risk.radius, sorter = new RadixSorter(T);
      const rankOf = (order: Uint32Array) => { const q = new Int32Array(T); order.forEach((t, i) => { q[t] = i; }); return q; };
      for (let o = 0; o < P; o++) {
        const key = OUTSIDE_PAIR_KEYS[o];
        const kp = directionIndex(key), km = directionIndex(key.map((x) => -x));
        const ro = rankOf(outsideTriangleOrderFromKeys(rep.keys, kp, sorter)), rm = rankOf(outsideTriangleOrderFromKeys(rep.keys, km, sorter));
        const po = rankOf(outsideTriangleOrder(c, kp, sorter)), pm = rankOf(outsideTriangleOrder(c, km, sorter));
        const { pairs, held } = rep.constraints![o];
        for (let i = 0; i < held.length; i++) {
          const f = pairs[i * 2], l = pairs[i * 2 + 1];
          const holds = ro[f] < ro[l] && rm[l] < rm[f];
          expect(holds).toBe(held[i] === 1);
          if (po[f] < po[l] && pm[l] < pm[f]) expect(holds).toBe(true);
          expect(outsideSeparable(p, ix, f, l, o) && !outsideSeparable(p, ix, l, f, o)).toBe(true);
        }
        const k = (t: number) => Math.fround(key[0] * c[t * 3] + key[1] * c[t * 3 + 1] + key[2] * c[t * 3 + 2]);
        for (let t = 0; t < T; t++) {
          for (let u = t + 1; u < T; u++) {
            if ((po[t] < po[u]) === (ro[t] < ro[u]) && (pm[t] < pm[u]) === (rm[t] < rm[u])) continue;
            expect(Math.abs(k(t) - k(u))).toBeLessThanOrEqual((r[t] + r[u]) * (1 + 1e-5) + 1e-4);
            const l1 = Math.abs(c[t * 3] - c[u * 3]) + Math.abs(c[t * 3 + 1] - c[u * 3 + 1]) + Math.abs(c[t * 3 + 2] - c[u * 3 + 2]);
            const tu = outsideSeparable(p, ix, t, u, o), ut = outsideSeparable(p, ix, u, t, o);
            if (l1 > (1 + 2 * OUTSIDE_REACH_FACTOR) * (r[t] + r[u]) + 1e-4) {
              expect(tu && ut).toBe(true);
            } else if (!(tu && ut)) {
              expect(tu !== ut).toBe(true);
              expect(tu ? ro[t] < ro[u] && rm[u] < rm[t] : ro[u] < ro[t] && rm[t] < rm[u]).toBe(true);
            }
          }
        }
      }
    }), { numRuns: 15, seed: 17 });
    // The meshes do exercise the repair (not a vacuous pass).
    expect(wrongSeen).toBeGreaterThan(0);
    expect(repairedSeen).toBeGreaterThan(0);
    expect(OUTSIDE_ORDER_COUNT).toBe(2 * P);
  });

  it('repairs the outside orders of buildMeshOrders only with orders: repaired', () => {
    const mesh = tiltedLayers([1, 1, 0.3], [1, 1, 0], 0.05, 0.4);
    expect(buildMeshOrders(mesh, { outside: 'all' }).outsideRepair).toBeUndefined();
    expect(buildMeshOrders(mesh, { outside: 'off', orders: 'repaired' }).outsideRepair).toBeUndefined();
    expect(buildMeshOrders(mesh, { outside: 'all', orders: 'repaired' }).outsideRepair!.repaired).toBeGreaterThan(0);
  });
});
