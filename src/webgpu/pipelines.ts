import { MESH_VERTEX_BUFFERS } from './mesh';

/** The colour format the methods render to unless told otherwise (matches WebGL2's RGBA8 canvas). */
export const DEFAULT_TARGET_FORMAT: GPUTextureFormat = 'rgba8unorm';

/** Premultiplied "over" (ONE, ONE_MINUS_SRC_ALPHA), the blend of every ordered method. */
export const PREMULTIPLIED_OVER: GPUBlendState = {
  color: { srcFactor: 'one', dstFactor: 'one-minus-src-alpha', operation: 'add' },
  alpha: { srcFactor: 'one', dstFactor: 'one-minus-src-alpha', operation: 'add' },
};

/**
 * Keeps lines marked `//#name ` in a WGSL source when flags[name] is true (the marker is
 * removed) and drops them otherwise. WGSL has no preprocessor, and an `enable` directive or a
 * builtin of an optional feature must not even appear where the feature is missing.
 */
export function specialise(source: string, flags: Record<string, boolean>): string {
  return source
    .split('\n')
    .flatMap((line) => {
      const m = /^(\s*)\/\/#(\w+) ?(.*)$/.exec(line);
      if (!m) return [line];
      return flags[m[2]] ? [m[1] + m[3]] : [];
    })
    .join('\n');
}

/** A mesh-drawing pipeline: depth test off, culling off, blending over the target. */
export function meshPipeline(
  device: GPUDevice,
  label: string,
  module: GPUShaderModule,
  layouts: GPUBindGroupLayout[],
  format: GPUTextureFormat,
  blend: GPUBlendState | undefined = PREMULTIPLIED_OVER,
  writeMask: GPUColorWriteFlags = GPUColorWrite.ALL,
  vertexBuffers: GPUVertexBufferLayout[] = MESH_VERTEX_BUFFERS,
): GPURenderPipeline {
  return device.createRenderPipeline({
    label,
    layout: device.createPipelineLayout({ label: `${label}:layout`, bindGroupLayouts: layouts }),
    vertex: { module, entryPoint: 'vs_main', buffers: vertexBuffers },
    fragment: { module, entryPoint: 'fs_main', targets: [{ format, blend, writeMask }] },
    primitive: { topology: 'triangle-list', cullMode: 'none' },
  });
}

/** A render pass that draws over what the target holds (the caller cleared it). */
export function overTarget(encoder: GPUCommandEncoder, view: GPUTextureView, label: string): GPURenderPassEncoder {
  return encoder.beginRenderPass({ label, colorAttachments: [{ view, loadOp: 'load', storeOp: 'store' }] });
}
