import { emptyCounters, type FrameCounters } from '../core/counters';
import type { GlContext } from '../gl/context';
import type { GpuMesh } from '../gl/gpu-mesh';
import { Program } from '../gl/program';
import { applyPassState, premultipliedOver } from '../gl/state';
import shadeGlsl from '../gl/shaders/shade.glsl?raw';
import unsortedVert from '../gl/shaders/unsorted.vert?raw';
import colorFrag from '../gl/shaders/color.frag?raw';
import shadeFragmentGlsl from '../gl/shaders/shade-fragment.glsl?raw';
import { bindTarget } from './mesh-indices';
import { drawObjects, ObjectUniforms } from './object-uniforms';
import type { Frame, MethodDescriptor, RenderObject, RenderTarget, TransparencyMethod } from './types';

/** Vertex source of the plain shaded draw, shared with `sort`. */
export const UNSORTED_PROGRAM = { vertex: `${shadeGlsl}\n${unsortedVert}`, fragment: `${shadeFragmentGlsl}\n${colorFrag}` };

/**
 * Method `none` (report 5.1): every object drawn once in its stored triangle order, blending
 * ONE, ONE_MINUS_SRC_ALPHA, depth test off. The unit every speed ratio is measured against.
 */
export class UnsortedMethod implements TransparencyMethod {
  readonly id = 'none';
  readonly byteLength = 0;
  private readonly program: Program;
  private readonly uniforms = new ObjectUniforms();

  constructor(private readonly ctx: GlContext) {
    this.program = new Program(ctx, 'none', UNSORTED_PROGRAM);
  }

  prepare(_mesh: GpuMesh): void {}

  release(_mesh: GpuMesh): void {}

  resize(_width: number, _height: number): void {}

  render(frame: Frame, objects: readonly RenderObject[], target: RenderTarget): FrameCounters {
    const gl = this.ctx.gl;
    const counters = emptyCounters();
    bindTarget(gl, target);
    applyPassState(gl, premultipliedOver(gl));
    this.program.use();
    drawObjects(gl, this.program, this.uniforms, frame, objects, counters);
    counters.passes = 1;
    return counters;
  }

  dispose(): void {
    this.program.dispose();
  }
}

export const noneMethod: MethodDescriptor = {
  id: 'none',
  label: 'No sorting (unsorted draw)',
  description: 'Draws each object once in stored order with depth test off: fast and wrong, the baseline for every ratio.',
  unavailableReason: () => null,
  create: (ctx) => new UnsortedMethod(ctx),
};
