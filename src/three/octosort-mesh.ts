import { BufferAttribute, BufferGeometry, InterleavedBuffer, InterleavedBufferAttribute, Vector3, Vector4, type Camera, type Material, type Mesh, type Object3D, type WebGLRenderer } from 'three';
import type { Mesh as CoreMesh } from '../core/mesh';
import { pieceClipPlanes, PIECE_CLIP_FLOATS } from '../core/split/piece-clip';
import type { MeshOrders } from '../core/mesh-orders';
import { ALL_OUTSIDE_RESIDENT } from '../core/octosort-plan';
import { ALL_CULLING } from '../core/plan';
import type { MeshInput, PreparedOrders } from '../core/prepare-orders';
import { interpolateSplitAttributes } from '../core/split-attributes';
import type { SplitMode } from '../core/split/index';
import { DrawPlan, planDraws, type DrawPlannerSettings } from '../webgl/draw-plan';
import { octosortFeatures, type OctosortFeatureOptions, type OctosortFeatures } from '../webgl/features';
import { LocationCache, PassDraws } from '../webgl/pass-draws';
import { enableClipDistances, restoreClipDistances } from '../webgl/clip-distance-state';
import type { OctosortWorker } from '../worker/client';
import { defaultBuilder, mainThreadBuilder, workerBuilder, type OrderBuilder } from './builder';
import { OctosortThreeError } from './errors';
import { gather, orderIndex, readGeometry, toFloat32 } from './geometry';
import { patchMaterial, pieceClipPixelOf, unpatchMaterial } from './material-patch';
import { PIECE_EDGE_ATTRIBUTES, PIECE_EDGE_SCALE_ATTRIBUTE } from './shader-inject';
import { DEFAULT_PIECE_CLIP_MARGIN_PX } from '../core/octosort-options';
import { pieceEdgeScales } from '../core/split/piece-edge-scales';
import { validateMesh } from './validate';

export interface OctosortThreeOptions extends OctosortFeatureOptions {
  /** Preprocessing (splitting, see prepareOrders): 'none' (default), 'long', 'intersections' or 'all'. */
  readonly prepare?: SplitMode;
  /** The 18 outside orders (one plain draw for a camera outside the box): 'auto' (default: when they fit 64 MiB), 'all', 'off'. */
  readonly outside?: 'auto' | 'all' | 'off';
  /**
   * Where preprocessing and orders are built: an OctosortWorker of yours, false for this
   * thread, or by default one shared module worker (this thread where Worker is unavailable).
   */
  readonly worker?: OctosortWorker | false;
  /** Widening of the octant clip planes, in pixels (see the vertex chunk). Default 0.25. */
  readonly clipMarginPx?: number;
  readonly onProgress?: (stage: 'prepare' | 'orders', fraction: number) => void;
  /** The fragment ray test in clipped passes (default true; tests switch it off to count the fragments the clip planes let through). */
  readonly rayTest?: boolean;
  /**
   * How a split mesh (prepare other than 'none', or a baked file's split) is drawn: 'neutral'
   * (default) draws each piece as its source triangle with a fragment test that keeps the
   * piece's part (octosort/webgl's piece chunks), so coverage is the unsplit mesh's exactly;
   * 'retess' draws the split triangles as they are (their new vertices snap to the raster on
   * their own: lines along split edges that are contours). 'neutral' costs a vertex stream of
   * 3 vertices per piece (every attribute, plus 3 vec4 edge tests: 216 B per piece with
   * position and normal) and the material's own program variant, so a material shared with a
   * mesh drawn otherwise is refused.
   */
  readonly raster?: 'neutral' | 'retess';
  /**
   * raster 'neutral' (default true): clip each piece's source triangle to the piece plus a band
   * of pieceClipMarginPx with gl_ClipDistance[3..5], so a source cut in k pieces is no longer
   * rasterised k times whole (fragments 1.00-1.03x the unsplit mesh's instead of up to 13x);
   * the piece test still decides every fragment, so the image is the same. Costs one vec3
   * attribute per piece vertex (36 B per piece). Off where WEBGL_clip_cull_distance is missing,
   * with clip 'discard', and for a RawShaderMaterial (its shader need not declare the
   * modelViewMatrix and projectionMatrix the band is computed from).
   */
  readonly pieceClip?: boolean;
  /** pieceClip's band in pixels on screen (default 1/16: it only has to cover vertex snapping); meshes sharing a material must agree on it. */
  readonly pieceClipMarginPx?: number;
}

