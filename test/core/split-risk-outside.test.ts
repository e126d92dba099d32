// The outside orders in the risk test (src/core/split/order-risk.ts, `outside: true`): a camera
// outside the box in a face or edge region draws one outside order (key s·centroid with zeros
// in s). The risk test with them is checked against brute force: cameras sampled in each
// region the plan would really use that order for (outsideDirection, outsideRayCosine), rays
// through sampled points of the triangle drawn first.
import { describe, expect, it } from 'vitest';
import { computeBounds, computeVertexNormals, type Bounds, type Mesh } from '../../src/core/mesh';
import { OUTSIDE_DIRECTIONS, OUTSIDE_MIN_RAY_COSINE, OUTSIDE_ORDER_COUNT, outsideDirection, outsideRayCosine } from '../../src/core/orders';
import { generateBuiltin } from '../../src/core/scenes/builtins';
import { seededRandom } from '../../src/core/scenes/stress';
import { OrderRisk, outsideConeContains } from '../../src/core/split/order-risk';
import { prepareMesh } from '../../src/core/split/index';

function mesh(positions: number[]): Mesh {
  const p = Float32Array.from(positions);
  const i = Uint32Array.from(Array.from({ length: p.length / 3 }, (_, k) => k));
  return { positions: p, normals: computeVertexNormals(p, i), indices: i, bounds: computeBounds(p) };
}

type V = [number, number, number];
const sub = (a: V, b: V): V => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const dot = (a: V, b: V): number => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a: V, b: V): V => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];

/**
 * Brute force: a camera sampled in some outside region k (one the plan would draw order k
 * for) whose ray through a sampled point of the triangle order k draws first meets the other
 * triangle behind it. Key ties count as both orders, as in the risk test. The pair is
 * triangles 0 and 1 of `p`; `b` is the mesh's box (the regions are the box's).
 */
function outsideMisorders(p: Float32Array, cameras: number, grid: number, seed = 3, b = computeBounds(p)): boolean {
  const tri = (t: number): V[] => [0, 1, 2].map((v) => [p[t * 9 + v * 3], p[t * 9 + v * 3 + 1], p[t * 9 + v * 3 + 2]] as V);
  const T = [tri(0), tri(1)];
  const cen = T.map((q) => [0, 1, 2].map((k) => Math.fround((q[0][k] + q[1][k] + q[2][k]) / 3)) as V);
  const pts = T.map((q) => {
    const out: V[] = [];
    for (let i = 0; i <= grid; i++) for (let j = 0; i + j <= grid; j++) {
      const u = (i + 0.5) / (grid + 1.5), v = (j + 0.5) / (grid + 1.5), w = 1 - u - v;
      out.push([0, 1, 2].map((k) => u * q[0][k] + v * q[1][k] + w * q[2][k]) as V);
    }
    return out;
  });
  const rand = seededRandom(seed);
  const size = Math.max(...[0, 1, 2].map((k) => b.max[k] - b.min[k]));
  // Is point x, on a ray from c through the first triangle's point at parameter 1, in front of
  // the other triangle q (meets q at a parameter > 1)?
  const hitsBehind = (c: V, x: V, q: V[]): boolean => {
    const n = cross(sub(q[1], q[0]), sub(q[2], q[0]));
    const d = sub(x, c), den = dot(n, d);
    if (den === 0) return false;
    const t = dot(n, sub(q[0], c)) / den;
    if (!(t > 1 + 1e-9)) return false;
    const h: V = [c[0] + t * d[0], c[1] + t * d[1], c[2] + t * d[2]];
    for (let e = 0; e < 3; e++) if (dot(cross(sub(q[(e + 1) % 3], q[e]), sub(h, q[e])), n) < 0) return false;
    return true;
  };
  for (let k = 0; k < OUTSIDE_ORDER_COUNT; k++) {
    const s = OUTSIDE_DIRECTIONS[k];
    const key = cen.map((c) => Math.fround(s[0] * c[0] + s[1] * c[1] + s[2] * c[2]));
    const firsts = key[0] > key[1] ? [0] : key[1] > key[0] ? [1] : [0, 1];
    let used = 0;
    for (let tries = 0; used < cameras && tries < cameras * 50; tries++) {
      // In the slab on the zero axes, beyond the box on the nonzero ones (from just outside to 4 sizes).
      const c = [0, 1, 2].map((i) => s[i] === 0
        ? b.min[i] + rand() * (b.max[i] - b.min[i])
        : s[i] > 0 ? b.min[i] - size * 4 * rand() ** 2 : b.max[i] + size * 4 * rand() ** 2) as V;
      if (outsideDirection(b, c) !== k || outsideRayCosine(b, c, k) < OUTSIDE_MIN_RAY_COSINE) continue;
      used++;
      for (const f of firsts) for (const x of pts[f]) if (hitsBehind(c, x, T[1 - f])) return true;
    }
    expect(used, `region ${k}: cameras sampled`).toBe(cameras);
  }
  return false;
}

