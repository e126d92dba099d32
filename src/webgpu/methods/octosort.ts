import { emptyCounters, type FrameCounters } from '../../core/counters';
import { indexBytesFor, narrowIndices, type Bounds, type Mesh } from '../../core/mesh';
import { ObjectMatrices } from '../../core/object-matrices';
import { ALL_OUTSIDE_RESIDENT as ALL_RESIDENT, planObject, type OutsideLookup } from '../../core/octosort-plan';
import { windowToRayMatrix } from '../../core/ray-matrix';
import { OutsideOrderCache } from '../../core/outside-order-cache';
import { createOutsideOrderSource, type OutsideOrderSource } from '../../methods/outside-order-source';
import { octosortOptions, outsideResidency, type OctosortOptions } from '../../core/octosort-options';
import { fixedOrdersWithKeys, outsideOrdersWithKeys, repairedOutsideOrder } from '../../core/order-repair';
import { OCTANTS, OUTSIDE_ORDER_COUNT, outsideOrdersFor, type FixedOrders } from '../../core/orders';
import { ALL_CULLING, PassPlan, type PlanOptions } from '../../core/plan';
import type { PreparedModel } from '../../core/prepared-model';
import { pieceMeshOrders, piecesOf } from '../../core/split/piece-stream';
import { createBufferWith } from '../buffers';
import type { WebGpuContext } from '../device';
import { DrawUniforms } from '../draw-uniforms';
import type { WebGpuMesh } from '../mesh';
import { meshPipeline, overTarget } from '../pipelines';
import type { Frame, MethodOptions, WebGpuMethod, WebGpuMethodDescriptor, WebGpuObject, WebGpuTarget } from '../types';
import { plainPipeline, targetFormat } from './none';
import { octosortMeshModule, PIECE_CLIP_FALLBACK, pieceClipMissing, piecePipelines, WebGpuPieceVertices } from './octosort-pieces';
import { WebGpuSceneOctosortMethod } from './octosort-scene';

interface OrderedMesh {
  readonly orders: FixedOrders;
  /**
   * The 8 octant orders, then the 18 outside orders (all resident) or the resident slots,
   * order o at index o * stride: stride = 3T, rounded up to even for 16-bit indices, so every
   * order starts on a 4-byte boundary (writeBuffer's alignment, for slot uploads).
   */
  readonly indices: GPUBuffer;
  readonly format: GPUIndexFormat;
  readonly stride: number;
  /** Where outside order k is (its order index), -1 when not resident; null: none kept. */
  readonly outside: OutsideLookup | null;
  readonly cache: OutsideOrderCache | null;
  /** The orders' bounds (the plan's culling). */
  readonly bounds: Bounds;
  /** A split mesh drawn raster-neutrally: the piece vertex stream the orders index; else the mesh's own buffers. */
  readonly pieces: WebGpuPieceVertices | null;
}

/**
 * WebGPU method `octosort`, the same method as src/methods/octosort.ts on the same core
 * plan (core/object-plan.ts `planObject`, core/plan.ts): per object, the planned octant
 * passes of its fixed orders, each one drawIndexed of a range of one index buffer, clipped
 * to its octant with clip distances where the device has `clip-distances` (else the ray
 * test discards), one plain draw for a single-pass object or an outside order.
 *
 * Index buffer per mesh: order o at index o * stride (OrderedMesh), 16-bit where the mesh's
 * vertices allow, the 18 outside orders after the 8 octant orders when they fit, else
 * `outsideSlots` resident slots filled by the WebGL2 method's worker (outside-order-source.ts)
 * on first need through the same OutsideOrderCache (core/outside-order-cache.ts): the
 * residency rules are WebGL2's (core/octosort-options.ts `outsideResidency`).
 *
 * A mesh split by preprocessing (a PreparedModel with `pieces`) is drawn raster-neutrally by
 * default (option `raster`, as WebGL2: octosort-pieces.ts): orders over the piece vertex stream
 * (pieceMeshOrders, 3 vertices per piece) and the piece pipelines, for plain plans too. Option
 * pieceClip (default on, as WebGL2) clips each source to its piece plus a band of
 * pieceClipMarginPx with three more clip distances (piece-clip-distances.wgsl), so the
 * rasteriser skips most of the source outside the piece; it needs `clip-distances` (and not
 * clip=discard), else the piece test alone draws the same image with more fragments
 * (`extra.pieceClip` false and one console warning).
 *
 * Counters are WebGL2's (passes, drawCalls, triangles, extra.octantPasses, ...): one draw
 * per pass, as WebGL2 without multi-draw.
 */
