import { emptyCounters, type FrameCounters } from '../core/counters';
import {
  fixedOrdersFor,
  OCTANTS,
  OUTSIDE_ORDER_COUNT,
  outsideOrdersFor,
  type FixedOrders,
} from '../core/orders';
import { octosortOptions, outsideResidency, type OctosortOptions, type OutsideResidency } from '../core/octosort-options';
import { ALL_RESIDENT, planObject, windowToRayMatrix, type OutsideLookup } from '../core/object-plan';
import { OutsideOrderCache } from '../core/outside-order-cache';
import { ALL_CULLING, PassPlan, type PlanOptions } from '../core/plan';
import type { Capabilities, GlContext } from '../gl/context';
import type { GpuMesh } from '../gl/gpu-mesh';
import { Program } from '../gl/program';
import { applyPassState, premultipliedOver } from '../gl/state';
import shadeGlsl from '../gl/shaders/shade.glsl?raw';
import octosortVert from '../gl/shaders/octosort.vert?raw';
import octosortFrag from '../gl/shaders/octosort.frag?raw';
import { UNSORTED_PROGRAM } from './none';
import { bindTarget, MeshIndexBuffers } from './mesh-indices';
import { ObjectUniforms, setShadingUniforms } from './object-uniforms';
import { createOutsideOrderSource, type OutsideOrderSource } from './outside-order-source';
import type { Frame, MethodDescriptor, RenderObject, RenderTarget, TransparencyMethod } from './types';

/**
 * Method `octosort`: the fixed-order method made fast.
 * - Pass culling (bounds and frustum) and range limiting come from the per-frame plan
 *   (core/plan.ts): most frames draw 1-4 octant passes, each only the leading part of its
 *   order that can reach the octant.
 * - Geometric clipping with gl_ClipDistance keeps the rasterised fragments at about one
 *   plain draw; without the extension, fragments outside the pass are discarded instead.
 * - The fragment stage keeps each pixel in exactly one pass (octosort.frag), by the sign of
 *   the pixel's ray direction: one mat3 multiply per fragment.
 * - An object whose plan is a single pass (the usual case for a camera outside it beyond a
 *   corner of its box) is one plain draw of that order: no clip planes, no ray test.
 * - With WEBGL_multi_draw, all passes of an object are one call; gl_DrawID picks the octant.
 * - A camera outside the box in a face or edge region (option `outside`) draws one outside
 *   order in full, plainly: exactly one plain draw's triangles and fragments.
 * The eight orders share one index buffer, order o at index offset o * 3T, 16-bit when the
 * mesh's vertices allow (8 x 3T x 2 bytes, else x 4); with outside orders the same buffer
 * holds the 18 outside orders after them, order k at (8 + k) * 3T (26 x 3T x 2 or 4 bytes);
 * with resident slots it holds S slots after them instead, slot j at (8 + j) * 3T.
 */
export class OctosortMethod implements TransparencyMethod {
  readonly id = 'octosort';
  readonly useClipDistance: boolean;
  readonly useMultiDraw: boolean;
  private readonly program: Program;
  /** Method none's program: an object with a single pass is one plain draw of that order. */
  private readonly plainProgram: Program;
  private readonly uniforms = new ObjectUniforms();
  private readonly meshes: MeshIndexBuffers<OctosortMesh>;
  private readonly plan = new PassPlan();
  private readonly planOptions: PlanOptions;
  private readonly windowToRay = new Float32Array(9);
  // Multi-draw arguments, reused every object: at most 8 passes.
  private readonly counts = new Int32Array(8);
  private readonly offsets = new Int32Array(8);
  private readonly drawOctants = new Int32Array(8);
  /** Builds outside orders for meshes in 'slots' residency; made on first need. */
  private outsideSource: OutsideOrderSource | null = null;

