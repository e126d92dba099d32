import { describe, expect, it } from 'vitest';
import { orient3d } from 'robust-predicates';
import { computeBounds, computeVertexNormals, type Mesh } from '../../src/core/mesh';
import { prepareMesh, totalArea, type PreparedMesh } from '../../src/core/split';
import { findIntersections, intersectPair, PairResult, PAIR_COPLANAR, PAIR_NONE, PAIR_SEGMENT } from '../../src/core/split/intersections';
import { weldByPosition } from '../../src/core/split/bvh';
import { ConstrainedTriangulation } from '../../src/core/split/retriangulate';

// ---------------------------------------------------------------- mesh helpers

function mesh(positions: ArrayLike<number>, indices: ArrayLike<number>): Mesh {
  const p = Float32Array.from(positions);
  const i = Uint32Array.from(indices);
  return { positions: p, normals: computeVertexNormals(p, i), indices: i, bounds: computeBounds(p) };
}

function merge(...ms: Mesh[]): Mesh {
  const pos: number[] = [], idx: number[] = [];
  for (const m of ms) {
    const base = pos.length / 3;
    pos.push(...m.positions);
    for (const v of m.indices) idx.push(v + base);
  }
  return mesh(pos, idx);
}

function transformed(m: Mesh, f: (x: number, y: number, z: number) => [number, number, number]): Mesh {
  const p: number[] = [];
  for (let v = 0; v < m.positions.length; v += 3) p.push(...f(m.positions[v], m.positions[v + 1], m.positions[v + 2]));
  return mesh(p, m.indices);
}

const octahedron = (): Mesh => mesh(
  [1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1],
  [0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5],
);

/** Octahedron subdivided `level` times, projected to the unit sphere: closed, welded. */
function icosphere(level: number): Mesh {
  const o = octahedron();
  let pos = Array.from(o.positions), idx = Array.from(o.indices);
  for (let l = 0; l < level; l++) {
    const mids = new Map<number, number>();
    const mid = (a: number, b: number): number => {
      const key = Math.min(a, b) * 4194304 + Math.max(a, b);
      let v = mids.get(key);
      if (v === undefined) {
        const x = pos[a * 3] + pos[b * 3], y = pos[a * 3 + 1] + pos[b * 3 + 1], z = pos[a * 3 + 2] + pos[b * 3 + 2];
        const s = 1 / Math.hypot(x, y, z);
        v = pos.length / 3;
        pos.push(x * s, y * s, z * s);
        mids.set(key, v);
      }
      return v;
    };
    const next: number[] = [];
    for (let t = 0; t < idx.length; t += 3) {
      const a = idx[t], b = idx[t + 1], c = idx[t + 2];
      const ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
      next.push(a, ab, ca, ab, b, bc, ca, bc, c, ab, bc, ca);
    }
    idx = next;
  }
  return mesh(pos, idx);
}

/** Latitude/longitude sphere with pole fans: 2 * w * (h - 1) triangles, closed. Typed arrays: used at 1M. */
function uvSphere(w: number, h: number, r = 1, cx = 0, cy = 0, cz = 0): Mesh {
  const nv = 2 + (h - 1) * w;
  const p = new Float32Array(nv * 3);
  p.set([cx, cy, cz + r], 0);
  p.set([cx, cy, cz - r], 3);
  for (let i = 1; i < h; i++) {
    const th = (Math.PI * i) / h;
    for (let j = 0; j < w; j++) {
      const ph = (2 * Math.PI * j) / w, o = (2 + (i - 1) * w + j) * 3;
      p[o] = cx + r * Math.sin(th) * Math.cos(ph); p[o + 1] = cy + r * Math.sin(th) * Math.sin(ph); p[o + 2] = cz + r * Math.cos(th);
    }
  }
  const ring = (i: number, j: number): number => 2 + (i - 1) * w + (j % w);
  const idx = new Uint32Array(2 * w * (h - 1) * 3);
  let k = 0;
  for (let j = 0; j < w; j++) { idx[k++] = 0; idx[k++] = ring(1, j); idx[k++] = ring(1, j + 1); }
  for (let i = 1; i < h - 1; i++) {
    for (let j = 0; j < w; j++) {
      const a = ring(i, j), b = ring(i + 1, j), c = ring(i + 1, j + 1), d = ring(i, j + 1);
      idx[k++] = a; idx[k++] = b; idx[k++] = c;
      idx[k++] = a; idx[k++] = c; idx[k++] = d;
    }
  }
  for (let j = 0; j < w; j++) { idx[k++] = 1; idx[k++] = ring(h - 1, j + 1); idx[k++] = ring(h - 1, j); }
  return { positions: p, normals: computeVertexNormals(p, idx), indices: idx, bounds: computeBounds(p) };
}

