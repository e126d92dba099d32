// Preprocessing that removes the sources of ordering error left by the 8 fixed orders:
// long triangles (split conformingly, long-edges.ts), intersecting triangles (cut along
// their intersection segments, intersections.ts + retriangulate.ts) and, in mode 'all',
// coarse triangles lying close to another layer (close-layers.ts). By default the long-edge
// and close-layer stages split only where some octant's fixed order can draw a pair wrong for
// some camera (order-risk.ts, long-at-risk.ts); piece-clip.ts gives the data to draw the
// result raster-neutrally (each piece as its source triangle). Pure: no DOM, no GL.
//
// prepareMesh never mutates its input. When a stage finds nothing to do, it passes its input
// arrays through, so a clean mesh comes back as the very same Mesh object.

import { computeBounds, type Mesh } from '../mesh';
import { medianEdgeLength, PairTable, splitLongEdges } from './long-edges';
import { splitLongAtRisk } from './long-at-risk';
import { CHAIN, findIntersections, isDegenerate, LOC_EDGE, LOC_INSIDE, SLOT_HI, SLOT_LO, type CutSet } from './intersections';
import { ConstrainedTriangulation, edgePoint } from './retriangulate';
import { chooseCutSides } from './cut-sides';
import { defaultCloseMinEdge, splitCloseLayers, type CloseOrderCheck } from './close-layers';
import { pieceClipPlanes } from './piece-clip';
import { choosePieceKeys, type PieceKeyOptions, type PieceKeyReport, type PieceOrderKeys } from './piece-keys';

const SEGMENT_CHAIN: readonly (readonly number[])[] = [[SLOT_LO, SLOT_HI], [SLOT_LO, SLOT_HI]];

export type SplitMode = 'none' | 'long' | 'intersections' | 'all';

export interface PrepareMeshOptions {
  readonly mode: SplitMode;
  /** Split triangles whose longest edge exceeds this many median edge lengths. Default DEFAULT_LONG_EDGE_FACTOR. */
  readonly longEdgeFactor?: number;
  /** Bound on long-edge refinement rounds. Default 32. */
  readonly maxLongRounds?: number;
  /**
   * How an intersecting triangle is cut. 'chord' (default): along its whole chord on the
   * other's plane, so every piece lies on one side of every plane that cut it (the BSP
   * property). 'segment': along the intersection segment only; pieces no longer cross, but
   * one may straddle a partner's plane beyond the segment. 'segment' makes fewer triangles.
   */
  readonly cutAlong?: CutAlong;
  /**
   * Which triangles of a crossing pair are cut. 'both' (default): both, conformingly (a point
   * on an edge goes to every triangle on that edge: no T-junction, what a re-tessellated
   * drawing needs). 'one': only one of them, along the intersection segment (split/cut-sides.ts:
   * the larger one), and no neighbour gets its points: afterwards no
   * two triangles cross (every piece meeting a partner meets it along its own edge), but the
   * cut mesh has T-junctions, so it is for raster-neutral drawing only (each piece rasterised
   * as its source triangle). With 'one' the cut is along the segment whatever cutAlong says.
   */
  readonly cutSides?: CutSides;
  /**
   * The close-layer split of mode 'all' (close-layers.ts): triangles coarser than the median
   * (by longest edge) are bisected while another layer faces them closer than their longest
   * edge / factor. Default DEFAULT_CLOSE_LAYERS; null turns it off.
   */
  readonly closeLayers?: CloseLayerSettings | null;
  /**
   * Split only where the fixed orders can be wrong (order-risk.ts): a long triangle only
   * while some triangle near it is at risk of being drawn in the wrong order, a close layer
   * only where the key misorders it for some camera. Default true; false restores the
   * unconditional rules (every long edge, every close coarse pair), for comparison.
   */
  readonly splitOnlyAtRisk?: boolean;
  /**
   * With splitOnlyAtRisk: also split where one of the 18 outside orders (a camera outside the
   * box in a face or edge region, OctosortOptions.outside) can draw a pair wrong for a camera
   * in its region (order-risk.ts). Default false: the octant orders only.
   */
  readonly riskOutsideOrders?: boolean;
  /**
   * The keys a raster-neutral draw sorts the pieces by (split/piece-keys.ts). 'own': every
   * piece by its own centroid. 'chosen': per (split source, fixed order) either the pieces'
   * own keys or their source's (which draws that source exactly as the unsplit mesh does), by a
   * seeded Monte Carlo estimate of the screen area each orders right (`PreparedMesh.keys`;
   * adds no triangle). Default 'own'.
   */
  readonly pieceKeys?: 'own' | 'chosen';
  /** The sampler's settings with pieceKeys 'chosen' (PieceKeyOptions: samples, seed, passes, ties). */
  readonly pieceKeyOptions?: PieceKeyOptions;
}

