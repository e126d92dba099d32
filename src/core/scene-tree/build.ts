import { computeBounds, type Bounds } from '../mesh';
import { buildRepairedOutsideRanks, repairOctantKeys, type OctantOrderKeys } from '../order-repair';
import { weldByPosition } from '../split/bvh';
import { buildFixedOrders, buildOutsideOrders, OCTANTS, OUTSIDE_ORDER_COUNT, outsideOrdersFromTriangleOrders, type FixedOrders, type OutsideOrders } from '../orders';
import { conformCuts, cutByPlane, CutRoots, triangleSide, type CutGeometry } from '../split/plane-cut';
import type { CutSides, SplitMode } from '../split/index';
import type { Vec3 } from '../vec';
import { ATTRIBUTES, MODEL_NORMAL, MODEL_POSITION, worldGeometry, type ScenePartSplit, type SceneSourceMesh, type SceneTreeObject, type WorldGeometryReport } from './world-geometry';

/**
 * Scene-scale octosort, the build (done once per static scene): a kd-tree over all objects in
 * world space, each triangle crossing a splitting plane cut along it (split/plane-cut.ts), so
 * every triangle lies in exactly one leaf cell, and per cell the 8 octant orders and the 18
 * outside orders of its own triangles.
 *
 * Why a kd-tree: two cells on either side of a plane never need their triangles interleaved
 * (every ray from the camera crosses the plane once, from the camera's side to the other), so
 * a walk of the tree, far side first, orders the cells back to front for any camera, with no
 * per-frame sort (scene-tree/plan.ts). Axis-aligned planes keep the cut points exact (the
 * cut coordinate is the float32 plane value itself) and the cells' boxes are what the outside
 * orders are defined on.
 *
 * Order layout (SceneTree.orderIndices): cell c owns 26 x 3 T_c indices from 26 x 3 first_c
 * (first_c: its first triangle in `indices`): its 8 octant orders, order o at
 * 3 (26 first_c + o T_c), then its 18 outside orders, order 8 + k likewise. The indices are
 * scene vertex ids (one vertex buffer for the whole scene).
 */

export type SplitRule = 'median' | 'fewest-cuts' | 'sweep';

export interface SceneTreeOptions {
  /** A cell is not split further at or below this many triangles. Default defaultLeafTriangles(the scene's triangles, whether the cross-part split runs). */
  readonly leafTriangles?: number;
  /**
   * How the plane is chosen: 'sweep' (default): every plane through a triangle's extreme
   * coordinate on each axis that leaves minSide of the triangles on each side, the one with
   * the least cut + balanceWeight |low - high| (finds the gaps between parts and the planes of
   * axis-aligned faces); 'fewest-cuts': centroid quantiles 0.3-0.7 on every axis, the one that
   * cuts the fewest triangles; 'median': the centroid median along the node's longest axis
   * (measured, docs/notes/issue-15.md).
   */
  readonly rule?: SplitRule;
  /**
   * Rule 'sweep': the weight of the imbalance against the cut triangles (cost = cut + w |low - high|).
   * Default DEFAULT_BALANCE_WEIGHT.
   */
  readonly balanceWeight?: number;
  /**
   * Rule 'sweep': a candidate must leave at least this fraction of the node's triangles on each
   * side (thin slabs of cells make poor cells: a camera near one sees its box grazing and
   * draws it in octant passes). Default DEFAULT_MIN_SIDE.
   */
  readonly minSide?: number;
  /**
   * The preprocessing of the whole scene before partitioning (split/index.ts, across objects):
   * 'intersections' (default) cuts crossing triangles along their intersections; 'all' also
   * splits long triangles and close layers; 'none' leaves the triangles as they are.
   */
  readonly prepare?: SplitMode;
  /**
   * The intersection cut of `prepare` (PrepareMeshOptions.cutSides): 'both' (default) cuts both
   * triangles of a crossing pair, conformingly (what a re-tessellated drawing needs: no crack);
   * 'one' cuts one of them (split/cut-sides.ts), about half the pieces, with T-junctions that
   * only a raster-neutral drawing (SceneDrawer raster 'neutral') does not see.
   */
  readonly cutSides?: CutSides;
  /**
   * The cross-part at-risk split after the preprocessing (split/parts-at-risk.ts): pieces of
   * different parts (connected surfaces: the objects, and separate surfaces of one) that some
   * octant's key can misorder are bisected, the larger of a pair, for at most maxRounds rounds
   * and down to minEdgeOfMedian x the scene's median edge. Needs a preprocessing other than
   * 'none' (an error otherwise). Default DEFAULT_PART_SPLIT; null turns it off.
   */
  readonly partSplit?: ScenePartSplit | null;
  /** Depth bound (default 24). */
  readonly maxDepth?: number;
  /** Called as the build goes: each stage with 0 first and 1 last (octosort/worker posts it to the page). */
  readonly onProgress?: (stage: SceneBuildStage, fraction: number) => void;
  /** The cells' octant and outside orders: 'key' (default) or 'repaired' (core/order-repair.ts). */
  readonly orders?: OctantOrderKeys;
}