  constructor(private readonly ctx: GlContext, private readonly options: OctosortOptions) {
    const caps = ctx.caps;
    this.useClipDistance = options.clip === 'distance' || (options.clip === 'auto' && caps.clipCullDistance && caps.maxClipDistances >= 3);
    this.useMultiDraw = options.multiDraw === 'on' || (options.multiDraw === 'auto' && caps.multiDraw);
    if (this.useClipDistance && !caps.clipCullDistance) throw new Error('octosort: clip=distance needs WEBGL_clip_cull_distance');
    if (this.useMultiDraw && !caps.multiDraw) throw new Error('octosort: multiDraw=on needs WEBGL_multi_draw');
    this.planOptions = { ...ALL_CULLING, cullByBounds: options.cullByBounds, cullByFrustum: options.cullByFrustum, rangeLimit: options.rangeLimit };
    const defines: string[] = [];
    // #extension lines must precede every declaration, so they go right after #version.
    if (this.useMultiDraw) defines.push('#extension GL_ANGLE_multi_draw : require', '#define MULTI_DRAW 1');
    if (this.useClipDistance) defines.push('#extension GL_ANGLE_clip_cull_distance : require', '#define CLIP_DISTANCE 1');
    this.program = new Program(ctx, 'octosort', { vertex: `${shadeGlsl}\n${octosortVert}`, fragment: octosortFrag, defines });
    this.plainProgram = new Program(ctx, 'octosort:plain', UNSORTED_PROGRAM);
    this.meshes = new MeshIndexBuffers(ctx, 'octosort');
  }

  get byteLength(): number {
    return this.meshes.byteLength;
  }

  prepare(mesh: GpuMesh): void {
    if (this.meshes.has(mesh)) return;
    const orders = fixedOrdersFor(mesh.model);
    const T = orders.triangleCount;
    const residency = outsideResidency(this.options.outside, T, mesh.indexBytes);
    let indices = orders.indices;
    if (residency !== 'none') {
      const extra = residency === 'all' ? OUTSIDE_ORDER_COUNT : this.options.outsideSlots;
      indices = new Uint32Array((OCTANTS + extra) * 3 * T);
      indices.set(orders.indices);
      // Free slots hold zeros (degenerate triangles); they are never drawn before filled.
      if (residency === 'all') indices.set(outsideOrdersFor(mesh.model).indices, orders.indices.length);
    }
    const data: { orders: FixedOrders; outside: OutsideLookup | null; cache: OutsideOrderCache | null } = { orders, outside: null, cache: null };
    const entry = this.meshes.add(mesh, mesh.narrow(indices), data);
    if (residency === 'all') data.outside = ALL_RESIDENT;
    if (residency === 'slots') {
      const slotBytes = 3 * T * mesh.indexBytes;
      const source = (this.outsideSource ??= createOutsideOrderSource());
      const cache = new OutsideOrderCache(
        this.options.outsideSlots,
        (k) => source.build(mesh.id, mesh.model.mesh, k),
        (slot, order) => entry.indices.updateRange((OCTANTS + slot) * slotBytes, mesh.narrow(order)),
        (message) => console.warn(`octosort: ${mesh.model.name}: ${message}`),
      );
      data.cache = cache;
      data.outside = (k) => {
        const slot = cache.lookup(k);
        return slot < 0 ? -1 : OCTANTS + slot;
      };
    }
  }

  release(mesh: GpuMesh): void {
    const data = this.meshes.release(mesh);
    if (!data) return;
    data.cache?.dispose();
    this.outsideSource?.forget(mesh.id);
  }

  resize(): void {}