/** What octosort submitted for the mesh in its last rendered frame. */
export interface OctosortFrameInfo {
  /** 'outside': one draw of an outside order; 'single': one octant pass, unclipped; 'clipped': octant passes; 'orthographic': one full octant order; 'culled'; 'bypass': three drew the whole mesh itself (a scene.overrideMaterial). */
  mode: 'outside' | 'single' | 'clipped' | 'orthographic' | 'culled' | 'bypass' | 'none';
  passes: number;
  triangles: number;
  /** GL draw calls: three's own draw plus octosort's (clipped frames: three's draw has 0 indices, octosort's follow). */
  calls: number;
}

const attached = new WeakSet<Object3D>();

/**
 * Where the orders come from when not from the options' worker: the GLTFLoader plugin's
 * stored orders (gltf-plugin.ts). Not a public option: its builder checks the file's orders
 * against the mesh (src/io/baked) and falls back to `fallback`, the options' own builder.
 */
export const ORDER_SOURCE = Symbol('octosort/three order source');
export type OrderSource = (fallback: OrderBuilder) => OrderBuilder;
interface InternalOptions extends OctosortThreeOptions {
  readonly [ORDER_SOURCE]?: OrderSource;
}

/**
 * octosort for one THREE.Mesh, in place: exact back-to-front order of its triangles from
 * every camera, through three's public API.
 *
 * How it draws (WebGLRenderer r187):
 * - The mesh gets an octosort geometry: the user's attributes (shared, not copied; new ones
 *   after a split), and one index attribute with every order back to back (orderIndex).
 * - `onBeforeRender` plans in the mesh's local space (matrixWorld, the camera's view and
 *   projection, the current viewport). A plain plan (camera outside the box: one outside
 *   order; or a single octant pass) becomes `geometry.setDrawRange`, and three's own draw is
 *   the one draw, exactly three's single-sided cost. A clipped plan sets an empty draw range:
 *   three still binds the program, uniforms, vertex array and blend state and issues an empty
 *   draw, and `onAfterRender`, with all of that still bound, issues the octant passes (one
 *   multi-draw, or a draw per pass) with the clip distances enabled around them only.
 * - Afterwards the draw range is put back to one whole order, so shadow maps, raycasting and
 *   other passes see every triangle exactly once.
 * - The material gets octosort's GLSL chunks through onBeforeCompile (material-patch.ts).
 * Until the orders arrive (from the worker), the mesh is untouched and three draws it as before.
 */