/**
 * The cross-part split's settings (docs/notes/issue-15.md, "The cross-part at-risk split" and
 * "The split by default (z15r)"): 3 rounds, no triangle split below a quarter of the scene's
 * median edge, the larger triangle of a pair only, touching pairs included; octosort:scope=scene's
 * default (with cells of half the leaf size, PART_SPLIT_LEAF_DIVISOR). Measured on the assembly
 * (SwiftShader, 256x256, against peel, 16 inside views): 0.370% -> 0.074% of covered pixels over
 * 1/255 at alpha 0.5, 0.132% -> 0.033% at alpha 1 (2 rounds: 0.103% / 0.039%), for 2.12x the
 * unsplit triangles in the kd cells instead of 1.28x; inside work 0.946x / 0.898x on two
 * 200-view samples. (refineBoth > 1: never both.)
 */
export const PART_SPLIT_SETTINGS: ScenePartSplit = { maxRounds: 3, minEdgeOfMedian: 0.25, refineBoth: 2, skipTouching: false };

/**
 * The cross-part split by default in buildSceneTree: off, for its growth (octosort:scope=scene
 * asks for PART_SPLIT_SETTINGS itself, core/scene-tree/whole.ts). With PART_SPLIT_SETTINGS the assembly
 * needs 2.12x its triangles instead of 1.28x (the kd cells only; from outside the method draws
 * the whole-scene cell, which never gets the split), and a build several times as long.
 */
export const DEFAULT_PART_SPLIT: ScenePartSplit | null = null;

function checkPartSplit(p: ScenePartSplit | null, prepare: SplitMode): ScenePartSplit | null {
  if (p === null) return null;
  // The split needs the preprocessing's corner reference coordinates (raster-neutral drawing).
  if (prepare === 'none' && p.maxRounds > 0) throw new RangeError("scene tree: partSplit needs a preprocessing: prepare 'none' leaves no reference coordinates to split along (use 'intersections')");
  if (!(Number.isInteger(p.maxRounds) && p.maxRounds >= 0 && p.maxRounds <= 16)) throw new RangeError(`scene tree: partSplit.maxRounds=${p.maxRounds} must be an integer in 0..16`);
  if (!(p.minEdgeOfMedian >= 0 && Number.isFinite(p.minEdgeOfMedian))) throw new RangeError(`scene tree: partSplit.minEdgeOfMedian=${p.minEdgeOfMedian} must be a number >= 0`);
  return p;
}

/** The stages of a scene build: the whole-scene preprocessing, the plane cuts, the cells' orders. */
export type SceneBuildStage = 'intersections' | 'partition' | 'orders';

/** The smallest default leaf (docs/notes/issue-15.md: triangle growth from cutting against the camera cell's passes). */
export const DEFAULT_LEAF_TRIANGLES = 8192;

