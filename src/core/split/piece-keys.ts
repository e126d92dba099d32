// Which key each split piece is sorted by, per fixed order: its own (s·centroid of the piece) or
// its source's (s·centroid of the unsplit triangle), chosen by a Monte Carlo estimate of the
// screen area each choice orders right.
//
// Why the source's key is a free fallback: a raster-neutral draw (piece-clip.ts) rasterises
// every piece as its whole source triangle and keeps only the piece's fragments, so coverage is
// the unsplit mesh's exactly and only the order changes. If every piece of source T takes T's
// key in an order, all of T's fragments are drawn at T's place in that order, as `none` draws
// them (the pieces of T never overlap each other, so their order among themselves is moot).
// A split can then never make that order worse for T than no split; where the pieces' own keys
// order T right against more of its neighbours (what the split was made for), they are kept.
//
// The estimate. Each choice is made per key set q: the 4 octant pairs (s, -s) (octant o and
// 7 - o share their keys, negated: octantKeys' layout), then the 18 outside orders one by one
// (OUTSIDE_DIRECTIONS order; their cameras are outside the box, at one end of a line, so an
// order and its opposite weigh a line's pairs differently and get a choice each). Key set q
// serves view directions d in a cone around s (the orthant O_s; for an outside order the rays
// with s·d >= OUTSIDE_MIN_RAY_COSINE |d| and s_i d_i >= 0 on s's nonzero axes, what
// planOctosort draws it for). A line x + λd through the mesh meets triangles at
// λ_0 < λ_1 < ...; a camera before hit i on that line sees hit i in front of the later ones,
// so the farther must be drawn first: key(far) > key(near) in the descending sort, or a tie
// with the lower piece id (the sort is stable; grid-like meshes have many exact ties). An octant pair's mirror order is the same
// lines reversed with negated keys: one count serves both of its orders.
// Lines are drawn through points sampled by area on the SPLIT sources only (every constraint a
// choice can change has a split source on its line) with d uniform on the sphere, seeded, so
// the result is deterministic; each line serves every key set whose cone holds d or -d (one
// octant pair, about 5 outside orders), uniformly within that cone. A line's weight makes the estimate per unit of screen area: a line
// is found through each of its hits on split sources j with density 1/|cos θ_j| per projected
// area, so its weight is 1 / Σ_j 1/|cos θ_j| (importance sampling). A pair of hits i < j gets
// a weight by where the cameras of its order are: an octant order serves cameras anywhere on
// the line (inside views too), so every hit may be the front one and a pair weighs
// 0.5^(j-i-1) (consecutive hits first, as a fading layer behind them matters less at alpha <
// 1); an outside order's cameras are outside the box, before hit 0, so a pair weighs 0.5^i
// (at alpha 1 only hit 0 must be drawn last, against every hit behind it). Pairs up to
// MAX_GAP hits apart.
//
// The choice: per (split source T, key set q), the weight of the sampled constraints touching T's
// pieces that each choice satisfies, the other endpoint at its current choice; the better wins,
// a tie to `ties`. Starting from the pieces' own keys (today's orders), a few passes let
// neighbouring split sources settle together. Unsplit sources keep their key (the source's: a
// one-piece source is the triangle itself).
//
// Memory: 22 keys per piece (88 B per piece) in the result, twice that while it runs, plus the
// sampled constraints (13 B each, a few per line).

import { triangleDoubleArea } from '../mesh';
import { OUTSIDE_DIRECTIONS, OUTSIDE_MIN_RAY_COSINE } from '../orders';
import { triangleCentroids } from '../sort/triangle-keys';
import { seededRandom } from '../view';
import { buildBvh, triangleBoxes, type Bvh } from './bvh';
import { pieceKeeps } from './piece-clip';

/** The 22 key sets the keys are chosen for (key vectors): 4 octant pairs (s_z = -1, octantKeys' layout), then the 18 outside orders (OUTSIDE_DIRECTIONS). */
export const PIECE_KEY_SETS: readonly (readonly [number, number, number])[] = [
  ...[0, 1, 2, 3].map((o) => [o & 1 ? 1 : -1, o & 2 ? 1 : -1, -1] as const),
  ...OUTSIDE_DIRECTIONS,
];
const OCTANT_PAIRS = 4;

