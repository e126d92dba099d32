import { Frustum } from '../frustum';
import { isPlainPlan, planOctosort } from '../octosort-plan';
import { ALL_CULLING, PassPlan, type PlanOptions } from '../plan';
import type { SceneTree } from './build';

/**
 * Scene-scale octosort, per frame: which cells to draw, in which order, and how.
 *
 * Order. At an inner node with plane x_a = k, the camera c is on one side; every ray from c
 * meets the points on its own side before it crosses the plane to the other, so the far
 * subtree is drawn first, then the near one. Applied at every node (a walk, no sort), this
 * orders the cells back to front for every camera, and the cell holding the camera comes
 * last. A camera exactly on a plane (c_a = k) may take either side: a ray from a point of the
 * plane stays on one side of it.
 *
 * Per cell the object planner (core/octosort-plan.ts) runs with the cell's box, the world
 * camera and the cell's orders: a cell the camera is outside of is drawn as one range of one
 * of its orders (a corner region's octant order or a face/edge region's outside order), plainly;
 * only the cell holding the camera (or a cell that a ray from the camera grazes, where the
 * outside order would not be exact, see OUTSIDE_MIN_RAY_COSINE) needs clipped octant passes.
 *
 * Culling: a subtree whose tight box is outside the frustum is skipped whole; within a cell the
 * planner culls octants and limits ranges as it does for an object.
 */
export interface ScenePlanInput {
  /** The camera in world space. */
  readonly camera: ArrayLike<number>;
  /** World -> clip (projection * view), column-major. */
  readonly viewProjection: ArrayLike<number>;
  /** Per-cell culling and range limiting (default all on). */
  readonly options?: PlanOptions;
  /** A one-pass plan is drawn plainly (default true, as for objects). */
  readonly plainSinglePass?: boolean;
  /** Use the cells' outside orders (default true); false: octant passes for every cell, for comparison. */
  readonly outside?: boolean;
}

/** A frame's plan for a scene (reused: plan again overwrites it; read it before the next frame). */
export class ScenePlan {
  /** Cells to draw, back to front: cells[0 .. count). */
  cells: Int32Array = new Int32Array(0);
  count = 0;
  /** Per cell (by cell index), its passes this frame; valid for the cells listed. */
  plans: PassPlan[] = [];
  /** Per cell (by cell index): whether its passes are clipped octant passes. */
  clipped: Uint8Array = new Uint8Array(0);
  /** The leaf whose region holds the camera (the last drawn if visible). */
  cameraCell = -1;
  /** Cells skipped: their subtree's box is outside the frustum, or their plan drew nothing. */
  culledCells = 0;
  /** Cells drawn with clipped octant passes. */
  clippedCells = 0;
  trianglesSubmitted = 0;

  /** @internal Sizes the per-cell storage for a tree. */
  reserve(cells: number): void {
    if (this.cells.length === cells) return;
    this.cells = new Int32Array(cells);
    this.clipped = new Uint8Array(cells);
    this.plans = Array.from({ length: cells }, () => new PassPlan());
  }
}

const frustum = new Frustum();
const stack = new Int32Array(64);

/** Plans one frame of a scene tree into `out`. Allocates nothing once `out` has seen the tree. */
export function planScene(tree: SceneTree, input: ScenePlanInput, out: ScenePlan = new ScenePlan()): ScenePlan {
  const { nodes, cells } = tree;
  out.reserve(cells.length);
  out.count = out.culledCells = out.clippedCells = out.trianglesSubmitted = 0;
  const options = input.options ?? ALL_CULLING;
  const plainSingle = input.plainSinglePass ?? true;
  const c = input.camera;
  if (options.cullByFrustum) frustum.set(input.viewProjection, options.depth ?? 'negOneToOne');
  const exact = options.frustumTest !== 'planes';

  // The camera's leaf: descend on the camera's side.
  let n = 0;
  while (nodes.axis[n] >= 0) n = c[nodes.axis[n]] > nodes.split[n] ? nodes.high[n] : nodes.low[n];
  out.cameraCell = nodes.low[n];

  // Far subtree first: push the near child, then the far one (popped first).
  let top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const node = stack[--top];
    if (options.cullByFrustum && frustum.excludes(nodes.min.subarray(node * 3, node * 3 + 3), nodes.max.subarray(node * 3, node * 3 + 3), exact)) {
      out.culledCells += leafCount(tree, node);
      continue;
    }
    const axis = nodes.axis[node];
    if (axis >= 0) {
      const cameraHigh = c[axis] > nodes.split[node];
      stack[top++] = cameraHigh ? nodes.high[node] : nodes.low[node];
      stack[top++] = cameraHigh ? nodes.low[node] : nodes.high[node];
      continue;
    }
    const cellIndex = nodes.low[node];
    const cell = cells[cellIndex];
    const plan = planOctosort({ bounds: cell.bounds, cameraModel: c, mvp: input.viewProjection, orders: cell.orders, options, outside: input.outside ?? true }, out.plans[cellIndex]);
    if (plan.passes.length === 0) { out.culledCells++; continue; }
    const clipped = !isPlainPlan(plan, plainSingle);
    out.clipped[cellIndex] = clipped ? 1 : 0;
    if (clipped) out.clippedCells++;
    out.cells[out.count++] = cellIndex;
    out.trianglesSubmitted += plan.trianglesSubmitted;
  }
  return out;
}

/** Leaves under a node (for the culling counter; a walk, only on culled subtrees). */
function leafCount(tree: SceneTree, node: number): number {
  const { axis, low, high } = tree.nodes;
  return axis[node] < 0 ? 1 : leafCount(tree, low[node]) + leafCount(tree, high[node]);
}