export interface CloseLayerSettings {
  readonly factor: number;
  /** Rounds of bisection at most (each halves the flagged triangles' size). */
  readonly rounds: number;
  /** Minimum size, as a multiple of the median longest edge. */
  readonly minEdgeOfMedian: number;
  /** Cosine between the gap and a face normal below which the pair is side by side, no layer. */
  readonly minFacing: number;
  /**
   * Also split the finer partner of a flagged close pair (below the minimum size) when it is
   * itself larger than factor x the gap, so both layers are refined alike. Default false.
   */
  readonly partners?: boolean;
  /**
   * When a bisection would leave a piece and an unsplit facing layer definitely misordered
   * (some fixed order, octant or outside, draws them wrong for every camera it serves) that the
   * key ordered right unsplit (split/close-order-check.ts): 'reject' leaves the triangle whole,
   * 'split' bisects the unsplit layer too. Default: neither (measured in docs/notes/issue-17.md,
   * "What z17n added": neither is better than none of it on every mesh).
   */
  readonly orderCheck?: CloseOrderCheck;
  /**
   * Refine the close region to the gap (close-layers.ts, CloseLayerOptions.toGap): later
   * rounds split the pieces of earlier rounds' bisections again, whatever their size, while a
   * facing layer at risk is closer than their longest edge / factor, and partners are split
   * too, so both layers of a close pair end below factor x the gap. On in DEFAULT_CLOSE_LAYERS
   * (2 rounds, within `maxGrowth` 4); absent means off, so settings written out without it keep
   * the one-sided rule (only triangles coarser than the median, no partners).
   */
  readonly toGap?: boolean;
  /**
   * With toGap: the growth budget, in triangles out per triangle into prepareMesh. A round of
   * the refinement that would pass it is not run, and the close stage is run again with the
   * one-sided rule instead (toGap off, one round: the rule before toGap). Why: pieces along an
   * intersection line touch (gap 0), so interpenetrating parts are refined again every round
   * (8 interpenetrating spheres, 115k triangles: 6.04x with toGap, 2.16x without). Default: no
   * budget; DEFAULT_CLOSE_LAYERS sets 4.
   */
  readonly maxGrowth?: number;
  /**
   * The close-layer stage's risk test also counts the 18 outside orders (order-risk.ts), whatever
   * PrepareMeshOptions.riskOutsideOrders says for the other stages. Default: riskOutsideOrders.
   */
  readonly riskOutside?: boolean;
  /**
   * A second, smaller factor for close pairs at risk in one of the 18 outside orders
   * (close-layers.ts, CloseLayerOptions.outsideFactor): the outside orders' view cones are
   * wider than an octant, so their key needs pieces OUTSIDE_CLOSE_SIZE_RATIO (sqrt 3) times
   * smaller against the gap (order-risk.ts): `factor / Math.sqrt(3)` is the octant rule's factor
   * carried over. Needs splitOnlyAtRisk (the default). Default: none (docs/notes/issue-17.md,
   * "What a8t added").
   */
  readonly outsideFactor?: number;
}

/**
 * The close-layer defaults: factor 4, the close region refined to the gap on both layers
 * (`toGap`) over 2 rounds, within a growth budget of 4x (else the one-sided rule). Why, measured
 * on the CPU twin of the raster-neutral GPU frame (test/support/neutral-draw.ts, which gives
 * SwiftShader's figures; SwiftShader itself agrees on folded-sheet, thin-shell and the teapot)
 * over issue 17's 68 configurations (17 meshes x Test-path / inside views x alpha 1 / 0.5, % of
 * covered pixels over 2/255 against the unsplit mesh's exact reference; docs/notes/issue-17.md,
 * "What a8g added" and "The close-layer default of the eighth session"):
 * - The one-sided rule (1 round, only triangles coarser than the median), the default until
 *   then, was worse than no split in 3 configurations: its halves' centroids moved past the
 *   unsplit partner's key. Refining both layers to the gap leaves 1 (thin-shell's Test path at
 *   alpha 1) and meets 0.01% in 51 against 46. It is worse than the one-sided rule on the
 *   teapot inside (0.0105% -> 0.0127%, none 0.0201%) and cad-strips inside (0.53% -> 0.79%, none
 *   0.82%).
 * - Growth stays below 1.01x on meshes that need no split (bunny 1.0082x, spot 1.0068x,
 *   stanford-bunny 1.0061x; the sphere 1.0000x); meshes of close layers grow more (teapot
 *   2.31x, Suzanne 2.03x, cow 1.95x, thin-shell 3.24x, crossing-planes 3.46x), which
 *   raster-neutral drawing pays in vertices, not fragments. Interpenetrating parts would grow
 *   without end (pieces along an intersection line touch: 8 spheres 6.04x, stacked-layers 6.3x,
 *   blobs 10.3x, boxes 37.6x): the budget sends them back to the one-sided rule.
 * - 3 rounds take thin-shell's Test path closer to none and 4 below it, but grow stanford-bunny
 *   past 1.01x at 4 (1.0113x) and the teapot to 5.0x.
 * - Re-tessellation, the reason the old default stopped at one round (every new vertex snaps to
 *   the rasteriser's grid on its own), no longer applies: octosort draws splits raster-neutrally
 *   by default. Drawn re-tessellated (`raster: 'retess'`), more rounds cost more contour error.
 */
export const DEFAULT_CLOSE_LAYERS: CloseLayerSettings = { factor: 4, rounds: 2, minEdgeOfMedian: 1, minFacing: 0.5, toGap: true, maxGrowth: 4 };

export type CutAlong = 'chord' | 'segment';
export type CutSides = 'both' | 'one';

export interface SplitReport {
  readonly trianglesIn: number;
  readonly trianglesOut: number;
  /** Input triangles subdivided by the long-edge pass. */
  readonly longSplit: number;
  /** Pairs meeting in a segment that crosses the interior of at least one of them. */
  readonly intersectingPairs: number;
  /** Coplanar pairs with overlapping interiors (duplicates included): counted, left unsplit. */
  readonly coplanarPairs: number;
  /** Zero-area input triangles the intersection pass skipped (kept in the output as they were). */
  readonly degenerateSkipped: number;
  readonly ms: number;
  readonly longRounds: number;
  /** Edges still over the limit when the round bound stopped the long-edge pass. */
  readonly longRemaining: number;
  readonly medianEdge: number;
  readonly longLimit: number;
  /** Triangles re-triangulated by the intersection pass (cut, or given points by a cut neighbour). */
  readonly trianglesCut: number;
  /**
   * Pieces dropped after cutting because two of their corners came out as one point (the
   * exact cut points of different pairs can coincide). Thin pieces of positive extent are
   * kept, however small: dropping one opens a crack (see `collapsed`).
   */
  readonly sliversDropped: number;
  /** Area of the dropped pieces (in their source's reference coordinates) over the total input area. */
  readonly droppedAreaFraction: number;
  /** Cut segments that could not be made edges (recursion bound); 0 unless input is pathological. */
  readonly constraintsFailed: number;
  /** Triangle pairs whose boxes overlapped: what the exact test had to look at. */
  readonly candidatePairs: number;
  readonly longMs: number;
  readonly intersectMs: number;
  /** Triangles (after the first two stages) bisected by the close-layer split, its rounds and time. */
  readonly closeSplit: number;
  readonly closeRounds: number;
  readonly closeMs: number;
  /** Long input triangles left whole because nothing near them is at risk (splitOnlyAtRisk). */
  readonly longKeptWhole: number;
  /** Close coarse pairs left whole because every octant's key orders them right (splitOnlyAtRisk). */
  readonly closeSafePairs: number;
  /** Close-layer flags cleared (CloseLayerSettings.orderCheck 'reject') or added ('split') by the order check. */
  readonly closeRejected: number;
  /** toGap's growth budget (CloseLayerSettings.maxGrowth) was reached: the close stage ran the one-sided rule instead. */
  readonly closeOverBudget: boolean;
  /** With pieceKeys 'chosen': what the choice did (split/piece-keys.ts) and its time in ms. */
  readonly pieceKeys?: PieceKeyReport & { readonly ms: number };
}