/**
 * Keys of a split mesh's pieces for buildMeshOrders (`octantKeys`, `outsideKeys`): `octant`
 * 4P floats (octant o < 4 sorts piece t by octant[o*P + t], 7 - o by its negation), `outside`
 * 18P floats (outside order k, OUTSIDE_DIRECTIONS[k], sorts by outside[k*P + t]).
 */
export interface PieceOrderKeys {
  readonly octant: Float32Array;
  readonly outside: Float32Array;
}

export interface PieceKeyOptions {
  /** Lines sampled per split source (each serves 1 octant pair and about 5 outside orders). Default 64. */
  readonly samples?: number;
  /** Seed of the sampler (mulberry32). Default 1. */
  readonly seed?: number;
  /** Passes of the choice over all split sources. Default 3. */
  readonly passes?: number;
  /**
   * How much more of the sampled weight (a fraction of both choices' total) the pieces' own
   * keys must satisfy than the source's key to be kept. Default DEFAULT_PIECE_KEY_MARGIN.
   */
  readonly margin?: number;
  /** Where the two choices come out even (after the margin): 'own' (default) or 'inherit'. */
  readonly ties?: 'own' | 'inherit';
  /**
   * 'sampled' (default): chosen per (source, pair) as above. 'inherit': every piece takes its
   * source's key in every order (the split then draws exactly as `none`: a test of the fallback).
   */
  readonly decide?: 'sampled' | 'inherit';
}

export interface PieceKeyReport {
  /** Split sources (more than one piece). */
  readonly splitSources: number;
  /** (split source, key set) choices that inherit the source's key, of 22 x splitSources (PIECE_KEY_SETS). */
  readonly inherited: number;
  /** Lines sampled and the pair constraints they gave (both endpoints' choices may matter). */
  readonly lines: number;
  readonly constraints: number;
}

export interface ChosenPieceKeys extends PieceOrderKeys {
  readonly report: PieceKeyReport;
}

/** The geometry the keys are chosen from: the unsplit mesh, the split mesh, each piece's source and fragment tests. */
export interface PieceKeyInput {
  readonly original: { readonly positions: Float32Array; readonly indices: Uint32Array };
  readonly split: { readonly positions: Float32Array; readonly indices: Uint32Array };
  readonly source: Uint32Array;
  /** pieceClipPlanes of the split (12 floats per piece): which piece keeps a point of its source. */
  readonly planes: Float32Array;
}

/**
 * The own keys' required lead (PieceKeyOptions.margin). A split's own keys are a deviation from
 * the fallback that is exact by construction, and the estimate is noisy (a few dozen lines
 * per source and key set): a small lead is demanded before leaving the fallback.
 */
export const DEFAULT_PIECE_KEY_MARGIN = 0.05;

/** Hits further apart along a line than this many are not paired (their weight would be below 1/8). */
const MAX_GAP = 4;
/** Cosines below this count as this: a grazing hit's 1/|cos| would swamp a line's weight. */
const MIN_COS = 1e-3;