/**
 * The default leaf size for a scene of `triangles` (unsplit): DEFAULT_LEAF_TRIANGLES up to
 * about 330k triangles, then the power of two nearest triangles / 40 (32768 at 1.34M). Why it
 * grows: the growth from cutting falls with fewer planes while the camera's cell stays a small
 * part of a big scene (measured: 1.34M triangles, leaf 8192 1.14x growth, 0.28x inside work;
 * 32768 1.08x, 0.41x).
 */
export function defaultLeafTriangles(triangles: number, partSplit = false): number {
  const target = triangles / 40;
  return Math.max(DEFAULT_LEAF_TRIANGLES, 2 ** Math.round(Math.log2(Math.max(1, target)))) / (partSplit ? PART_SPLIT_LEAF_DIVISOR : 1);
}

/**
 * With the cross-part split the default leaf is this many times smaller. Why: the split makes
 * the cells denser (1.80x the unsplit triangles on the assembly instead of 1.28x), and a camera
 * inside the box draws its own cell and the cells its rays graze with octant passes of nearly
 * their whole orders, so inside work follows the cell size: assembly, 200 inside views, leaf
 * 8192 / 4096 / 2048: 1.118x / 0.856x / 0.690x the unsplit triangles (another 200: 1.066x /
 * 0.815x), for 1.80x / 1.87x / 1.98x triangles in the cells; the misordered pixels of the CPU
 * reference 0.092% / 0.068% / 0.070% (docs/notes/issue-15.md, z15r).
 */
export const PART_SPLIT_LEAF_DIVISOR = 2;

export interface SceneCell {
  /** First triangle in SceneTree.indices; the cell's triangles are [first, first + count). */
  readonly first: number;
  readonly count: number;
  /** Tight box of the cell's vertices (what its orders' range data and outside regions use). */
  readonly bounds: Bounds;
  readonly orders: FixedOrders;
  readonly outside: OutsideOrders;
}

/**
 * The tree, flat. Node 0 is the root. An inner node n splits at x_axis[n] = split[n] into
 * low[n] (x <= split) and high[n] (x >= split); a leaf has axis -1 and low = its cell. min/max
 * hold each node's tight box (3 floats per node), for frustum culling of whole subtrees.
 */
export interface SceneTreeNodes {
  readonly axis: Int8Array;
  readonly split: Float32Array;
  readonly low: Int32Array;
  readonly high: Int32Array;
  readonly min: Float32Array;
  readonly max: Float32Array;
}

export interface SceneTreeReport extends WorldGeometryReport {
  /** Triangles after the plane cuts (what the cells hold). */
  readonly triangles: number;
  readonly trianglesCut: number;
  readonly piecesCollapsed: number;
  readonly cells: number;
  readonly depth: number;
  readonly ms: number;
}

export interface SceneTree {
  readonly objectCount: number;
  readonly vertexCount: number;
  readonly triangleCount: number;
  /** World-space positions (the space of the planes, the orders and the camera). */
  readonly positions: Float32Array;
  /** Model-space positions and normals of each vertex's object (see world-geometry.ts). */
  readonly modelPositions: Float32Array;
  readonly normals: Float32Array;
  /** The object (index into the input objects) of each vertex. */
  readonly objectIds: Uint32Array;
  /** The cells' triangles back to back, cell by cell (scene vertex ids). */
  readonly indices: Uint32Array;
  readonly cells: readonly SceneCell[];
  readonly nodes: SceneTreeNodes;
  readonly bounds: Bounds;
  readonly report: SceneTreeReport;
  /**
   * Raster-neutral drawing (split/piece-clip.ts): the scene before any cut, and per triangle of
   * `indices` its source triangle there and its corners' reference coordinates in it (6
   * float64, as PreparedMesh.reference), through the intersection split and the plane cuts.
   */
  readonly original: SceneSourceMesh;
  readonly source: Uint32Array;
  readonly reference: Float64Array;
}

/** Orders per cell in the index layout: 8 octant orders, then 18 outside orders. */
export const SCENE_CELL_ORDERS = OCTANTS + OUTSIDE_ORDER_COUNT;

const clock: { now(): number } = (globalThis as { performance?: { now(): number } }).performance ?? Date;