/**
 * Default k of the long-edge split (edges longer than k x the median edge are bisected),
 * chosen from measurement (docs/results/split/README.md: CPU emulation of octosort and sort
 * against the exact reference, 512x512, 12 Test-path and 12 inside views, alpha 1 and 0.5).
 * On the flat sponge (long merged rectangles, the case the split is for) k = 4 costs +24.5%
 * triangles and takes octosort's pixels over 8/255 from 0.93% to 0.038% (alpha 0.5, Test
 * path); k = 3 (+42%) and k = 2 (+131%) get no lower against the unsplit truth (0.038%,
 * 0.039%: what is left is mostly re-tessellation under the rasteriser's 1/16-pixel vertex
 * snapping, and the flat sponge has 444 T-junctions of its own), k = 6 (+8%) leaves 0.27%.
 * On rocker-arm, whose fixed orders are already exact, smaller k only adds sub-pixel
 * re-tessellation differences (k = 2: +44% triangles, 0.03% of pixels over 8/255; k = 4:
 * +1.7%, 0.0006%). The teapot, the sphere, the smooth sponge, fandisk and the bunny have
 * no edge over 4 x median.
 */
export const DEFAULT_LONG_EDGE_FACTOR = 4;

const clock: { now(): number } = (globalThis as { performance?: { now(): number } }).performance ?? Date;

export interface PreparedMesh {
  readonly mesh: Mesh;
  readonly report: SplitReport;
  /** For each output triangle, the input triangle it came from. */
  readonly source: Uint32Array;
  /**
   * CornerReference: for each output triangle, its 3 corners' reference coordinates (u, v) in
   * its source triangle (A + u (B - A) + v (C - A)), 6 float64 per triangle. Made by the
   * stages themselves (midpoints as means, cut points from the triangulation's own
   * coordinates), never by projecting a float32 position back, so a piece thinner than
   * float32 rounding keeps its true shape; one value per (vertex, source), so the pieces of a
   * source share their corners exactly. What piece-clip.ts builds the fragment tests from.
   */
  readonly reference: Float64Array;
  /**
   * With pieceKeys 'chosen' and a split that changed the mesh: the keys the orders sort the
   * pieces by (buildMeshOrders' octantKeys and outsideKeys; split/piece-keys.ts).
   */
  readonly keys?: PieceOrderKeys;
}

