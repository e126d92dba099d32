import { emptyCounters, type FrameCounters } from '../core/counters';
import type { Capabilities, GlContext } from '../gl/context';
import { Framebuffer, formats, type AttachmentSpec } from '../gl/framebuffer';
import type { GpuMesh } from '../gl/gpu-mesh';
import { Program } from '../gl/program';
import { TexelProbe } from '../gl/query';
import { applyPassState, premultipliedOver } from '../gl/state';
import shadeGlsl from '../gl/shaders/shade.glsl?raw';
import peelVert from '../gl/shaders/peel.vert?raw';
import peelFrag from '../gl/shaders/peel.frag?raw';
import copyFrag from '../gl/shaders/peel-copy.frag?raw';
import { bindSampler, FullscreenTriangle, TextureBlit, unbindSamplers } from './fullscreen';
import { drawObjects, ObjectUniforms, setShadingUniforms } from './object-uniforms';
import { TriangleSoups } from './triangle-soup';
import type { Frame, MethodDescriptor, MethodOptions, RenderObject, RenderTarget, TransparencyMethod } from './types';

/** Vertex source of both peeling methods' geometry passes (shared shading + invariant position). */
export const PEEL_VERTEX = `${shadeGlsl}\n${peelVert}`;

export const PEEL_DEFAULT_MAX_LAYERS = 128;

export type AccumulationFormat = 'rgba16f' | 'rgba32f';

/** What peel does with fragments at exactly equal depth on a pixel (see peel.frag). */
export type TieMode = 'keep' | 'merge';

export interface PeelOptions {
  /** Layers peeled at most per frame; hitting it is reported as `extra.capped`. */
  maxLayers: number;
  /** Format of the front-to-back accumulation target ('auto' resolves with the caps). */
  accumulation: AccumulationFormat;
  /** 'keep' (default): every fragment is a layer; 'merge': equal depths count once (classic). */
  ties: TieMode;
}

/** Reads an integer option that may arrive as a number or a numeric string (CLI). */
export function intOption(options: MethodOptions, key: string, fallback: number, min: number, max: number): number {
  const raw = options[key];
  if (raw === undefined) return fallback;
  const n = typeof raw === 'string' ? Number(raw) : raw;
  if (typeof n !== 'number' || !Number.isInteger(n) || n < min || n > max) {
    throw new Error(`option ${key}=${String(raw)}: expected an integer in ${min}..${max}`);
  }
  return n;
}

/**
 * Precision decision. A layer's own colour is one fragment, stored in RGBA16F: half floats
 * keep 11 significant bits, an error under 0.13/255 that the under-blend then weights by
 * transmittance, so it never adds up past that. The accumulation is different: it is rounded
 * once per layer, up to 128 times, so it is RGBA32F when EXT_float_blend allows blending
 * into it; without that extension it falls back to RGBA16F, where the rounding can reach
 * about 1/255 at low alpha and many layers (measured within 1/255 on 100 layers at alpha
 * 0.05 by the browser test). RGBA8 is never used: it rounds every layer to 1/255 and could
 * be 60/255 off after 128 layers, which is no ground truth; without EXT_color_buffer_float
 * the method is unavailable instead.
 */
export function parsePeelOptions(options: MethodOptions, caps: Capabilities): PeelOptions {
  const maxLayers = intOption(options, 'maxLayers', PEEL_DEFAULT_MAX_LAYERS, 1, 1024);
  const acc = String(options.accumulation ?? 'auto');
  if (acc !== 'auto' && acc !== 'rgba16f' && acc !== 'rgba32f') throw new Error(`option accumulation=${acc}: expected auto, rgba16f or rgba32f`);
  if (acc === 'rgba32f' && !caps.floatBlend) throw new Error('option accumulation=rgba32f needs EXT_float_blend (blending into RGBA32F)');
  const accumulation: AccumulationFormat = acc === 'auto' ? (caps.floatBlend ? 'rgba32f' : 'rgba16f') : acc;
  const ties = String(options.ties ?? 'keep');
  if (ties !== 'keep' && ties !== 'merge') throw new Error(`option ties=${ties}: expected keep or merge`);
  return { maxLayers, accumulation, ties };
}

