// Does a round of the close-layer bisection make the fixed orders worse? A split moves its
// pieces' centroids, and so their keys, against EVERY neighbour, not only against the close
// partner that flagged it: one round of bisection of the coarser layer of a close pair moves
// each half's centroid a quarter of the triangle along the layer, past the unsplit partner's
// key, and an aligned pair the key ordered right comes out wrong for every camera of an order
// (issue 17: thin-shell, folded-sheet, cad-strips with partners).
//
// The test, per order pair (s, -s) of the 4 octant pairs and the 9 outside pairs (the
// plan draws outside orders from outside the box, so they count even where the split's risk
// test leaves them out): a pair X, Y is DEFINITELY misordered when its true order is the
// same for every camera the order serves (order-risk.ts `separable` one way and not the
// other) and the key s·centroid puts them the other way round (a key tie counts: it draws
// the lower id first in both s and -s). A split triangle is rejected when one of its pieces
// and a piece (or the whole) of a neighbour are definitely misordered while the two unsplit
// triangles were not. Pairs that some camera sees either way (ambiguous) are what the split
// is for and are not judged here.
//
// Bounds that keep it cheap (core/order-repair.ts, module header): the key misorders a pair
// by at most r_X + r_Y (L1 radii around the float32 centroids), and a wrongly ordered pair lies
// within reach x (r_X + r_Y) in L1 (reach 2 for octants, 1 + OUTSIDE_REACH_FACTOR outside).
// A piece's L1 radius is at most twice its parent's, which bounds the neighbour query.

import { buildBvh, queryBox, triangleBoxes, weldByPosition } from './bvh';
import { closest, triangleDistance } from './triangle-distance';
import { triangleCentroids } from '../sort/triangle-keys';
import { faceNormals, l1Radii, longestEdgeLengths, sharesCorner } from './triangle-measures';
import { OCTANT_PAIR_CONES, OUTSIDE_PAIR_CONES, OUTSIDE_PAIR_KEYS, OUTSIDE_REACH_FACTOR, separableInCone } from './order-risk';

interface CheckedOrder {
  readonly key: readonly number[];
  readonly cones: readonly Float64Array[];
  /** Bound on a misordered pair's L1 distance, over the sum of its L1 radii. */
  readonly reach: number;
}

const ORDERS: readonly CheckedOrder[] = [
  ...OCTANT_PAIR_CONES.map(({ cones, sign }) => ({ key: sign, cones, reach: 2 })),
  ...OUTSIDE_PAIR_KEYS.map((key, o) => ({ key, cones: OUTSIDE_PAIR_CONES[o], reach: 1 + OUTSIDE_REACH_FACTOR })),
];

/** Triangles of one mesh with what the test needs: float32 centroids (the keys' own) and L1 radii. */
class KeyedTriangles {
  readonly centroids: Float32Array;
  readonly radius: Float64Array;
  constructor(readonly positions: Float32Array, readonly indices: Uint32Array) {
    this.centroids = triangleCentroids({ positions, indices });
    this.radius = l1Radii(positions, indices, this.centroids);
  }

  /** The two keys of the last keysWithinReach call (fields, not a tuple: this runs per pair and order). */
  private kx = 0;
  private ky = 0;

  /**
   * Sets kx, ky (float32 keys s·centroid, as the orders sort) and says whether the pair can be
   * misordered at all: keys within the sum of L1 radii, centroids within the order's reach.
   */
  private keysWithinReach(x: number, y: number, order: CheckedOrder): boolean {
    const c = this.centroids, r = this.radius[x] + this.radius[y];
    const [sx, sy, sz] = order.key;
    this.kx = Math.fround(sx * c[x * 3] + sy * c[x * 3 + 1] + sz * c[x * 3 + 2]);
    this.ky = Math.fround(sx * c[y * 3] + sy * c[y * 3 + 1] + sz * c[y * 3 + 2]);
    if (Math.abs(this.kx - this.ky) > r) return false;
    const l1 = Math.abs(c[x * 3] - c[y * 3]) + Math.abs(c[x * 3 + 1] - c[y * 3 + 1]) + Math.abs(c[x * 3 + 2] - c[y * 3 + 2]);
    return l1 <= order.reach * r;
  }

  /** Whether order pair `order` draws x and y in the wrong order for every camera it serves (see the header). */
  definitelyMisordered(x: number, y: number, order: CheckedOrder): boolean {
    if (!this.keysWithinReach(x, y, order)) return false;
    const kx = this.kx, ky = this.ky;
    // Order s draws the larger key first (as the farther); a tie draws either first in s or -s.
    const xFirstRight = kx >= ky ? this.separable(x, y, order) : false;
    const yFirstRight = ky >= kx ? this.separable(y, x, order) : false;
    if (kx > ky) return !xFirstRight && this.separable(y, x, order);
    if (ky > kx) return !yFirstRight && this.separable(x, y, order);
    return xFirstRight !== yFirstRight;
  }