export function prepareMesh(mesh: Mesh, options: PrepareMeshOptions): PreparedMesh {
  const t0 = clock.now();
  const trianglesIn = mesh.indices.length / 3;
  const doLong = options.mode === 'long' || options.mode === 'all';
  const doCut = options.mode === 'intersections' || options.mode === 'all';
  let positions = mesh.positions, normals = mesh.normals, indices = mesh.indices;
  let source: Uint32Array | null = null;
  let ref = identityReference(trianglesIn);
  let longSplit = 0, longRounds = 0, longRemaining = 0, medianEdge = 0, longLimit = 0;
  const atRisk = options.splitOnlyAtRisk ?? true;
  let longKeptWhole = 0;
  if (doLong && atRisk) {
    medianEdge = medianEdgeLength(positions, indices);
    longLimit = (options.longEdgeFactor ?? DEFAULT_LONG_EDGE_FACTOR) * medianEdge;
    const r = splitLongAtRisk(positions, normals, indices, longLimit, options.maxLongRounds ?? 32, ref, { outside: options.riskOutsideOrders ?? false });
    if (r.indices !== indices) source = r.origin;
    ref = r.ref ?? ref;
    ({ positions, normals, indices } = r);
    longSplit = r.split; longRounds = r.rounds; longRemaining = r.remaining; longKeptWhole = r.keptWhole;
  } else if (doLong) {
    const r = splitLongEdges(positions, normals, indices, options.longEdgeFactor ?? DEFAULT_LONG_EDGE_FACTOR, options.maxLongRounds ?? 32, ref);
    if (r.indices !== indices) source = r.origin;
    ref = r.ref ?? ref;
    ({ positions, normals, indices } = r);
    longSplit = r.split; longRounds = r.rounds; longRemaining = r.remaining; medianEdge = r.median; longLimit = r.limit;
  }
  const t1 = clock.now();
  let cut: CutStats = { intersectingPairs: 0, coplanarPairs: 0, degenerate: 0, trianglesCut: 0, slivers: 0, droppedArea: 0, failed: 0, candidates: 0 };
  if (doCut) {
    const r = splitIntersections(positions, normals, indices, options.cutAlong ?? 'chord', ref, options.cutSides ?? 'both');
    if (r.indices !== indices) {
      const prev = source;
      source = prev ? r.source.map((t) => prev[t]) : r.source;
      ref = r.ref ?? ref;
    }
    ({ positions, normals, indices } = r);
    cut = r.stats;
  }
  const t2 = clock.now();
  let closeSplit = 0, closeRounds = 0, closeSafePairs = 0, closeRejected = 0, closeOverBudget = false;
  const close = options.closeLayers === undefined ? DEFAULT_CLOSE_LAYERS : options.closeLayers;
  if (options.mode === 'all' && close) {
    const toGap = close.toGap ?? false;
    if (close.maxGrowth !== undefined && !(close.maxGrowth >= 1)) throw new RangeError(`octosort: closeLayers.maxGrowth must be a number >= 1 (triangles out per triangle in), got ${close.maxGrowth}`);
    const base = {
      factor: close.factor, maxRounds: close.rounds, minFacing: close.minFacing,
      minEdge: close.minEdgeOfMedian * defaultCloseMinEdge(positions, indices), onlyAtRisk: atRisk,
      riskOutside: close.riskOutside ?? options.riskOutsideOrders ?? false, splitPartners: close.partners ?? false,
      toGap,
      ...(close.outsideFactor !== undefined ? { outsideFactor: close.outsideFactor } : {}),
      ...(close.orderCheck ? { orderCheck: close.orderCheck } : {}),
    };
    const budget = toGap && close.maxGrowth !== undefined ? { maxTriangles: close.maxGrowth * trianglesIn } : {};
    let r = splitCloseLayers(positions, normals, indices, { ...base, ...budget }, ref);
    if (r.exceeded) {
      closeOverBudget = true;
      r = splitCloseLayers(positions, normals, indices, { ...base, toGap: false, maxRounds: 1 }, ref);
    }
    closeSafePairs = r.safePairs; closeRejected = r.rejected;
    if (r.indices !== indices && r.rounds > 0) {
      const prev = source;
      source = prev ? r.origin.map((t) => prev[t]) : r.origin;
      ref = r.ref ?? ref;
      ({ positions, normals, indices } = r);
    }
    closeSplit = r.split; closeRounds = r.rounds;
  }
  const t3 = clock.now();
  const changed = positions !== mesh.positions || indices !== mesh.indices;
  const out: Mesh = changed ? { positions, normals, indices, bounds: computeBounds(positions) } : mesh;
  const area = cut.droppedArea > 0 ? totalArea(mesh.positions, mesh.indices) : 0;
  if (!source) source = identity(trianglesIn);
  const keyMode = options.pieceKeys ?? 'own';
  if (keyMode !== 'own' && keyMode !== 'chosen') throw new RangeError(`prepare: pieceKeys '${String(keyMode)}' is not 'own' or 'chosen'`);
  let keys: PieceOrderKeys | undefined, keyReport: (PieceKeyReport & { ms: number }) | undefined;
  if (keyMode === 'chosen' && changed) {
    const k0 = clock.now();
    const chosen = choosePieceKeys({ original: mesh, split: out, source, planes: pieceClipPlanes(mesh, out, source, ref) }, options.pieceKeyOptions);
    keys = { octant: chosen.octant, outside: chosen.outside };
    keyReport = { ...chosen.report, ms: clock.now() - k0 };
  }
  return {
    mesh: out,
    source,
    reference: ref,
    ...(keys ? { keys } : {}),
    report: {
      ...(keyReport ? { pieceKeys: keyReport } : {}),
      trianglesIn, trianglesOut: out.indices.length / 3, longSplit,
      intersectingPairs: cut.intersectingPairs, coplanarPairs: cut.coplanarPairs, degenerateSkipped: cut.degenerate,
      ms: t3 - t0, longRounds, longRemaining, medianEdge, longLimit,
      trianglesCut: cut.trianglesCut, sliversDropped: cut.slivers,
      droppedAreaFraction: area > 0 ? cut.droppedArea / area : 0, constraintsFailed: cut.failed,
      candidatePairs: cut.candidates, longMs: t1 - t0, intersectMs: t2 - t1,
      closeSplit, closeRounds, closeMs: t3 - t2, longKeptWhole, closeSafePairs, closeRejected, closeOverBudget,
    },
  };
}

/** Sum of triangle areas, in float64. */
export function totalArea(p: Float32Array, idx: Uint32Array): number {
  let s = 0;
  for (let t = 0; t < idx.length; t += 3) s += triangleArea(p, idx[t], idx[t + 1], idx[t + 2]);
  return s;
}

function triangleArea(p: Float32Array, a: number, b: number, c: number): number {
  const ux = p[b * 3] - p[a * 3], uy = p[b * 3 + 1] - p[a * 3 + 1], uz = p[b * 3 + 2] - p[a * 3 + 2];
  const vx = p[c * 3] - p[a * 3], vy = p[c * 3 + 1] - p[a * 3 + 1], vz = p[c * 3 + 2] - p[a * 3 + 2];
  return 0.5 * Math.hypot(uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx);
}

export interface CutStats {
  intersectingPairs: number;
  coplanarPairs: number;
  degenerate: number;
  trianglesCut: number;
  slivers: number;
  droppedArea: number;
  failed: number;
  candidates: number;
}

/**
 * Output vertices created by cutting, welded by the bits of (position, normal): the pieces of
 * one triangle share their cut vertices, and the two triangles on either side of a pierced edge
 * share the point on that edge (both compute it from the same canonical crossing).
 */
class NewVertices {
  pos = new Float32Array(3 * 64);
  nrm = new Float32Array(3 * 64);
  count = 0;
  private table = new Int32Array(256).fill(-1);
  private readonly key = new Float32Array(6);
  private readonly bits = new Uint32Array(this.key.buffer);

  constructor(readonly base: number) {}

  add(x: number, y: number, z: number, nx: number, ny: number, nz: number): number {
    // Rehash first: it re-adds through this method and so reuses the key scratch.
    if (this.count * 2 >= this.table.length) this.rehash();
    const k = this.key, b = this.bits;
    k[0] = x + 0; k[1] = y + 0; k[2] = z + 0; k[3] = nx + 0; k[4] = ny + 0; k[5] = nz + 0;
    const mask = this.table.length - 1;
    let h = 0;
    for (let i = 0; i < 6; i++) h = Math.imul(h ^ b[i], 0x9e3779b1) ^ (h >>> 13);
    h = (h >>> 0) & mask;
    for (;;) {
      const v = this.table[h];
      if (v < 0) break;
      let same = true;
      for (let i = 0; i < 3 && same; i++) same = this.pos[v * 3 + i] === k[i] && this.nrm[v * 3 + i] === k[3 + i];
      if (same) return this.base + v;
      h = (h + 1) & mask;
    }
    const v = this.count++;
    if (v * 3 + 3 > this.pos.length) {
      const p = new Float32Array(this.pos.length * 2), n = new Float32Array(this.pos.length * 2);
      p.set(this.pos); n.set(this.nrm); this.pos = p; this.nrm = n;
    }
    this.pos.set(k.subarray(0, 3), v * 3);
    this.nrm.set(k.subarray(3, 6), v * 3);
    this.table[h] = v;
    return this.base + v;
  }