// One big triangle over another, `gap` apart along y, the upper one moved by `shift` along x,
// and two small triangles far above and below: they make the box's y slab tall, so cameras in
// the x face region see across both layers (with the layers alone, a camera in the slab lies
// between them and no ray meets both).
function layers(shift: number, gap: number): Mesh {
  const tri = (x: number, y: number): number[] => [-1 + x, y, -0.8, 1 + x, y, -0.8, x, y, 1];
  const far = (y: number): number[] => [0, y, 5, 0.1, y, 5, 0, y, 5.1];
  return mesh([...tri(0, 0), ...tri(shift, gap), ...far(2), ...far(-2)]);
}

describe('order risk with the outside orders', () => {
  it('a layer pair the octant orders get right but the x outside order gets wrong is at risk', () => {
    // Shifted 0.05 along x: the upper layer has the larger x key, so the +x face order draws it
    // first, while a camera on the -x side looking slightly up sees the lower one first.
    const m = layers(0.05, 0.1);
    expect(new OrderRisk(m.positions, m.indices).pairAtRisk(0, 1)).toBe(false);
    expect(new OrderRisk(m.positions, m.indices, { outside: true }).pairAtRisk(0, 1)).toBe(true);
    expect(outsideMisorders(m.positions, 40, 10, 3, m.bounds)).toBe(true);
    // prepareMesh splits it only when asked to count the outside orders.
    const close = { factor: 4, rounds: 1, minEdgeOfMedian: 0, minFacing: 0.5 };
    expect(prepareMesh(m, { mode: 'all', closeLayers: close }).mesh).toBe(m);
    const split = prepareMesh(m, { mode: 'all', closeLayers: close, riskOutsideOrders: true });
    expect(split.report.trianglesOut).toBeGreaterThan(4);
  });

  it('a pair that every order gets right for every camera it serves stays safe', () => {
    // Two small triangles far apart along (1, 0.9, 1.1): every key orders them by that offset.
    const tri = (o: V): number[] => [o[0], o[1], o[2], o[0] + 0.2, o[1] + 0.05, o[2], o[0], o[1] + 0.2, o[2] + 0.1];
    const m = mesh([...tri([0, 0, 0]), ...tri([2, 1.8, 2.2])]);
    expect(new OrderRisk(m.positions, m.indices, { outside: true }).pairAtRisk(0, 1)).toBe(false);
    expect(outsideMisorders(m.positions, 200, 8)).toBe(false);
  });

  it('is never "safe" where sampled outside cameras find a wrong ray, and includes the octant answer', () => {
    const rand = seededRandom(11);
    let risky = 0, confirmed = 0, safe = 0, outsideOnly = 0, outsideConfirmed = 0;
    for (let i = 0; i < 160; i++) {
      // Even i: two random triangles, the second moved off by a random offset. Odd i: two
      // layers (the second a copy of the first, shifted a little sideways) a small gap apart
      // along a random direction near a coordinate axis, the case where the octant orders are
      // right and a face or edge order is not.
      const pos: number[] = [];
      const first: number[] = [];
      for (let v = 0; v < 9; v++) first.push((rand() - 0.5) * 0.8);
      let off: number[];
      if (i % 2 === 0) {
        off = [rand() * 2 - 1, rand() * 2 - 1, rand() * 2 - 1].map((x) => x * rand() * 3);
      } else {
        const axis = Math.floor(rand() * 3), n = [0, 0, 0].map(() => (rand() - 0.5) * 0.6);
        n[axis] = rand() < 0.5 ? -1 : 1;
        // Flatten the layer onto the plane through 0 with normal n, then shift along n.
        for (let v = 0; v < 3; v++) {
          const q = first.slice(v * 3, v * 3 + 3), d = (q[0] * n[0] + q[1] * n[1] + q[2] * n[2]) / (n[0] ** 2 + n[1] ** 2 + n[2] ** 2);
          for (let k = 0; k < 3; k++) first[v * 3 + k] = q[k] - d * n[k];
        }
        const gap = 0.02 + rand() * 0.1;
        off = n.map((x) => x * gap + (rand() - 0.5) * 0.1);
      }
      for (let t = 0; t < 2; t++) for (let v = 0; v < 3; v++) for (let k = 0; k < 3; k++) pos.push(first[v * 3 + k] + (t ? off[k] : 0));
      const p = Float32Array.from(pos), ix = Uint32Array.from([0, 1, 2, 3, 4, 5]);
      // The pair as part of a larger mesh: its box, grown by 2 on every side.
      const pb = computeBounds(p);
      const box: Bounds = { min: [pb.min[0] - 2, pb.min[1] - 2, pb.min[2] - 2], max: [pb.max[0] + 2, pb.max[1] + 2, pb.max[2] + 2] };
      const octant = new OrderRisk(p, ix).pairAtRisk(0, 1);
      const withOutside = new OrderRisk(p, ix, { outside: true }).pairAtRisk(0, 1);
      if (octant) expect(withOutside, `pair ${i}: octant at risk`).toBe(true);
      const wrong = outsideMisorders(p, 24, 6, i, box);
      if (wrong) expect(withOutside, `pair ${i}: a sampled outside camera misorders it`).toBe(true);
      if (withOutside) { risky++; if (wrong || octant) confirmed++; } else safe++;
      if (withOutside && !octant) outsideOnly++;
      if (wrong && !octant) outsideConfirmed++;
    }
    // Both answers occur, and the outside orders add pairs of their own.
    expect(safe).toBeGreaterThan(10);
    expect(outsideOnly).toBeGreaterThan(5);
    expect(confirmed).toBeGreaterThan(0);
    // Pairs that sampling shows an outside order really misorders while the octant test says safe.
    expect(outsideConfirmed).toBeGreaterThan(5);
    console.log(`[split-risk-outside] ${risky} at risk (${outsideOnly} by the outside orders only, ${outsideConfirmed} of them sampled wrong; ${confirmed} confirmed by sampling or the octant test), ${safe} safe`);
  });
});