/** Torus: saddle regions, so vertex neighbours lie on both sides of each other's planes. */
function torus(R: number, r: number, nu: number, nv: number): Mesh {
  const p: number[] = [], idx: number[] = [];
  for (let i = 0; i < nu; i++) {
    for (let j = 0; j < nv; j++) {
      const u = (2 * Math.PI * i) / nu, v = (2 * Math.PI * j) / nv;
      p.push((R + r * Math.cos(v)) * Math.cos(u), (R + r * Math.cos(v)) * Math.sin(u), r * Math.sin(v));
    }
  }
  const at = (i: number, j: number): number => (i % nu) * nv + (j % nv);
  for (let i = 0; i < nu; i++) for (let j = 0; j < nv; j++) idx.push(at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j), at(i + 1, j + 1), at(i, j + 1));
  return mesh(p, idx);
}

/** Box with one vertex per face corner (24 vertices, seams on every edge), 2 triangles per face. */
function seamBox(sx: number, sy: number, sz: number): Mesh {
  const p: number[] = [], idx: number[] = [];
  const face = (o: number[], u: number[], v: number[]): void => {
    const b = p.length / 3;
    for (const [a, c] of [[0, 0], [1, 0], [1, 1], [0, 1]]) p.push(o[0] + a * u[0] + c * v[0], o[1] + a * u[1] + c * v[1], o[2] + a * u[2] + c * v[2]);
    idx.push(b, b + 1, b + 2, b, b + 2, b + 3);
  };
  face([0, 0, 0], [0, sy, 0], [sx, 0, 0]); face([0, 0, sz], [sx, 0, 0], [0, sy, 0]);
  face([0, 0, 0], [sx, 0, 0], [0, 0, sz]); face([0, sy, 0], [0, 0, sz], [sx, 0, 0]);
  face([0, 0, 0], [0, 0, sz], [0, sy, 0]); face([sx, 0, 0], [0, sy, 0], [0, 0, sz]);
  return mesh(p, idx);
}