  private rehash(): void {
    const size = this.table.length * 2;
    this.table = new Int32Array(size).fill(-1);
    const n = this.count;
    this.count = 0;
    const pos = this.pos, nrm = this.nrm;
    this.pos = new Float32Array(pos.length); this.nrm = new Float32Array(nrm.length);
    for (let v = 0; v < n; v++) this.add(pos[v * 3], pos[v * 3 + 1], pos[v * 3 + 2], nrm[v * 3], nrm[v * 3 + 1], nrm[v * 3 + 2]);
  }
}

export interface CutResult {
  readonly positions: Float32Array;
  readonly normals: Float32Array;
  readonly indices: Uint32Array;
  /** Output triangle -> input triangle. */
  readonly source: Uint32Array;
  /** With `ref` given: the output's corner reference coordinates (see CornerReference). */
  readonly ref?: Float64Array;
  readonly stats: CutStats;
}

/** Cuts every triangle along its intersection segments with the others (or, with sides 'one', one triangle of each crossing pair). */
export function splitIntersections(positions: Float32Array, normals: Float32Array, indices: Uint32Array,
  cutAlong: CutAlong = 'chord', ref?: Float64Array, sides: CutSides = 'both'): CutResult {
  if (sides !== 'both' && sides !== 'one') throw new RangeError(`split: cutSides '${String(sides)}' must be both or one`);
  const one = sides === 'one';
  const chain = cutAlong === 'chord' && !one ? CHAIN : SEGMENT_CHAIN;
  const search = findIntersections(positions, indices);
  const { cuts, canon } = search;
  // Per record: the side cut (one-sided), or -1 for none; with 'both' every side the pair test marked.
  const chosen = one ? chooseCutSides(cuts, positions, indices) : null;
  const cutsSide = (r: number, s: number): boolean => cuts.cut[2 * r + s] === 1 && (!chosen || chosen[r] === s);
  const stats: CutStats = {
    intersectingPairs: cuts.count, coplanarPairs: search.coplanarPairs, degenerate: search.degenerate,
    trianglesCut: 0, slivers: 0, droppedArea: 0, failed: 0, candidates: search.candidatePairs,
  };
  const nt = indices.length / 3;
  if (cuts.count === 0) return { positions, normals, indices, source: identity(nt), stats, ...(ref ? { ref } : {}) };

  // Segments per triangle (CSR over the pair records; entry = record * 2 + side).
  const segStart = new Uint32Array(nt + 1);
  for (let r = 0; r < cuts.count; r++) for (let s = 0; s < 2; s++) if (cutsSide(r, s)) segStart[cuts.tris[2 * r + s] + 1]++;
  for (let t = 0; t < nt; t++) segStart[t + 1] += segStart[t];
  const segs = new Uint32Array(segStart[nt]);
  const fill = segStart.slice(0, nt);
  for (let r = 0; r < cuts.count; r++) for (let s = 0; s < 2; s++) if (cutsSide(r, s)) segs[fill[cuts.tris[2 * r + s]]++] = 2 * r + s;

  // Points on edges, registered on the geometric edge (canonical ends) so that every triangle
  // using that edge - the cut one, its neighbour, a seam twin - gets the same boundary vertex:
  // no T-junction along the cut. Entry: canonical parameter t from the lower canonical end,
  // then the point id (record * 6 + slot).
  const edgeSlots = new PairTable(64);
  const edgePts: number[][] = [];
  const onEdge = new Uint8Array(positions.length / 3);
  for (let r = 0; r < cuts.count; r++) {
    for (let s = 0; s < 2; s++) {
      if (one && !cutsSide(r, s)) continue;
      const t = cuts.tris[2 * r + s];
      for (const slot of chain[s]) {
        const loc = cuts.loc[12 * r + 6 * s + slot];
        if (loc < LOC_EDGE || loc >= LOC_INSIDE) continue;
        const k = loc - LOC_EDGE;
        let a = indices[t * 3 + k], b = indices[t * 3 + (k + 1) % 3];
        if (canon[b] < canon[a]) { const x = a; a = b; b = x; }
        const slotId = edgeSlots.getOrAdd(canon[a], canon[b], edgeSlots.size);
        if (slotId === edgePts.length) edgePts.push([]);
        const pid = 6 * r + slot;
        edgePts[slotId].push(edgeParameter(positions, a, b, cuts.points, pid * 3), pid);
        onEdge[canon[a]] = 1; onEdge[canon[b]] = 1;
      }
    }
  }

  const fresh = new NewVertices(positions.length / 3);
  const out: number[] = [];
  const src: number[] = [];
  const cdt = new ConstrainedTriangulation();
  const outRef: number[] | null = ref ? [] : null;
  const ctx: TriangleContext = { positions, normals, indices, canon, cuts, chain, edgeSlots, edgePts, fresh, cdt, out, stats, ref: ref ?? null, outRef, own: one ? new Set() : null };
  for (let t = 0; t < nt; t++) {
    const a = indices[t * 3], b = indices[t * 3 + 1], c = indices[t * 3 + 2];
    let touched = segStart[t + 1] > segStart[t];
    // One-sided: only a triangle's own segments cut it (its neighbours keep T-junctions).
    for (let k = 0; k < 3 && !touched && !one; k++) {
      const u = canon[indices[t * 3 + k]], v = canon[indices[t * 3 + (k + 1) % 3]];
      touched = onEdge[u] === 1 && onEdge[v] === 1 && edgeSlots.get(u, v) >= 0;
    }
    if (!touched || isDegenerate(positions, a, b, c)) {
      out.push(a, b, c); src.push(t);
      if (ref && outRef) for (let k = 0; k < 6; k++) outRef.push(ref[t * 6 + k]);
      continue;
    }
    stats.trianglesCut++;
    const before = out.length;
    cutTriangle(ctx, t, segs.subarray(segStart[t], segStart[t + 1]));
    for (let k = before; k < out.length; k += 3) src.push(t);
  }
  const P = new Float32Array(positions.length + fresh.count * 3);
  const N = new Float32Array(normals.length + fresh.count * 3);
  P.set(positions); P.set(fresh.pos.subarray(0, fresh.count * 3), positions.length);
  N.set(normals); N.set(fresh.nrm.subarray(0, fresh.count * 3), normals.length);
  return { positions: P, normals: N, indices: Uint32Array.from(out), source: Uint32Array.from(src), stats, ...(outRef ? { ref: Float64Array.from(outRef) } : {}) };
}

