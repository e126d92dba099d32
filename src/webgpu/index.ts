/**
 * octosort/webgpu: the WebGPU renderer (see the README's WebGPU section).
 * @packageDocumentation
 * @module octosort/webgpu
 */
// octosort/webgpu: the WebGPU renderer. A device layer (WebGpuContext), meshes and scenes on
// a device, the methods (none, octosort, gpusort, abuffer) behind one interface, a frame
// helper, and the project's GPU radix sort. Types need @webgpu/types (gpu-types.d.ts).
/// <reference path="./gpu-types.d.ts" />
export {
  WebGpuContext,
  WebGpuError,
  webGpuUnavailableReason,
  OPTIONAL_FEATURES,
  type WebGpuCaps,
  type WebGpuContextOptions,
  type OptionalFeature,
  type FeatureFallback,
  type DeviceLoss,
} from './device';
export { WebGpuMesh, MESH_VERTEX_BUFFERS } from './mesh';
export { WebGpuScene } from './scene';
export type { WebGpuMethod, WebGpuMethodDescriptor, WebGpuObject, WebGpuTarget, Frame, MethodOptions } from './types';
export { WEBGPU_METHODS, createWebGpuMethod } from './registry';
export { WebGpuUnsortedMethod, webGpuNoneMethod } from './methods/none';
export { WebGpuOctosortMethod, webGpuOctosortMethod } from './methods/octosort';
export { WebGpuSceneOctosortMethod } from './methods/octosort-scene';
export { WebGpuSortMethod, webGpuSortMethod } from './methods/gpusort';
export { WebGpuABufferMethod, webGpuABufferMethod, parseABufferOptions, NODE_BYTES, ABUFFER_MAX_LAYERS, type ABufferOptions } from './methods/abuffer';
export { renderWebGpuScene, createTarget, readTarget } from './render-scene';
export { RadixSorter, RADIX_BLOCK } from './radix-sort';