  render(frame: Frame, objects: readonly RenderObject[], target: RenderTarget): FrameCounters {
    const gl = this.ctx.gl;
    const counters = emptyCounters();
    let octantPasses = 0, culledByBounds = 0, culledByFrustum = 0, culledByRange = 0, singlePassObjects = 0, outsideObjects = 0, outsideMissing = 0;
    bindTarget(gl, target);
    applyPassState(gl, premultipliedOver(gl));
    // Clip distances are global enables, on only while the clipping program draws (a
    // distance left enabled that the shader does not write is undefined).
    const clipEnum = this.useClipDistance ? (this.ctx.ext.clipCullDistance?.CLIP_DISTANCE0_WEBGL as number | undefined) : undefined;
    const setClip = (on: boolean) => {
      if (clipEnum !== undefined) for (let i = 0; i < 3; i++) on ? gl.enable(clipEnum + i) : gl.disable(clipEnum + i);
    };
    const rayTestWanted = frame.shading !== 'count' || this.options.countKeepsRayTest;
    let current: Program | null = null;
    for (const o of objects) {
      const ordered = this.meshes.get(o.mesh);
      const u = this.uniforms.update(frame, o);
      const c = u.cameraModel;
      const plan = planObject(u, o.mesh.model.mesh.bounds, ordered.data.orders, this.planOptions, this.plan, ordered.data.outside);
      culledByBounds += plan.culledByBounds;
      culledByFrustum += plan.culledByFrustum;
      culledByRange += plan.culledByRange;
      if (plan.outsideWanted >= 0 && plan.outsideOrder < 0) outsideMissing++;
      const n = plan.passes.length;
      if (n === 0) continue;
      // One pass: every fragment of the object that can be seen lies in its octant (the
      // plan culled the other seven because nothing visible is there), so clipping and the
      // ray test would change nothing: draw the order plainly, with method none's program.
      // Measured on SwiftShader, clip distances cost time even where they clip nothing.
      // An outside order is always drawn plainly: it is no octant, nothing to clip to.
      const outside = plan.outsideOrder >= 0;
      if (outside) outsideObjects++;
      const plain = outside || (n === 1 && this.options.plainSinglePass);
      if (plain) singlePassObjects++;
      const p = plain ? this.plainProgram : this.program;
      if (p !== current) {
        p.use();
        setClip(!plain);
        current = p;
      }
      setShadingUniforms(p, frame, u);
      if (!plain) {
        p.vec3('uCameraModel', c[0], c[1], c[2]);
        p.int('uRayTest', rayTestWanted ? 1 : 0);
        const marginPerW = windowToRayMatrix(u.modelView, frame.projection, target.width, target.height, this.options.clipMarginPx, this.windowToRay);
        p.float('uClipMarginPerW', marginPerW);
        gl.uniformMatrix3fv(p.loc('uWindowToRay'), false, this.windowToRay);
      }
      ordered.vertexArray.bind();
      const T = o.mesh.triangleCount;
      const bytes = o.mesh.indexBytes;
      for (let i = 0; i < n; i++) {
        const pass = plan.passes[i];
        this.counts[i] = pass.count * 3;
        this.offsets[i] = (pass.octant * T + pass.first) * 3 * bytes;
        this.drawOctants[i] = pass.octant;
        counters.triangles += pass.count;
      }
      octantPasses += n;
      if (plain) {
        gl.drawElements(gl.TRIANGLES, this.counts[0], o.mesh.indexType, this.offsets[0]);
        counters.drawCalls++;
      } else if (this.useMultiDraw) {
        gl.uniform1iv(p.loc('uDrawOctant'), this.drawOctants);
        this.ctx.ext.multiDraw.multiDrawElementsWEBGL(gl.TRIANGLES, this.counts, 0, o.mesh.indexType, this.offsets, 0, n);
        counters.drawCalls++;
      } else {
        for (let i = 0; i < n; i++) {
          p.int('uOctant', this.drawOctants[i]);
          gl.drawElements(gl.TRIANGLES, this.counts[i], o.mesh.indexType, this.offsets[i]);
          counters.drawCalls++;
        }
      }
    }
    gl.bindVertexArray(null);
    // Switch them off so no later pass inherits them.
    if (current === this.program) setClip(false);
    counters.passes = objects.length ? Math.ceil(octantPasses / objects.length) : 0;
    counters.extra = {
      octantPasses,
      culledByBounds,
      culledByFrustum,
      culledByRange,
      singlePassObjects,
      outsideObjects,
      outsideMissing,
      clip: this.useClipDistance ? 'distance' : 'discard',
      multiDraw: this.useMultiDraw,
    };
    return counters;
  }

  dispose(): void {
    this.meshes.forEach((data) => data.cache?.dispose());
    this.outsideSource?.dispose();
    this.outsideSource = null;
    this.meshes.dispose();
    this.program.dispose();
    this.plainProgram.dispose();
  }
}

/** Per mesh: the 8 fixed orders and where its outside orders are (null: none). */
export interface OctosortMesh {
  readonly orders: FixedOrders;
  readonly outside: OutsideLookup | null;
  /** The resident slots in 'slots' residency. */
  readonly cache: OutsideOrderCache | null;
}

/** Moved to core (shared with the WebGPU backend); re-exported for existing importers. */
export { octosortOptions, outsideResidency, type OctosortOptions, type OutsideResidency };
export { ALL_RESIDENT, planObject, windowToRayMatrix, type OutsideLookup };

export const octosortMethod: MethodDescriptor = {
  id: 'octosort',
  label: 'octosort (fixed orders, culled, clipped, one draw)',
  description:
    'Eight precomputed orders; per frame only the octant passes and order ranges that can show geometry, clipped geometrically, in one multi-draw per object.',
  unavailableReason: (_caps: Capabilities) => null,
  create: (ctx, options) => new OctosortMethod(ctx, octosortOptions(options)),
};