/** Each triangle its own source: corners (0,0), (1,0), (0,1). */
function identityReference(n: number): Float64Array {
  const r = new Float64Array(n * 6);
  for (let t = 0; t < n; t++) { r[t * 6 + 2] = 1; r[t * 6 + 5] = 1; }
  return r;
}

function identity(n: number): Uint32Array {
  const a = new Uint32Array(n);
  for (let i = 0; i < n; i++) a[i] = i;
  return a;
}

/** Parameter of point (pts[o..o+2]) along a -> b by projection, in float64. */
function edgeParameter(p: Float32Array, a: number, b: number, pts: Float64Array, o: number): number {
  const ux = p[b * 3] - p[a * 3], uy = p[b * 3 + 1] - p[a * 3 + 1], uz = p[b * 3 + 2] - p[a * 3 + 2];
  const dx = pts[o] - p[a * 3], dy = pts[o + 1] - p[a * 3 + 1], dz = pts[o + 2] - p[a * 3 + 2];
  return (dx * ux + dy * uy + dz * uz) / (ux * ux + uy * uy + uz * uz);
}

interface TriangleContext {
  positions: Float32Array;
  normals: Float32Array;
  indices: Uint32Array;
  canon: Uint32Array;
  cuts: CutSet;
  chain: readonly (readonly number[])[];
  edgeSlots: PairTable;
  edgePts: number[][];
  fresh: NewVertices;
  cdt: ConstrainedTriangulation;
  out: number[];
  stats: CutStats;
  /** Input corner reference coordinates (6 per triangle) and the output's, when tracked. */
  ref: Float64Array | null;
  outRef: number[] | null;
  /** One-sided cut: the pair records of the triangle being cut (its own edge points only); null: every point on its edges. */
  own: Set<number> | null;
}

// Points closer than this (reference coordinates, i.e. fraction of the triangle) to its
// boundary are moved inside: they are there only by rounding of a point that is exactly inside.
const INSIDE_MARGIN = 1e-12;
const ref = new Float64Array(2);

