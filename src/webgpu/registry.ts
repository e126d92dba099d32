import { webGpuNoneMethod } from './methods/none';
import { webGpuOctosortMethod } from './methods/octosort';
import { webGpuABufferMethod } from './methods/abuffer';
import { webGpuSortMethod } from './methods/gpusort';
import type { WebGpuContext } from './device';
import type { MethodOptions, WebGpuMethod, WebGpuMethodDescriptor } from './types';

/** The WebGPU methods, in menu order. */
export const WEBGPU_METHODS: readonly WebGpuMethodDescriptor[] = [webGpuNoneMethod, webGpuOctosortMethod, webGpuSortMethod, webGpuABufferMethod];

export function createWebGpuMethod(id: string, ctx: WebGpuContext, options?: MethodOptions): WebGpuMethod {
  const d = WEBGPU_METHODS.find((m) => m.id === id);
  if (!d) throw new Error(`unknown WebGPU method '${id}' (known: ${WEBGPU_METHODS.map((m) => m.id).join(', ')})`);
  return d.create(ctx, options);
}
