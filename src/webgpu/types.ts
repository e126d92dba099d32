import type { FrameCounters } from '../core/counters';
import type { Mat4 } from '../core/vec';
import type { Frame, MethodOptions } from '../methods/types';
import type { WebGpuContext } from './device';
import type { WebGpuMesh } from './mesh';

export type { Frame, MethodOptions };

/** A placed mesh as the WebGPU methods draw it. */
export interface WebGpuObject {
  readonly name: string;
  readonly mesh: WebGpuMesh;
  readonly modelMatrix: Mat4;
}

/**
 * Where a method draws: a colour texture the caller cleared to the opaque background. Its
 * format is the methods' pipeline format (`rgba8unorm` by default; a canvas's preferred
 * format works too: pipelines are made per format).
 */
export interface WebGpuTarget {
  readonly texture: GPUTexture;
  readonly view: GPUTextureView;
  readonly width: number;
  readonly height: number;
  /**
   * true (default): the image is stored bottom row first, as WebGL framebuffers hold it, and
   * rasterised exactly as WebGL2 on the same device (shade.wgsl); readTarget returns it top
   * down. false: WebGPU's own top-down orientation, for a canvas that is presented.
   */
  readonly rowsBottomUp?: boolean;
}

/**
 * One transparency method on WebGPU, in the spirit of TransparencyMethod (DESIGN.md):
 * `render` composites the objects in the order given (already back to front at object
 * level) over the target, premultiplied "over", and submits its own command buffers, so a
 * method never depends on encoder state another left. It returns when its work is submitted
 * (and, for abuffer, once it has checked its node budget on the GPU timeline).
 */
export interface WebGpuMethod {
  readonly id: string;
  prepare(mesh: WebGpuMesh): void;
  release(mesh: WebGpuMesh): void;
  render(frame: Frame, objects: readonly WebGpuObject[], target: WebGpuTarget): Promise<FrameCounters>;
  /** GPU bytes the method holds beyond the shared meshes. */
  readonly byteLength: number;
  /** Idempotent. */
  destroy(): void;
}

export interface WebGpuMethodDescriptor {
  readonly id: string;
  readonly label: string;
  readonly description: string;
  create(ctx: WebGpuContext, options?: MethodOptions): WebGpuMethod;
}
