import { emptyCounters, type FrameCounters } from '../core/counters';
import type { Capabilities, GlContext } from '../gl/context';
import { Framebuffer, formats } from '../gl/framebuffer';
import type { GpuMesh } from '../gl/gpu-mesh';
import { Program } from '../gl/program';
import { TexelProbe, type ProbeResult } from '../gl/query';
import { applyPassState, premultipliedOver } from '../gl/state';
import dualFrag from '../gl/shaders/dualpeel.frag?raw';
import shadeFragmentGlsl from '../gl/shaders/shade-fragment.glsl?raw';
import compositeFrag from '../gl/shaders/dualpeel-composite.frag?raw';
import copyFrag from '../gl/shaders/peel-copy.frag?raw';
import { bindSampler, FullscreenTriangle, fullscreenProgram, TextureBlit, unbindSamplers } from './fullscreen';
import { drawObjects, ObjectUniforms } from './object-uniforms';
import { intOption, PEEL_VERTEX } from './peel';
import type { Frame, MethodDescriptor, MethodOptions, RenderObject, RenderTarget, TransparencyMethod } from './types';

/** Peel passes at most in 'converge' mode: 2 layers each, so the same 128 layers as `peel`. */
export const DUALPEEL_MAX_PASSES = 64;

export interface DualPeelOptions {
  /** 'converge': peel until nothing is left (at most 64 peel passes); a number: exactly that many. */
  passes: 'converge' | number;
}

export function parseDualPeelOptions(options: MethodOptions): DualPeelOptions {
  const raw = options.passes ?? 'converge';
  if (raw === 'converge') return { passes: 'converge' };
  return { passes: intOption(options, 'passes', 0, 1, DUALPEEL_MAX_PASSES) };
}

// Clear values per attachment. (-1, -1) is the MAX-neutral min/max: near = 1 > far = -1,
// "nothing here"; any fragment's (-z, z) with z in [0, 1] is >= it in both channels.
const EMPTY_MIN_MAX = [-1, -1, 0, 0];
const ZERO = [0, 0, 0, 0];

/**
 * Method `dualpeel`: dual depth peeling (Bavoil & Myers 2008). Each peel pass removes the
 * nearest and the farthest remaining layer at every pixel, so N layers take N/2 peel passes
 * plus the initial min/max pass: ceil(N/2) + 1 geometry passes.
 *
 * Targets (bytes per pixel; 80 in all):
 *   pass[0], pass[1]  ping-pong, three attachments each, all blended with MAX:
 *                       0 RG32F   (-near, far) still to peel (8)
 *                       1 RGBA32F front accumulation, premultiplied, under (16)
 *                       2 RGBA16F this pass's back layer (8)
 *   back              RGBA32F back accumulation, premultiplied, over (16)
 *   probe             RGBA8 at 1/16 x 1/16 (~0.016)
 * 32-bit floats where values accumulate across passes (the front is rewritten once per pass,
 * the back blended once per pass: up to 64 roundings each); half floats where a value is one
 * fragment's colour. RG32F with MAX blending needs EXT_float_blend (32-bit float blending)
 * on top of EXT_color_buffer_float, hence the availability rule.
 *
 * Frame: init pass (min/max of everything), then per peel pass: geometry into pass[k % 2]
 * reading pass[(k + 1) % 2]; a full-screen pass blending this pass's back layer over the back
 * accumulation (ONE, ONE_MINUS_SRC_ALPHA: back layers arrive far to near); in 'converge'
 * mode a probe readback of the new min/max ("is anything left? two distinct depths?"). Last,
 * final = front + (1 - front.a) * back, blended over the target.
 *
 * Counters: passes = geometry passes (init included); drawCalls = objects x passes + one
 * back blend per peel pass + probes + the composite; extra = { layers, passes (peel passes),
 * converged }. In 'converge' mode `layers` is exact: the most layers at any pixel (the probe
 * says, before each peel pass, whether it removes two layers somewhere or only the middle
 * one). With a fixed number of passes there is no per-pass readback (the fast path, as
 * Babylon's passCount), `layers` is the capacity 2 x passes, and one probe at the end tells
 * whether anything was left unpeeled (`converged`).
 */
export class DualPeelMethod implements TransparencyMethod {
  readonly id = 'dualpeel';
  readonly options: DualPeelOptions;
  private readonly geometry: Program;
  private readonly copy: TextureBlit;
  private readonly composite: Program;
  private readonly fullscreen: FullscreenTriangle;
  private readonly probe: TexelProbe;
  private readonly pass: [Framebuffer, Framebuffer];
  private readonly back: Framebuffer;
  private readonly uniforms = new ObjectUniforms();
  private disposed = false;

  constructor(private readonly ctx: GlContext, options: MethodOptions = {}) {
    this.options = parseDualPeelOptions(options);
    const f = formats(ctx.gl);
    this.geometry = new Program(ctx, 'dualpeel:peel', { vertex: PEEL_VERTEX, fragment: `${shadeFragmentGlsl}\n${dualFrag}` });
    this.copy = new TextureBlit(ctx, 'dualpeel:back-blend', copyFrag);
    this.composite = fullscreenProgram(ctx, 'dualpeel:composite', compositeFrag);
    this.fullscreen = new FullscreenTriangle(ctx, 'dualpeel:fullscreen');
    this.probe = new TexelProbe(ctx, 'dualpeel:probe', 'minmax', this.fullscreen);
    this.pass = [0, 1].map((i) => new Framebuffer(ctx, `dualpeel:pass${i}`, { colors: [f.rg32f, f.rgba32f, f.rgba16f] })) as [Framebuffer, Framebuffer];
    this.back = new Framebuffer(ctx, 'dualpeel:back', { colors: [f.rgba32f] });
  }