/** Re-triangulates triangle t along its segments (record*2+side ids) and boundary points. */
function cutTriangle(ctx: TriangleContext, t: number, segIds: Uint32Array): void {
  const { positions: p, normals: n, indices, canon, cuts, cdt, stats } = ctx;
  const vi = [indices[t * 3], indices[t * 3 + 1], indices[t * 3 + 2]];
  const c0 = [p[vi[0] * 3], p[vi[0] * 3 + 1], p[vi[0] * 3 + 2]];
  const e1 = [p[vi[1] * 3] - c0[0], p[vi[1] * 3 + 1] - c0[1], p[vi[1] * 3 + 2] - c0[2]];
  const e2 = [p[vi[2] * 3] - c0[0], p[vi[2] * 3 + 1] - c0[1], p[vi[2] * 3 + 2] - c0[2]];
  const g11 = dot(e1, e1), g12 = dot(e1, e2), g22 = dot(e2, e2), det = g11 * g22 - g12 * g12;
  cdt.reset();
  // Per CDT vertex: the 3D position and normal it stands for (NaN: derive from (u, v)).
  const vx: number[] = [NaN, NaN, NaN], vn: number[] = [NaN, NaN, NaN];
  const known = (v: number, x: number, y: number, z: number, nx: number, ny: number, nz: number): void => {
    while (vx.length <= v * 3) { vx.push(NaN); vn.push(NaN); }
    if (!Number.isNaN(vx[v * 3]) || v < 3) return;
    vx[v * 3] = x; vx[v * 3 + 1] = y; vx[v * 3 + 2] = z;
    vn[v * 3] = nx; vn[v * 3 + 1] = ny; vn[v * 3 + 2] = nz;
  };
  // Per CDT vertex, its reference coordinates in the triangle's SOURCE (when tracked; NaN:
  // compose from the triangulation's own (u, v) in this triangle). Points on an edge get them
  // from the edge's canonical ends and parameter, the same operations on every triangle of
  // that source using the edge, so they are one value per (vertex, source).
  const tr = ctx.ref;
  const vr: number[] = tr ? [tr[t * 6], tr[t * 6 + 1], tr[t * 6 + 2], tr[t * 6 + 3], tr[t * 6 + 4], tr[t * 6 + 5]] : [];
  const pointVertex = new Map<number, number>();
  const own = ctx.own;
  if (own) { own.clear(); for (const seg of segIds) own.add(seg >> 1); }
  for (let k = 0; k < 3; k++) {
    const ia = vi[k], ib = vi[(k + 1) % 3];
    const slot = ctx.edgeSlots.get(canon[ia], canon[ib]);
    if (slot < 0) continue;
    const flip = canon[ib] < canon[ia];
    const [lo, hi] = flip ? [ib, ia] : [ia, ib];
    const list = ctx.edgePts[slot];
    for (let i = 0; i < list.length; i += 2) {
      const tc = list[i], pid = list[i + 1];
      if (own && !own.has(Math.floor(pid / 6))) continue;
      const tl = flip ? 1 - tc : tc;
      if (!(tl > 0)) { pointVertex.set(pid, k); continue; }
      if (!(tl < 1)) { pointVertex.set(pid, (k + 1) % 3); continue; }
      edgePoint(k, tl, ref);
      const v = cdt.addPoint(ref[0], ref[1]);
      if (v < 0) continue;
      pointVertex.set(pid, v);
      // Normal interpolated along the edge from its canonical lower end: the same float
      // operations on both sides of the edge, so the vertices weld.
      const nx = (1 - tc) * n[lo * 3] + tc * n[hi * 3], ny = (1 - tc) * n[lo * 3 + 1] + tc * n[hi * 3 + 1], nz = (1 - tc) * n[lo * 3 + 2] + tc * n[hi * 3 + 2];
      const o = pid * 3;
      known(v, cuts.points[o], cuts.points[o + 1], cuts.points[o + 2], nx, ny, nz);
      if (tr && v >= 3) {
        const cl = lo === ia ? k : (k + 1) % 3, ch = lo === ia ? (k + 1) % 3 : k;
        while (vr.length <= v * 2 + 1) vr.push(NaN);
        vr[v * 2] = (1 - tc) * vr[cl * 2] + tc * vr[ch * 2];
        vr[v * 2 + 1] = (1 - tc) * vr[cl * 2 + 1] + tc * vr[ch * 2 + 1];
      }
    }
  }
  const vertexOf = (rec: number, side: number, slot: number): number => {
    const loc = cuts.loc[12 * rec + 6 * side + slot];
    if (loc < LOC_EDGE) return loc;
    const pid = 6 * rec + slot, o = pid * 3;
    if (loc < LOC_INSIDE) return pointVertex.get(pid) ?? -1;
    const dx = cuts.points[o] - c0[0], dy = cuts.points[o + 1] - c0[1], dz = cuts.points[o + 2] - c0[2];
    const b1 = e1[0] * dx + e1[1] * dy + e1[2] * dz, b2 = e2[0] * dx + e2[1] * dy + e2[2] * dz;
    let u = (g22 * b1 - g12 * b2) / det, v = (g11 * b2 - g12 * b1) / det;
    u = Math.max(u, INSIDE_MARGIN); v = Math.max(v, INSIDE_MARGIN);
    if (u + v > 1 - 2 * INSIDE_MARGIN) { const s = (1 - 3 * INSIDE_MARGIN) / (u + v); u *= s; v *= s; }
    const id = cdt.addPoint(u, v);
    if (id >= 3) {
      const wa = 1 - u - v;
      known(id, cuts.points[o], cuts.points[o + 1], cuts.points[o + 2],
        wa * n[vi[0] * 3] + u * n[vi[1] * 3] + v * n[vi[2] * 3],
        wa * n[vi[0] * 3 + 1] + u * n[vi[1] * 3 + 1] + v * n[vi[2] * 3 + 1],
        wa * n[vi[0] * 3 + 2] + u * n[vi[1] * 3 + 2] + v * n[vi[2] * 3 + 2]);
    }
    return id;
  };
  // Each cut is the polyline A0-LO-HI-A1 (or B0-LO-HI-B1): the whole chord, through the
  // segment's endpoints so that they are vertices on both triangles' sides of the cut
  // (or just LO-HI with cutAlong 'segment').
  for (const seg of segIds) {
    const rec = seg >> 1, side = seg & 1;
    let prev = -1;
    for (const slot of ctx.chain[side]) {
      const v = vertexOf(rec, side, slot);
      if (v < 0) { stats.failed++; prev = -1; continue; }
      if (prev >= 0 && prev !== v) cdt.addSegment(prev, v);
      prev = v;
    }
  }
  stats.failed += cdt.failed;
  cdt.legalize();
  emitPieces(ctx, vi, c0, e1, e2, vx, vn, vr);
}

function emitPieces(ctx: TriangleContext, vi: number[], c0: number[], e1: number[], e2: number[], vx: number[], vn: number[], vr: number[]): void {
  const { positions: p, normals: n, cdt, fresh, out, stats, outRef } = ctx;
  if (outRef) {
    // Vertices inside this triangle (cut points, crossings): composed from the triangulation's
    // exact (u, v), which are float64 and never rounded to float32 as the 3D position is.
    for (let v = 3; v < cdt.vertexCount; v++) {
      while (vr.length <= v * 2 + 1) vr.push(NaN);
      if (!Number.isNaN(vr[v * 2])) continue;
      const u = cdt.x[v], w = cdt.y[v];
      vr[v * 2] = vr[0] + u * (vr[2] - vr[0]) + w * (vr[4] - vr[0]);
      vr[v * 2 + 1] = vr[1] + u * (vr[3] - vr[1]) + w * (vr[5] - vr[1]);
    }
  }
  const map: number[] = [vi[0], vi[1], vi[2]];
  for (let v = 3; v < cdt.vertexCount; v++) {
    const u = cdt.x[v], w = cdt.y[v];
    let x = vx[v * 3], nx = vn[v * 3], y: number, z: number, ny: number, nz: number;
    if (v * 3 < vx.length && !Number.isNaN(x)) {
      y = vx[v * 3 + 1]; z = vx[v * 3 + 2]; ny = vn[v * 3 + 1]; nz = vn[v * 3 + 2];
    } else {
      // A point the triangulation created where two cuts cross: on this triangle's plane.
      x = c0[0] + u * e1[0] + w * e2[0]; y = c0[1] + u * e1[1] + w * e2[1]; z = c0[2] + u * e1[2] + w * e2[2];
      const wa = 1 - u - w;
      nx = wa * n[vi[0] * 3] + u * n[vi[1] * 3] + w * n[vi[2] * 3];
      ny = wa * n[vi[0] * 3 + 1] + u * n[vi[1] * 3 + 1] + w * n[vi[2] * 3 + 1];
      nz = wa * n[vi[0] * 3 + 2] + u * n[vi[1] * 3 + 2] + w * n[vi[2] * 3 + 2];
    }
    const l = Math.hypot(nx, ny, nz);
    if (l > 0) { nx /= l; ny /= l; nz /= l; } else { nx = n[vi[0] * 3]; ny = n[vi[0] * 3 + 1]; nz = n[vi[0] * 3 + 2]; }
    map.push(fresh.add(x, y, z, nx, ny, nz));
  }
  if (outRef) unifyCollapsedReferences(ctx, map, vr);
  const src = triangleArea(p, vi[0], vi[1], vi[2]);
  for (let k = 0; k < cdt.triangleCount; k++) {
    const a = cdt.tv[k * 3], b = cdt.tv[k * 3 + 1], c = cdt.tv[k * 3 + 2];
    // Double area in reference coordinates is the piece's fraction of the source triangle.
    const frac = cdt.orient(a, b, c);
    const ia = map[a], ib = map[b], ic = map[c];
    if (collapsed(p, fresh, ia, ib, ic)) {
      stats.slivers++;
      stats.droppedArea += Math.max(frac, 0) * src;
      continue;
    }
    out.push(ia, ib, ic);
    if (outRef) outRef.push(vr[a * 2], vr[a * 2 + 1], vr[b * 2], vr[b * 2 + 1], vr[c * 2], vr[c * 2 + 1]);
  }
}