export class WebGpuOctosortMethod implements WebGpuMethod {
  readonly id = 'octosort';
  readonly useClipDistance: boolean;
  /** Option pieceClip where the device can clip (clip-distances, not clip=discard): split meshes clip each source to its piece. */
  readonly pieceClip: boolean;
  private readonly draws: DrawUniforms;
  private readonly clipped: GPURenderPipeline;
  private readonly plain: GPURenderPipeline;
  private readonly matrices = new ObjectMatrices();
  private readonly plan = new PassPlan();
  private readonly planOptions: PlanOptions;
  private readonly windowToRay = new Float32Array(9);
  private readonly pieceRayScratch = new Float32Array(9);
  private readonly meshes = new Map<WebGpuMesh, OrderedMesh>();
  private outsideSource: OutsideOrderSource | null = null;
  /** The piece pipelines (raster-neutral split meshes); made on first need. */
  private pieceDraw: { clipped: GPURenderPipeline; plain: GPURenderPipeline } | null = null;
  private readonly format: GPUTextureFormat;

  constructor(private readonly ctx: WebGpuContext, private readonly options: OctosortOptions, format: GPUTextureFormat) {
    if (options.clip === 'distance' && !ctx.caps.clipDistances) throw new Error('octosort (WebGPU): clip=distance needs the clip-distances feature');
    this.useClipDistance = options.clip !== 'discard' && ctx.caps.clipDistances;
    this.pieceClip = options.pieceClip && this.useClipDistance;
    this.planOptions = { ...ALL_CULLING, cullByBounds: options.cullByBounds, cullByFrustum: options.cullByFrustum, rangeLimit: options.rangeLimit };
    const device = ctx.device;
    this.draws = new DrawUniforms(device, 'octosort');
    this.format = format;
    const module = octosortMeshModule(device, this.useClipDistance);
    this.clipped = meshPipeline(device, 'octosort', module, [this.draws.layout], format);
    this.plain = plainPipeline(device, this.draws, 'octosort', format);
  }

  get byteLength(): number {
    let n = this.draws.byteLength;
    for (const m of this.meshes.values()) n += m.indices.size + (m.pieces?.byteLength ?? 0);
    return n;
  }