export class OctosortMesh {
  /** Resolves once octosort draws the mesh; rejects with the build's error (the mesh stays as it was). */
  readonly ready: Promise<this>;
  readonly label: string;
  /** What the last frame submitted (for tests and statistics). */
  readonly frame: OctosortFrameInfo = { mode: 'none', passes: 0, triangles: 0, calls: 0 };
  /** True once the mesh is drawn from a split's pieces, raster-neutrally (option `raster`). */
  rasterNeutral = false;
  /** True while the last frame clipped each piece (option pieceClip, a split drawn raster-neutrally, clip distances on this context). */
  pieceClip = false;
  /** The geometry carries pieceClip's attribute and the material its chunk (the features decide per frame). */
  private pieceClipBuilt = false;
  /** CLIP_DISTANCE3..5 the app had on before this mesh's draw (bit i), when pieceClip enabled them. */
  private pieceClipWasEnabled = -1;
  private readonly original: BufferGeometry;
  private readonly material: Material;
  private geometry: BufferGeometry | null = null;
  /** Attributes made for the octosort geometry (a split's), disposed with it; the rest are the user's. */
  private readonly ownAttributes = new Set<string>();
  private settings: DrawPlannerSettings | null = null;
  private triangleCount = 0;
  private indexBytes: 2 | 4 = 2;
  private readonly plan = new DrawPlan();
  private readonly draws = new PassDraws();
  private readonly locations = new LocationCache();
  private readonly viewport = new Vector4();
  private readonly viewportArray = [0, 0, 0, 0];
  private readonly eye = new Vector3();
  private readonly ahead = new Vector3();
  private pending = false;
  private disposed = false;
  private hooked = false;
  private readonly ownHooks: { before: boolean; after: boolean };
  private readonly previousBefore: Object3D['onBeforeRender'];
  private readonly previousAfter: Object3D['onAfterRender'];
  private readonly featureOptions: OctosortFeatureOptions;

  constructor(readonly mesh: Mesh, private readonly options: OctosortThreeOptions = {}) {
    this.label = `octosort/three(${mesh.name || mesh.uuid.slice(0, 8)})`;
    if (attached.has(mesh)) throw new OctosortThreeError(`${this.label}: the mesh is already drawn by octosort (dispose the first OctosortMesh)`);
    validateMesh(mesh, this.label);
    const margin = options.clipMarginPx ?? 0.25;
    if (!(margin >= 0) || !Number.isFinite(margin)) throw new OctosortThreeError(`${this.label}: clipMarginPx=${margin} is not a number >= 0`);
    const pieceMargin = options.pieceClipMarginPx ?? DEFAULT_PIECE_CLIP_MARGIN_PX;
    if (!(pieceMargin >= 0) || !Number.isFinite(pieceMargin)) throw new OctosortThreeError(`${this.label}: pieceClipMarginPx=${pieceMargin} is not a number >= 0`);
    attached.add(mesh);
    this.original = mesh.geometry;
    this.material = mesh.material as Material;
    this.featureOptions = { ...(options.clip ? { clip: options.clip } : {}), ...(options.multiDraw ? { multiDraw: options.multiDraw } : {}) };
    this.ownHooks = { before: Object.prototype.hasOwnProperty.call(mesh, 'onBeforeRender'), after: Object.prototype.hasOwnProperty.call(mesh, 'onAfterRender') };
    this.previousBefore = mesh.onBeforeRender;
    this.previousAfter = mesh.onAfterRender;
    const own: OrderBuilder = options.worker === false ? mainThreadBuilder : options.worker ? workerBuilder(options.worker) : defaultBuilder;
    const source = (options as InternalOptions)[ORDER_SOURCE];
    const builder = source ? source(own) : own;
    this.ready = this.build(builder).then(
      () => this,
      (e: unknown) => {
        if (!this.disposed) attached.delete(mesh);
        throw e;
      },
    );
  }

  /** Frees octosort's index and hooks and gives the mesh its own geometry and material state back. Idempotent. */
  dispose(): void {
    if (this.disposed) return;
    this.disposed = true;
    attached.delete(this.mesh);
    if (!this.geometry) return;
    const mesh = this.mesh;
    if (mesh.geometry === this.geometry) mesh.geometry = this.original;
    if (this.ownHooks.before) mesh.onBeforeRender = this.previousBefore;
    else delete (mesh as Partial<Object3D>).onBeforeRender;
    if (this.ownHooks.after) mesh.onAfterRender = this.previousAfter;
    else delete (mesh as Partial<Object3D>).onAfterRender;
    if (this.hooked) unpatchMaterial(this.material);
    // three's geometry dispose deletes the GPU buffers of every attribute the geometry holds:
    // take the user's (shared) attributes out first, so only octosort's index (and a split's
    // own attributes) go; the user's geometry keeps its buffers and vertex arrays.
    const g = this.geometry;
    for (const name of Object.keys(g.attributes)) if (!this.ownAttributes.has(name)) g.deleteAttribute(name);
    g.dispose();
    this.geometry = null;
  }

