import type { Pass } from '../plan';
import { SCENE_CELL_ORDERS, type SceneCell } from './build';

/**
 * Where a planned pass of a cell starts in the scene's order index data (sceneOrderIndices),
 * in indices: the cell's block at 26 x 3 first, its order `pass.octant` (0..7 an octant
 * order, 8 + k outside order k) T_c triangles apart, then the pass's first rank.
 */
export function scenePassOffset(cell: SceneCell, pass: Pass): number {
  return 3 * (SCENE_CELL_ORDERS * cell.first + pass.octant * cell.count + pass.first);
}