interface BuildNode {
  axis: number;
  split: number;
  low: number;
  high: number;
  ids: Uint32Array | null;
}

/** Builds the partition and every cell's orders (about the cost of the orders of the whole scene, plus the cuts). */
export function buildSceneTree(objects: readonly SceneTreeObject[], options: SceneTreeOptions = {}): SceneTree {
  const t0 = clock.now();
  const partSplit = checkPartSplit(options.partSplit === undefined ? DEFAULT_PART_SPLIT : options.partSplit, options.prepare ?? 'intersections');
  const leaf = options.leafTriangles ?? defaultLeafTriangles(objects.reduce((n, o) => n + o.mesh.indices.length / 3, 0), partSplit !== null && partSplit.maxRounds > 0);
  if (!(Number.isInteger(leaf) && leaf >= 1)) throw new RangeError(`scene tree: leafTriangles=${leaf} must be an integer >= 1`);
  const rule = options.rule ?? 'sweep';
  if (rule !== 'median' && rule !== 'fewest-cuts' && rule !== 'sweep') throw new RangeError(`scene tree: rule '${String(rule)}' must be median, fewest-cuts or sweep`);
  const balance = options.balanceWeight ?? DEFAULT_BALANCE_WEIGHT;
  if (!(balance >= 0 && Number.isFinite(balance))) throw new RangeError(`scene tree: balanceWeight=${balance} must be a number >= 0`);
  const minSide = options.minSide ?? DEFAULT_MIN_SIDE;
  if (!(minSide >= 0 && minSide < 0.5)) throw new RangeError(`scene tree: minSide=${minSide} must be in [0, 0.5)`);
  const cutSides = options.cutSides ?? 'both';
  if (cutSides !== 'both' && cutSides !== 'one') throw new RangeError(`scene tree: cutSides '${String(cutSides)}' must be both or one`);
  const maxDepth = options.maxDepth ?? 24;
  // planScene's walk keeps at most depth + 1 nodes on its 64-entry stack.
  if (!(Number.isInteger(maxDepth) && maxDepth >= 0 && maxDepth <= 48)) throw new RangeError(`scene tree: maxDepth=${maxDepth} must be an integer in 0..48`);
  const progress = options.onProgress ?? (() => {});
  progress('intersections', 0);
  const { geometry: g, original, report: worldReport } = worldGeometry(objects, options.prepare ?? 'intersections', cutSides, partSplit);
  progress('intersections', 1);
  progress('partition', 0);

  const nodes: BuildNode[] = [];
  let trianglesCut = 0, collapsed = 0, depthReached = 0;
  const all = new Uint32Array(g.triangleCount);
  for (let t = 0; t < all.length; t++) all[t] = t;
  const roots = new CutRoots();
  // Depth-first with an explicit stack: [node, ids, depth].
  const stack: Array<[number, Uint32Array, number]> = [[newNode(nodes), all, 0]];
  while (stack.length) {
    const [n, ids, depth] = stack.pop()!;
    depthReached = Math.max(depthReached, depth);
    const plane = ids.length > leaf && depth < maxDepth ? (rule === 'sweep' ? sweepPlane(g, ids, balance, minSide) : choosePlane(g, ids, rule)) : null;
    if (!plane) { nodes[n].ids = ids; continue; }
    const r = cutByPlane(g, ids, plane.axis, plane.k, roots);
    trianglesCut += r.cut;
    collapsed += r.collapsed;
    const node = nodes[n];
    node.axis = plane.axis;
    node.split = plane.k;
    node.low = newNode(nodes);
    node.high = newNode(nodes);
    stack.push([node.high, r.high, depth + 1], [node.low, r.low, depth + 1]);
  }
  // Edges in a splitting plane, cut on one side only: give the other side the points too.
  for (const node of nodes) if (node.ids) node.ids = conformCuts(g, node.ids, roots);
  progress('partition', 1);
  return { ...assemble(g, nodes, objects.length, worldReport, { trianglesCut, collapsed, depth: depthReached, t0, progress }, options.orders ?? 'key'), original };
}

