import { emptyCounters, type FrameCounters } from '../core/counters';
import type { MeshOrders } from '../core/mesh-orders';
import { ALL_OUTSIDE_RESIDENT, planObject, type OutsideLookup } from '../core/octosort-plan';
import { octosortOptions, outsideResidency, type OctosortOptions, type OutsideResidency } from '../core/octosort-options';
import { orderRanksWithKeys, outsideRanksWithKeys, repairedOutsideOrder } from '../core/order-repair';
import { allOutsideOrdersFit, OCTANTS, OUTSIDE_ORDER_COUNT, type FixedOrders } from '../core/orders';
import { PassPlan, type PlanOptions } from '../core/plan';
import { windowToRayMatrix } from '../core/ray-matrix';
import { indexBytesFor, type Bounds, type Mesh } from '../core/mesh';
import type { Capabilities, GlContext, Restorable } from '../gl/context';
import type { GpuMesh } from '../gl/gpu-mesh';
import { Program } from '../gl/program';
import { applyPassState, premultipliedOver } from '../gl/state';
import shadeGlsl from '../gl/shaders/shade.glsl?raw';
import octosortVert from '../gl/shaders/octosort.vert?raw';
import octosortFrag from '../gl/shaders/octosort.frag?raw';
import shadeFragmentGlsl from '../gl/shaders/shade-fragment.glsl?raw';
import { OCTOSORT_FRAGMENT_CHUNK, OCTOSORT_VERTEX_CHUNK } from '../webgl/chunks';
import { OctosortDrawer, type OutsideSlotsOption } from '../webgl/drawer';
import { PIECE_STREAM_BYTES_PER_PIECE } from '../core/split/piece-stream';
import { PIECE_EDGE_SCALE_BYTES_PER_PIECE } from '../core/split/piece-edge-scales';
import { octosortFeatures } from '../webgl/features';
import { UNSORTED_PROGRAM } from './none';
import { SceneOctosortMethod } from './octosort-scene';
import { bindTarget } from './mesh-indices';
import { setShadingUniforms } from './object-uniforms';
import { createOutsideOrderSource, type OutsideOrderSource } from './outside-order-source';
import { pieceMeshOrders, pieceProgramSource, piecesOf, PieceVertices } from './piece-mesh';
import type { Frame, MethodDescriptor, MethodOptions, RenderObject, RenderTarget, TransparencyMethod } from './types';

// The options are parsed in core (src/core/octosort-options.ts), once for both backends.
export { octosortOptions, outsideResidency, type OctosortOptions, type OutsideResidency };

/**
 * Method `octosort`: the fixed-order method made fast, as a user of the raw WebGL2 API
 * (src/webgl, `octosort/webgl`): one OctosortDrawer per mesh plans and draws each object,
 * this method only chooses the program and uploads the project's shading uniforms.
 * - Pass culling (bounds and frustum) and range limiting come from the per-frame plan
 *   (core/plan.ts): most frames draw 1-4 octant passes, each only the leading part of its
 *   order that can reach the octant.
 * - Geometric clipping with gl_ClipDistance keeps the rasterised fragments at about one
 *   plain draw; without the extension, fragments outside the pass are discarded instead.
 * - The fragment stage keeps each pixel in exactly one pass (the fragment chunk), by the sign
 *   of the pixel's ray direction: one mat3 multiply per fragment.
 * - A plan that is drawn plainly (one pass, or an outside order) uses method none's program:
 *   measured on SwiftShader, clip distances cost time even where they clip nothing.
 * - With WEBGL_multi_draw, all passes of an object are one call; gl_DrawID picks the octant.
 * - A camera outside the box in a face or edge region (option `outside`) draws one outside
 *   order in full, plainly: exactly one plain draw's triangles and fragments.
 * - A mesh split by preprocessing is drawn raster-neutrally by default (option `raster`,
 *   piece-mesh.ts): each piece as its source triangle, with the piece test; plain plans use
 *   the same program then (the piece test is needed in every draw).
 */
