import { emptyCounters, type FrameCounters } from '../../core/counters';
import { ObjectMatrices } from '../../core/object-matrices';
import type { WebGpuContext } from '../device';
import { DrawUniforms } from '../draw-uniforms';
import type { WebGpuMesh } from '../mesh';
import { DEFAULT_TARGET_FORMAT, meshPipeline, overTarget } from '../pipelines';
import shadeWgsl from '../shaders/shade.wgsl?raw';
import unsortedWgsl from '../shaders/unsorted.wgsl?raw';
import type { Frame, WebGpuMethod, WebGpuMethodDescriptor, WebGpuObject, WebGpuTarget } from '../types';

/** Source of the plain shaded draw, shared with gpusort and octosort's single-pass objects. */
export const UNSORTED_WGSL = `${shadeWgsl}\n${unsortedWgsl}`;

/** The plain pipeline and its draw uniforms, for the methods that draw some objects plainly. */
export function plainPipeline(device: GPUDevice, draws: DrawUniforms, label: string, format: GPUTextureFormat): GPURenderPipeline {
  const module = device.createShaderModule({ label: `${label}:plain`, code: UNSORTED_WGSL });
  return meshPipeline(device, `${label}:plain`, module, [draws.layout], format);
}

/**
 * WebGPU method `none`: every object drawn once in its stored order, one drawIndexed each,
 * blending over, no depth test. The unit of every WebGPU speed ratio.
 */
export class WebGpuUnsortedMethod implements WebGpuMethod {
  readonly id = 'none';
  private readonly draws: DrawUniforms;
  private readonly pipeline: GPURenderPipeline;
  private readonly matrices = new ObjectMatrices();

  constructor(private readonly ctx: WebGpuContext, format: GPUTextureFormat = DEFAULT_TARGET_FORMAT) {
    this.draws = new DrawUniforms(ctx.device, 'none');
    this.pipeline = plainPipeline(ctx.device, this.draws, 'none', format);
  }

  get byteLength(): number {
    return this.draws.byteLength;
  }

  prepare(_mesh: WebGpuMesh): void {}

  release(_mesh: WebGpuMesh): void {}

  async render(frame: Frame, objects: readonly WebGpuObject[], target: WebGpuTarget): Promise<FrameCounters> {
    const device = this.ctx.device;
    const counters = emptyCounters();
    this.draws.begin();
    const offsets = objects.map((o) => this.draws.push(frame, this.matrices.updateFor(frame, o), target));
    const group = this.draws.upload();
    const encoder = device.createCommandEncoder({ label: 'none' });
    const pass = overTarget(encoder, target.view, 'none');
    pass.setPipeline(this.pipeline);
    objects.forEach((o, i) => {
      pass.setBindGroup(0, group, [offsets[i]]);
      o.mesh.setVertexBuffers(pass);
      pass.setIndexBuffer(o.mesh.indices, 'uint32');
      pass.drawIndexed(o.mesh.triangleCount * 3);
      counters.drawCalls++;
      counters.triangles += o.mesh.triangleCount;
    });
    pass.end();
    device.queue.submit([encoder.finish()]);
    counters.passes = 1;
    return counters;
  }

  destroy(): void {
    this.draws.destroy();
  }
}

export const webGpuNoneMethod: WebGpuMethodDescriptor = {
  id: 'none',
  label: 'No sorting (unsorted draw), WebGPU',
  description: 'Each object once in stored order: the baseline for every WebGPU ratio.',
  create: (ctx, options) => new WebGpuUnsortedMethod(ctx, targetFormat(options)),
};

/** The `format` method option (the target's colour format), default rgba8unorm. */
export function targetFormat(options: Record<string, unknown> = {}): GPUTextureFormat {
  return (options.format as GPUTextureFormat | undefined) ?? DEFAULT_TARGET_FORMAT;
}