/** Chooses every piece's key per order pair (file comment). */
export function choosePieceKeys(input: PieceKeyInput, options: PieceKeyOptions = {}): ChosenPieceKeys {
  const { original, split, source, planes } = input;
  const T = original.indices.length / 3, P = split.indices.length / 3, Q = PIECE_KEY_SETS.length;
  if (source.length !== P) throw new RangeError(`piece keys: ${source.length} sources for ${P} pieces`);
  if (planes.length !== P * 12) throw new RangeError(`piece keys: ${planes.length / 12} piece tests for ${P} pieces`);
  const samples = options.samples ?? 64, passes = options.passes ?? 3;
  if (!(Number.isInteger(samples) && samples >= 0)) throw new RangeError(`piece keys: samples ${samples} must be a whole number >= 0`);
  if (!(Number.isInteger(passes) && passes >= 0)) throw new RangeError(`piece keys: passes ${passes} must be a whole number >= 0`);
  const ties = options.ties ?? 'own', margin = options.margin ?? DEFAULT_PIECE_KEY_MARGIN;
  if (!(margin >= 0 && margin < 1)) throw new RangeError(`piece keys: margin ${margin} must be in [0, 1)`);
  if (ties !== 'own' && ties !== 'inherit') throw new RangeError(`piece keys: ties '${String(ties)}' is not 'own' or 'inherit'`);
  const decide = options.decide ?? 'sampled';
  if (decide !== 'sampled' && decide !== 'inherit') throw new RangeError(`piece keys: decide '${String(decide)}' is not 'sampled' or 'inherit'`);

  // Pieces per source (CSR) and the split sources.
  const start = new Uint32Array(T + 1);
  for (let t = 0; t < P; t++) {
    if (source[t] >= T) throw new RangeError(`piece keys: piece ${t}'s source ${source[t]} is not a triangle of the ${T}`);
    start[source[t] + 1]++;
  }
  for (let s = 0; s < T; s++) start[s + 1] += start[s];
  const fill = start.slice(0, T), piecesOf = new Uint32Array(P);
  for (let t = 0; t < P; t++) piecesOf[fill[source[t]]++] = t;
  const isSplit = new Uint8Array(T);
  let splitSources = 0;
  for (let s = 0; s < T; s++) if (start[s + 1] - start[s] > 1) { isSplit[s] = 1; splitSources++; }

  // Own and inherited keys, as buildOrderRanks / outsideTriangleOrder compute them (float64
  // dot of float32 centroids, rounded once), so an inherited piece sorts exactly as its source.
  const own = pairKeys(triangleCentroids(split), P);
  const inh = pairKeys(triangleCentroids(original), T);
  // choice[q*T + s]: 1 = source s's pieces take s's key in pair q. Unsplit sources: always.
  const choice = new Uint8Array(Q * T);
  for (let q = 0; q < Q; q++) for (let s = 0; s < T; s++) choice[q * T + s] = isSplit[s] ? (decide === 'inherit' ? 1 : 0) : 1;

  let lines = 0, constraintCount = 0;
  if (decide === 'sampled' && splitSources > 0 && samples > 0 && passes > 0) {
    const sampled = sampleConstraints(input, isSplit, start, piecesOf, samples, options.seed ?? 1);
    lines = sampled.lines;
    constraintCount = sampled.far.length;
    choose(sampled, own, inh, source, isSplit, choice, T, P, passes, ties, margin);
  }

  const octant = new Float32Array(OCTANT_PAIRS * P), outside = new Float32Array((Q - OCTANT_PAIRS) * P);
  let inherited = 0;
  for (let q = 0; q < Q; q++) {
    const out = q < OCTANT_PAIRS ? octant.subarray(q * P, (q + 1) * P) : outside.subarray((q - OCTANT_PAIRS) * P, (q - OCTANT_PAIRS + 1) * P);
    for (let t = 0; t < P; t++) out[t] = choice[q * T + source[t]] ? inh[q * T + source[t]] : own[q * P + t];
    for (let s = 0; s < T; s++) if (isSplit[s] && choice[q * T + s]) inherited++;
  }
  return { octant, outside, report: { splitSources, inherited, lines, constraints: constraintCount } };
}

/** keys[q*n + t] = fround(s_q·centroid_t), the expression of buildOrderRanks. */
function pairKeys(c: Float32Array, n: number): Float32Array {
  const keys = new Float32Array(PIECE_KEY_SETS.length * n);
  PIECE_KEY_SETS.forEach(([sx, sy, sz], q) => {
    for (let t = 0; t < n; t++) keys[q * n + t] = sx * c[t * 3] + sy * c[t * 3 + 1] + sz * c[t * 3 + 2];
  });
  return keys;
}

/** Sampled constraints of all key sets: in key set q (`pair`), piece `far` must be drawn before piece `near`, with weight `weight`. */
interface Constraints {
  readonly pair: Uint8Array;
  readonly far: Uint32Array;
  readonly near: Uint32Array;
  readonly weight: Float32Array;
  readonly lines: number;
}

