import type { Bounds } from '../core/mesh';
import { ObjectView } from '../core/object-view';
import { isPlainPlan, planOctosort, type OutsideLookup } from '../core/octosort-plan';
import type { OrderRanks } from '../core/orders';
import { PassPlan, type PlanOptions } from '../core/plan';
import { windowToRayMatrix } from '../core/ray-matrix';

/** What a plan needs of a frame, per object: column-major 4x4 matrices and the viewport. */
export interface DrawView {
  readonly modelMatrix: ArrayLike<number>;
  readonly viewMatrix: ArrayLike<number>;
  /** A perspective projection (the ray test assumes the usual form, without skew). */
  readonly projectionMatrix: ArrayLike<number>;
  /** [x, y, width, height] as given to gl.viewport. */
  readonly viewport: ArrayLike<number>;
}

/** A frame's plan for one object (reused by its planner: read it before the next `plan`). */
export class DrawPlan {
  readonly passes = new PassPlan();
  readonly view = new ObjectView();
  /** Octant passes with clipping and the ray test; false: one plain draw. */
  clipped = false;
  readonly windowToRay = new Float32Array(9);
  clipMarginPerW = 0;
  /** Triangles the draws submit. */
  get triangles(): number {
    return this.passes.trianglesSubmitted;
  }
}

/** What a mesh's planner holds: the mesh's bounds and orders, and how to plan. */
export interface DrawPlannerSettings {
  readonly bounds: Bounds;
  readonly orders: OrderRanks;
  readonly planOptions: PlanOptions;
  /** Where the outside orders are (null: none). */
  readonly outside: OutsideLookup | null;
  readonly plainSinglePass: boolean;
  readonly clipMarginPx: number;
}

/**
 * Per-frame planning of one mesh: core's planner (planOctosort) plus what the shaders need
 * for clipped passes (the window-to-ray matrix, the clip margin). Shared by OctosortDrawer
 * (raw WebGL2, its own index buffer) and the three.js adapter (the orders in three's index).
 */
export function planDraws(s: DrawPlannerSettings, view: DrawView, out: DrawPlan): DrawPlan {
  const v = out.view.update(view.modelMatrix, view.viewMatrix, view.projectionMatrix);
  planOctosort({ bounds: s.bounds, cameraModel: v.cameraModel, mvp: v.mvp, orders: s.orders, options: s.planOptions, outside: s.outside }, out.passes);
  out.clipped = out.passes.passes.length > 0 && !isPlainPlan(out.passes, s.plainSinglePass);
  if (out.clipped) {
    const vp = view.viewport;
    out.clipMarginPerW = windowToRayMatrix(v.modelView, view.projectionMatrix, vp[2], vp[3], s.clipMarginPx, out.windowToRay, vp[0], vp[1]);
  }
  return out;
}
