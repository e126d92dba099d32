import type { Bounds } from './mesh';
import { OCTANTS, OUTSIDE_MIN_RAY_COSINE, outsideDirection, outsideRayCosine, type OrderRanks } from './orders';
import { PassPlan, planPasses, type PlanOptions } from './plan';

/**
 * Where outside order k is in a mesh's index buffer (its order index there, >= OCTANTS), or
 * -1 when it is not there now (a resident slot not yet built).
 */
export type OutsideLookup = (k: number) => number;

/** All 18 outside orders follow the 8 octant orders: order k at order index OCTANTS + k. */
export const ALL_OUTSIDE_RESIDENT: OutsideLookup = (k) => OCTANTS + k;

export interface OctosortPlanInput {
  /** Model-space AABB of the mesh (must contain every vertex). */
  readonly bounds: Bounds;
  /** The camera in model space. */
  readonly cameraModel: ArrayLike<number>;
  /** Model -> clip (projection * view * model), column-major. */
  readonly mvp: ArrayLike<number>;
  readonly orders: OrderRanks;
  readonly options: PlanOptions;
  /** true: all 18 outside orders follow the octant orders; a lookup; or null/false: none. */
  readonly outside?: boolean | OutsideLookup | null;
}

/**
 * The plan octosort draws for one object: the octant plan (core/plan.ts) and, with outside
 * orders, the camera in a face or edge region of the box (`outsideDirection` >= 0) that no ray
 * into the box grazes (`outsideRayCosine` >= OUTSIDE_MIN_RAY_COSINE), an octant plan of 2 or
 * more passes asks for that outside order (`plan.outsideWanted`) and, where the lookup finds
 * it, is replaced by one full pass of it (`plan.outsideOrder`). A plan of 0 passes (culled)
 * or 1 pass (already one plain, possibly range-limited draw) is kept.
 *
 * This is the one planner of the WebGL2 method, the raw WebGL2 API, the three.js adapter and
 * the WebGPU renderer.
 */
export function planOctosort(input: OctosortPlanInput, out: PassPlan = new PassPlan()): PassPlan {
  const { bounds, cameraModel, mvp, orders, options, outside } = input;
  planPasses({ bounds, cameraModel, mvp, orders, options }, out);
  if (outside && out.passes.length > 1) {
    const k = outsideDirection(bounds, cameraModel);
    if (k >= 0 && outsideRayCosine(bounds, cameraModel, k) >= OUTSIDE_MIN_RAY_COSINE) {
      out.outsideWanted = k;
      const at = outside === true ? OCTANTS + k : outside(k);
      if (at >= 0) out.useOutsideOrder(k, orders.triangleCount, at);
    }
  }
  return out;
}

/**
 * Whether a plan is drawn plainly (no clip planes, no ray test): an outside order (no octant
 * to clip to), or a single octant pass when `plainSinglePass` is on. One pass means the plan
 * culled the other seven octants because nothing visible is there, so every visible fragment
 * lies in that pass's octant and clipping would change nothing.
 */
export function isPlainPlan(plan: PassPlan, plainSinglePass: boolean): boolean {
  return plan.outsideOrder >= 0 || (plan.passes.length === 1 && plainSinglePass);
}

/**
 * planOctosort from an object's matrices (ObjectView / ObjectMatrices, updated for this
 * frame): the model-space camera and model -> clip matrix exactly as the methods upload them.
 * What the WebGL2 and WebGPU methods call, and what tests predict the counters with.
 */
export function planObject(
  u: { readonly cameraModel: ArrayLike<number>; readonly mvp: ArrayLike<number> },
  bounds: Bounds,
  orders: OrderRanks,
  options: PlanOptions,
  out: PassPlan = new PassPlan(),
  outside: boolean | OutsideLookup | null = false,
): PassPlan {
  return planOctosort({ bounds, cameraModel: u.cameraModel, mvp: u.mvp, orders, options, outside }, out);
}
