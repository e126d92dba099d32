import { emptyCounters, type FrameCounters } from '../core/counters';
import type { Capabilities, GlContext } from '../gl/context';
import { Framebuffer, formats } from '../gl/framebuffer';
import type { GpuMesh } from '../gl/gpu-mesh';
import { Program } from '../gl/program';
import { applyPassState, type PassState } from '../gl/state';
import shadeGlsl from '../gl/shaders/shade.glsl?raw';
import unsortedVert from '../gl/shaders/unsorted.vert?raw';
import accumulateFrag from '../gl/shaders/wboit-accumulate.frag?raw';
import shadeFragmentGlsl from '../gl/shaders/shade-fragment.glsl?raw';
import { drawObjects, ObjectUniforms } from './object-uniforms';
import { layoutDefines, WboitComposite, type WboitLayout } from './wboit-composite';
import type { Frame, MethodDescriptor, MethodOptions, RenderObject, RenderTarget, TransparencyMethod } from './types';

/**
 * Method `wboit` (report 5.3): weighted blended order-independent transparency (McGuire &
 * Bavoil 2013, weight from McGuire 2015). One geometry pass accumulates into two half-float
 * targets with commutative blending, so triangle order does not matter; one full-screen pass
 * resolves them onto the target. An approximation: coverage is exact, colour is a weighted
 * average of the layers (see wboit-accumulate.frag for the weight and its saturation).
 *
 * Targets, 10 bytes per pixel in both layouts (both attachments half float):
 *   attachment 0  RGBA16F  8 B  sum(w*C).rgb, and sum(w*alpha) or the revealage in .a
 *   attachment 1  R16F     2 B  the revealage prod(1 - alpha), or sum(w*alpha)
 * R16F rather than R8 for the revealage: it is a product of up to hundreds of factors, and
 * UNORM8 would round every factor's result to 1/255 (the error grows with depth complexity);
 * and in the 'separate' layout the same attachment holds sum(w*alpha), up to 3e2 per layer,
 * which UNORM cannot store at all. One target layout for both paths keeps them comparable.
 *
 * Blend paths (option `blend`):
 *   'indexed'   OES_draw_buffers_indexed, one blend function per attachment (the paper's form):
 *                 attachment 0: ONE, ONE                   -> accum += (w*C, w*alpha)
 *                 attachment 1: ZERO, ONE_MINUS_SRC_COLOR  -> revealage *= (1 - alpha)
 *   'separate'  plain WebGL2, which has one blend function for all attachments. The paper's
 *               refactoring exchanges the revealage and sum(w*alpha), so one
 *               blendFuncSeparate(ONE, ONE, ZERO, ONE_MINUS_SRC_ALPHA) serves both:
 *                 attachment 0: rgb  = src.rgb + dst.rgb                (src.rgb = w*C)
 *                               a    = 0 * src.a + (1 - src.a) * dst.a  (src.a = alpha)
 *                                    -> dst.a = prod(1 - alpha), the revealage
 *                 attachment 1: r    = src.r + dst.r                    (src.r = w*alpha)
 *                                    -> sum(w*alpha); R16F has no alpha for the alpha factors
 *               Both paths compute the same sums with the same half-float precision, so
 *               they give the same image.
 *   'auto'      'indexed' when the extension exists, else 'separate'.
 */
export type WboitBlendOption = 'auto' | WboitLayout;

export interface WboitOptions {
  blend: WboitBlendOption;
}

const BLEND_OPTIONS: readonly WboitBlendOption[] = ['auto', 'indexed', 'separate'];

export function parseWboitOptions(options: MethodOptions = {}): WboitOptions {
  for (const key of Object.keys(options)) {
    if (key !== 'blend') throw new Error(`wboit: unknown option '${key}' (known: blend)`);
  }
  const blend = options.blend ?? 'auto';
  if (typeof blend !== 'string' || !BLEND_OPTIONS.includes(blend as WboitBlendOption)) {
    throw new Error(`wboit: option blend must be one of ${BLEND_OPTIONS.join(', ')} (got ${String(blend)})`);
  }
  return { blend: blend as WboitBlendOption };
}

/** The blend path that runs for `requested` with these capabilities; throws when impossible. */
export function resolveBlendPath(requested: WboitBlendOption, caps: Capabilities): WboitLayout {
  if (requested === 'separate') return 'separate';
  if (caps.drawBuffersIndexed) return 'indexed';
  if (requested === 'indexed') throw new Error("wboit: blend 'indexed' needs OES_draw_buffers_indexed, which this context lacks (use 'separate' or 'auto')");
  return 'separate';
}

/** Clear values of the two attachments: "no fragment yet" in each layout. */
const CLEAR: Record<WboitLayout, [Float32Array, Float32Array]> = {
  // accum = 0 (sums), revealage = 1 (empty product)
  indexed: [new Float32Array([0, 0, 0, 0]), new Float32Array([1, 0, 0, 0])],
  // accum.rgb = 0, accum.a = revealage = 1; sum(w*alpha) = 0
  separate: [new Float32Array([0, 0, 0, 1]), new Float32Array([0, 0, 0, 0])],
};