  private async build(builder: OrderBuilder): Promise<void> {
    const source = this.original;
    const input = readGeometry(source);
    const prepare = this.options.prepare ?? 'none';
    const outside = this.options.outside ?? 'auto';
    const progress = this.options.onProgress ? { onProgress: this.options.onProgress } : {};
    const extras = Object.keys(source.attributes).filter((n) => n !== 'position' && n !== 'normal');
    // With a split and attributes to interpolate, the orders are built again for the final
    // vertices (seam vertices may be duplicated), so the first build skips the outside orders.
    // Drawn raster-neutrally, a split needs no second build (its pieces take every attribute
    // from their source's corners); re-tessellated with attributes to interpolate, it does.
    const neutral = (this.options.raster ?? 'neutral') === 'neutral';
    if (this.options.raster !== undefined && this.options.raster !== 'neutral' && this.options.raster !== 'retess') {
      throw new OctosortThreeError(`${this.label}: raster '${String(this.options.raster)}' is not 'neutral' or 'retess'`);
    }
    let prepared = await builder(input, { prepare, outside: prepare !== 'none' && extras.length > 0 && !neutral ? 'off' : outside, ...progress });
    if (this.disposed) return;
    const g = new BufferGeometry();
    g.name = source.name ? `${source.name} (octosort)` : 'octosort';
    let orders = prepared.orders, pieces = false;
    // A baked file's split (the GLTFLoader plugin) is the geometry itself: re-tessellated, it is drawn as it is.
    if (!prepared.sourceTriangles || (!neutral && prepared.positions === input.positions)) {
      for (const name of Object.keys(source.attributes)) g.setAttribute(name, source.attributes[name]);
    } else if (neutral && prepared.pieces) {
      orders = this.pieceGeometry(g, prepared);
      pieces = this.rasterNeutral = true;
    } else {
      prepared = await this.splitGeometry(g, input, prepared, extras, builder, outside);
      if (this.disposed) return;
      orders = prepared.orders;
    }
    g.setIndex(orderIndex(orders));
    this.attach(g, orders, pieces);
  }

  /**
   * A split drawn raster-neutrally (core piece-clip.ts): piece t is vertices 3t..3t+2, its
   * source triangle's corners A, B, C with every attribute of the user's geometry at them (no
   * interpolation: the source's own values), plus its three edge tests as vec4 attributes
   * (PIECE_EDGE_ATTRIBUTES, one interleaved buffer, the same on the piece's 3 vertices). The
   * orders are the split mesh's (the same rank tables: piece t is split triangle t), their
   * index data gathered over this stream, so gl_VertexID % 3 is the corner.
   */
  private pieceGeometry(g: BufferGeometry, prepared: PreparedOrders): MeshOrders {
    const source = prepared.sourceTriangles!, p = prepared.pieces!, T = source.length;
    const own = (name: string, attribute: BufferAttribute | InterleavedBufferAttribute) => {
      g.setAttribute(name, attribute);
      this.ownAttributes.add(name);
    };
    const vertexOf = new Uint32Array(3 * T);
    for (let t = 0; t < T; t++) for (let k = 0; k < 3; k++) vertexOf[t * 3 + k] = p.original.indices[source[t] * 3 + k];
    for (const name of Object.keys(this.original.attributes)) {
      const a = this.original.getAttribute(name);
      own(name, new BufferAttribute(gather(toFloat32(a), a.itemSize, vertexOf), a.itemSize));
    }
    const split: CoreMesh = { positions: prepared.positions, indices: prepared.indices, normals: prepared.normals ?? new Float32Array(0), bounds: prepared.orders.bounds };
    const planes = p.planes ?? pieceClipPlanes({ ...p.original, bounds: split.bounds }, split, source, p.reference);
    const edges = new Float32Array(3 * T * PIECE_CLIP_FLOATS);
    for (let v = 0; v < 3 * T; v++) edges.set(planes.subarray(((v / 3) | 0) * PIECE_CLIP_FLOATS, (((v / 3) | 0) + 1) * PIECE_CLIP_FLOATS), v * PIECE_CLIP_FLOATS);
    const buffer = new InterleavedBuffer(edges, PIECE_CLIP_FLOATS);
    PIECE_EDGE_ATTRIBUTES.forEach((name, k) => own(name, new InterleavedBufferAttribute(buffer, 4, k * 4)));
    // pieceClip: per piece vertex each test's gradient length (vertex 3t + k is corner k of piece t, as pieceEdgeScales lays it out).
    const raw = (this.material as { isRawShaderMaterial?: boolean }).isRawShaderMaterial === true;
    if (this.options.pieceClip !== false && !raw) {
      own(PIECE_EDGE_SCALE_ATTRIBUTE, new BufferAttribute(pieceEdgeScales(p.original, source, planes), 3));
      this.pieceClipBuilt = true;
    }
    const identity = new Uint32Array(3 * T);
    for (let i = 0; i < identity.length; i++) identity[i] = i;
    // Rank tables only (expanded index data would name the split mesh's vertices).
    const { indices: _expanded, ...ranks } = prepared.orders.orders;
    const outside = prepared.orders.outside;
    return {
      vertexCount: 3 * T, triangleCount: T, bounds: prepared.orders.bounds, orders: ranks, triangles: identity,
      ...(outside && !outside.indices ? { outside } : {}),
    };
  }