function newNode(nodes: BuildNode[]): number {
  nodes.push({ axis: -1, split: 0, low: -1, high: -1, ids: null });
  return nodes.length - 1;
}

/**
 * The plane for a node, or null when no plane separates anything (every candidate leaves one
 * side empty: a node whose triangles all straddle the median, say). k is a float32.
 */
function choosePlane(g: CutGeometry, ids: Uint32Array, rule: SplitRule): { axis: number; k: number } | null {
  const centroids = new Float64Array(ids.length * 3);
  const min = [Infinity, Infinity, Infinity], max = [-Infinity, -Infinity, -Infinity];
  for (let n = 0; n < ids.length; n++) {
    const t = ids[n];
    for (let i = 0; i < 3; i++) {
      const v = g.indices[t * 3 + i] * 3;
      for (let a = 0; a < 3; a++) {
        const x = g.positions[v + a];
        centroids[n * 3 + a] += x / 3;
        if (x < min[a]) min[a] = x;
        if (x > max[a]) max[a] = x;
      }
    }
  }
  const axes = [0, 1, 2].sort((a, b) => max[b] - min[b] - (max[a] - min[a]));
  // 'median': the centroid median of the longest axis that separates anything. 'fewest-cuts':
  // the centroid quantiles 0.3 .. 0.7 of every axis (a plane in a gap between parts cuts
  // nothing), the one that cuts fewest, ties to the more balanced.
  const quantiles = rule === 'median' ? [0.5] : [0.3, 0.4, 0.5, 0.6, 0.7];
  let best: { axis: number; k: number } | null = null, bestCost = Infinity;
  const keys = new Float64Array(ids.length);
  for (const axis of axes) {
    if (!(max[axis] > min[axis])) continue;
    for (let n = 0; n < ids.length; n++) keys[n] = centroids[n * 3 + axis];
    keys.sort();
    for (const q of quantiles) {
      let k = Math.fround(keys[Math.min(keys.length - 1, Math.floor(keys.length * q))]);
      // A plane on the box's face separates nothing: move it inside.
      if (!(k > min[axis] && k < max[axis])) k = Math.fround((min[axis] + max[axis]) / 2);
      if (!(k > min[axis] && k < max[axis])) continue;
      let lo = 0, hi = 0, cut = 0;
      for (let n = 0; n < ids.length; n++) {
        const s = triangleSide(g, ids[n], axis, k);
        if (s < 0) lo++;
        else if (s > 0) hi++;
        else cut++;
      }
      // A plane that leaves one side with nothing but cut pieces makes no progress.
      if (lo === 0 || hi === 0) continue;
      if (rule === 'median') return { axis, k };
      const cost = cut + Math.abs(lo - hi) / ids.length;
      if (cost < bestCost) { bestCost = cost; best = { axis, k }; }
    }
  }
  return best;
}

/** Rule 'sweep': weight of |low - high| against one cut triangle (chosen by measurement, docs/notes/issue-15.md). */
export const DEFAULT_BALANCE_WEIGHT = 0.01;
/** Rule 'sweep': the least fraction of a node's triangles on each side of its plane. */
export const DEFAULT_MIN_SIDE = 0.2;

/**
 * Rule 'sweep': every plane through a triangle's extreme coordinate on each axis is a
 * candidate (so the gaps between parts, and faces in an axis plane, are found exactly: a plane
 * there cuts nothing), priced as cut + w |low - high| with the sides counted from the sorted
 * extents (one binary search each), the cheapest taken. k is a float32 (a vertex coordinate).
 */