export class OctosortMethod implements TransparencyMethod {
  readonly id = 'octosort';
  readonly useClipDistance: boolean;
  readonly useMultiDraw: boolean;
  private readonly program: Program;
  /** Method none's program: a plan drawn plainly needs no clip planes and no ray test. */
  private readonly plainProgram: Program;
  /** The program with the piece test (raster-neutral split meshes); made on first need. */
  private pieceProgram: Program | null = null;
  private readonly vertexPrelude: string;
  /** GL enum of the first piece clip distance (CLIP_DISTANCE3), when option pieceClip is on and clip distances exist. */
  private readonly pieceClip0: number | null;
  private readonly rayScratch = new Float32Array(9);
  private readonly meshes = new Map<GpuMesh, OctosortMeshEntry>();
  private readonly viewport = new Int32Array(4);
  /** Builds outside orders for meshes in 'slots' residency; made on first need. */
  private outsideSource: OutsideOrderSource | null = null;

  constructor(private readonly ctx: GlContext, private readonly options: OctosortOptions) {
    const features = octosortFeatures(ctx.gl, { clip: options.clip, multiDraw: options.multiDraw });
    this.useClipDistance = features.clipDistance;
    this.pieceClip0 = options.pieceClip && features.clipDistance0 !== null ? features.clipDistance0 + 3 : null;
    this.useMultiDraw = features.multiDraw;
    this.vertexPrelude = features.vertexPrelude;
    const vertex = `${features.vertexPrelude}\n${shadeGlsl}\n${OCTOSORT_VERTEX_CHUNK}\n${octosortVert}`;
    const fragment = `${shadeFragmentGlsl}\nprecision highp int;\n${OCTOSORT_FRAGMENT_CHUNK}\n${octosortFrag}`;
    this.program = new Program(ctx, 'octosort', { vertex, fragment });
    this.plainProgram = new Program(ctx, 'octosort:plain', UNSORTED_PROGRAM);
  }

  get byteLength(): number {
    let n = 0;
    for (const e of this.meshes.values()) n += e.drawer.byteLength + (e.pieces?.vertices.byteLength ?? 0) + (e.pieces?.edgeScales?.byteLength ?? 0);
    return n;
  }

  prepare(mesh: GpuMesh): void {
    if (this.meshes.has(mesh)) return;
    const label = `octosort:${mesh.model.name}#${mesh.id}`;
    const split = this.options.raster === 'neutral' ? piecesOf(mesh.model) : null;
    let meshOrders: MeshOrders, residency: OutsideResidency, m: Mesh, pieces: PieceVertices | undefined;
    if (split) {
      // Orders over the piece vertex stream (3 vertices per piece), not over the split mesh's.
      const T = mesh.model.mesh.indices.length / 3;
      residency = outsideResidency(this.options.outside, T, indexBytesFor(3 * T));
      const built = pieceMeshOrders(mesh.model.mesh, residency === 'all', 'ranks', this.options.orders, mesh.model);
      meshOrders = built.orders;
      m = built.soup;
      pieces = new PieceVertices(this.ctx, `${label}:pieces`, split, mesh.model.mesh, this.pieceClip0 !== null);
      this.pieceProgram ??= new Program(this.ctx, 'octosort:pieces', pieceProgramSource(this.vertexPrelude));
    } else {
      // Rank tables: the drawer gathers the index data from the mesh's triangles while it
      // uploads, so no copy of the GPU's index buffer stays on the CPU.
      const orders = orderRanksWithKeys(mesh.model, this.options.orders);
      const T = orders.triangleCount;
      residency = outsideResidency(this.options.outside, T, mesh.indexBytes);
      m = mesh.model.mesh;
      meshOrders = {
        vertexCount: mesh.vertexCount,
        triangleCount: T,
        bounds: m.bounds,
        orders,
        triangles: m.indices,
        ...(residency === 'all' ? { outside: outsideRanksWithKeys(mesh.model, this.options.orders) } : {}),
      };
    }
    let outsideSlots: OutsideSlotsOption | undefined;
    if (residency === 'slots') {
      const source = (this.outsideSource ??= createOutsideOrderSource());
      outsideSlots = {
        count: this.options.outsideSlots,
        // Repaired outside orders come from one repair of all 18 (page thread, once per mesh).
        build: this.options.orders === 'repaired' ? (k) => Promise.resolve().then(() => repairedOutsideOrder({ mesh: m }, k)) : (k) => source.build(mesh.id, m, k),
        onError: (message) => console.warn(`octosort: ${mesh.model.name}: ${message}`),
      };
    }
    const drawer = new OctosortDrawer(this.ctx.gl, meshOrders, {
      clip: this.options.clip,
      multiDraw: this.options.multiDraw,
      culling: { cullByBounds: this.options.cullByBounds, cullByFrustum: this.options.cullByFrustum, rangeLimit: this.options.rangeLimit },
      clipMarginPx: this.options.clipMarginPx,
      plainSinglePass: this.options.plainSinglePass,
      ...(outsideSlots ? { outsideSlots } : {}),
      label,
    });
    // The context's registry restores resources in creation order after context loss.
    const restorable = this.ctx.track({ label: `${label}:indices`, get byteLength() { return drawer.byteLength; }, restore: () => drawer.restore() });
    this.meshes.set(mesh, pieces ? { drawer, restorable, pieces } : { drawer, restorable });
  }

