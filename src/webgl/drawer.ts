import { checkMeshOrders, forEachOrderIndexChunk, meshOrdersByteLength, type MeshOrders } from '../core/mesh-orders';
import { indexTypeFor } from '../core/mesh';
import { ALL_OUTSIDE_RESIDENT, type OutsideLookup } from '../core/octosort-plan';
import { OCTANTS, OUTSIDE_ORDER_COUNT } from '../core/orders';
import { OutsideOrderCache } from '../core/outside-order-cache';
import { ALL_CULLING, type PlanOptions } from '../core/plan';
import { DrawPlan, planDraws, type DrawPlannerSettings, type DrawView } from './draw-plan';
import { LocationCache, PassDraws, type IndexLayout } from './pass-draws';
import { octosortFeatures, type OctosortFeatureOptions, type OctosortFeatures } from './features';
import { clipDistanceStateChanged } from './clip-distance-state';

/**
 * Outside orders kept in a few resident slots, built on demand (for meshes whose 18 outside
 * orders would not fit GPU memory): `build(k)` returns outside order k (3T indices, from
 * `buildOutsideOrder` in a worker, say); until it arrives the camera's frames draw octant
 * passes (the same image, more work).
 */
export interface OutsideSlotsOption {
  readonly count: number;
  build(direction: number): Promise<Uint32Array>;
  onError?(message: string): void;
}

export interface OctosortDrawerOptions extends OctosortFeatureOptions {
  /** Pass culling and range limiting (all on by default; off reproduces the published 8 full passes). */
  readonly culling?: Partial<Pick<PlanOptions, 'cullByBounds' | 'cullByFrustum' | 'rangeLimit'>>;
  /** Widening of each clip plane in pixels on screen; must exceed the rasteriser's snapping. Default 0.25. */
  readonly clipMarginPx?: number;
  /** Draw a plan of one octant pass plainly (no clip planes, no ray test). Default true. */
  readonly plainSinglePass?: boolean;
  /** Resident outside-order slots, for MeshOrders built without `outside`. */
  readonly outsideSlots?: OutsideSlotsOption;
  /** Shows in error messages. */
  readonly label?: string;
}

export { DrawPlan, type DrawView };

export interface DrawOptions {
  /** Apply the fragment ray test in clipped passes (default true; tests switch it off to count rasterised fragments). */
  readonly rayTest?: boolean;
}

/**
 * octosort for a mesh the app draws itself (octosort/webgl). It owns one index buffer with
 * the mesh's orders; per frame `plan` decides the passes and `draw` issues them with the
 * app's own program and vertex array, which must be bound (and the program must include the
 * two GLSL chunks, or for plain plans at least draw the mesh's vertices).
 *
 * Index buffer layout: the 8 octant orders back to back, order o at index offset o * 3T, then
 * either the 18 outside orders (order k at (8 + k) * 3T) or the resident slots (slot j at
 * (8 + j) * 3T). 16-bit indices when the mesh has at most 65,536 vertices, else 32-bit.
 *
 * GL state: `draw` binds its index buffer to the bound vertex array and puts the previous
 * ELEMENT_ARRAY_BUFFER binding back afterwards; it enables the 3 clip distances only around
 * clipped passes and restores their previous enables; it sets the octosort uniforms of the
 * program in use (program state, which only octosort's uniforms touch). It never changes the
 * program, the vertex array, blending, depth or the framebuffer: those are the app's.
 *
 * Upload: the index data is made from the MeshOrders a chunk at a time (forEachOrderIndexChunk:
 * rank tables gathered from the mesh's triangles, or copied from expanded index data) and
 * written with bufferSubData, so the CPU never holds the whole buffer; nothing expanded is
 * kept afterwards (`cpuByteLength` says what is).
 *
 * Context loss: the drawer keeps the MeshOrders (and the filled slots' orders); after
 * `webglcontextrestored` call `restore()`, which uploads them again the same way (the app's
 * own programs are new objects then; locations are looked up again).
 */
