import { Frustum, type DepthRange } from './frustum';
import type { Bounds } from './mesh';
import { largestCoordinate, OCTANTS, reachCount, reachSlack, type OrderRanks } from './orders';
import type { Mat4 } from './vec';

/**
 * The per-frame pass plan of the fixed-order method for one object (report sections 3.4,
 * 5.4.2): which of the 8 octant passes to draw, and how much of each order.
 *
 * Octant o around the model-space camera c is the box region
 *   { p : s_i (p_i - c_i) >= 0 on every axis i },  s = octantSign(o)  (see orders.ts).
 * Pass o draws order o clipped to that region. The culling steps, each optional:
 *  1. bounds:  skip o if the region misses the mesh AABB. Per axis: s_i = +1 needs
 *     max_i >= c_i, s_i = -1 needs min_i <= c_i. A camera outside the box in a corner
 *     direction keeps 1 pass, outside a face 4 (2 on an edge region), inside all 8.
 *  2. frustum: clamp the AABB to the octant (the sub-box: [max(min_i, c_i), max_i] for
 *     s_i = +1, [min_i, min(max_i, c_i)] for s_i = -1) and skip o if that sub-box is
 *     disjoint from the view frustum. Every fragment of pass o lies in the sub-box, so this
 *     is conservative. The plane test ('planes': entirely outside one plane) removes the
 *     octants behind the camera; the default separating-axis test ('exact') also removes
 *     those beside a frustum corner, so a view whose fov is below 90 degrees in every
 *     direction (diagonal included) keeps at most 4 octants (report section 3.4; exactly at
 *     90 degrees the rounding tolerance may keep a fifth).
 *  3. range:   draw only ranks [0, reachCount) of the order, with the camera clamped into
 *     the bounds (orders.ts explains why the dropped tail cannot touch the octant; `bounds`
 *     must therefore contain every vertex); a pass whose count is 0 is skipped.
 * Pass order within a frame does not matter: every view ray from c stays in one octant, so
 * passes never blend over each other on one pixel (up to rays exactly on a clip plane).
 *
 * With every option off, the plan is the published one: 8 passes of the full order.
 */

export interface PlanOptions {
  cullByBounds: boolean;
  cullByFrustum: boolean;
  rangeLimit: boolean;
  /** Widening for the range test, in model units; default `reachSlack(bounds, camera)`. */
  rangeSlack?: number;
  /** Clip-space depth convention of `mvp`; default WebGL's [-w, w]. */
  depth?: DepthRange;
  /** Box-vs-frustum test: 'planes' (one plane excludes the box) or 'exact' (default). */
  frustumTest?: 'planes' | 'exact';
}

export const ALL_CULLING: Readonly<PlanOptions> = { cullByBounds: true, cullByFrustum: true, rangeLimit: true };
export const NO_CULLING: Readonly<PlanOptions> = { cullByBounds: false, cullByFrustum: false, rangeLimit: false };

export interface PlanInput {
  /** Model-space AABB of the mesh. */
  bounds: Bounds;
  /** Camera position in model space (`cameraInModelSpace`). */
  cameraModel: ArrayLike<number>;
  /** Model -> clip matrix (projection * view * model), column-major. */
  mvp: Mat4 | ArrayLike<number>;
  orders: OrderRanks;
  options: PlanOptions;
}

export interface Pass {
  /** Octant, which is also the order to draw and the clip sign mask for the shader. */
  octant: number;
  /** First triangle (rank) within order `octant`; index offset is (octant * T + first) * 3. */
  first: number;
  /** Triangles to draw from `first`. */
  count: number;
}

/**
 * A reusable plan: `planPasses(input, plan)` overwrites it in place and reuses its 8 pass
 * objects, so planning allocates nothing per frame. Do not keep a pass across frames.
 */
export class PassPlan {
  /** Passes to draw, in increasing octant order. */
  readonly passes: Pass[] = [];
  culledByBounds = 0;
  culledByFrustum = 0;
  /** Passes dropped because the range test left no triangle. */
  culledByRange = 0;
  trianglesSubmitted = 0;
  /**
   * -1 for an octant plan. Otherwise the plan is one full pass of outside order k
   * (OUTSIDE_DIRECTIONS[k] in orders.ts, set by `useOutsideOrder`); its pass's `octant` is
   * the order's index in the method's index buffer (see useOutsideOrder), and it is drawn
   * plainly (no clip planes, no ray test).
   */
  outsideOrder = -1;
  /**
   * The outside order the camera's region asked for (set by the method's planner, -1 when
   * none); differs from outsideOrder when that order was not resident (octosort's slots).
   */
  outsideWanted = -1;
  private readonly outsidePass: Pass = { octant: OCTANTS, first: 0, count: 0 };
  private readonly slots: Pass[] = Array.from({ length: OCTANTS }, (_, octant) => ({ octant, first: 0, count: 0 }));