function sampleConstraints(input: PieceKeyInput, isSplit: Uint8Array, start: Uint32Array, piecesOf: Uint32Array, samples: number, seed: number): Constraints {
  const { original: { positions: p, indices: ix }, planes } = input;
  const T = ix.length / 3;
  // Area CDF over the split sources (twice the areas: only their ratios matter).
  const ids: number[] = [];
  for (let s = 0; s < T; s++) if (isSplit[s]) ids.push(s);
  const cdf = new Float64Array(ids.length);
  let total = 0;
  ids.forEach((s, i) => { total += triangleDoubleArea(p, ix[s * 3], ix[s * 3 + 1], ix[s * 3 + 2]); cdf[i] = total; });
  const bvh = buildBvh(triangleBoxes(p, ix), Uint32Array.from({ length: T }, (_, t) => t));
  const rand = seededRandom(seed);
  const gauss = (): number => {
    // Box-Muller; 1 - rand() is in (0, 1], so the log is finite.
    return Math.sqrt(-2 * Math.log(1 - rand())) * Math.cos(2 * Math.PI * rand());
  };
  const out = new ConstraintSink();
  const hits = new HitList();
  const stack = { stack: new Int32Array(256) };
  const d = [0, 0, 0];
  let lines = 0;
  const count = samples * ids.length;
  const inCone = (k: number, sign: number): boolean => {
    // outsideRayCosine's measure (s not normalised, against the unit ray) and the region's own signs.
    const [sx, sy, sz] = OUTSIDE_DIRECTIONS[k];
    const x = sign * d[0], y = sign * d[1], z = sign * d[2];
    if (sx * x < 0 || sy * y < 0 || sz * z < 0) return false;
    return sx * x + sy * y + sz * z >= OUTSIDE_MIN_RAY_COSINE * Math.hypot(x, y, z);
  };
  for (let n = 0; n < count && total > 0; n++) {
    // A direction uniform on the sphere: the line serves the one octant pair whose orthant holds
    // d or -d and every outside order whose cone holds d or -d (each uniformly within its cone).
    do { d[0] = gauss(); d[1] = gauss(); d[2] = gauss(); } while (!(d[0] * d[0] + d[1] * d[1] + d[2] * d[2] > 0));
    // A point by area on a split source.
    const r = rand() * total;
    let lo = 0, hi = cdf.length - 1;
    while (lo < hi) { const m = (lo + hi) >> 1; if (cdf[m] < r) lo = m + 1; else hi = m; }
    const t0 = ids[lo];
    let u = rand(), v = rand();
    if (u + v > 1) { u = 1 - u; v = 1 - v; }
    const a = ix[t0 * 3] * 3, b = ix[t0 * 3 + 1] * 3, c = ix[t0 * 3 + 2] * 3;
    const o = [0, 1, 2].map((k) => p[a + k] + u * (p[b + k] - p[a + k]) + v * (p[c + k] - p[a + k]));
    lines++;
    lineHits(bvh, p, ix, o, d, hits, stack);
    const m = hits.count;
    if (m < 2) continue;
    hits.sort();
    // The line's weight (importance sampling over the split sources it crosses) and each hit's piece, by λ.
    let inv = 0;
    const piece = hits.piece, tri = hits.sortedTri;
    for (let i = 0; i < m; i++) {
      const h = hits.order[i], s = hits.tri[h];
      tri[i] = s;
      if (isSplit[s]) inv += 1 / Math.max(MIN_COS, hits.cos[h]);
      piece[i] = -1;
      for (let k = start[s]; k < start[s + 1]; k++) {
        const t = piecesOf[k];
        if (start[s + 1] - start[s] === 1 || pieceKeeps(planes, t, hits.u[h], hits.v[h])) { piece[i] = t; break; }
      }
    }
    if (!(inv > 0)) continue;
    const w = 1 / inv;
    // Key set q seen along d (reversed = false: the camera before hit 0) or along -d.
    const emit = (q: number, reversed: boolean): void => {
      for (let i = 0; i < m; i++) {
        const ii = reversed ? m - 1 - i : i, near = piece[ii];
        if (near < 0) continue;
        for (let j = i + 1; j < m && j - i <= MAX_GAP; j++) {
          const jj = reversed ? m - 1 - j : j, far = piece[jj];
          if (far < 0 || !(isSplit[tri[ii]] || isSplit[tri[jj]])) continue;
          out.push(q, far, near, w * (q < OCTANT_PAIRS ? 0.5 ** (j - i - 1) : 0.5 ** i));
        }
      }
    };
    // Octant pairs have s_z = -1: d itself when d_z < 0, else the line reversed.
    const flip = d[2] > 0 ? -1 : 1;
    emit((flip * d[0] > 0 ? 1 : 0) | (flip * d[1] > 0 ? 2 : 0), flip < 0);
    for (let k = 0; k < OUTSIDE_DIRECTIONS.length; k++) {
      if (inCone(k, 1)) emit(OCTANT_PAIRS + k, false);
      else if (inCone(k, -1)) emit(OCTANT_PAIRS + k, true);
    }
  }
  return { ...out.finish(), lines };
}