export class OctosortDrawer {
  readonly triangleCount: number;
  readonly vertexCount: number;
  /** gl.UNSIGNED_SHORT or gl.UNSIGNED_INT. */
  readonly indexType: number;
  readonly indexBytes: 2 | 4;
  features: OctosortFeatures;
  private buffer: WebGLBuffer | null = null;
  /** Filled outside slots' index data by position in the buffer (in indices), what restore() uploads again after the stored orders. */
  private readonly slotParts: Array<{ at: number; data: Uint16Array | Uint32Array }> = [];
  private readonly bytes: number;
  /** Where draw() finds the orders in the buffer (one object, not one per draw). */
  private readonly layout: IndexLayout;
  private readonly planOptions: PlanOptions;
  private readonly plainSinglePass: boolean;
  private readonly clipMarginPx: number;
  private readonly outside: OutsideLookup | null;
  private readonly cache: OutsideOrderCache | null;
  private readonly planner: DrawPlannerSettings;
  private readonly current = new DrawPlan();
  private readonly locations = new LocationCache();
  private readonly draws = new PassDraws();
  private disposed = false;

  constructor(
    private readonly gl: WebGL2RenderingContext,
    readonly mesh: MeshOrders,
    private readonly options: OctosortDrawerOptions = {},
  ) {
    const T = (this.triangleCount = mesh.triangleCount);
    this.vertexCount = mesh.vertexCount;
    checkMeshOrders(mesh, this.label);
    const margin = options.clipMarginPx ?? 0.25;
    if (!(margin >= 0) || !Number.isFinite(margin)) throw new RangeError(`${this.label}: clipMarginPx=${margin} is not a number >= 0`);
    this.clipMarginPx = margin;
    this.plainSinglePass = options.plainSinglePass ?? true;
    this.planOptions = { ...ALL_CULLING, ...options.culling };
    this.features = octosortFeatures(gl, options);
    const wide = indexTypeFor(mesh.vertexCount) === 'uint32';
    this.indexBytes = wide ? 4 : 2;
    this.indexType = wide ? gl.UNSIGNED_INT : gl.UNSIGNED_SHORT;
    this.layout = { triangleCount: T, indexBytes: this.indexBytes, indexType: this.indexType, baseBytes: 0 };

    const slots = mesh.outside ? 0 : options.outsideSlots ? options.outsideSlots.count : 0;
    const orderCount = OCTANTS + (mesh.outside ? OUTSIDE_ORDER_COUNT : slots);
    // Free slots are not uploaded (the buffer starts zeroed: degenerate triangles); a slot is
    // never drawn before it is filled.
    this.bytes = orderCount * 3 * T * this.indexBytes;
    this.restore();

    if (mesh.outside) {
      this.outside = ALL_OUTSIDE_RESIDENT;
      this.cache = null;
    } else if (slots > 0 && options.outsideSlots) {
      const source = options.outsideSlots;
      const slotIndices = 3 * T;
      const cache = new OutsideOrderCache(
        slots,
        (k) => source.build(k),
        (slot, order) => this.upload((OCTANTS + slot) * slotIndices, order),
        (message) => (source.onError ?? ((m: string) => console.warn(`${this.label}: ${m}`)))(message),
      );
      this.cache = cache;
      this.outside = (k) => {
        const slot = cache.lookup(k);
        return slot < 0 ? -1 : OCTANTS + slot;
      };
    } else {
      this.outside = null;
      this.cache = null;
    }
    this.planner = { bounds: mesh.bounds, orders: mesh.orders, planOptions: this.planOptions, outside: this.outside, plainSinglePass: this.plainSinglePass, clipMarginPx: this.clipMarginPx };
  }

  get label(): string {
    return this.options.label ?? 'octosort';
  }

  /** GPU bytes of the index buffer. */
  get byteLength(): number {
    return this.bytes;
  }

  /**
   * CPU bytes this drawer keeps alive in typed arrays: the MeshOrders' own arrays (rank
   * tables and range data, or the expanded index data; not `triangles`, the app's mesh) and
   * the filled outside slots' orders, each needed for the plan or for restore(). The upload's
   * chunk scratch is not kept.
   */
  get cpuByteLength(): number {
    return meshOrdersByteLength(this.mesh) + this.slotParts.reduce((n, p) => n + p.data.byteLength, 0);
  }

  /** The vertex shader prelude for this drawer's features (see octosortFeatures). */
  get vertexPrelude(): string {
    return this.features.vertexPrelude;
  }

  /** The resident-slot bookkeeping, when the drawer keeps outside orders in slots. */
  get outsideCache(): OutsideOrderCache | null {
    return this.cache;
  }

  /**
   * Plans one object's draws for this frame: the culled, range-limited octant passes, or one
   * plain pass of an outside order. Allocates nothing; the returned plan is reused.
   */
  plan(view: DrawView): DrawPlan {
    return planDraws(this.planner, view, this.current);
  }

