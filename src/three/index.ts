/**
 * octosort/three: exact transparency for static three.js meshes (WebGLRenderer, three as a
 * peer dependency, tested with r187). `await octosort(mesh)` turns a Mesh with a transparent
 * material into one whose triangles are drawn back to front from every camera; `dispose()`
 * gives the mesh back. See OctosortMesh for how it draws through three's public API.
 * @packageDocumentation
 * @module octosort/three
 */
export { OctosortMesh, octosort } from './octosort-mesh';
export type { OctosortFrameInfo, OctosortThreeOptions } from './octosort-mesh';
export { OctosortThreeError } from './errors';
export { OctosortGLTFPlugin, octosortGLTFPlugin } from './gltf-plugin';
export type { OctosortGLTFPluginOptions, OctosortGLTFResult } from './gltf-plugin';
export { MAX_SCENE_MESHES, OctosortScene, octosortScene } from './octosort-scene';
export type { OctosortSceneFrameInfo, OctosortSceneOptions } from './octosort-scene';