/** The hits of one line: triangle, λ, reference coordinates (u, v) in it, |cos| to the line; `order` sorts them by λ. */
class HitList {
  count = 0;
  tri = new Uint32Array(64);
  lambda = new Float64Array(64);
  u = new Float64Array(64);
  v = new Float64Array(64);
  cos = new Float64Array(64);
  order = new Uint32Array(64);
  piece = new Int32Array(64);
  sortedTri = new Uint32Array(64);
  push(t: number, lambda: number, u: number, v: number, cos: number): void {
    if (this.count === this.tri.length) {
      const n = this.count * 2;
      const grow = <A extends Uint32Array | Float64Array | Int32Array>(x: A, make: (n: number) => A): A => { const g = make(n); g.set(x); return g; };
      this.tri = grow(this.tri, (k) => new Uint32Array(k)); this.lambda = grow(this.lambda, (k) => new Float64Array(k));
      this.u = grow(this.u, (k) => new Float64Array(k)); this.v = grow(this.v, (k) => new Float64Array(k));
      this.cos = grow(this.cos, (k) => new Float64Array(k)); this.order = new Uint32Array(n); this.piece = new Int32Array(n); this.sortedTri = new Uint32Array(n);
    }
    const i = this.count++;
    this.tri[i] = t; this.lambda[i] = lambda; this.u[i] = u; this.v[i] = v; this.cos[i] = cos;
  }
  sort(): void {
    const n = this.count, lam = this.lambda, ord = this.order;
    for (let i = 0; i < n; i++) ord[i] = i;
    // Insertion sort: a line meets a handful of layers. Ties by triangle id (deterministic).
    for (let i = 1; i < n; i++) {
      const x = ord[i];
      let j = i - 1;
      while (j >= 0 && (lam[ord[j]] > lam[x] || (lam[ord[j]] === lam[x] && this.tri[ord[j]] > this.tri[x]))) { ord[j + 1] = ord[j]; j--; }
      ord[j + 1] = x;
    }
  }
}