  /** A split's vertices: positions and normals from the split, every other attribute interpolated. */
  private async splitGeometry(g: BufferGeometry, input: MeshInput, prepared: PreparedOrders, extras: string[], builder: OrderBuilder, outside: 'auto' | 'all' | 'off'): Promise<PreparedOrders> {
    const own = (name: string, values: Float32Array, itemSize: number) => {
      g.setAttribute(name, new BufferAttribute(values, itemSize));
      this.ownAttributes.add(name);
    };
    if (extras.length === 0) {
      own('position', prepared.positions, 3);
      if (prepared.normals && this.original.getAttribute('normal')) own('normal', prepared.normals, 3);
      return prepared;
    }
    const attrs = extras.map((name) => {
      const a = this.original.getAttribute(name);
      return { name, values: toFloat32(a), itemSize: a.itemSize };
    });
    const r = interpolateSplitAttributes(input, { positions: prepared.positions, indices: prepared.indices, sourceTriangles: prepared.sourceTriangles! }, attrs);
    const positions = gather(prepared.positions, 3, r.vertexOf);
    own('position', positions, 3);
    if (prepared.normals && this.original.getAttribute('normal')) own('normal', gather(prepared.normals, 3, r.vertexOf), 3);
    attrs.forEach((a, i) => own(a.name, r.values[i], a.itemSize));
    return builder({ positions, indices: r.indices }, { prepare: 'none', outside });
  }