function sweepPlane(g: CutGeometry, ids: Uint32Array, w: number, minSide: number): { axis: number; k: number } | null {
  const n = ids.length;
  const least = Math.max(1, Math.ceil(minSide * n));
  const lo = new Float64Array(n), hi = new Float64Array(n);
  let best: { axis: number; k: number } | null = null, bestCost = Infinity;
  for (let axis = 0; axis < 3; axis++) {
    const flats: number[] = [];
    for (let m = 0; m < n; m++) {
      const t = ids[m];
      let a = Infinity, b = -Infinity;
      for (let i = 0; i < 3; i++) {
        const x = g.positions[g.indices[t * 3 + i] * 3 + axis];
        if (x < a) a = x;
        if (x > b) b = x;
      }
      lo[m] = a; hi[m] = b;
      if (a === b) flats.push(a);
    }
    const sLo = lo.slice().sort(), sHi = hi.slice().sort(), sFlat = Float64Array.from(flats).sort();
    const boxMin = sLo[0], boxMax = sHi[n - 1];
    const price = (k: number): void => {
      if (!(k > boxMin && k < boxMax)) return;
      // Low: every corner <= k (max <= k); high: every corner >= k and not all = k.
      const low = upperBound(sHi, k);
      const high = n - lowerBound(sLo, k) - (upperBound(sFlat, k) - lowerBound(sFlat, k));
      if (low < least || high < least) return;
      const cost = n - low - high + w * Math.abs(low - high);
      if (cost < bestCost) { bestCost = cost; best = { axis, k }; }
    };
    for (let m = 0; m < n; m++) if (m === 0 || sHi[m] !== sHi[m - 1]) price(sHi[m]);
    for (let m = 0; m < n; m++) if (m === 0 || sLo[m] !== sLo[m - 1]) price(sLo[m]);
  }
  return best;
}

/** First index with a[i] >= x (a sorted ascending). */
function lowerBound(a: Float64Array, x: number): number {
  let l = 0, r = a.length;
  while (l < r) { const m = (l + r) >> 1; if (a[m] < x) l = m + 1; else r = m; }
  return l;
}

/** First index with a[i] > x. */
function upperBound(a: Float64Array, x: number): number {
  let l = 0, r = a.length;
  while (l < r) { const m = (l + r) >> 1; if (a[m] <= x) l = m + 1; else r = m; }
  return l;
}