/** Every triangle the whole line o + λd meets (Möller-Trumbore in float64; both faces). */
function lineHits(bvh: Bvh, p: Float32Array, ix: Uint32Array, o: number[], d: number[], hits: HitList, scratch: { stack: Int32Array }): void {
  hits.count = 0;
  const { nodeBox, nodeLeft, nodeStart, nodeSize, order } = bvh;
  if (bvh.nodeCount === 0 || nodeSize[0] === 0) return;
  const dl = Math.hypot(d[0], d[1], d[2]);
  const inv = [1 / d[0], 1 / d[1], 1 / d[2]];
  let stack = scratch.stack, sp = 0;
  stack[sp++] = 0;
  while (sp > 0) {
    const node = stack[--sp];
    // Slab test of the whole line against the node's box.
    let lo = -Infinity, hi = Infinity;
    for (let k = 0; k < 3; k++) {
      const b0 = nodeBox[node * 6 + k], b1 = nodeBox[node * 6 + 3 + k];
      if (d[k] === 0) { if (o[k] < b0 || o[k] > b1) { lo = Infinity; break; } continue; }
      let t0 = (b0 - o[k]) * inv[k], t1 = (b1 - o[k]) * inv[k];
      if (t0 > t1) { const x = t0; t0 = t1; t1 = x; }
      if (t0 > lo) lo = t0;
      if (t1 < hi) hi = t1;
    }
    if (lo > hi) continue;
    const left = nodeLeft[node];
    if (left >= 0) {
      if (sp + 2 > stack.length) { const g = new Int32Array(stack.length * 2); g.set(stack); stack = scratch.stack = g; }
      stack[sp++] = left; stack[sp++] = left + 1;
      continue;
    }
    for (let i = nodeStart[node], end = nodeStart[node] + nodeSize[node]; i < end; i++) {
      const t = order[i];
      const a = ix[t * 3] * 3, b = ix[t * 3 + 1] * 3, c = ix[t * 3 + 2] * 3;
      const e1x = p[b] - p[a], e1y = p[b + 1] - p[a + 1], e1z = p[b + 2] - p[a + 2];
      const e2x = p[c] - p[a], e2y = p[c + 1] - p[a + 1], e2z = p[c + 2] - p[a + 2];
      const px = d[1] * e2z - d[2] * e2y, py = d[2] * e2x - d[0] * e2z, pz = d[0] * e2y - d[1] * e2x;
      const det = e1x * px + e1y * py + e1z * pz;
      if (det === 0) continue;
      const f = 1 / det;
      const sx = o[0] - p[a], sy = o[1] - p[a + 1], sz = o[2] - p[a + 2];
      const u = f * (sx * px + sy * py + sz * pz);
      if (u < 0 || u > 1) continue;
      const qx = sy * e1z - sz * e1y, qy = sz * e1x - sx * e1z, qz = sx * e1y - sy * e1x;
      const v = f * (d[0] * qx + d[1] * qy + d[2] * qz);
      if (v < 0 || u + v > 1) continue;
      const lambda = f * (e2x * qx + e2y * qy + e2z * qz);
      const nx = e1y * e2z - e1z * e2y, ny = e1z * e2x - e1x * e2z, nz = e1x * e2y - e1y * e2x;
      const cos = Math.abs(nx * d[0] + ny * d[1] + nz * d[2]) / (Math.hypot(nx, ny, nz) * dl);
      hits.push(t, lambda, u, v, cos);
    }
  }
}

/** Growable constraint arrays (typed, no per-constraint objects). */
class ConstraintSink {
  private n = 0;
  private pair = new Uint8Array(1024);
  private far = new Uint32Array(1024);
  private near = new Uint32Array(1024);
  private weight = new Float32Array(1024);
  push(q: number, far: number, near: number, w: number): void {
    if (this.n === this.far.length) {
      const m = this.n * 2;
      const p = new Uint8Array(m); p.set(this.pair); this.pair = p;
      const f = new Uint32Array(m); f.set(this.far); this.far = f;
      const nn = new Uint32Array(m); nn.set(this.near); this.near = nn;
      const w2 = new Float32Array(m); w2.set(this.weight); this.weight = w2;
    }
    const i = this.n++;
    this.pair[i] = q; this.far[i] = far; this.near[i] = near; this.weight[i] = w;
  }
  finish(): { pair: Uint8Array; far: Uint32Array; near: Uint32Array; weight: Float32Array } {
    return { pair: this.pair.slice(0, this.n), far: this.far.slice(0, this.n), near: this.near.slice(0, this.n), weight: this.weight.slice(0, this.n) };
  }
}