  private attach(g: BufferGeometry, orders: MeshOrders, pieces: boolean): void {
    const T = (this.triangleCount = orders.triangleCount);
    this.indexBytes = g.index!.array instanceof Uint32Array ? 4 : 2;
    this.settings = {
      bounds: orders.bounds,
      orders: orders.orders,
      planOptions: ALL_CULLING,
      outside: orders.outside ? ALL_OUTSIDE_RESIDENT : null,
      plainSinglePass: true,
      clipMarginPx: this.options.clipMarginPx ?? 0.25,
    };
    g.setDrawRange(0, 3 * T);
    const src = this.original;
    if (!src.boundingBox) src.computeBoundingBox();
    if (!src.boundingSphere) src.computeBoundingSphere();
    g.boundingBox = src.boundingBox!.clone();
    g.boundingSphere = src.boundingSphere!.clone();
    if (g.attributes.position !== src.attributes.position) {
      g.computeBoundingBox();
      g.computeBoundingSphere();
    }
    this.geometry = g;
    patchMaterial(this.material, (r) => this.features(r), this.featureOptions, this.label, pieces ? (this.pieceClipBuilt ? 'clip' : 'test') : 'none', this.options.pieceClipMarginPx ?? DEFAULT_PIECE_CLIP_MARGIN_PX);
    this.hooked = true;
    const mesh = this.mesh, self = this, before = this.previousBefore, after = this.previousAfter;
    mesh.onBeforeRender = function (renderer, scene, camera, geometry, material, group) {
      before.call(this, renderer, scene, camera, geometry, material, group);
      self.beforeRender(renderer, camera, geometry, material);
    };
    mesh.onAfterRender = function (renderer, scene, camera, geometry, material, group) {
      self.afterRender(renderer, geometry);
      after.call(this, renderer, scene, camera, geometry, material, group);
    };
    mesh.geometry = g;
  }

  private beforeRender(renderer: WebGLRenderer, camera: Camera, geometry: BufferGeometry, material: Material): void {
    const g = this.geometry, s = this.settings;
    this.pending = false;
    if (!g || !s || geometry !== g) return;
    this.pieceClip = false;
    this.planFrame(renderer, camera, g, s, material);
    if (this.frame.mode !== 'bypass' && this.frame.mode !== 'culled') this.enablePieceClip(renderer);
  }

  /**
   * pieceClip around this mesh's draws (three's own and the clipped passes of afterRender):
   * the band's uniform for this viewport, CLIP_DISTANCE3..5 on, each put back in afterRender
   * as the app had it.
   */
  private enablePieceClip(renderer: WebGLRenderer): void {
    const clip0 = this.pieceClipBuilt ? this.features(renderer).clipDistance0 : null;
    this.pieceClip = clip0 !== null;
    const pixel = pieceClipPixelOf(this.material);
    if (clip0 === null || !pixel) return;
    renderer.getCurrentViewport(this.viewport);
    const m = 2 * (this.options.pieceClipMarginPx ?? DEFAULT_PIECE_CLIP_MARGIN_PX);
    pixel.set(m / this.viewport.z, m / this.viewport.w);
    // As last known per context, not asked each frame (a synchronous GPU wait in Chrome).
    this.pieceClipWasEnabled = enableClipDistances(renderer.getContext() as WebGL2RenderingContext, clip0 + 3, 3);
  }

  private disablePieceClip(renderer: WebGLRenderer): void {
    const was = this.pieceClipWasEnabled;
    if (was < 0) return;
    this.pieceClipWasEnabled = -1;
    const clip0 = this.features(renderer).clipDistance0;
    if (clip0 === null) return;
    restoreClipDistances(renderer.getContext() as WebGL2RenderingContext, clip0 + 3, 3, was);
  }