function rng(seed: number): () => number {
  let s = seed >>> 0;
  return () => {
    s = (s + 0x6d2b79f5) >>> 0;
    let t = s;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

// ---------------------------------------------------------------- checks

/** How many triangles use each geometric edge (ends keyed by position). */
function edgeUse(m: Mesh): Map<string, number> {
  const canon = weldByPosition(m.positions);
  const use = new Map<string, number>();
  for (let t = 0; t < m.indices.length; t += 3) {
    for (let k = 0; k < 3; k++) {
      const a = canon[m.indices[t + k]], b = canon[m.indices[t + (k + 1) % 3]];
      const key = `${Math.min(a, b)},${Math.max(a, b)}`;
      use.set(key, (use.get(key) ?? 0) + 1);
    }
  }
  return use;
}

function maxEdge(m: Mesh): number {
  let best = 0;
  const p = m.positions;
  for (let t = 0; t < m.indices.length; t += 3) {
    for (let k = 0; k < 3; k++) {
      const a = m.indices[t + k], b = m.indices[t + (k + 1) % 3];
      best = Math.max(best, Math.hypot(p[a * 3] - p[b * 3], p[a * 3 + 1] - p[b * 3 + 1], p[a * 3 + 2] - p[b * 3 + 2]));
    }
  }
  return best;
}

function corner(m: Mesh, t: number, k: number): [number, number, number] {
  const v = m.indices[t * 3 + k] * 3;
  return [m.positions[v], m.positions[v + 1], m.positions[v + 2]];
}

/** Signed distance of q from the plane of input triangle t (positive on its normal side). */
function planeDistance(m: Mesh, t: number, q: [number, number, number]): number {
  const [a, b, c] = [corner(m, t, 0), corner(m, t, 1), corner(m, t, 2)];
  const ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2], vx = c[0] - a[0], vy = c[1] - a[1], vz = c[2] - a[2];
  const nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
  return -orient3d(...a, ...b, ...c, ...q) / Math.hypot(nx, ny, nz);
}

/**
 * For every intersecting input pair (s, t): each output piece of s lies on one closed side of
 * t's plane (its vertices' distances, beyond `tol`, never have both signs), and vice versa.
 * Returns the number of pieces checked.
 */
function expectPiecesOnOneSide(input: Mesh, out: PreparedMesh, tol: number): number {
  const { cuts } = findIntersections(input.positions, input.indices);
  const pieces = new Map<number, number[]>();
  for (let t = 0; t < out.source.length; t++) {
    const s = out.source[t];
    if (!pieces.has(s)) pieces.set(s, []);
    pieces.get(s)!.push(t);
  }
  let checked = 0;
  for (let r = 0; r < cuts.count; r++) {
    for (let side = 0; side < 2; side++) {
      const s = cuts.tris[2 * r + side], t = cuts.tris[2 * r + 1 - side];
      if (!cuts.cut[2 * r + side]) continue;
      expect(pieces.get(s)!.length).toBeGreaterThan(1);
      for (const piece of pieces.get(s)!) {
        const d = [0, 1, 2].map((k) => planeDistance(input, t, corner(out.mesh, piece, k)));
        const pos = d.some((x) => x > tol), neg = d.some((x) => x < -tol);
        expect(pos && neg, `piece ${piece} of ${s} straddles the plane of ${t}: ${d}`).toBe(false);
        checked++;
      }
    }
  }
  return checked;
}

/** Every output piece faces the same way as the input triangle it came from (winding kept). */
function expectWindingKept(input: Mesh, out: PreparedMesh): void {
  const normal = (m: Mesh, t: number): number[] => {
    const [a, b, c] = [corner(m, t, 0), corner(m, t, 1), corner(m, t, 2)];
    const u = [0, 1, 2].map((k) => b[k] - a[k]), v = [0, 1, 2].map((k) => c[k] - a[k]);
    return [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
  };
  let flipped = 0;
  for (let t = 0; t < out.source.length; t++) {
    const n = normal(out.mesh, t), m = normal(input, out.source[t]);
    const len = Math.hypot(...n) * Math.hypot(...m);
    // Pieces too small for float32 to give them a direction are not judged.
    if (len > 0 && (n[0] * m[0] + n[1] * m[1] + n[2] * m[2]) / len < 0.5 && Math.hypot(...n) > 1e-9) flipped++;
  }
  expect(flipped).toBe(0);
}

function expectAreaPreserved(a: Mesh, b: Mesh, rel = 1e-6): void {
  const A = totalArea(a.positions, a.indices), B = totalArea(b.positions, b.indices);
  expect(Math.abs(A - B) / A).toBeLessThan(rel);
}

// ---------------------------------------------------------------- tests

describe('exact triangle/triangle test', () => {
  const pair = (tri1: number[], tri2: number[]): { kind: number; res: PairResult } => {
    const m = mesh([...tri1, ...tri2], [0, 1, 2, 3, 4, 5]);
    const res = new PairResult();
    const kind = intersectPair(m.positions, m.indices, weldByPosition(m.positions), 0, 1, res);
    return { kind, res };
  };

  it('finds the segment of two crossing triangles, in both argument orders', () => {
    const A = [-1, -1, 0, 1, -1, 0, 0, 1, 0];
    const B = [0.25, 0, -1, 0.25, 0.5, 1, 0.25, -0.5, 1];
    for (const [s, t] of [[A, B], [B, A]]) {
      const { kind, res } = pair(s, t);
      expect(kind).toBe(PAIR_SEGMENT);
      const pts = [Array.from(res.points.subarray(0, 3)), Array.from(res.points.subarray(3, 6))].sort((p, q) => p[1] - q[1]);
      expect(pts).toEqual([[0.25, -0.25, 0], [0.25, 0.25, 0]]);
      expect(res.cut1 && res.cut2).toBe(true);
    }
  });

  it('agrees with an independent float computation on random pairs (segment to 1e-9)', () => {
    const rand = rng(7);
    let segments = 0, none = 0;
    for (let n = 0; n < 3000; n++) {
      const tri = (): number[] => Array.from({ length: 9 }, () => rand() * 2 - 1);
      const A = tri(), B = tri();
      const ref = floatSegment(A, B);
      if (ref === 'ambiguous') continue;
      const { kind, res } = pair(A.map(Math.fround), B.map(Math.fround));
      // The reference ran on float64 inputs; compare on the float32-rounded ones.
      const ref32 = floatSegment(A.map(Math.fround), B.map(Math.fround));
      if (ref32 === 'ambiguous') continue;
      if (ref32 === null) { expect(kind).toBe(PAIR_NONE); none++; continue; }
      expect(kind).toBe(PAIR_SEGMENT);
      const got = [Array.from(res.points.subarray(0, 3)), Array.from(res.points.subarray(3, 6))];
      const [p, q] = ref32;
      const d = (x: number[], y: number[]): number => Math.hypot(x[0] - y[0], x[1] - y[1], x[2] - y[2]);
      const err = Math.min(Math.max(d(got[0], p), d(got[1], q)), Math.max(d(got[0], q), d(got[1], p)));
      expect(err).toBeLessThan(1e-9 * Math.max(1, d(p, q)));
      segments++;
    }
    expect(segments).toBeGreaterThan(100);
    expect(none).toBeGreaterThan(100);
  });

  it('treats manifold contacts as no intersection and coplanar overlap as coplanar', () => {
    // Shared edge, folded at an angle.
    expect(pair([0, 0, 0, 1, 0, 0, 0, 1, 0], [1, 0, 0, 0, 0, 0, 0.3, -0.2, 0.7]).kind).toBe(PAIR_NONE);
    // Shared edge, flat (coplanar, other side).
    expect(pair([0, 0, 0, 1, 0, 0, 0, 1, 0], [1, 0, 0, 0, 0, 0, 0.5, -1, 0]).kind).toBe(PAIR_NONE);
    // Shared edge, folded flat onto the same side: coplanar overlap.
    expect(pair([0, 0, 0, 1, 0, 0, 0, 1, 0], [1, 0, 0, 0, 0, 0, 0.5, 0.5, 0]).kind).toBe(PAIR_COPLANAR);
    // Shared vertex, saddle-like (the other corners on both sides), not overlapping.
    expect(pair([0, 0, 0, 1, 0, 0, 0, 1, 0], [0, 0, 0, -1, -0.2, 0.5, -0.2, -1, -0.5]).kind).toBe(PAIR_NONE);
    // Shared vertex, and a genuine crossing that starts at it.
    const fin = pair([0, 0, 0, 2, 0, 0, 0, 2, 0], [0, 0, 0, 1, 1, 1, 1, 1, -1]);
    expect(fin.kind).toBe(PAIR_SEGMENT);
    const ends = [Array.from(fin.res.points.subarray(0, 3)), Array.from(fin.res.points.subarray(3, 6))].sort((p, q) => p[0] - q[0]);
    expect(ends).toEqual([[0, 0, 0], [1, 1, 0]]);
    // A corner touching the other's interior: a point, not a segment.
    expect(pair([0, 0, 0, 1, 0, 0, 0, 1, 0], [0.2, 0.2, 0, 0.5, 0.5, 1, 0.1, 0.6, 1]).kind).toBe(PAIR_NONE);
    // Same triangle twice, and coplanar overlap of distinct triangles.
    expect(pair([0, 0, 0, 1, 0, 0, 0, 1, 0], [0, 0, 0, 1, 0, 0, 0, 1, 0]).kind).toBe(PAIR_COPLANAR);
    expect(pair([0, 0, 0, 1, 0, 0, 0, 1, 0], [0.2, 0.2, 0, 1.2, 0.2, 0, 0.2, 1.2, 0]).kind).toBe(PAIR_COPLANAR);
    // Standing on the other's interior along an edge: cuts the lower one only.
    const t = pair([-1, -1, 0, 1, -1, 0, 0, 1, 0], [-0.2, 0, 0, 0.2, 0, 0, 0, 0, 1]);
    expect(t.kind).toBe(PAIR_SEGMENT);
    expect([t.res.cut1, t.res.cut2]).toEqual([true, false]);
  });
});

/**
 * Reference segment in plain float64: clip the line L = plane1 ∩ plane2 against both triangles
 * and intersect the parameter intervals. 'ambiguous' when any quantity is too close to a tie
 * for floats to decide.
 */
function floatSegment(A: number[], B: number[]): [number[], number[]] | null | 'ambiguous' {
  const sub = (p: number[], q: number[]): number[] => [p[0] - q[0], p[1] - q[1], p[2] - q[2]];
  const cross = (u: number[], v: number[]): number[] => [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
  const dotp = (u: number[], v: number[]): number => u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
  const P = (T: number[], i: number): number[] => T.slice(i * 3, i * 3 + 3);
  const n1 = cross(sub(P(A, 1), P(A, 0)), sub(P(A, 2), P(A, 0)));
  const n2 = cross(sub(P(B, 1), P(B, 0)), sub(P(B, 2), P(B, 0)));
  const D = cross(n1, n2);
  const interval = (T: number[], n: number[], o: number[]): [number, number] | null | 'ambiguous' => {
    const d = [0, 1, 2].map((i) => dotp(n, sub(P(T, i), o)) / Math.hypot(...n));
    if (d.some((x) => Math.abs(x) < 1e-6)) return 'ambiguous';
    const ts: number[] = [];
    for (let i = 0; i < 3; i++) {
      const j = (i + 1) % 3;
      if (d[i] * d[j] < 0) {
        const s = d[i] / (d[i] - d[j]);
        const q = P(T, i).map((x, k) => x + s * (P(T, j)[k] - x));
        ts.push(dotp(q, D));
      }
    }
    if (ts.length === 0) return null;
    return [Math.min(...ts), Math.max(...ts)];
  };
  const I1 = interval(A, n2, P(B, 0)), I2 = interval(B, n1, P(A, 0));
  if (I1 === 'ambiguous' || I2 === 'ambiguous') return 'ambiguous';
  if (I1 === null || I2 === null) return null;
  const lo = Math.max(I1[0], I2[0]), hi = Math.min(I1[1], I2[1]);
  const scale = Math.hypot(...D);
  if (Math.abs(hi - lo) < 1e-6 * scale) return 'ambiguous';
  if (hi < lo) return null;
  // Points on L at parameters lo, hi: L passes through a point X0 solving both plane equations.
  const dd = dotp(D, D);
  const h1 = dotp(n1, P(A, 0)), h2 = dotp(n2, P(B, 0));
  const X0 = cross(D, [0, 1, 2].map((k) => h1 * n2[k] - h2 * n1[k])).map((x) => -x / dd);
  const at = (s: number): number[] => X0.map((x, k) => x + ((s - dotp(X0, D)) / dd) * D[k]);
  return [at(lo), at(hi)];
}

describe('intersection split', () => {
  it('cuts two crossing triangles along the exact segment, each piece on one side', () => {
    const m = mesh([-1, -1, 0, 1, -1, 0, 0, 1, 0, 0.25, 0, -1, 0.25, 0.5, 1, 0.25, -0.5, 1], [0, 1, 2, 3, 4, 5]);
    const out = prepareMesh(m, { mode: 'intersections' });
    expect(out.report.intersectingPairs).toBe(1);
    expect(out.report.trianglesOut).toBeGreaterThan(4);
    // Exact coordinates here, so the side test is exact (tolerance 0).
    expect(expectPiecesOnOneSide(m, out, 0)).toBe(out.report.trianglesOut);
    // The segment is an edge in both triangles' pieces.
    const P = [0.25, -0.25, 0], Q = [0.25, 0.25, 0];
    const isAt = (t: number, k: number, q: number[]): boolean => corner(out.mesh, t, k).every((x, i) => x === q[i]);
    for (const src of [0, 1]) {
      let found = false;
      for (let t = 0; t < out.source.length; t++) {
        if (out.source[t] !== src) continue;
        for (let k = 0; k < 3; k++) if (isAt(t, k, P) && isAt(t, (k + 1) % 3, Q) || isAt(t, k, Q) && isAt(t, (k + 1) % 3, P)) found = true;
      }
      expect(found, `segment is an edge of triangle ${src}'s pieces`).toBe(true);
    }
    expectAreaPreserved(m, out.mesh, 1e-12);
  });

  it('returns closed manifold meshes untouched: octahedron, sphere, torus, seam box', () => {
    for (const m of [octahedron(), icosphere(4), torus(1, 0.35, 48, 24), seamBox(1, 2, 3), uvSphere(64, 32)]) {
      const out = prepareMesh(m, { mode: 'intersections' });
      expect(out.report.intersectingPairs).toBe(0);
      expect(out.report.coplanarPairs).toBe(0);
      expect(out.mesh).toBe(m);
      expect(out.report.candidatePairs).toBeGreaterThan(0);
    }
  });

  it('counts coplanar overlap and leaves it alone', () => {
    const m = mesh([0, 0, 0, 1, 0, 0, 0, 1, 0, 0.2, 0.2, 0, 1.2, 0.2, 0, 0.2, 1.2, 0], [0, 1, 2, 3, 4, 5]);
    const out = prepareMesh(m, { mode: 'all' });
    expect(out.report.coplanarPairs).toBe(1);
    expect(out.report.intersectingPairs).toBe(0);
    expect(out.mesh.indices.length).toBe(6);
  });

  it('survives degenerate input: zero-area, duplicate and point-touching triangles', () => {
    const m = mesh(
      [0, 0, 0, 1, 0, 0, 0, 1, 0, /* collinear */ 0, 0, 0, 0.5, 0.5, 0.5, 1, 1, 1, /* repeated corner */ 0.3, 0.3, -1, 0.3, 0.3, -1, 0.3, 0.6, 1,
        /* touches triangle 0's interior at one point */ 0.2, 0.2, 0, 0.5, 0.5, 1, 0.1, 0.6, 1, /* duplicate of 0 */ 0, 0, 0, 1, 0, 0, 0, 1, 0],
      [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14],
    );
    const out = prepareMesh(m, { mode: 'all' });
    expect(out.report.degenerateSkipped).toBe(2);
    expect(out.report.coplanarPairs).toBe(1);
    expect(out.report.intersectingPairs).toBe(0);
    expect(out.mesh.indices.length).toBe(m.indices.length);
  });

  it('splits two interpenetrating spheres: area kept, every piece on one side of each partner', () => {
    const a = icosphere(3), b = transformed(icosphere(3), (x, y, z) => [x * 0.8 + 0.7, y * 0.8 + 0.13, z * 0.8 + 0.05]);
    const m = merge(a, b);
    const out = prepareMesh(m, { mode: 'intersections' });
    expect(out.report.intersectingPairs).toBeGreaterThan(50);
    expect(out.report.constraintsFailed).toBe(0);
    expect(out.report.droppedAreaFraction).toBeLessThan(1e-9);
    expectAreaPreserved(m, out.mesh);
    expect(expectPiecesOnOneSide(m, out, 1e-6)).toBeGreaterThan(100);
    expectWindingKept(m, out);
    // No crack along the cut: every geometric edge of the result is used exactly twice by
    // each sphere's own pieces (the spheres were closed, the cut adds no T-junction).
    for (const part of [0, 1]) {
      const tris: number[] = [];
      for (let t = 0; t < out.source.length; t++) if ((out.source[t] < a.indices.length / 3 ? 0 : 1) === part) tris.push(...out.mesh.indices.subarray(t * 3, t * 3 + 3));
      const use = edgeUse({ ...out.mesh, indices: Uint32Array.from(tris) });
      const bad = [...use.values()].filter((n) => n !== 2).length;
      expect(bad).toBe(0);
    }
  });

  it('cuts boxes with seams (duplicated vertices) and exactly coplanar face halves without cracks', () => {
    const a = seamBox(1, 1, 1);
    const rot = (x: number, y: number, z: number): [number, number, number] => {
      // Rotate about (1, 2, 3)/|.| by 0.6 rad, then move into a's corner.
      const [kx, ky, kz] = [1, 2, 3].map((v) => v / Math.hypot(1, 2, 3));
      const c = Math.cos(0.6), s = Math.sin(0.6), d = kx * x + ky * y + kz * z;
      const cx = ky * z - kz * y, cy = kz * x - kx * z, cz = kx * y - ky * x;
      return [x * c + cx * s + kx * d * (1 - c) + 0.55, y * c + cy * s + ky * d * (1 - c) + 0.4, z * c + cz * s + kz * d * (1 - c) + 0.3];
    };
    const b = transformed(seamBox(1, 1, 1), rot);
    const m = merge(a, b);
    const out = prepareMesh(m, { mode: 'intersections' });
    expect(out.report.intersectingPairs).toBeGreaterThan(4);
    expect(out.report.coplanarPairs).toBe(0);
    expect(out.report.constraintsFailed).toBe(0);
    expectAreaPreserved(m, out.mesh);
    expectPiecesOnOneSide(m, out, 1e-6);
    expectWindingKept(m, out);
    for (const part of [0, 1]) {
      const tris: number[] = [];
      for (let t = 0; t < out.source.length; t++) if ((out.source[t] < 12 ? 0 : 1) === part) tris.push(...out.mesh.indices.subarray(t * 3, t * 3 + 3));
      expect([...edgeUse({ ...out.mesh, indices: Uint32Array.from(tris) }).values()].every((n) => n === 2)).toBe(true);
    }
  });

  it("'segment' cuts only along the segments: fewer pieces, same area, still crack-free", () => {
    const a = icosphere(3), b = transformed(icosphere(3), (x, y, z) => [x * 0.8 + 0.7, y * 0.8 + 0.13, z * 0.8 + 0.05]);
    const m = merge(a, b);
    const chord = prepareMesh(m, { mode: 'intersections' });
    const seg = prepareMesh(m, { mode: 'intersections', cutAlong: 'segment' });
    expect(seg.report.intersectingPairs).toBe(chord.report.intersectingPairs);
    expect(seg.report.trianglesOut).toBeLessThan(chord.report.trianglesOut);
    expectAreaPreserved(m, seg.mesh);
    const use = edgeUse(seg.mesh);
    // Each sphere stays closed; the curve where they cross is shared by 4 pieces.
    expect([...use.values()].every((n) => n === 2 || n === 4)).toBe(true);
  });

  it('handles many triangles cutting one big triangle (crossing cuts inside it)', () => {
    const rand = rng(3);
    const pos = [-2, -2, 0, 2, -2, 0, 0, 2, 0];
    const idx = [0, 1, 2];
    for (let i = 0; i < 40; i++) {
      const cx = rand() - 0.5, cy = rand() - 0.5, ang = rand() * Math.PI, s = 0.3 + rand() * 0.5;
      const dx = Math.cos(ang) * s, dy = Math.sin(ang) * s;
      const b = pos.length / 3;
      pos.push(cx - dx, cy - dy, -0.5 - rand() * 0.2, cx + dx, cy + dy, -0.4, cx + rand() * 0.1, cy + rand() * 0.1, 0.6);
      idx.push(b, b + 1, b + 2);
    }
    const m = mesh(pos, idx);
    const out = prepareMesh(m, { mode: 'intersections' });
    expect(out.report.intersectingPairs).toBeGreaterThanOrEqual(40);
    expect(out.report.constraintsFailed).toBe(0);
    expectAreaPreserved(m, out.mesh);
    expect(expectPiecesOnOneSide(m, out, 1e-6)).toBeGreaterThan(40);
  });
});

describe('long-edge split', () => {
  it('leaves no edge over k x median, no T-junction, same area (stretched sphere)', () => {
    const m = transformed(icosphere(3), (x, y, z) => (x > 0.4 ? [x * 12, y, z] : [x, y, z]));
    const before = maxEdge(m);
    const out = prepareMesh(m, { mode: 'long', longEdgeFactor: 2 });
    const r = out.report;
    expect(before).toBeGreaterThan(r.longLimit);
    expect(r.longSplit).toBeGreaterThan(0);
    expect(r.longRemaining).toBe(0);
    expect(maxEdge(out.mesh)).toBeLessThanOrEqual(r.longLimit);
    expect([...edgeUse(out.mesh).values()].every((n) => n === 2)).toBe(true);
    expectAreaPreserved(m, out.mesh);
    expectWindingKept(m, out);
    for (let i = 0; i < out.mesh.normals.length; i += 3) {
      expect(Math.hypot(out.mesh.normals[i], out.mesh.normals[i + 1], out.mesh.normals[i + 2])).toBeCloseTo(1, 5);
    }
  });

  it('splits across seams of duplicated vertices without opening them', () => {
    const m = seamBox(1, 1, 20);
    const out = prepareMesh(m, { mode: 'long', longEdgeFactor: 1.5 });
    expect(out.report.longSplit).toBe(8); // the 8 side triangles; the caps have no long edge
    expect(maxEdge(out.mesh)).toBeLessThanOrEqual(out.report.longLimit);
    expect([...edgeUse(out.mesh).values()].every((n) => n === 2)).toBe(true);
    expectAreaPreserved(m, out.mesh);
  });

  it("'all' splits long triangles first, then cuts them: no long edge survives the cut", () => {
    const bar = (f: (x: number, y: number, z: number) => [number, number, number]): Mesh => transformed(seamBox(0.2, 0.2, 4), f);
    const m = merge(bar((x, y, z) => [x, y, z - 2]), bar((x, y, z) => [z - 2, x + 0.05, y + 0.03]));
    const out = prepareMesh(m, { mode: 'all', longEdgeFactor: 3 });
    expect(out.report.longSplit).toBeGreaterThan(0);
    expect(out.report.intersectingPairs).toBeGreaterThan(0);
    expect(maxEdge(out.mesh)).toBeLessThanOrEqual(out.report.longLimit);
    expectAreaPreserved(m, out.mesh);
  });

  it('reports the round bound instead of looping', () => {
    const m = seamBox(1, 1, 1000);
    const out = prepareMesh(m, { mode: 'long', longEdgeFactor: 1, maxLongRounds: 2 });
    expect(out.report.longRounds).toBe(2);
    expect(out.report.longRemaining).toBeGreaterThan(0);
  });

  it('leaves a uniform mesh untouched', () => {
    const m = icosphere(3);
    expect(prepareMesh(m, { mode: 'long' }).mesh).toBe(m);
  });
});

describe('constrained triangulation', () => {
  it('makes random crossing and collinear segments edges, covering the triangle exactly', () => {
    const rand = rng(11);
    for (let trial = 0; trial < 50; trial++) {
      const cdt = new ConstrainedTriangulation();
      cdt.reset();
      const pts: number[] = [];
      for (let i = 0; i < 12; i++) {
        let u = rand(), v = rand();
        if (u + v >= 1) { u = 1 - u; v = 1 - v; }
        // Some on a grid so that collinear points and segments through vertices occur.
        if (i % 3 === 0) { u = Math.round(u * 8) / 8 || 0.125; v = Math.round(v * 8) / 8 || 0.125; if (u + v >= 1) { u = 0.25; v = 0.25; } }
        pts.push(cdt.addPoint(u, v));
      }
      const segs: [number, number][] = [];
      for (let i = 0; i < 8; i++) segs.push([pts[Math.floor(rand() * pts.length)], pts[Math.floor(rand() * pts.length)]]);
      segs.push([0, pts[0]], [pts[1], 2]);
      for (const [a, b] of segs) cdt.addSegment(a, b);
      cdt.legalize();
      expect(cdt.failed).toBe(0);
      let area = 0;
      for (let t = 0; t < cdt.triangleCount; t++) {
        const o = cdt.orient(cdt.tv[t * 3], cdt.tv[t * 3 + 1], cdt.tv[t * 3 + 2]);
        expect(o).toBeGreaterThan(0);
        area += o;
      }
      expect(area).toBeCloseTo(1, 12);
      // Every constraint is a chain of constrained edges (it may pass through vertices).
      for (const [a, b] of segs) {
        if (a === b) continue;
        const on: number[] = [];
        for (let v = 0; v < cdt.vertexCount; v++) {
          if (cdt.orient(a, b, v) !== 0) continue;
          const s = ((cdt.x[v] - cdt.x[a]) * (cdt.x[b] - cdt.x[a]) + (cdt.y[v] - cdt.y[a]) * (cdt.y[b] - cdt.y[a])) /
            ((cdt.x[b] - cdt.x[a]) ** 2 + (cdt.y[b] - cdt.y[a]) ** 2);
          if (s >= 0 && s <= 1) on.push(v);
        }
        expect(on.length).toBeGreaterThanOrEqual(2);
      }
    }
  });
});

describe('at scale (times logged; the results asserted)', () => {
  it('1M-triangle sphere: no intersection, untouched', () => {
    const m = uvSphere(1000, 501);
    expect(m.indices.length / 3).toBe(1_000_000);
    const out = prepareMesh(m, { mode: 'all' });
    expect(out.report.intersectingPairs).toBe(0);
    expect(out.report.longSplit).toBe(0);
    expect(out.mesh).toBe(m);
    const r = out.report;
    console.log(`[split] 1M sphere: ${r.ms.toFixed(0)} ms (long ${r.longMs.toFixed(0)}, intersections ${r.intersectMs.toFixed(0)}), ` +
      `${(r.trianglesIn / (r.ms / 1000) / 1e6).toFixed(2)} M triangles/s, ${r.candidatePairs} box pairs`);
  });

  it('many intersections: 8 interpenetrating spheres', () => {
    const parts: Mesh[] = [];
    for (let i = 0; i < 8; i++) parts.push(uvSphere(120, 61, 0.5, (i % 4) * 0.35, Math.floor(i / 4) * 0.4, 0.1 * i));
    const m = merge(...parts);
    // The one-sided close-layer rule, written out: the default would try toGap first (pieces
    // along the intersection lines touch, so it refines them every round, 6.04x) and fall back
    // to this same result past its 4x budget, at ~30 s more here (close-to-gap.test.ts tests the
    // fallback on the cut boxes). This test is about the cut at scale.
    const out = prepareMesh(m, { mode: 'all', closeLayers: { factor: 4, rounds: 1, minEdgeOfMedian: 1, minFacing: 0.5 } });
    const r = out.report;
    expect(r.intersectingPairs).toBeGreaterThan(1000);
    expect(r.constraintsFailed).toBe(0);
    expect(r.trianglesOut).toBeLessThan(4 * r.trianglesIn);
    expectAreaPreserved(m, out.mesh);
    console.log(`[split] 8 spheres ${r.trianglesIn} tris: ${r.intersectingPairs} pairs, ${r.trianglesCut} triangles cut, ` +
      `${r.trianglesIn} -> ${r.trianglesOut} (x${(r.trianglesOut / r.trianglesIn).toFixed(3)}), ${r.ms.toFixed(0)} ms, ` +
      `${(r.trianglesIn / (r.ms / 1000) / 1e6).toFixed(2)} M triangles/s, slivers ${r.sliversDropped}`);
  });
});