describe('the cone of view directions of each outside region', () => {
  it('holds every ray the plan draws an outside order for, out to the 60-degree rim', () => {
    // Rays from cameras the plan would draw order k for (outsideDirection, outsideRayCosine)
    // to box points, the corners included (they give the flattest rays, on the rim).
    const b: Bounds = { min: [-1, -1, -1], max: [1, 1, 1] };
    const rand = seededRandom(5);
    let rays = 0, nearRim = 0, outsideCircle = 0;
    for (let k = 0; k < OUTSIDE_ORDER_COUNT; k++) {
      const s = OUTSIDE_DIRECTIONS[k];
      for (let tries = 0; tries < 2000; tries++) {
        const c = [0, 1, 2].map((i) => s[i] === 0 ? -1 + 2 * rand() : -s[i] * (1 + 6 * rand() ** 2)) as V;
        if (outsideDirection(b, c) !== k || outsideRayCosine(b, c, k) < OUTSIDE_MIN_RAY_COSINE) continue;
        for (let j = 0; j < 4; j++) {
          const p = [0, 1, 2].map(() => (rand() < 0.5 ? (rand() < 0.5 ? -1 : 1) : 2 * rand() - 1)) as V;
          const d = sub(p, c);
          expect(outsideConeContains(s, d), `region ${k}, ray ${d}`).toBe(true);
          rays++;
          if (dot(s, d) / Math.hypot(...d) < OUTSIDE_MIN_RAY_COSINE + 0.02) nearRim++;
        }
      }
      // The cone is larger than the plan's set: directions past 60 degrees of a face are in it
      // only off the tangent planes; one well past the rim is not.
      const face = s.filter((x) => x !== 0).length === 1;
      if (face) {
        const i = s.findIndex((x) => x !== 0), j = (i + 1) % 3;
        const d: V = [0, 0, 0]; d[i] = s[i]; d[j] = 2;
        if (!outsideConeContains(s, d)) outsideCircle++;
      }
    }
    expect(rays).toBeGreaterThan(2500);
    expect(nearRim).toBeGreaterThan(12);
    expect(outsideCircle).toBe(6);
  });
});

describe('growth with the outside orders counted', () => {
  it('sphere and bunny: prepare=all still adds under 1%, and never fewer triangles than the octant rule', () => {
    // With the one-sided close-layer rule (the default until the eighth session) the outside
    // orders stay under 1%. The default now refines close layers to the gap (toGap, 2 rounds):
    // the default itself stays under 1% (the growth target), but with riskOutsideOrders on top
    // the bunny reaches 1.012x (measured), so that opt-in combination is only checked to add.
    const oneSided = { factor: 4, rounds: 1, minEdgeOfMedian: 1, minFacing: 0.5 };
    for (const name of ['sphere', 'bunny']) {
      const m = generateBuiltin(name).mesh;
      const octant = prepareMesh(m, { mode: 'all', closeLayers: oneSided }).report;
      const both = prepareMesh(m, { mode: 'all', closeLayers: oneSided, riskOutsideOrders: true }).report;
      expect(both.trianglesOut / both.trianglesIn, name).toBeLessThan(1.01);
      expect(both.trianglesOut, name).toBeGreaterThanOrEqual(octant.trianglesOut);
      const byDefault = prepareMesh(m, { mode: 'all' }).report;
      const byDefaultBoth = prepareMesh(m, { mode: 'all', riskOutsideOrders: true }).report;
      expect(byDefault.trianglesOut / byDefault.trianglesIn, name).toBeLessThan(1.01);
      expect(byDefaultBoth.trianglesOut, name).toBeGreaterThanOrEqual(byDefault.trianglesOut);
    }
  });
});