  /** @internal Used by planPasses. */
  reset(): void {
    this.passes.length = 0;
    this.culledByBounds = this.culledByFrustum = this.culledByRange = this.trianglesSubmitted = 0;
    this.outsideOrder = this.outsideWanted = -1;
  }

  /**
   * Replaces the passes with one full pass of outside order k over T triangles, found at
   * order index `bufferOrder` of the index buffer (OCTANTS + k when all 18 follow the octant
   * orders; OCTANTS + slot for resident slots). The culling counters of the octant plan it
   * replaces are kept.
   */
  useOutsideOrder(k: number, triangleCount: number, bufferOrder = OCTANTS + k): void {
    this.passes.length = 0;
    this.outsideOrder = k;
    this.outsidePass.octant = bufferOrder;
    this.outsidePass.first = 0;
    this.outsidePass.count = triangleCount;
    this.passes.push(this.outsidePass);
    this.trianglesSubmitted = triangleCount;
  }

  /** @internal Used by planPasses. */
  add(octant: number, first: number, count: number): void {
    const p = this.slots[octant];
    p.first = first;
    p.count = count;
    this.passes.push(p);
    this.trianglesSubmitted += count;
  }
}

// Scratch for one call (single-threaded): the frustum and the octant sub-box.
const frustum = new Frustum();
const subMin = new Float64Array(3);
const subMax = new Float64Array(3);

/**
 * True if octant o around c comes within `slack` of the box (closed sets: touching counts).
 * Why a slack: the fragment stage picks a pixel's octant from the sign of its float32 ray
 * direction, which for a camera within rounding of a box face plane can point, for the
 * fragments on that face, into the octant the float64 plan would cull: those pixels would be
 * discarded by every pass drawn (holes). Keeping such an octant costs one more,
 * range-limited, pass, and only while the camera sits on the plane. A precaution: SwiftShader
 * shows no hole without it either (the browser test of a camera on the sponge's top plane
 * passes both ways); other GPUs round their own way.
 */
export function octantTouchesBounds(o: number, c: ArrayLike<number>, bounds: Bounds, slack = 0): boolean {
  for (let i = 0; i < 3; i++) {
    const positive = (o >> i) & 1;
    if (positive ? bounds.max[i] < c[i] - slack : bounds.min[i] > c[i] + slack) return false;
  }
  return true;
}

/**
 * The slack of octantTouchesBounds for a camera and box: 1e-6 of the largest coordinate
 * magnitude involved, well above a float32 ray's sign error there (a few ulp of the largest
 * component, ~1e-7 relative) and far below any distance a camera is really placed at.
 */
export function boundsSlack(bounds: Bounds, c: ArrayLike<number>): number {
  return 1e-6 * largestCoordinate(bounds, c);
}

/**
 * The box clamped to octant o around c, written to min/max. An octant kept by the slack of
 * octantTouchesBounds but just missing the box gives the box's face on that axis (a flat
 * slab), never an inverted box.
 */
export function octantSubBox(o: number, c: ArrayLike<number>, bounds: Bounds, min: Float64Array, max: Float64Array): void {
  for (let i = 0; i < 3; i++) {
    if ((o >> i) & 1) {
      min[i] = Math.min(Math.max(bounds.min[i], c[i]), bounds.max[i]);
      max[i] = bounds.max[i];
    } else {
      min[i] = bounds.min[i];
      max[i] = Math.max(Math.min(bounds.max[i], c[i]), bounds.min[i]);
    }
  }
}

export function planPasses(input: PlanInput, out: PassPlan = new PassPlan()): PassPlan {
  const { bounds, cameraModel: c, mvp, orders, options } = input;
  const T = orders.triangleCount;
  out.reset();
  if (options.cullByFrustum) frustum.set(mvp, options.depth ?? 'negOneToOne');
  const exact = options.frustumTest !== 'planes';
  const slack = options.rangeLimit ? (options.rangeSlack ?? reachSlack(bounds, c)) : 0;
  const touchSlack = boundsSlack(bounds, c);

  for (let o = 0; o < OCTANTS; o++) {
    if (options.cullByBounds && !octantTouchesBounds(o, c, bounds, touchSlack)) {
      out.culledByBounds++;
      continue;
    }
    if (options.cullByFrustum) {
      // Without bounds culling the octant may miss the box; the clamped box is then empty
      // (min > max on some axis) and nothing of the mesh can be in this pass either.
      if (!octantTouchesBounds(o, c, bounds, touchSlack)) {
        out.culledByFrustum++;
        continue;
      }
      octantSubBox(o, c, bounds, subMin, subMax);
      if (frustum.excludes(subMin, subMax, exact)) {
        out.culledByFrustum++;
        continue;
      }
    }
    const count = options.rangeLimit ? reachCount(orders, o, c, slack, bounds) : T;
    if (count === 0) {
      out.culledByRange++;
      continue;
    }
    out.add(o, 0, count);
  }
  return out;
}