  get byteLength(): number {
    return this.pass[0].byteLength + this.pass[1].byteLength + this.back.byteLength + this.probe.byteLength;
  }

  prepare(_mesh: GpuMesh): void {}

  release(_mesh: GpuMesh): void {}

  resize(width: number, height: number): void {
    for (const p of this.pass) p.resize(width, height);
    this.back.resize(width, height);
    this.probe.resize(width, height);
  }

  render(frame: Frame, objects: readonly RenderObject[], target: RenderTarget): FrameCounters {
    const gl = this.ctx.gl;
    const counters = emptyCounters();
    const converge = this.options.passes === 'converge';
    const maxPasses = converge ? DUALPEEL_MAX_PASSES : (this.options.passes as number);
    this.back.bind();
    applyPassState(gl, { blend: null, depthTest: null, cullFace: null });
    gl.clearBufferfv(gl.COLOR, 0, ZERO);

    this.geometryPass(frame, objects, 0, true, counters);
    let left: ProbeResult = converge ? this.probe.test(this.pass[0].colors[0], counters) : { any: true, anyDistinct: true };
    let peelPasses = 0;
    let layers = 0;
    while (left.any && peelPasses < maxPasses) {
      peelPasses++;
      layers += left.anyDistinct ? 2 : 1;
      this.geometryPass(frame, objects, peelPasses, false, counters);
      this.blendBack(this.pass[peelPasses % 2], counters);
      if (converge) left = this.probe.test(this.pass[peelPasses % 2].colors[0], counters);
    }
    if (!converge) left = this.probe.test(this.pass[peelPasses % 2].colors[0], counters);

    gl.bindFramebuffer(gl.FRAMEBUFFER, target.framebuffer);
    gl.viewport(0, 0, target.width, target.height);
    applyPassState(gl, premultipliedOver(gl));
    this.composite.use();
    bindSampler(this.composite, 'uFront', 0, this.pass[peelPasses % 2].colors[1]);
    bindSampler(this.composite, 'uBack', 1, this.back.colors[0]);
    this.fullscreen.draw(counters);
    unbindSamplers(gl, 2);
    counters.extra = { layers: converge ? layers : 2 * peelPasses, passes: peelPasses, converged: !left.any };
    return counters;
  }

  /** The init pass (k = 0) or peel pass k: writes pass[k % 2], reads pass[(k + 1) % 2]. */
  private geometryPass(frame: Frame, objects: readonly RenderObject[], k: number, init: boolean, counters: FrameCounters): void {
    const gl = this.ctx.gl;
    const out = this.pass[k % 2];
    const prev = this.pass[(k + 1) % 2];
    out.bind();
    // MAX for every draw buffer (factors are ignored by MAX). State first: clears obey masks.
    applyPassState(gl, { blend: { src: gl.ONE, dst: gl.ONE, equation: gl.MAX }, depthTest: null, cullFace: null });
    gl.clearBufferfv(gl.COLOR, 0, EMPTY_MIN_MAX);
    gl.clearBufferfv(gl.COLOR, 1, ZERO);
    gl.clearBufferfv(gl.COLOR, 2, ZERO);
    this.geometry.use();
    bindSampler(this.geometry, 'uDepth', 0, prev.colors[0]);
    bindSampler(this.geometry, 'uFront', 1, prev.colors[1]);
    this.geometry.int('uInit', init ? 1 : 0);
    drawObjects(gl, this.geometry, this.uniforms, frame, objects, counters);
    unbindSamplers(gl, 2);
    counters.passes++;
  }

  /** Blends one pass's back layer over the back layers peeled before it (all farther). */
  private blendBack(pass: Framebuffer, counters: FrameCounters): void {
    const gl = this.ctx.gl;
    this.back.bind();
    this.copy.draw(pass.colors[2], premultipliedOver(gl), counters);
  }

  dispose(): void {
    if (this.disposed) return;
    this.disposed = true;
    this.geometry.dispose();
    this.copy.dispose();
    this.composite.dispose();
    this.probe.dispose();
    this.fullscreen.dispose();
    for (const p of this.pass) p.dispose();
    this.back.dispose();
  }
}

export function dualPeelUnavailableReason(caps: Capabilities): string | null {
  const missing = [caps.colorBufferFloat ? null : 'EXT_color_buffer_float', caps.floatBlend ? null : 'EXT_float_blend'].filter(Boolean);
  if (missing.length === 0) return null;
  return `needs ${missing.join(' and ')}: dual peeling MAX-blends (-depth, depth) into an RG32F target (32-bit float rendering and blending)`;
}

export const dualPeelMethod: MethodDescriptor = {
  id: 'dualpeel',
  label: 'Dual depth peeling',
  description: "Dual depth peeling: nearest and farthest layer per pass, until none is left or a fixed pass count (Babylon's default is 5).",
  unavailableReason: dualPeelUnavailableReason,
  create: (ctx, options) => new DualPeelMethod(ctx, options),
};