/**
 * Method `peel`: front-to-back depth peeling (Everitt 2001), the exact per-fragment ground
 * truth, intersecting triangles and overlapping objects included: every layer pass draws all
 * objects of the frame together, so the object order given to render() does not matter.
 *
 * Targets (bytes per pixel, RGBA32F accumulation; 48 in all, 40 with ties=merge):
 *   layer[0], layer[1]  RGBA16F colour (8) + R32UI triangle index (4, ties=keep only) +
 *                       DEPTH_COMPONENT32F texture (4), ping-pong: a pass writes one while
 *                       its fragment shader reads the other's depth and triangle index.
 *   accum               RGBA32F (16) or RGBA16F (8): premultiplied colour, front to back.
 *   probe               RGBA8 at 1/16 x 1/16 (~0.016).
 * Per layer: a geometry pass (depth LESS into a fresh depth buffer, discarding everything at
 * or in front of the previous layer), a probe readback ("did any fragment survive?"; see
 * src/gl/query.ts for why not an occlusion query), and a full-screen pass that blends the
 * layer UNDER the accumulation: dst.rgb += (1 - dst.a) src.rgb, dst.a += (1 - dst.a) src.a,
 * i.e. blendFuncSeparate(ONE_MINUS_DST_ALPHA, ONE, ONE_MINUS_DST_ALPHA, ONE). The first pass
 * that finds nothing ends the loop; a full-screen pass then puts the accumulation over the
 * target (ONE, ONE_MINUS_SRC_ALPHA).
 *
 * Counters: passes = geometry passes, the final empty one included (so N layers take N + 1
 * unless capped); drawCalls = objects x passes + one probe per pass + one under-blend per
 * layer + the composite; extra = { layers, capped }. `capped` means maxLayers layers were
 * peeled and more may exist (the cap stops before the pass that would tell).
 *
 * Equal depths (ties=keep, the default): classic depth peeling counts fragments at exactly
 * equal depth on a pixel once. That is not rare: where a surface folds over at its silhouette,
 * its two sheets meet at float32 depths that are often bit-equal on the pixels next to the
 * fold, and the CPU reference (float64 depths) keeps both. So peel orders fragments by
 * (depth, triangle index in the frame), each one its own layer (peel.frag). The index needs a
 * triangle identity in the shader, which WebGL2 lacks in indexed draws, so peel draws every
 * mesh as a triangle soup (src/methods/triangle-soup.ts: 72 bytes per triangle, reported in
 * byteLength). ties=merge is the classic algorithm, indexed, for comparison.
 * Known limit: fragments at depth exactly 1.0 (the far plane) never pass the depth test
 * against the cleared buffer.
 */
export class DepthPeelMethod implements TransparencyMethod {
  readonly id = 'peel';
  readonly options: PeelOptions;
  private readonly geometry: Program;
  private readonly copy: TextureBlit;
  private readonly fullscreen: FullscreenTriangle;
  private readonly probe: TexelProbe;
  private readonly layers: [Framebuffer, Framebuffer];
  private readonly accum: Framebuffer;
  private readonly uniforms = new ObjectUniforms();
  private readonly soups: TriangleSoups;
  private disposed = false;

  constructor(private readonly ctx: GlContext, options: MethodOptions = {}) {
    this.options = parsePeelOptions(options, ctx.caps);
    const f = formats(ctx.gl);
    const accumSpec: AttachmentSpec = this.options.accumulation === 'rgba32f' ? f.rgba32f : f.rgba16f;
    this.geometry = new Program(ctx, 'peel:layer', { vertex: PEEL_VERTEX, fragment: peelFrag, defines: this.options.ties === 'keep' ? ['#define KEEP_TIES 1'] : [] });
    this.copy = new TextureBlit(ctx, 'peel:copy', copyFrag);
    this.fullscreen = new FullscreenTriangle(ctx, 'peel:fullscreen');
    this.probe = new TexelProbe(ctx, 'peel:probe', 'depth', this.fullscreen);
    const keepTies = this.options.ties === 'keep';
    this.soups = new TriangleSoups(ctx, 'peel');
    const layerColors = keepTies ? [f.rgba16f, f.r32ui] : [f.rgba16f];
    this.layers = [0, 1].map((i) => new Framebuffer(ctx, `peel:layer${i}`, { colors: layerColors, depth: 'texture' })) as [Framebuffer, Framebuffer];
    this.accum = new Framebuffer(ctx, 'peel:accum', { colors: [accumSpec] });
  }

  get byteLength(): number {
    return this.layers[0].byteLength + this.layers[1].byteLength + this.accum.byteLength + this.probe.byteLength + this.soups.byteLength;
  }

  prepare(mesh: GpuMesh): void {
    if (this.options.ties === 'keep') this.soups.add(mesh);
  }

  release(mesh: GpuMesh): void {
    this.soups.release(mesh);
  }

  resize(width: number, height: number): void {
    for (const l of this.layers) l.resize(width, height);
    this.accum.resize(width, height);
    this.probe.resize(width, height);
  }

