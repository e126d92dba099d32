// Scene-scale octosort (issue 15): one partition of a whole static scene, exact order across
// objects. build.ts makes it once; plan.ts walks it per frame; draw-ranges.ts says where each
// planned pass lies in the index buffer.
export type { SceneBuildStage, SceneCell, SceneTree, SceneTreeNodes, SceneTreeOptions, SceneTreeReport, SplitRule } from './build';
export { buildSceneTree, DEFAULT_BALANCE_WEIGHT, DEFAULT_LEAF_TRIANGLES, DEFAULT_MIN_SIDE, DEFAULT_PART_SPLIT, PART_SPLIT_SETTINGS, defaultLeafTriangles, SCENE_CELL_ORDERS, sceneOrderIndices } from './build';
export type { ScenePlanInput } from './plan';
export { planScene, ScenePlan } from './plan';
export type { ScenePartSplit, SceneTreeObject } from './world-geometry';
export { scenePassOffset } from './draw-ranges';
export { checkSceneObjects, SceneTreeInputError, sceneTreeBuildBytes } from './check-input';
export type { SceneInputLimits } from './check-input';
export { sceneTreeTransferables } from './transfer';
export type { SceneSourceMesh } from './world-geometry';
export type { ScenePieceLayout } from './pieces';
export { scenePieceClipPlanes, scenePieceLayout, scenePieceOrderIndices } from './pieces';
export { drawnSceneTree, drawsWholeCell, eyeInsideBounds, neededSceneTree, sceneObjectsBounds, sceneTreeOptionsOf, WHOLE_SCENE_LEAF, wholeSceneTreeOptions, wholeSceneTreeOptionsOf, type SceneTreeKind } from './whole';
