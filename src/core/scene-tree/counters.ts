import type { SceneTree } from './build';
import type { ScenePlan } from './plan';

/**
 * What a scope=scene frame reports beside its draw counters (FrameCounters.extra), the same
 * on every backend, so a test compares WebGPU's frame with WebGL2's field by field.
 */
export interface SceneFrameExtra {
  readonly scope: 'scene';
  /** Leaves of the tree. */
  readonly cells: number;
  /** Cells drawn this frame (plan order). */
  readonly cellsDrawn: number;
  readonly culledCells: number;
  /** Cells drawn as clipped octant passes (the camera's own, or one a ray grazes). */
  readonly clippedCells: number;
  /** Ranges drawn: one per plain cell, one per octant pass of a clipped cell. */
  readonly cellPasses: number;
  /** Triangles of the cut scene (after the intersection split and the plane cuts). */
  readonly sceneTriangles: number;
}

/** The frame's SceneFrameExtra from the tree and its plan. */
export function sceneFrameExtra(tree: SceneTree, plan: ScenePlan): SceneFrameExtra {
  let passes = 0;
  for (let i = 0; i < plan.count; i++) passes += plan.plans[plan.cells[i]].passes.length;
  return {
    scope: 'scene', cells: tree.cells.length, cellsDrawn: plan.count, culledCells: plan.culledCells,
    clippedCells: plan.clippedCells, cellPasses: passes, sceneTriangles: tree.triangleCount,
  };
}