  /**
   * Issues a plan's draws (TRIANGLES) with the program and vertex array the app has bound.
   * Returns the number of draw calls. `plan` defaults to the last one planned.
   */
  draw(plan: DrawPlan = this.current, options: DrawOptions = {}): number {
    const gl = this.gl;
    if (this.disposed) throw new Error(`${this.label}: draw after dispose`);
    const passes = plan.passes.passes;
    const n = passes.length;
    if (n === 0 || !this.buffer) return 0;
    const program = gl.getParameter(gl.CURRENT_PROGRAM) as WebGLProgram | null;
    if (!program) throw new Error(`${this.label}: draw needs the app's program in use (gl.useProgram)`);
    const loc = this.locations.of(gl, program);
    const d = this.draws;
    d.layOut(plan, this.layout);
    const previousElements = gl.getParameter(gl.ELEMENT_ARRAY_BUFFER_BINDING) as WebGLBuffer | null;
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, this.buffer);
    let calls: number;
    try {
      if (!plan.clipped) {
        if (loc.rayTest) gl.uniform1i(loc.rayTest, 0);
        gl.drawElements(gl.TRIANGLES, d.counts[0], this.indexType, d.offsets[0]);
        calls = 1;
      } else {
        calls = d.drawClipped(gl, this.features, loc, plan, n, this.indexType, this.label, options.rayTest !== false);
      }
    } finally {
      gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, previousElements);
    }
    return calls;
  }

  /** Plans and draws in one call; returns the plan (for its counters). */
  planAndDraw(view: DrawView, options?: DrawOptions): DrawPlan {
    const p = this.plan(view);
    this.draw(p, options);
    return p;
  }

  /** Recreates the index buffer (after context loss) and looks the extensions up again. */
  restore(): void {
    const gl = this.gl;
    // Every enable is back to its default (off) in the restored context.
    clipDistanceStateChanged(gl);
    this.features = octosortFeatures(gl, this.options);
    const b = gl.createBuffer();
    if (!b) {
      if (gl.isContextLost()) return; // restore() again after webglcontextrestored
      throw new Error(`${this.label}: createBuffer failed`);
    }
    this.buffer = b;
    this.withElementBuffer(() => {
      gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, this.bytes, gl.STATIC_DRAW);
      forEachOrderIndexChunk(this.mesh, (at, data) => gl.bufferSubData(gl.ELEMENT_ARRAY_BUFFER, at * this.indexBytes, data));
      for (const part of this.slotParts) gl.bufferSubData(gl.ELEMENT_ARRAY_BUFFER, part.at * this.indexBytes, part.data);
    });
  }

  /** Frees the index buffer and the slot bookkeeping. Idempotent. */
  dispose(): void {
    if (this.disposed) return;
    this.disposed = true;
    this.cache?.dispose();
    if (this.buffer) this.gl.deleteBuffer(this.buffer);
    this.buffer = null;
  }

  /** Writes indices at `indexOffset` into the GL buffer and keeps them for restore() (a filled slot). */
  private upload(indexOffset: number, indices: Uint32Array): void {
    if (this.disposed) return;
    const data = this.indexBytes === 4 ? indices : Uint16Array.from(indices);
    const i = this.slotParts.findIndex((p) => p.at === indexOffset);
    if (i >= 0) this.slotParts[i] = { at: indexOffset, data };
    else this.slotParts.push({ at: indexOffset, data });
    if (!this.buffer || this.gl.isContextLost()) return; // restore() uploads the parts
    this.withElementBuffer(() => this.gl.bufferSubData(this.gl.ELEMENT_ARRAY_BUFFER, indexOffset * this.indexBytes, data));
  }

  /**
   * Runs `f` with this drawer's buffer on ELEMENT_ARRAY_BUFFER of no vertex array: that
   * binding is vertex-array state, and binding it while the app's vertex array is bound
   * would rewire the app's mesh. Both bindings are put back as they were.
   */
  private withElementBuffer(f: () => void): void {
    const gl = this.gl;
    const vao = gl.getParameter(gl.VERTEX_ARRAY_BINDING) as WebGLVertexArrayObject | null;
    gl.bindVertexArray(null);
    const previous = gl.getParameter(gl.ELEMENT_ARRAY_BUFFER_BINDING) as WebGLBuffer | null;
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, this.buffer);
    f();
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, previous);
    gl.bindVertexArray(vao);
  }
}
