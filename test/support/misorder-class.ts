// What kind of mistake is a pair of pieces drawn out of depth order (issue 17's diagnosis of
// the error left after prepare=all)? Judged over the cameras of the order the pair was drawn
// in (its cones, order-risk.ts), not the one camera that showed it:
//   ambiguous  neither "far first" nor "near first" is right for every camera of the order: no
//              key can order the pair for all of them; only a split (or another order) resolves it;
//   definite   "far first" is right for every camera of the order, yet the key drew the near
//              piece first: a reorder of the keys fixes it (order repair's kind), no split;
//   touching   the pieces cross or are coplanar (distance 0, no corner shared): the cut should
//              have left them meeting along edges only;
//   other      "near first" is right for every camera of the order, yet the pixel showed near in
//              front: the camera was outside the order's cones (the plan's choice, margins).
// Pieces that share a corner are judged like any other pair (`separable` leaves the shared
// corners' zero differences out); `adjacent` says so.
import { OUTSIDE_DIRECTIONS } from '../../src/core/orders';
import { OCTANT_PAIR_CONES, OUTSIDE_PAIR_CONES, OUTSIDE_PAIR_KEYS, separableInCone } from '../../src/core/split/order-risk';
import { triangleDistance } from '../../src/core/split/triangle-distance';
import { sharesCorner } from '../../src/core/split/triangle-measures';

export type MisorderClass = 'ambiguous' | 'definite' | 'touching' | 'other';

const same = (a: readonly number[], b: readonly number[], sign: number): boolean => a.every((x, i) => x === sign * b[i]);

/**
 * The cones of order `order` (0..7 octant with sign bits x, y, z as neutral-draw.ts numbers
 * them, 8 + k outside order k of OUTSIDE_DIRECTIONS) and whether the order is the negated key of
 * the stored pair (then "far before near" in it is `separable(near, far)` over the stored cones).
 */
export function orderCones(order: number): { cones: readonly Float64Array[]; flip: boolean } {
  if (!(Number.isInteger(order) && order >= 0 && order < 8 + OUTSIDE_DIRECTIONS.length)) throw new RangeError(`order ${order}: expected 0..${7 + OUTSIDE_DIRECTIONS.length}`);
  if (order < 8) {
    const s = [order & 1 ? 1 : -1, order & 2 ? 1 : -1, order & 4 ? 1 : -1];
    for (const e of OCTANT_PAIR_CONES) {
      if (same(e.sign, s, 1)) return { cones: e.cones, flip: false };
      if (same(e.sign, s, -1)) return { cones: e.cones, flip: true };
    }
  } else {
    const s = OUTSIDE_DIRECTIONS[order - 8];
    for (const [o, key] of OUTSIDE_PAIR_KEYS.entries()) {
      if (same(key, s, 1)) return { cones: OUTSIDE_PAIR_CONES[o], flip: false };
      if (same(key, s, -1)) return { cones: OUTSIDE_PAIR_CONES[o], flip: true };
    }
  }
  throw new Error(`order ${order}: no cone`);
}

/** `far` before `near` is right for every camera of `order`. */
export function rightForEveryCamera(p: Float32Array, ix: Uint32Array, far: number, near: number, order: number): boolean {
  const { cones, flip } = orderCones(order);
  return cones.every((M) => flip ? separableInCone(p, ix, near, far, M) : separableInCone(p, ix, far, near, M));
}

/**
 * The class of pieces `near` and `far` (triangles of p, ix; `canon` = weldByPosition(p)) that
 * order `order` drew near-first where far was behind (see the file comment).
 */
export function misorderClass(p: Float32Array, ix: Uint32Array, canon: Uint32Array, near: number, far: number, order: number): { cls: MisorderClass; adjacent: boolean } {
  const adjacent = sharesCorner(canon, ix, near, far);
  if (!adjacent && !(triangleDistance(p, ix, near, far) > 0)) return { cls: 'touching', adjacent };
  const cls = rightForEveryCamera(p, ix, far, near, order) ? 'definite' : rightForEveryCamera(p, ix, near, far, order) ? 'other' : 'ambiguous';
  return { cls, adjacent };
}
