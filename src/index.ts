/**
 * octosort: correct, fast transparency for static meshes. The pure core: the fixed orders,
 * the per-frame pass plan, the preprocessing, the CPU reference renderer and the metrics. No
 * DOM and no WebGL: it runs in Node, in a page and in a Web Worker.
 *
 * The WebGL2 drawing is in `octosort/webgl`, the worker entry in `octosort/worker`, the file
 * loaders in `octosort/io`.
 * @packageDocumentation
 * @module octosort
 */

export { VERSION } from './version';

// Meshes and orders
export type { Bounds, Mesh } from './core/mesh';
export { computeBounds, computeVertexNormals, indexBytesFor } from './core/mesh';
export type { Vec3, Mat4 } from './core/vec';
export type { MeshOrders, OrderInput, BuildMeshOrdersOptions } from './core/mesh-orders';
export {
  buildMeshOrders,
  meshOrdersTransferables,
  orderIndexData,
  forEachOrderIndexChunk,
  ORDER_CHUNK_TRIANGLES,
  meshOrdersBytes,
  meshOrdersBuildBytes,
  MeshOrdersBudgetError,
} from './core/mesh-orders';
export type { FixedOrders, OrderRanks, OutsideOrders, OutsideRanks, BuildOrdersOptions } from './core/orders';
export {
  OCTANTS,
  OUTSIDE_ORDER_COUNT,
  OUTSIDE_DIRECTIONS,
  OUTSIDE_ALL_MAX_BYTES,
  OUTSIDE_MIN_RAY_COSINE,
  allOutsideOrdersFit,
  buildFixedOrders,
  buildOrderRanks,
  buildOutsideOrder,
  buildOutsideOrders,
  octantOf,
  octantSign,
  outsideDirection,
  outsideRayCosine,
  reachCount,
} from './core/orders';
export type { OrderRepairReport } from './core/order-repair';

// Preprocessing and orders in one step (what the worker runs)
export type { MeshInput, PrepareOrdersOptions, PreparedOrders, PreparedPieces } from './core/prepare-orders';
export { prepareOrders } from './core/prepare-orders';
export type { SplitMode, SplitReport, PrepareMeshOptions, PreparedMesh } from './core/split/index';
export { prepareMesh } from './core/split/index';
export { SPLIT_MODES, parseSplitMode } from './core/prepared-model';
export type { RasterNeutralGeometry, SplitPieces } from './core/split/piece-clip';
export { PIECE_CLIP_FLOATS, pieceClipPlanes, pieceKeeps, pieceOrderInput, pieceVertexStream, rasterNeutralGeometry, splitPiecesGeometry } from './core/split/piece-clip';
export type { ChosenPieceKeys, PieceKeyInput, PieceKeyOptions, PieceKeyReport, PieceOrderKeys } from './core/split/piece-keys';
export { PACKED_PIECE_CLIP_FLOATS, packPieceClipPlanes, unpackPieceClipPlanes } from './core/split/piece-clip-pack';

// The per-frame plan
export type { Pass, PlanInput, PlanOptions } from './core/plan';
export { ALL_CULLING, NO_CULLING, PassPlan, planPasses } from './core/plan';
export type { OctosortPlanInput, OutsideLookup } from './core/octosort-plan';
export { ALL_OUTSIDE_RESIDENT, isPlainPlan, planOctosort } from './core/octosort-plan';
export { OutsideOrderCache } from './core/outside-order-cache';
export { ObjectView } from './core/object-view';
export { windowToRayMatrix } from './core/ray-matrix';
export type { DepthRange } from './core/frustum';

// Sorting
export type { SortDirection } from './core/sort/radix';
export { NaNKeyError, RadixSorter, radixSortFloat32 } from './core/sort/radix';

// Ground truth and metrics
export type { ReferenceInput, ReferenceObject, SubmissionOrder } from './core/reference/render';
export { renderInOrder, renderReference } from './core/reference/render';
export type { RgbaImage } from './core/image';
export { createImage } from './core/image';
export type { ImageError } from './core/metrics';
export { compareImages, coverageMask, errorHeatmap } from './core/metrics';

// The page's side of octosort/worker
export type { WorkerBuildOptions, WorkerLike, WorkerSceneOptions } from './worker/client';
export { OctosortWorker, OctosortWorkerError } from './worker/client';

// Scene-scale octosort: one partition of a whole static scene (exact order across objects)
export type { SceneBuildStage, SceneCell, SceneInputLimits, ScenePartSplit, ScenePieceLayout, SceneSourceMesh, SceneTree, SceneTreeNodes, SceneTreeObject, SceneTreeOptions, SceneTreeReport, ScenePlanInput, SplitRule } from './core/scene-tree/index';
export { buildSceneTree, checkSceneObjects, DEFAULT_BALANCE_WEIGHT, DEFAULT_LEAF_TRIANGLES, DEFAULT_MIN_SIDE, DEFAULT_PART_SPLIT, defaultLeafTriangles, PART_SPLIT_SETTINGS, planScene, SceneTreeInputError, sceneTreeBuildBytes, sceneTreeTransferables, ScenePlan, SCENE_CELL_ORDERS, sceneOrderIndices, scenePassOffset, scenePieceClipPlanes, scenePieceLayout, scenePieceOrderIndices } from './core/scene-tree/index';
export { drawnSceneTree, drawsWholeCell, eyeInsideBounds, neededSceneTree, sceneObjectsBounds, sceneTreeOptionsOf, WHOLE_SCENE_LEAF, wholeSceneTreeOptions, wholeSceneTreeOptionsOf, type SceneTreeKind } from './core/scene-tree/index';