/**
 * Gives every triangulation vertex that rounds to the same float32 point as another one the
 * same reference coordinates (in place, `vr`), before the collapsed pieces between them are
 * dropped. Why: a dropped piece is empty in float32 but not in the reference coordinates the
 * raster-neutral fragment test works in (an interior cut point 1e-7 inside a side, an edge
 * point beside another one on the same side). Its strip was then kept by no piece: a fragment
 * exactly on the source's side there was lost (stress:crossing-planes, 6 pixels up to
 * 102/255 off over the Test path at alpha 0.5, the configuration where prepare=all was worse
 * than none). Dropping the piece contracts its points to one in float32; contracting them in
 * reference coordinates too keeps the remaining pieces a tiling of the triangle, as long as
 * the point kept stays on every side its group lies on. So the value kept is: a corner's (the
 * group holds a corner, or edge points on two sides, which meet there); else an edge point's,
 * on its side (the smallest one, lexicographically, in the source's coordinates: the same
 * choice on another cut triangle of the same source along that edge, a long-edge split's
 * sibling, which has the same edge points with the same values); else the smallest one. Not
 * covered: a group that meets two sides here and only one in the sibling picks the corner here
 * and an edge point there (a gap of float32 size along their common edge). A piece the
 * contraction leaves flat keeps nothing (pieceClipPlanes).
 */
function unifyCollapsedReferences(ctx: TriangleContext, map: readonly number[], vr: number[]): void {
  const { cdt, positions: p, fresh } = ctx;
  const n = cdt.vertexCount;
  // Sides of this triangle a vertex lies on, exactly (edgePoint puts edge points there; the
  // others are kept INSIDE_MARGIN inside): bit 0 y = 0 (corners 0-1), bit 1 x + y = 1 (1-2),
  // bit 2 x = 0 (2-0). A corner's own bits name the two sides meeting there.
  const sides = (v: number): number => (cdt.y[v] === 0 ? 1 : 0) | (cdt.x[v] + cdt.y[v] === 1 ? 2 : 0) | (cdt.x[v] === 0 ? 4 : 0);
  const CORNER_OF_SIDES: Record<number, number> = { 5: 0, 3: 1, 6: 2 };
  const smaller = (a: number, b: number): boolean => vr[a * 2] < vr[b * 2] || (vr[a * 2] === vr[b * 2] && vr[a * 2 + 1] < vr[b * 2 + 1]);
  const target = new Int32Array(n).fill(-1);
  // A handful of vertices per cut triangle: a quadratic scan beats a hash here.
  for (let a = 3; a < n; a++) {
    if (target[a] >= 0) continue;
    const group = [a];
    for (let b = 0; b < n; b++) if (b !== a && samePoint(p, fresh, map[a], map[b])) group.push(b);
    if (group.length === 1) continue;
    let corner = -1, mask = 0, edge = -1, any = -1;
    for (const v of group) {
      if (v < 3) { corner = v; continue; }
      const s = sides(v);
      mask |= s;
      if (s && (edge < 0 || smaller(v, edge))) edge = v;
      if (any < 0 || smaller(v, any)) any = v;
    }
    if (corner < 0 && CORNER_OF_SIDES[mask] !== undefined) corner = CORNER_OF_SIDES[mask];
    const keep = corner >= 0 ? corner : edge >= 0 ? edge : any;
    for (const v of group) if (v >= 3) target[v] = keep;
  }
  for (let v = 3; v < n; v++) {
    const k = target[v];
    if (k >= 0 && k !== v) { vr[v * 2] = vr[k * 2]; vr[v * 2 + 1] = vr[k * 2 + 1]; }
  }
}

/**
 * Whether two corners of a piece are one point (same bits). Only such a piece is dropped: a
 * thin piece of positive extent, however small its area, closes the gap between its long edge
 * and its two short ones, and without it the pieces around it meet in a T-junction (a crack
 * in a closed mesh). A collapsed piece adds nothing: its two remaining edges coincide.
 */
function collapsed(p: Float32Array, fresh: NewVertices, a: number, b: number, c: number): boolean {
  return samePoint(p, fresh, a, b) || samePoint(p, fresh, b, c) || samePoint(p, fresh, a, c);
}

function samePoint(p: Float32Array, fresh: NewVertices, a: number, b: number): boolean {
  if (a === b) return true;
  for (let k = 0; k < 3; k++) if (coordinate(p, fresh, a, k) !== coordinate(p, fresh, b, k)) return false;
  return true;
}

function coordinate(p: Float32Array, fresh: NewVertices, v: number, k: number): number {
  return v < fresh.base ? p[v * 3 + k] : fresh.pos[(v - fresh.base) * 3 + k];
}

function dot(a: number[], b: number[]): number {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