  prepare(mesh: WebGpuMesh): void {
    if (this.meshes.has(mesh)) return;
    const label = `octosort:${mesh.model.name}#${mesh.id}`;
    const device = this.ctx.device;
    const split = this.options.raster === 'neutral' ? piecesOf(mesh.model as PreparedModel) : null;
    let orders: FixedOrders, outsideIndices: () => Uint32Array, orderMesh: Mesh, vertexCount: number, residency: ReturnType<typeof outsideResidency>;
    let pieces: WebGpuPieceVertices | null = null;
    if (split) {
      // Orders over the piece vertex stream (3 vertices per piece), built as WebGL2's
      // (pieceMeshOrders), expanded: this method uploads index data, not rank tables.
      const T = mesh.model.mesh.indices.length / 3;
      vertexCount = 3 * T;
      residency = outsideResidency(this.options.outside, T, indexBytesFor(vertexCount));
      const built = pieceMeshOrders(mesh.model.mesh, residency === 'all', 'expanded', this.options.orders, mesh.model);
      orders = built.orders.orders as FixedOrders;
      const outsideOrders = built.orders.outside;
      outsideIndices = () => outsideOrders!.indices!;
      orderMesh = built.soup;
      pieces = new WebGpuPieceVertices(device, label, split, mesh.model.mesh, this.pieceClip);
      if (!this.pieceDraw && pieceClipMissing(this.options, this.ctx)) console.warn(PIECE_CLIP_FALLBACK);
      this.pieceDraw ??= piecePipelines(device, this.draws, this.format, this.useClipDistance, this.pieceClip);
    } else {
      orders = fixedOrdersWithKeys(mesh.model, this.options.orders);
      vertexCount = mesh.vertexCount;
      residency = outsideResidency(this.options.outside, orders.triangleCount, indexBytesFor(vertexCount));
      outsideIndices = () => outsideOrdersWithKeys(mesh.model, this.options.orders).indices;
      orderMesh = mesh.model.mesh;
    }
    const T = orders.triangleCount;
    const bytes = indexBytesFor(vertexCount);
    const stride = bytes === 2 && T % 2 === 1 ? 3 * T + 1 : 3 * T;
    const count = OCTANTS + (residency === 'all' ? OUTSIDE_ORDER_COUNT : residency === 'slots' ? this.options.outsideSlots : 0);
    const all = new Uint32Array(count * stride);
    for (let o = 0; o < OCTANTS; o++) all.set(orders.indices.subarray(o * 3 * T, (o + 1) * 3 * T), o * stride);
    if (residency === 'all') {
      const outside = outsideIndices();
      for (let k = 0; k < OUTSIDE_ORDER_COUNT; k++) all.set(outside.subarray(k * 3 * T, (k + 1) * 3 * T), (OCTANTS + k) * stride);
    }
    // Free slots hold zeros (degenerate triangles); they are never drawn before filled.
    const data = narrowIndices(all, vertexCount);
    const indices = createBufferWith(device, `${label}:orders`, data, GPUBufferUsage.INDEX | GPUBufferUsage.COPY_DST);
    let outside: OutsideLookup | null = residency === 'all' ? ALL_RESIDENT : null;
    let cache: OutsideOrderCache | null = null;
    if (residency === 'slots') {
      const source = (this.outsideSource ??= createOutsideOrderSource());
      const c = new OutsideOrderCache(
        this.options.outsideSlots,
        // Repaired outside orders come from one repair of all 18 (page thread, once per mesh).
        this.options.orders === 'repaired' ? (k) => Promise.resolve().then(() => repairedOutsideOrder({ mesh: orderMesh }, k)) : (k) => source.build(mesh.id, orderMesh, k),
        (slot, order) => {
          const narrow = narrowIndices(order, vertexCount);
          // stride keeps the offset 4-byte aligned; an odd 16-bit length is padded with one index.
          const padded = narrow.length % 2 === 1 && bytes === 2 ? Uint16Array.from({ length: narrow.length + 1 }, (_, i) => narrow[i] ?? 0) : narrow;
          if (!this.ctx.lost) device.queue.writeBuffer(indices, (OCTANTS + slot) * stride * bytes, padded.buffer as ArrayBuffer, padded.byteOffset, padded.byteLength);
        },
        (message) => console.warn(`octosort (WebGPU): ${mesh.model.name}: ${message}`),
      );
      cache = c;
      outside = (k) => {
        const slot = c.lookup(k);
        return slot < 0 ? -1 : OCTANTS + slot;
      };
    }
    this.meshes.set(mesh, { orders, indices, format: bytes === 2 ? 'uint16' : 'uint32', stride, outside, cache, bounds: orderMesh.bounds, pieces });
  }

  release(mesh: WebGpuMesh): void {
    const m = this.meshes.get(mesh);
    if (!m) return;
    m.indices.destroy();
    m.pieces?.destroy();
    m.cache?.dispose();
    this.outsideSource?.forget(mesh.id);
    this.meshes.delete(mesh);
  }

