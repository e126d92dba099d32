/**
 * octosort/webgl: octosort for a raw WebGL2 app that draws its own meshes with its own
 * shaders. Build the orders (core `buildMeshOrders`, or `OctosortWorker` off the main thread),
 * make an {@link OctosortDrawer} for the mesh, include the two GLSL chunks in your shaders
 * (with `vertexPrelude` after `#version`), and each frame, with your program and vertex array
 * bound, call `drawer.planAndDraw(view)`. A mesh split by preprocessing can be drawn
 * raster-neutrally (coverage exactly the unsplit mesh's): see the piece chunks.
 * @packageDocumentation
 * @module octosort/webgl
 */
export { clipDistanceStateChanged } from './clip-distance-state';
export { OCTOSORT_FRAGMENT_CHUNK, OCTOSORT_UNIFORMS, OCTOSORT_VERTEX_CHUNK } from './chunks';
export type { DrawOptions, DrawView, OctosortDrawerOptions, OutsideSlotsOption } from './drawer';
export { DrawPlan, OctosortDrawer } from './drawer';
export { OCTOSORT_PIECE_FRAGMENT_CHUNK, OCTOSORT_PIECE_VERTEX_CHUNK, PIECE_VERTEX_LAYOUT, interleavePieceVertices } from './pieces';
export type { MultiDrawExtension, OctosortFeatureOptions, OctosortFeatures } from './features';
export { OctosortFeatureError, octosortFeatures } from './features';
export type { SceneDrawOptions, SceneDrawerOptions, SceneDrawView } from './scene-drawer';
export { SCENE_VERTEX_FLOATS, SceneDrawPlan, SceneDrawer, sceneVertexData } from './scene-drawer';
export { SCENE_PIECE_VERTEX_LAYOUT, scenePieceEdgeScales, scenePieceVertexData } from './scene-pieces';
