import type { MeshOrders } from '../core/mesh-orders';
import { indexTypeFor } from '../core/mesh';
import { ObjectView } from '../core/object-view';
import { ALL_OUTSIDE_RESIDENT, isPlainPlan, planOctosort, type OutsideLookup } from '../core/octosort-plan';
import { OCTANTS, OUTSIDE_ORDER_COUNT } from '../core/orders';
import { OutsideOrderCache } from '../core/outside-order-cache';
import { ALL_CULLING, PassPlan, type PlanOptions } from '../core/plan';
import { windowToRayMatrix } from '../core/ray-matrix';
import { OCTOSORT_UNIFORMS } from './chunks';
import { octosortFeatures, type OctosortFeatureOptions, type OctosortFeatures } from './features';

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

/** What the drawer needs of a frame, per object: column-major 4x4 matrices and the viewport. */
export interface DrawView {
  readonly modelMatrix: ArrayLike<number>;
  readonly viewMatrix: ArrayLike<number>;
  /** A perspective projection (the ray test assumes the usual form, without skew). */
  readonly projectionMatrix: ArrayLike<number>;
  /** [x, y, width, height] as given to gl.viewport. */
  readonly viewport: ArrayLike<number>;
}

/** A frame's plan for one object (reused by the drawer: read it before the next `plan`). */
export class DrawPlan {
  readonly passes = new PassPlan();
  readonly view = new ObjectView();
  /** Octant passes with clipping and the ray test; false: one plain draw. */
  clipped = false;
  readonly windowToRay = new Float32Array(9);
  clipMarginPerW = 0;
  /** Triangles the draws submit. */
  get triangles(): number {
    return this.passes.trianglesSubmitted;
  }
}

export interface DrawOptions {
  /** Apply the fragment ray test in clipped passes (default true; tests switch it off to count rasterised fragments). */
  readonly rayTest?: boolean;
}