/** The passes of the choice (file comment), in place on `choice`. */
function choose(c: Constraints, own: Float32Array, inh: Float32Array, source: Uint32Array, isSplit: Uint8Array, choice: Uint8Array,
  T: number, P: number, passes: number, ties: 'own' | 'inherit', margin: number): void {
  const Q = PIECE_KEY_SETS.length, n = c.far.length;
  // A constraint whose outcome is the same for every choice of both its sources is
  // uninformative: it only adds the same amount to both sums of its slots. Its satisfied weight
  // goes to `base` of those slots at once (the margin counts it), and only the others are listed:
  // most sampled pairs are far apart in key, so this keeps the passes short, with the same result.
  const base = new Float64Array(Q * T), touched = new Uint8Array(Q * T);
  const informative = new Uint8Array(n);
  const sat = (i: number, q: number, kf: number, kn: number): number =>
    kf > kn ? c.weight[i] : kf < kn ? 0 : q < OCTANT_PAIRS ? 0.5 * c.weight[i] : c.far[i] < c.near[i] ? c.weight[i] : 0;
  const at = new Uint32Array(Q * T + 1);
  for (let i = 0; i < n; i++) {
    const q = c.pair[i], f = c.far[i], nr = c.near[i], sf = source[f], sn = source[nr];
    const f0 = inh[q * T + sf], f1 = isSplit[sf] ? own[q * P + f] : f0;
    const n0 = inh[q * T + sn], n1 = isSplit[sn] ? own[q * P + nr] : n0;
    const v = sat(i, q, f0, n0);
    const same = sat(i, q, f0, n1) === v && sat(i, q, f1, n0) === v && sat(i, q, f1, n1) === v;
    informative[i] = same ? 0 : 1;
    for (const src of sn !== sf ? [sf, sn] : [sf]) {
      if (!isSplit[src]) continue;
      const slot = q * T + src;
      touched[slot] = 1;
      if (same) base[slot] += v; else at[slot + 1]++;
    }
  }
  for (let k = 0; k < Q * T; k++) at[k + 1] += at[k];
  const list = new Uint32Array(at[Q * T]), put = at.slice(0, Q * T);
  for (let i = 0; i < n; i++) {
    if (!informative[i]) continue;
    const q = c.pair[i], sf = source[c.far[i]], sn = source[c.near[i]];
    if (isSplit[sf]) list[put[q * T + sf]++] = i;
    if (isSplit[sn] && sn !== sf) list[put[q * T + sn]++] = i;
  }
  // Satisfied weight of a constraint: all of it when far sorts first. On a key tie the stable
  // sort draws the lower piece id first: exact for an outside order; an octant pair's mirror
  // order negates the keys and keeps id order, so a tie is right in one of its two: half.
  // (Inlined below: this loop is most of the choice's time.)
  const { far, near, weight } = c;
  for (let pass = 0; pass < passes; pass++) {
    let changed = 0;
    for (let q = 0; q < Q; q++) {
      const qT = q * T, qP = q * P, octantPair = q < OCTANT_PAIRS;
      for (let s = 0; s < T; s++) {
        if (!isSplit[s]) continue;
        const slot = qT + s;
        const k0 = at[slot], k1 = at[slot + 1];
        if (!touched[slot]) continue;
        let keepOwn = base[slot], inherit = base[slot];
        for (let k = k0; k < k1; k++) {
          const i = list[k], f = far[i], nr = near[i], sf = source[f], sn = source[nr], w = weight[i];
          // Each endpoint's key under both choices of s (the other source at its current choice).
          const fOwn = sf === s ? own[qP + f] : choice[qT + sf] ? inh[qT + sf] : own[qP + f];
          const fInh = sf === s ? inh[qT + sf] : fOwn;
          const nOwn = sn === s ? own[qP + nr] : choice[qT + sn] ? inh[qT + sn] : own[qP + nr];
          const nInh = sn === s ? inh[qT + sn] : nOwn;
          const tie = octantPair ? 0.5 * w : f < nr ? w : 0;
          keepOwn += fOwn > nOwn ? w : fOwn < nOwn ? 0 : tie;
          inherit += fInh > nInh ? w : fInh < nInh ? 0 : tie;
        }
        // The own keys must win by `margin` of the sampled weight; else the source's key (the fallback that draws it as unsplit).
        const lead = keepOwn - inherit - margin * (keepOwn + inherit);
        const next = lead < 0 || (lead === 0 && ties === 'inherit') ? 1 : 0;
        if (next !== choice[slot]) { choice[slot] = next; changed++; }
      }
    }
    if (changed === 0) break;
  }
}