export class WboitMethod implements TransparencyMethod {
  readonly id = 'wboit';
  readonly blendPath: WboitLayout;
  private readonly program: Program;
  private readonly composite: WboitComposite;
  private readonly targets: Framebuffer;
  private readonly uniforms = new ObjectUniforms();
  private disposed = false;

  constructor(private readonly ctx: GlContext, options: WboitOptions = { blend: 'auto' }) {
    const reason = wboitUnavailableReason(ctx.caps);
    if (reason) throw new Error(`wboit: ${reason}`);
    this.blendPath = resolveBlendPath(options.blend, ctx.caps);
    const f = formats(ctx.gl);
    this.targets = new Framebuffer(ctx, `wboit:targets:${this.blendPath}`, { colors: [f.rgba16f, f.r16f], depth: null });
    this.program = new Program(ctx, `wboit:accumulate:${this.blendPath}`, {
      vertex: `${shadeGlsl}\n${unsortedVert}`,
      fragment: `${shadeFragmentGlsl}\n${accumulateFrag}`,
      defines: layoutDefines(this.blendPath),
    });
    this.composite = new WboitComposite(ctx, this.blendPath);
  }

  /** Target bytes (10 per pixel); 0 once disposed. */
  get byteLength(): number {
    return this.disposed ? 0 : this.targets.byteLength;
  }

  prepare(_mesh: GpuMesh): void {}

  release(_mesh: GpuMesh): void {}

  resize(width: number, height: number): void {
    this.targets.resize(Math.max(1, width), Math.max(1, height));
  }

  render(frame: Frame, objects: readonly RenderObject[], target: RenderTarget): FrameCounters {
    if (this.disposed) throw new Error('wboit: render after dispose');
    const gl = this.ctx.gl;
    const counters = emptyCounters();
    // The composite reads the targets 1:1 by pixel, so they must match the target's size;
    // resize() is a no-op when they already do.
    this.resize(target.width, target.height);

    // Pass 1: accumulate every object into the two targets, depth test off (transparent
    // geometry only: nothing occludes), both faces.
    this.targets.bind();
    applyPassState(gl, this.accumulateState(gl));
    const [clear0, clear1] = CLEAR[this.blendPath];
    gl.clearBufferfv(gl.COLOR, 0, clear0);
    gl.clearBufferfv(gl.COLOR, 1, clear1);
    if (this.blendPath === 'indexed') this.applyIndexedBlend(gl);
    this.program.use();
    drawObjects(gl, this.program, this.uniforms, frame, objects, counters);
    counters.passes = 1;

    // Pass 2: resolve onto the target. Its applyPassState (non-indexed blendFuncSeparate)
    // also resets attachment 1's indexed blend function, so nothing leaks to later passes.
    counters.drawCalls += this.composite.draw(target, this.targets.colors[0], this.targets.colors[1]);
    counters.extra = { blend: this.blendPath };
    return counters;
  }

  /**
   * The whole state of the accumulate pass. In the 'indexed' path this sets attachment 0's
   * function (ONE, ONE) for all attachments; applyIndexedBlend then overrides attachment 1.
   */
  private accumulateState(gl: WebGL2RenderingContext): PassState {
    const blend =
      this.blendPath === 'indexed'
        ? { src: gl.ONE, dst: gl.ONE }
        : { src: gl.ONE, dst: gl.ONE, srcAlpha: gl.ZERO, dstAlpha: gl.ONE_MINUS_SRC_ALPHA };
    return { blend, depthTest: null, cullFace: null };
  }

  private applyIndexedBlend(gl: WebGL2RenderingContext): void {
    // Read the extension object now, not at construction: context restore replaces it.
    const ext = this.ctx.ext.drawBuffersIndexed;
    if (!ext) throw new Error("wboit: blend path 'indexed' but OES_draw_buffers_indexed is gone (context restored without it)");
    ext.blendEquationSeparateiOES(1, gl.FUNC_ADD, gl.FUNC_ADD);
    ext.blendFuncSeparateiOES(1, gl.ZERO, gl.ONE_MINUS_SRC_COLOR, gl.ZERO, gl.ONE_MINUS_SRC_COLOR);
  }

  dispose(): void {
    if (this.disposed) return;
    this.disposed = true;
    this.composite.dispose();
    this.program.dispose();
    this.targets.dispose();
  }
}

/** Why wboit cannot run here, or null. */
export function wboitUnavailableReason(caps: Capabilities): string | null {
  if (!caps.colorBufferFloat) {
    return 'needs EXT_color_buffer_float: the accumulation (RGBA16F) and revealage (R16F) targets are half-float render targets';
  }
  return null;
}

export const wboitMethod: MethodDescriptor = {
  id: 'wboit',
  label: 'Weighted blended OIT (McGuire & Bavoil)',
  description:
    'One unordered geometry pass into half-float accumulation and revealage targets, then a full-screen composite: order-independent and cheap, but colours are a weighted average (an approximation).',
  unavailableReason: wboitUnavailableReason,
  create: (ctx, options) => new WboitMethod(ctx, parseWboitOptions(options)),
};