  /** Whether the key order of x and y under `order` can be wrong for some camera it serves (order-risk.ts pairAtRisk, one order pair). */
  atRisk(x: number, y: number, order: CheckedOrder): boolean {
    if (!this.keysWithinReach(x, y, order)) return false;
    const kx = this.kx, ky = this.ky;
    if (kx >= ky && !this.separable(x, y, order)) return true;
    return ky >= kx && !this.separable(y, x, order);
  }

  /** far before near is right for every view direction of the order's cones. */
  private separable(far: number, near: number, order: CheckedOrder): boolean {
    for (const M of order.cones) if (!separableInCone(this.positions, this.indices, far, near, M)) return false;
    return true;
  }
}

/**
 * The pairs (a, b), flat as [a0, b0, a1, b1, ...], of a split input triangle a and an unsplit
 * facing layer b such that a piece of a and b are definitely misordered in some order pair
 * where a and b were ordered right by the key for every camera. `parent[i]` is the input
 * triangle of output triangle i. Two split layers are not judged against each other: their
 * pieces are refined alike.
 *
 * Only LAYER pairs are judged, as flagCloseLayers picks them: no shared corner position, a gap
 * (closest points) below the longer one's longest edge, facing one of the normals by at least
 * `minFacing`. Neighbours along one curved surface also swap key order when a piece's
 * centroid moves, and can be "definitely" misordered at grazing angles, but they cover next to
 * no pixels that way; counting them rejected every split.
 */
export function introducedMisorders(posIn: Float32Array, idxIn: Uint32Array, posOut: Float32Array, idxOut: Uint32Array, parent: Uint32Array, minFacing: number): number[] {
  const nIn = idxIn.length / 3, nOut = idxOut.length / 3;
  const start = new Uint32Array(nIn + 1);
  for (let i = 0; i < nOut; i++) start[parent[i] + 1]++;
  for (let t = 0; t < nIn; t++) start[t + 1] += start[t];
  const kids = new Uint32Array(nOut);
  const fill = start.slice(0, nIn);
  for (let i = 0; i < nOut; i++) kids[fill[parent[i]]++] = i;
  const splitIds: number[] = [];
  for (let t = 0; t < nIn; t++) if (start[t + 1] - start[t] > 1) splitIds.push(t);
  if (splitIds.length === 0) return [];
  const before = new KeyedTriangles(posIn, idxIn), after = new KeyedTriangles(posOut, idxOut);
  const L = longestEdgeLengths(posIn, idxIn), normal = faceNormals(posIn, idxIn);
  // Boxes grown by each triangle's longest edge: a judged pair's gap is below the larger one.
  const boxes = triangleBoxes(posIn, idxIn);
  for (let t = 0; t < nIn; t++) for (let k = 0; k < 3; k++) { boxes[t * 6 + k] -= L[t]; boxes[t * 6 + 3 + k] += L[t]; }
  const ids: number[] = [];
  for (let t = 0; t < nIn; t++) if (L[t] > 0) ids.push(t);
  const bvh = buildBvh(boxes, Uint32Array.from(ids));
  const canon = weldByPosition(posIn);
  let found = new Uint32Array(256);
  const scratch = { stack: new Int32Array(256) };
  const query = new Float32Array(6);
  const out: number[] = [];
  for (const a of splitIds) {
    if (!(L[a] > 0)) continue;
    query.set(boxes.subarray(a * 6, a * 6 + 6));
    let count = queryBox(bvh, query, 0, found, scratch);
    while (count === found.length) {
      found = new Uint32Array(found.length * 2);
      count = queryBox(bvh, query, 0, found, scratch);
    }
    let firstB = -1;
    for (let i = 0; i < count; i++) {
      const b = found[i];
      if (b === a || sharesCorner(canon, idxIn, a, b) || !facingLayers(a, b)) continue;
      // Two split layers are refined alike: judged are the pieces against unsplit layers.
      if (start[b + 1] - start[b] > 1) continue;
      if (introduces(a, b) > 0) { firstB = b; break; }
    }
    if (firstB >= 0) out.push(a, firstB);
  }
  function facingLayers(a: number, b: number): boolean {
    const d = triangleDistance(posIn, idxIn, a, b);
    if (!(d > 0) || d >= Math.max(L[a], L[b])) return false;
    const wx = (closest.b[0] - closest.a[0]) / d, wy = (closest.b[1] - closest.a[1]) / d, wz = (closest.b[2] - closest.a[2]) / d;
    return Math.max(
      Math.abs(wx * normal[a * 3] + wy * normal[a * 3 + 1] + wz * normal[a * 3 + 2]),
      Math.abs(wx * normal[b * 3] + wy * normal[b * 3 + 1] + wz * normal[b * 3 + 2]),
    ) >= minFacing;
  }
  /** How many order pairs a's split leaves (a piece of a, b) definitely misordered in while a, b were right. */
  function introduces(a: number, b: number): number {
    let n = 0;
    for (const order of ORDERS) {
      let rightBefore: boolean | null = null;
      search: for (let i = start[a]; i < start[a + 1]; i++) for (let j = start[b]; j < start[b + 1]; j++) {
        if (!after.definitelyMisordered(kids[i], kids[j], order)) continue;
        rightBefore ??= !before.atRisk(a, b, order);
        if (rightBefore) n++;
        break search;
      }
    }
    return n;
  }
  return out;
}