  /** Plans the frame: three's own draw range (a plain plan), or none and the clipped passes pending for afterRender. */
  private planFrame(renderer: WebGLRenderer, camera: Camera, g: BufferGeometry, s: DrawPlannerSettings, material: Material): void {
    const T = this.triangleCount, f = this.frame;
    f.calls = 1;
    if (material !== this.material) {
      // scene.overrideMaterial (a depth or normal pass): no chunks in it, three draws every triangle once.
      g.setDrawRange(0, 3 * T);
      f.mode = 'bypass'; f.passes = 1; f.triangles = T;
      return;
    }
    if ((camera as { isOrthographicCamera?: boolean }).isOrthographicCamera) {
      // Parallel rays along d: s·p grows along every ray for s = sign(d), so the octant order
      // of the view direction, whole and unclipped, is the exact order for every pixel.
      this.eye.setFromMatrixPosition(camera.matrixWorld);
      camera.getWorldDirection(this.ahead).add(this.eye);
      this.mesh.worldToLocal(this.eye);
      this.mesh.worldToLocal(this.ahead).sub(this.eye);
      const o = (this.ahead.x > 0 ? 1 : 0) | (this.ahead.y > 0 ? 2 : 0) | (this.ahead.z > 0 ? 4 : 0);
      g.setDrawRange(o * 3 * T, 3 * T);
      f.mode = 'orthographic'; f.passes = 1; f.triangles = T;
      return;
    }
    renderer.getCurrentViewport(this.viewport);
    this.viewport.toArray(this.viewportArray);
    const plan = planDraws(s, { modelMatrix: this.mesh.matrixWorld.elements, viewMatrix: camera.matrixWorldInverse.elements, projectionMatrix: camera.projectionMatrix.elements, viewport: this.viewportArray }, this.plan);
    const passes = plan.passes.passes;
    f.passes = passes.length;
    f.triangles = plan.triangles;
    if (passes.length === 0) {
      g.setDrawRange(0, 0);
      f.mode = 'culled';
    } else if (!plan.clipped) {
      const p = passes[0];
      g.setDrawRange((p.octant * T + p.first) * 3, p.count * 3);
      f.mode = plan.passes.outsideOrder >= 0 ? 'outside' : 'single';
    } else {
      // three binds everything and draws 0 indices; afterRender draws the passes.
      g.setDrawRange(0, 0);
      f.mode = 'clipped';
      this.pending = true;
    }
  }

  private afterRender(renderer: WebGLRenderer, geometry: BufferGeometry): void {
    const g = this.geometry;
    if (!g || geometry !== g) return;
    try {
      this.drawPending(renderer);
    } finally {
      this.disablePieceClip(renderer);
    }
    g.setDrawRange(0, 3 * this.triangleCount);
  }

  private drawPending(renderer: WebGLRenderer): void {
    if (this.pending) {
      this.pending = false;
      const gl = renderer.getContext() as WebGL2RenderingContext;
      const program = gl.getParameter(gl.CURRENT_PROGRAM) as WebGLProgram | null;
      if (program) {
        const features = this.features(renderer);
        const layout = { triangleCount: this.triangleCount, indexBytes: this.indexBytes, indexType: this.indexBytes === 4 ? gl.UNSIGNED_INT : gl.UNSIGNED_SHORT, baseBytes: 0 };
        const n = this.draws.layOut(this.plan, layout);
        const calls = this.draws.drawClipped(gl, features, this.locations.of(gl, program), this.plan, n, layout.indexType, this.label, this.options.rayTest !== false);
        this.frame.calls += calls;
        renderer.info.render.calls += calls;
        renderer.info.render.triangles += this.plan.triangles;
      }
    }
  }

  /** The context's features for these options; looked up again after a context restore (new extension objects). */
  private features(renderer: WebGLRenderer): OctosortFeatures {
    return featuresOf(renderer, this.featureOptions);
  }
}

const featureCache = new WeakMap<WebGLRenderer, Map<string, OctosortFeatures>>();

/** The context's octosort features for these options (cached per renderer, dropped on a context restore). */
export function featuresOf(renderer: WebGLRenderer, options: OctosortFeatureOptions): OctosortFeatures {
  let perOptions = featureCache.get(renderer);
  if (!perOptions) {
    const map = (perOptions = new Map());
    featureCache.set(renderer, map);
    // three's own restore listener was added first, so the context is ready when this runs.
    renderer.domElement.addEventListener('webglcontextrestored', () => map.clear());
  }
  const key = `${options.clip ?? 'auto'}:${options.multiDraw ?? 'auto'}`;
  let f = perOptions.get(key);
  if (!f) {
    f = octosortFeatures(renderer.getContext() as WebGL2RenderingContext, options);
    perOptions.set(key, f);
  }
  return f;
}


/** `await octosort(mesh)`: draws the mesh with exact triangle order from here on (see OctosortMesh). */
export async function octosort(mesh: Mesh, options?: OctosortThreeOptions): Promise<OctosortMesh> {
  return new OctosortMesh(mesh, options).ready;
}