  async render(frame: Frame, objects: readonly WebGpuObject[], target: WebGpuTarget): Promise<FrameCounters> {
    const device = this.ctx.device;
    const counters = emptyCounters();
    let octantPasses = 0, culledByBounds = 0, culledByFrustum = 0, culledByRange = 0, singlePassObjects = 0, outsideObjects = 0, outsideMissing = 0;
    const rayTest = frame.shading !== 'count' || this.options.countKeepsRayTest;
    const skipPieceTest = frame.shading === 'count' && !this.options.countKeepsPieceTest;
    let piecesClipped = false;
    // Plan every object first (the uniforms are one upload), then encode.
    const planned: Array<{ o: WebGpuObject; m: OrderedMesh; offset: number; plain: boolean; passes: Array<{ octant: number; first: number; count: number }> }> = [];
    this.draws.begin();
    for (const o of objects) {
      const m = this.meshes.get(o.mesh);
      if (!m) throw new Error(`octosort (WebGPU): mesh ${o.mesh.model.name} was not prepared`);
      // extra.pieceClip: a split mesh in the frame is clipped to its pieces (culled or not).
      piecesClipped ||= !!m.pieces && this.pieceClip;
      const u = this.matrices.updateFor(frame, o);
      const plan = planObject(u, m.bounds, m.orders, this.planOptions, this.plan, m.outside);
      culledByBounds += plan.culledByBounds;
      culledByFrustum += plan.culledByFrustum;
      culledByRange += plan.culledByRange;
      if (plan.outsideWanted >= 0 && plan.outsideOrder < 0) outsideMissing++;
      const n = plan.passes.length;
      if (n === 0) continue;
      const outside = plan.outsideOrder >= 0;
      if (outside) outsideObjects++;
      const plain = outside || (n === 1 && this.options.plainSinglePass);
      if (plain) singlePassObjects++;
      let margin = 0;
      if (!plain) margin = windowToRayMatrix(u.modelView, frame.projection, target.width, target.height, this.options.clipMarginPx, this.windowToRay);
      // pieceClip: its own on-screen band (pieceClipMarginPx), for plain plans too; model units, as the edge scales.
      const pieceClips = !!m.pieces && this.pieceClip;
      const pieceMarginPerW = pieceClips ? windowToRayMatrix(u.modelView, frame.projection, target.width, target.height, this.options.pieceClipMarginPx, this.pieceRayScratch) : 0;
      const pieceExtras = m.pieces ? { pieceMarginPerW, skipPieceTest } : {};
      const offset = this.draws.push(frame, u, target, plain ? pieceExtras : { windowToRay: this.windowToRay, clipMarginPerW: margin, rayTest, ...pieceExtras });
      planned.push({ o, m, offset, plain, passes: plan.passes.map((p) => ({ octant: p.octant, first: p.first, count: p.count })) });
      octantPasses += n;
    }
    const group = this.draws.upload();
    const encoder = device.createCommandEncoder({ label: 'octosort' });
    const pass = overTarget(encoder, target.view, 'octosort');
    let current: GPURenderPipeline | null = null;
    for (const { o, m, offset, plain, passes } of planned) {
      const pieceDraw = m.pieces ? this.pieceDraw : null;
      const pipeline = pieceDraw ? (plain ? pieceDraw.plain : pieceDraw.clipped) : plain ? this.plain : this.clipped;
      if (pipeline !== current) pass.setPipeline((current = pipeline));
      pass.setBindGroup(0, group, [offset]);
      if (m.pieces) m.pieces.bind(pass);
      else o.mesh.setVertexBuffers(pass);
      pass.setIndexBuffer(m.indices, m.format);
      for (const p of passes) {
        // firstInstance = the octant (octosort.wgsl); the plain pipeline ignores it.
        pass.drawIndexed(p.count * 3, 1, p.octant * m.stride + p.first * 3, 0, plain ? 0 : p.octant);
        counters.drawCalls++;
        counters.triangles += p.count;
      }
    }
    pass.end();
    device.queue.submit([encoder.finish()]);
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
      multiDraw: false,
      pieceClip: piecesClipped,
    };
    return counters;
  }

  /** Whether a prepared mesh is drawn raster-neutrally, from its pieces (tests). */
  drawsPieces(mesh: WebGpuMesh): boolean {
    return !!this.meshes.get(mesh)?.pieces;
  }

  destroy(): void {
    for (const mesh of [...this.meshes.keys()]) this.release(mesh);
    this.outsideSource?.dispose();
    this.outsideSource = null;
    this.draws.destroy();
  }
}

export const webGpuOctosortMethod: WebGpuMethodDescriptor = {
  id: 'octosort',
  label: 'octosort (fixed orders, culled, clipped), WebGPU',
  description: 'The eight precomputed orders and the outside orders; per frame the planned passes, clipped with clip distances where the device has them. With scope=scene: the whole static scene as one kd-tree partition (exact across objects).',
  create: (ctx, options: MethodOptions = {}) => {
    const { format, ...rest } = options;
    const o = octosortOptions(rest);
    // Scene-scale octosort (core/scene-tree): one partition of the whole scene (octosort-scene.ts).
    if (o.scope === 'scene') return new WebGpuSceneOctosortMethod(ctx, o, targetFormat({ format }));
    return new WebGpuOctosortMethod(ctx, o, targetFormat({ format }));
  },
};