  render(frame: Frame, objects: readonly RenderObject[], target: RenderTarget): FrameCounters {
    const gl = this.ctx.gl;
    const counters = emptyCounters();
    this.accum.bind();
    applyPassState(gl, { blend: null, depthTest: null, cullFace: null });
    gl.clearBufferfv(gl.COLOR, 0, [0, 0, 0, 0]);

    let layers = 0;
    let capped = false;
    for (;;) {
      if (layers === this.options.maxLayers) {
        capped = true;
        break;
      }
      const layer = this.layers[layers % 2];
      const previous = this.layers[(layers + 1) % 2];
      this.peelLayer(frame, objects, layer, previous, layers === 0, counters);
      if (!this.probe.test(layer.depthTexture, counters).any) break;
      this.underBlend(layer, counters);
      layers++;
    }

    gl.bindFramebuffer(gl.FRAMEBUFFER, target.framebuffer);
    gl.viewport(0, 0, target.width, target.height);
    this.copy.draw(this.accum.colors[0], premultipliedOver(gl), counters);
    counters.extra = { layers, capped };
    return counters;
  }

  /** One geometry pass: the nearest fragments behind the `previous` layer (in the key order of peel.frag). */
  private peelLayer(frame: Frame, objects: readonly RenderObject[], layer: Framebuffer, previous: Framebuffer, first: boolean, counters: FrameCounters): void {
    const gl = this.ctx.gl;
    const keepTies = this.options.ties === 'keep';
    layer.bind();
    // Pass state first: clears obey the colour and depth write masks. LEQUAL with ties kept:
    // the last drawn of equal-depth survivors (the largest triangle index) wins.
    applyPassState(gl, { blend: null, depthTest: { func: keepTies ? gl.LEQUAL : gl.LESS, write: true }, cullFace: null });
    gl.clearBufferfv(gl.COLOR, 0, [0, 0, 0, 0]);
    if (keepTies) gl.clearBufferuiv(gl.COLOR, 1, [0, 0, 0, 0]);
    gl.clearBufferfv(gl.DEPTH, 0, [1]);
    this.geometry.use();
    // The other ping-pong target's depth and indices: never this pass's attachments (no feedback loop).
    bindSampler(this.geometry, 'uPrevDepth', 0, previous.depthTexture);
    this.geometry.int('uFirstLayer', first ? 1 : 0);
    if (keepTies) {
      bindSampler(this.geometry, 'uPrevTriangle', 1, previous.colors[1]);
      this.drawSoups(frame, objects, counters);
    } else {
      drawObjects(gl, this.geometry, this.uniforms, frame, objects, counters);
    }
    unbindSamplers(gl, keepTies ? 2 : 1);
    counters.passes++;
  }

  /** Every object as its triangle soup, in the given order; triangle indices count on across objects. */
  private drawSoups(frame: Frame, objects: readonly RenderObject[], counters: FrameCounters): void {
    const gl = this.ctx.gl;
    let base = 0;
    for (const o of objects) {
      const soup = this.soups.get(o.mesh);
      setShadingUniforms(this.geometry, frame, this.uniforms.updateFor(frame, o));
      this.geometry.uint('uTriangleBase', base);
      soup.vertexArray.bind();
      gl.drawArrays(gl.TRIANGLES, 0, soup.triangleCount * 3);
      counters.drawCalls++;
      counters.triangles += soup.triangleCount;
      base += soup.triangleCount;
    }
    gl.bindVertexArray(null);
  }

  /** Blends a peeled layer under everything peeled before it. */
  private underBlend(layer: Framebuffer, counters: FrameCounters): void {
    const gl = this.ctx.gl;
    this.accum.bind();
    const under = { src: gl.ONE_MINUS_DST_ALPHA, dst: gl.ONE, srcAlpha: gl.ONE_MINUS_DST_ALPHA, dstAlpha: gl.ONE };
    this.copy.draw(layer.colors[0], { blend: under, depthTest: null, cullFace: null }, counters);
  }

  dispose(): void {
    if (this.disposed) return;
    this.disposed = true;
    this.geometry.dispose();
    this.copy.dispose();
    this.probe.dispose();
    this.fullscreen.dispose();
    for (const l of this.layers) l.dispose();
    this.accum.dispose();
    this.soups.dispose();
  }
}

export function peelUnavailableReason(caps: Capabilities): string | null {
  return caps.colorBufferFloat
    ? null
    : 'needs EXT_color_buffer_float: peel renders layers and their accumulation into float targets (RGBA8 would round each of up to 128 layers to 1/255)';
}

export const peelMethod: MethodDescriptor = {
  id: 'peel',
  label: 'Depth peeling (ground truth)',
  description: 'Front-to-back depth peeling, one layer per pass until none is left (at most 128): exact per fragment, the reference every other method is measured against.',
  unavailableReason: peelUnavailableReason,
  create: (ctx, options) => new DepthPeelMethod(ctx, options),
};