interface Locations {
  readonly cameraModel: WebGLUniformLocation | null;
  readonly clipMarginPerW: WebGLUniformLocation | null;
  readonly octants: WebGLUniformLocation | null;
  readonly windowToRay: WebGLUniformLocation | null;
  readonly rayTest: WebGLUniformLocation | null;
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
 * Context loss: the drawer keeps a reference to its index data; after `webglcontextrestored`
 * call `restore()` (the app's own programs are new objects then; locations are looked up again).
 */
export class OctosortDrawer {
  readonly triangleCount: number;
  readonly vertexCount: number;
  /** gl.UNSIGNED_SHORT or gl.UNSIGNED_INT. */
  readonly indexType: number;
  readonly indexBytes: 2 | 4;
  features: OctosortFeatures;
  private buffer: WebGLBuffer | null = null;
  private readonly data: Uint16Array | Uint32Array;
  private readonly planOptions: PlanOptions;
  private readonly plainSinglePass: boolean;
  private readonly clipMarginPx: number;
  private readonly outside: OutsideLookup | null;
  private readonly cache: OutsideOrderCache | null;
  private readonly current = new DrawPlan();
  private readonly locations = new WeakMap<WebGLProgram, Locations>();
  private readonly counts = new Int32Array(OCTANTS);
  private readonly offsets = new Int32Array(OCTANTS);
  private readonly octants = new Int32Array(OCTANTS);
  private disposed = false;

  constructor(
    private readonly gl: WebGL2RenderingContext,
    readonly mesh: MeshOrders,
    private readonly options: OctosortDrawerOptions = {},
  ) {
    const T = (this.triangleCount = mesh.triangleCount);
    this.vertexCount = mesh.vertexCount;
    if (mesh.orders.triangleCount !== T || mesh.orders.indices.length !== OCTANTS * 3 * T) {
      throw new RangeError(`${this.label}: the orders hold ${mesh.orders.indices.length} indices, expected ${OCTANTS * 3 * T} for ${T} triangles`);
    }
    if (mesh.outside && mesh.outside.indices.length !== OUTSIDE_ORDER_COUNT * 3 * T) {
      throw new RangeError(`${this.label}: the outside orders hold ${mesh.outside.indices.length} indices, expected ${OUTSIDE_ORDER_COUNT * 3 * T}`);
    }
    const margin = options.clipMarginPx ?? 0.25;
    if (!(margin >= 0) || !Number.isFinite(margin)) throw new RangeError(`${this.label}: clipMarginPx=${margin} is not a number >= 0`);
    this.clipMarginPx = margin;
    this.plainSinglePass = options.plainSinglePass ?? true;
    this.planOptions = { ...ALL_CULLING, ...options.culling };
    this.features = octosortFeatures(gl, options);
    const wide = indexTypeFor(mesh.vertexCount) === 'uint32';
    this.indexBytes = wide ? 4 : 2;
    this.indexType = wide ? gl.UNSIGNED_INT : gl.UNSIGNED_SHORT;

    const slots = mesh.outside ? 0 : options.outsideSlots ? options.outsideSlots.count : 0;
    const orderCount = OCTANTS + (mesh.outside ? OUTSIDE_ORDER_COUNT : slots);
    const data = wide ? new Uint32Array(orderCount * 3 * T) : new Uint16Array(orderCount * 3 * T);
    data.set(mesh.orders.indices);
    if (mesh.outside) data.set(mesh.outside.indices, OCTANTS * 3 * T);
    // Free slots hold zeros (degenerate triangles); a slot is never drawn before it is filled.
    this.data = data;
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
  }

  get label(): string {
    return this.options.label ?? 'octosort';
  }

  /** GPU bytes of the index buffer. */
  get byteLength(): number {
    return this.data.byteLength;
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
    const p = this.current;
    const v = p.view.update(view.modelMatrix, view.viewMatrix, view.projectionMatrix);
    planOctosort({ bounds: this.mesh.bounds, cameraModel: v.cameraModel, mvp: v.mvp, orders: this.mesh.orders, options: this.planOptions, outside: this.outside }, p.passes);
    p.clipped = p.passes.passes.length > 0 && !isPlainPlan(p.passes, this.plainSinglePass);
    if (p.clipped) {
      const vp = view.viewport;
      p.clipMarginPerW = windowToRayMatrix(v.modelView, view.projectionMatrix, vp[2], vp[3], this.clipMarginPx, p.windowToRay, vp[0], vp[1]);
    }
    return p;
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
    const loc = this.locationsOf(program);
    const T = this.triangleCount, bytes = this.indexBytes;
    for (let i = 0; i < n; i++) {
      const pass = passes[i];
      this.counts[i] = pass.count * 3;
      this.offsets[i] = (pass.octant * T + pass.first) * 3 * bytes;
      this.octants[i] = pass.octant;
    }
    const previousElements = gl.getParameter(gl.ELEMENT_ARRAY_BUFFER_BINDING) as WebGLBuffer | null;
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, this.buffer);
    let calls = 0;
    if (!plan.clipped) {
      if (loc.rayTest) gl.uniform1i(loc.rayTest, 0);
      gl.drawElements(gl.TRIANGLES, this.counts[0], this.indexType, this.offsets[0]);
      calls = 1;
    } else {
      if (!loc.windowToRay || !loc.octants) {
        gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, previousElements);
        throw new Error(`${this.label}: the program in use lacks ${OCTOSORT_UNIFORMS.windowToRay} or ${OCTOSORT_UNIFORMS.octants}: include OCTOSORT_VERTEX_CHUNK and OCTOSORT_FRAGMENT_CHUNK and call octosortVertex() and octosortKeepFragment()`);
      }
      const c = plan.view.cameraModel;
      if (loc.cameraModel) gl.uniform3f(loc.cameraModel, c[0], c[1], c[2]);
      if (loc.clipMarginPerW) gl.uniform1f(loc.clipMarginPerW, plan.clipMarginPerW);
      if (loc.rayTest) gl.uniform1i(loc.rayTest, options.rayTest === false ? 0 : 1);
      gl.uniformMatrix3fv(loc.windowToRay, false, plan.windowToRay);
      const clip0 = this.features.clipDistance0;
      // Clip distances are global enables: on only around these passes (a plane left enabled
      // that a later shader does not write is undefined), then back as they were.
      let wasEnabled = 0;
      if (clip0 !== null) {
        for (let i = 0; i < 3; i++) {
          if (gl.isEnabled(clip0 + i)) wasEnabled |= 1 << i;
          else gl.enable(clip0 + i);
        }
      }
      const multi = this.features.multiDrawExtension;
      if (multi) {
        gl.uniform1iv(loc.octants, this.octants);
        multi.multiDrawElementsWEBGL(gl.TRIANGLES, this.counts, 0, this.indexType, this.offsets, 0, n);
        calls = 1;
      } else {
        for (let i = 0; i < n; i++) {
          gl.uniform1i(loc.octants, this.octants[i]);
          gl.drawElements(gl.TRIANGLES, this.counts[i], this.indexType, this.offsets[i]);
        }
        calls = n;
      }
      if (clip0 !== null) for (let i = 0; i < 3; i++) if (!(wasEnabled & (1 << i))) gl.disable(clip0 + i);
    }
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, previousElements);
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
    this.features = octosortFeatures(gl, this.options);
    const b = gl.createBuffer();
    if (!b) {
      if (gl.isContextLost()) return; // restore() again after webglcontextrestored
      throw new Error(`${this.label}: createBuffer failed`);
    }
    this.buffer = b;
    this.withElementBuffer(() => gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, this.data, gl.STATIC_DRAW));
  }

  /** Frees the index buffer and the slot bookkeeping. Idempotent. */
  dispose(): void {
    if (this.disposed) return;
    this.disposed = true;
    this.cache?.dispose();
    if (this.buffer) this.gl.deleteBuffer(this.buffer);
    this.buffer = null;
  }

  /** Writes indices at `indexOffset` into the retained data and the GL buffer (a filled slot). */
  private upload(indexOffset: number, indices: Uint32Array): void {
    if (this.disposed) return;
    this.data.set(indices, indexOffset);
    if (!this.buffer || this.gl.isContextLost()) return; // restore() re-uploads the retained data
    const part = this.data.subarray(indexOffset, indexOffset + indices.length);
    this.withElementBuffer(() => this.gl.bufferSubData(this.gl.ELEMENT_ARRAY_BUFFER, indexOffset * this.indexBytes, part));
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

  private locationsOf(program: WebGLProgram): Locations {
    let loc = this.locations.get(program);
    if (!loc) {
      const gl = this.gl;
      const at = (name: string) => gl.getUniformLocation(program, name);
      loc = {
        cameraModel: at(OCTOSORT_UNIFORMS.cameraModel),
        clipMarginPerW: at(OCTOSORT_UNIFORMS.clipMarginPerW),
        octants: at(OCTOSORT_UNIFORMS.octants),
        windowToRay: at(OCTOSORT_UNIFORMS.windowToRay),
        rayTest: at(OCTOSORT_UNIFORMS.rayTest),
      };
      this.locations.set(program, loc);
    }
    return loc;
  }
}