  release(mesh: GpuMesh): void {
    const e = this.meshes.get(mesh);
    if (!e) return;
    this.meshes.delete(mesh);
    e.drawer.dispose();
    this.ctx.untrack(e.restorable);
    e.pieces?.dispose();
    this.outsideSource?.forget(mesh.id);
  }

  resize(): void {}

  render(frame: Frame, objects: readonly RenderObject[], target: RenderTarget): FrameCounters {
    const gl = this.ctx.gl;
    const counters = emptyCounters();
    let octantPasses = 0, culledByBounds = 0, culledByFrustum = 0, culledByRange = 0, singlePassObjects = 0, outsideObjects = 0, outsideMissing = 0;
    bindTarget(gl, target);
    applyPassState(gl, premultipliedOver(gl));
    const rayTest = frame.shading !== 'count' || this.options.countKeepsRayTest;
    const pieceTest = frame.shading !== 'count' || this.options.countKeepsPieceTest;
    this.viewport[2] = target.width;
    this.viewport[3] = target.height;
    let current: Program | null = null;
    for (const o of objects) {
      const entry = this.meshes.get(o.mesh);
      if (!entry) throw new Error(`octosort: mesh '${o.mesh.model.name}' was not prepared`);
      const plan = entry.drawer.plan({ modelMatrix: o.modelMatrix, viewMatrix: frame.view, projectionMatrix: frame.projection, viewport: this.viewport });
      const passes = plan.passes;
      culledByBounds += passes.culledByBounds;
      culledByFrustum += passes.culledByFrustum;
      culledByRange += passes.culledByRange;
      if (passes.outsideWanted >= 0 && passes.outsideOrder < 0) outsideMissing++;
      const n = passes.passes.length;
      if (n === 0) continue;
      if (passes.outsideOrder >= 0) outsideObjects++;
      if (!plan.clipped) singlePassObjects++;
      const p = entry.pieces && this.pieceProgram ? this.pieceProgram : plan.clipped ? this.program : this.plainProgram;
      if (p !== current) {
        p.use();
        current = p;
      }
      // The plan's matrices are the object's for this frame: no second model-view per object.
      setShadingUniforms(p, frame, plan.view);
      const pieceClip = entry.pieces?.clips ? this.pieceClip0 : null;
      if (entry.pieces) p.int('uSkipPieceTest', pieceTest ? 0 : 1);
      if (pieceClip !== null) {
        // Its own on-screen band (pieceClipMarginPx), for plain plans too (whose plan has no clip planes).
        p.float('uPieceMarginPerW', windowToRayMatrix(plan.view.modelView, frame.projection, target.width, target.height, this.options.pieceClipMarginPx, this.rayScratch));
        for (let i = 0; i < 3; i++) gl.enable(pieceClip + i);
      }
      if (entry.pieces) entry.pieces.bind();
      else o.mesh.vertexArray.bind();
      counters.drawCalls += entry.drawer.draw(plan, { rayTest });
      if (pieceClip !== null) for (let i = 0; i < 3; i++) gl.disable(pieceClip + i);
      counters.triangles += plan.triangles;
      octantPasses += n;
    }
    gl.bindVertexArray(null);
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

  /** Whether a prepared mesh is drawn raster-neutrally, from its pieces (tests, the demo's hook). */
  drawsPieces(mesh: GpuMesh): boolean {
    return !!this.meshes.get(mesh)?.pieces;
  }

  /** The drawer of a prepared mesh (tests look at its slots). */
  drawerOf(mesh: GpuMesh): OctosortDrawer | undefined {
    return this.meshes.get(mesh)?.drawer;
  }

  dispose(): void {
    for (const mesh of [...this.meshes.keys()]) this.release(mesh);
    this.outsideSource?.dispose();
    this.outsideSource = null;
    this.program.dispose();
    this.plainProgram.dispose();
    this.pieceProgram?.dispose();
    this.pieceProgram = null;
  }
}

interface OctosortMeshEntry {
  readonly drawer: OctosortDrawer;
  readonly restorable: Restorable;
  /** The piece vertex stream of a split mesh drawn raster-neutrally. */
  readonly pieces?: PieceVertices;
}

/** The outside lookup of core/octosort-plan.ts (re-exported for the tests). */
export type { OutsideLookup };
export { ALL_OUTSIDE_RESIDENT as ALL_RESIDENT, planObject, windowToRayMatrix };

export const octosortMethod: MethodDescriptor = {
  id: 'octosort',
  label: 'octosort (fixed orders, culled, clipped, one draw)',
  description:
    'Eight precomputed orders; per frame only the octant passes and order ranges that can show geometry, clipped geometrically, in one multi-draw per object.',
  unavailableReason: (_caps: Capabilities) => null,
  create: (ctx, options) => {
    const o = octosortOptions(options);
    return o.scope === 'scene' ? new SceneOctosortMethod(ctx, o) : new OctosortMethod(ctx, o);
  },
  // The drawer's one index buffer: 8 octant orders, then all 18 outside orders or the slots.
  // A split mesh drawn raster-neutrally (prepare(): pieceMeshOrders, PieceVertices) indexes
  // its piece stream of 3 vertices per piece instead, and holds that stream: 3 vertices of
  // PIECE_VERTEX_LAYOUT per piece (216 bytes), and with pieceClip (the default) the edge
  // scales beside it (36 bytes per piece; counted whether or not the device has the extension:
  // an estimate made before any context is asked must not fall short).
  meshBytes: ({ triangles, vertices, pieces }, options) => {
    const o = octosortOptions(options);
    const neutral = o.raster === 'neutral' && (pieces ?? 0) > 0;
    const bytes = indexBytesFor(neutral ? 3 * triangles : vertices);
    const residency = outsideResidency(o.outside, triangles, bytes);
    const extra = residency === 'all' ? OUTSIDE_ORDER_COUNT : residency === 'slots' ? o.outsideSlots : 0;
    const stream = neutral ? triangles * (PIECE_STREAM_BYTES_PER_PIECE + (o.pieceClip ? PIECE_EDGE_SCALE_BYTES_PER_PIECE : 0)) : 0;
    return (OCTANTS + extra) * 3 * triangles * bytes + stream;
  },
};