function assemble(
  g: CutGeometry, nodes: BuildNode[], objectCount: number, worldReport: WorldGeometryReport,
  s: { trianglesCut: number; collapsed: number; depth: number; t0: number; progress: (stage: SceneBuildStage, fraction: number) => void }, keys: OctantOrderKeys,
): Omit<SceneTree, 'original'> {
  const N = nodes.length;
  const flat: SceneTreeNodes = {
    axis: new Int8Array(N), split: new Float32Array(N), low: new Int32Array(N), high: new Int32Array(N),
    min: new Float32Array(N * 3), max: new Float32Array(N * 3),
  };
  let total = 0;
  for (const n of nodes) if (n.ids) total += n.ids.length;
  const indices = new Uint32Array(total * 3);
  const source = new Uint32Array(total);
  const reference = new Float64Array(total * 6);
  // Vertices in use, renumbered in order of first use (the cut tables left unreferenced ones:
  // the corners of the triangles that were cut and are gone).
  const remap = new Int32Array(g.vertexCount).fill(-1);
  let vertexCount = 0, at = 0;
  const cellRanges: Array<{ first: number; count: number }> = [];
  for (let n = 0; n < N; n++) {
    const node = nodes[n];
    flat.axis[n] = node.axis;
    flat.split[n] = node.split;
    flat.low[n] = node.low;
    flat.high[n] = node.high;
    if (!node.ids) continue;
    flat.low[n] = cellRanges.length;
    cellRanges.push({ first: at, count: node.ids.length });
    for (const t of node.ids) {
      source[at] = g.source[t];
      reference.set(g.reference.subarray(t * 6, t * 6 + 6), at * 6);
      for (let i = 0; i < 3; i++) {
        const v = g.indices[t * 3 + i];
        if (remap[v] < 0) remap[v] = vertexCount++;
        indices[at * 3 + i] = remap[v];
      }
      at++;
    }
  }
  const positions = new Float32Array(vertexCount * 3);
  const modelPositions = new Float32Array(vertexCount * 3);
  const normals = new Float32Array(vertexCount * 3);
  const objectIds = new Uint32Array(vertexCount);
  for (let v = 0; v < g.vertexCount; v++) {
    const w = remap[v];
    if (w < 0) continue;
    objectIds[w] = g.tags[v];
    let l = 0;
    for (let i = 0; i < 3; i++) {
      positions[w * 3 + i] = g.positions[v * 3 + i];
      modelPositions[w * 3 + i] = g.attributes[v * ATTRIBUTES + MODEL_POSITION + i];
      const c = g.attributes[v * ATTRIBUTES + MODEL_NORMAL + i];
      normals[w * 3 + i] = c;
      l += c * c;
    }
    // Interpolated normals are shorter than 1 (the shading assumes unit normals).
    l = Math.sqrt(l);
    if (l > 0) for (let i = 0; i < 3; i++) normals[w * 3 + i] /= l;
    else normals[w * 3 + 2] = 1;
  }
  s.progress('orders', 0);
  const weld = keys === 'repaired' ? weldByPosition(positions) : undefined;
  const cells: SceneCell[] = cellRanges.map(({ first, count }, k) => {
    const cellIndices = indices.subarray(first * 3, (first + count) * 3);
    const bounds = boundsOf(positions, cellIndices);
    const mesh = { positions, normals: new Float32Array(0), indices: cellIndices, bounds };
    const octantKeys = weld ? repairOctantKeys(positions, cellIndices, { weld }).keys : undefined;
    const cell = { first, count, bounds, orders: buildFixedOrders(mesh, octantKeys ? { octantKeys } : {}), outside: weld ? outsideOrdersFromTriangleOrders(mesh, buildRepairedOutsideRanks(mesh, { weld }).triangleOrder) : buildOutsideOrders(mesh) };
    if (k + 1 < cellRanges.length) s.progress('orders', (k + 1) / cellRanges.length);
    return cell;
  });
  s.progress('orders', 1);
  // Tight node boxes, bottom up (children have larger ids than their parent).
  for (let n = N - 1; n >= 0; n--) {
    const b = flat.axis[n] < 0 ? cells[flat.low[n]].bounds : null;
    for (let i = 0; i < 3; i++) {
      flat.min[n * 3 + i] = b ? b.min[i] : Math.min(flat.min[flat.low[n] * 3 + i], flat.min[flat.high[n] * 3 + i]);
      flat.max[n * 3 + i] = b ? b.max[i] : Math.max(flat.max[flat.low[n] * 3 + i], flat.max[flat.high[n] * 3 + i]);
    }
  }
  return {
    objectCount, vertexCount, triangleCount: total, positions, modelPositions, normals, objectIds, indices, source, reference, cells, nodes: flat,
    bounds: computeBounds(positions),
    report: {
      ...worldReport, triangles: total, trianglesCut: s.trianglesCut, piecesCollapsed: s.collapsed,
      cells: cells.length, depth: s.depth, ms: clock.now() - s.t0,
    },
  };
}

/** Box of the vertices the indices use. An empty cell (possible only for a degenerate split) gets a point box. */
function boundsOf(p: Float32Array, ix: Uint32Array): Bounds {
  const min: Vec3 = [Infinity, Infinity, Infinity], max: Vec3 = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < ix.length; i++) {
    const v = ix[i] * 3;
    for (let a = 0; a < 3; a++) {
      if (p[v + a] < min[a]) min[a] = p[v + a];
      if (p[v + a] > max[a]) max[a] = p[v + a];
    }
  }
  return ix.length ? { min, max } : { min: [0, 0, 0], max: [0, 0, 0] };
}

/**
 * The index data the GPU draws from (layout in the file comment): every cell's 26 orders. 16-bit
 * when the scene has at most 65,536 vertices.
 */
export function sceneOrderIndices(tree: SceneTree): Uint16Array | Uint32Array {
  const n = SCENE_CELL_ORDERS * 3 * tree.triangleCount;
  const out = tree.vertexCount <= 65536 ? new Uint16Array(n) : new Uint32Array(n);
  for (const c of tree.cells) {
    const base = SCENE_CELL_ORDERS * 3 * c.first;
    out.set(c.orders.indices, base);
    out.set(c.outside.indices, base + OCTANTS * 3 * c.count);
  }
  return out;
}
