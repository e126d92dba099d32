import type { DrawView } from './draw-plan';
import { DrawPlan } from './draw-plan';
import { ObjectView } from '../core/object-view';
import type { PassPlan } from '../core/plan';
import { ALL_CULLING, type PlanOptions } from '../core/plan';
import { DEFAULT_PIECE_CLIP_MARGIN_PX } from '../core/octosort-options';
import { windowToRayMatrix } from '../core/ray-matrix';
import { sceneOrderIndices, type SceneTree } from '../core/scene-tree/build';
import { scenePassOffset } from '../core/scene-tree/draw-ranges';
import { scenePieceOrderIndices, type ScenePieceLayout } from '../core/scene-tree/pieces';
import { planScene, ScenePlan } from '../core/scene-tree/plan';
import { LocationCache, PassDraws } from './pass-draws';
import { octosortFeatures, type OctosortFeatureOptions, type OctosortFeatures } from './features';
import { clipDistanceStateChanged, enableClipDistances, restoreClipDistances } from './clip-distance-state';

const IDENTITY = new Float32Array([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]);

export interface SceneDrawerOptions extends OctosortFeatureOptions {
  /** Per-cell culling and range limiting (all on by default). */
  readonly culling?: Partial<Pick<PlanOptions, 'cullByBounds' | 'cullByFrustum' | 'rangeLimit'>>;
  /** Widening of each clip plane in pixels on screen (as OctosortDrawerOptions.clipMarginPx). Default 0.25. */
  readonly clipMarginPx?: number;
  /** A cell planned as one octant pass is drawn plainly. Default true. */
  readonly plainSinglePass?: boolean;
  /** Draw cells the camera is outside of with their outside orders (default true). */
  readonly outside?: boolean;
  /**
   * 'retess' (default): the cut scene drawn as it is, indices = the tree's vertex ids (vertex
   * buffer: sceneVertexData). 'neutral': each piece drawn as its source triangle, indices =
   * the piece stream's vertex ids (vertex buffer: scenePieceVertexData; the app's program
   * adds the piece chunks), so the scene covers exactly the pixels it covers uncut.
   */
  readonly raster?: 'neutral' | 'retess';
  /** raster 'neutral': the piece stream's layout (core scenePieceLayout), when the app has made it for scenePieceVertexData already. */
  readonly pieceLayout?: ScenePieceLayout;
  /**
   * raster 'neutral' only (default false here: the app must feed the edge scales; method
   * octosort turns it on): clip each source triangle to its
   * piece plus a band of pieceClipMarginPx with CLIP_DISTANCE3..5 (0..2 are the octant planes), so
   * a cut source is no longer rasterised whole once per piece; the piece test still decides
   * in the band. Needs WEBGL_clip_cull_distance (without it the drawer draws as without the
   * option), the app's vertex shader writing gl_ClipDistance[3..5] (scene.vert's
   * octosortPieceClipDistances) from scenePieceEdgeScales and the uniform
   * `uPieceMarginPerW`, which the drawer sets.
   */
  readonly pieceClip?: boolean;
  /** pieceClip's band around each internal piece edge, in pixels on screen (OctosortOptions.pieceClipMarginPx). Default 1/16 (it only has to cover vertex snapping; see docs/notes/issue-17.md). */
  readonly pieceClipMarginPx?: number;
  readonly label?: string;
}

/** What the scene's view needs: the frame's matrices (the scene is in world space: no model matrix). */
export type SceneDrawView = Omit<DrawView, 'modelMatrix'>;

/** A frame's plan for a scene: the tree walk (core's ScenePlan) and the clipped passes' shader data. */
export class SceneDrawPlan {
  readonly scene = new ScenePlan();
  /** The world-space view (model = identity) the clipped cells' passes use: camera, window-to-ray matrix, margin. */
  readonly clip = new DrawPlan();
  /** pieceClip: the piece band in world units per clip w (the uniform uPieceMarginPerW); 0 without pieceClip. */
  pieceMarginPerW = 0;
  /** Triangles the draws submit. */
  get triangles(): number {
    return this.scene.trianglesSubmitted;
  }
}

export interface SceneDrawOptions {
  /** Apply the fragment ray test in clipped passes (default true). */
  readonly rayTest?: boolean;
  /**
   * Called before a run of plain ranges and before a clipped cell, so an app can switch to a
   * cheaper program for the plain draws (then set its uniforms there). Without them, the
   * program in use draws everything: the drawer turns the clip planes and the ray test off for
   * plain ranges.
   */
  readonly beforePlain?: () => void;
  readonly beforeClipped?: () => void;
}

/**
 * Scene-scale octosort for raw WebGL2 (octosort/webgl): one static scene, all its objects, in
 * the exact back-to-front order of a kd-tree over the scene (core `buildSceneTree`). It owns
 * one index buffer, every cell's 26 orders (layout in core/scene-tree/build.ts); the app owns
 * the scene's vertex buffer, made from the tree's `positions` (world), `modelPositions`,
 * `normals` and `objectIds` (the indices are the tree's vertex ids), and a program whose
 * vertex shader calls `octosortVertex(worldPosition, gl_Position)` (the orders, the camera
 * and the clip planes are in world space) and picks each vertex's object's matrices and
 * material by its object id.
 *
 * Per frame `plan` walks the tree (cells back to front, frustum-culled) and `draw` issues it:
 * consecutive plain cells (the camera outside: one range of one order each) as ONE multi-draw
 * with WEBGL_multi_draw (multi-draw draws in array order), else a loop; a clipped cell (the
 * camera's own, which comes last, or one a ray grazes) as its octant passes with the clip
 * planes, exactly as OctosortDrawer draws an object.
 *
 * With `raster: 'neutral'` the index data addresses the piece stream instead
 * (scenePieceVertexData: each cut triangle drawn as its source triangle of the uncut scene, the
 * app's program adding the piece chunks), so the scene covers exactly the pixels it covers uncut.
 *
 * GL state as OctosortDrawer: the previous ELEMENT_ARRAY_BUFFER binding and clip-distance
 * enables are put back; the program, vertex array, blending and framebuffer are the app's.
 */
export class SceneDrawer {
  readonly triangleCount: number;
  readonly indexType: number;
  readonly indexBytes: 2 | 4;
  features: OctosortFeatures;
  private buffer: WebGLBuffer | null = null;
  private readonly data: Uint16Array | Uint32Array;
  private readonly planOptions: PlanOptions;
  private readonly plainSinglePass: boolean;
  private readonly clipMarginPx: number;
  private readonly current = new SceneDrawPlan();
  private readonly locations = new LocationCache();
  private readonly draws = new PassDraws();
  private counts: Int32Array;
  private offsets: Int32Array;
  private disposed = false;
  private readonly pieceClipWanted: boolean;
  private readonly pieceClipMarginPx: number;
  private readonly pieceRayScratch = new Float32Array(9);

  constructor(private readonly gl: WebGL2RenderingContext, readonly tree: SceneTree, private readonly options: SceneDrawerOptions = {}) {
    this.triangleCount = tree.triangleCount;
    const margin = options.clipMarginPx ?? 0.25;
    if (!(margin >= 0) || !Number.isFinite(margin)) throw new RangeError(`${this.label}: clipMarginPx=${margin} is not a number >= 0`);
    this.clipMarginPx = margin;
    this.plainSinglePass = options.plainSinglePass ?? true;
    this.planOptions = { ...ALL_CULLING, ...options.culling };
    this.features = octosortFeatures(gl, options);
    const raster = options.raster ?? 'retess';
    if (raster !== 'neutral' && raster !== 'retess') throw new RangeError(`${this.label}: raster '${String(raster)}' must be neutral or retess`);
    this.pieceClipWanted = options.pieceClip ?? false;
    const pieceMargin = options.pieceClipMarginPx ?? DEFAULT_PIECE_CLIP_MARGIN_PX;
    if (!(pieceMargin >= 0) || !Number.isFinite(pieceMargin)) throw new RangeError(`${this.label}: pieceClipMarginPx=${pieceMargin} is not a number >= 0`);
    this.pieceClipMarginPx = pieceMargin;
    if (this.pieceClipWanted && raster !== 'neutral') throw new RangeError(`${this.label}: pieceClip needs raster 'neutral'`);
    this.data = raster === 'neutral' ? scenePieceOrderIndices(tree, options.pieceLayout) : sceneOrderIndices(tree);
    this.indexBytes = this.data.BYTES_PER_ELEMENT as 2 | 4;
    this.indexType = this.indexBytes === 4 ? gl.UNSIGNED_INT : gl.UNSIGNED_SHORT;
    this.counts = new Int32Array(tree.cells.length);
    this.offsets = new Int32Array(tree.cells.length);
    this.restore();
  }

  get label(): string {
    return this.options.label ?? 'octosort:scene';
  }

  /** GPU bytes of the index buffer (26 orders x 3 indices per triangle of the cut scene; 4-byte indices with raster 'neutral' from 21,846 pieces on). */
  get byteLength(): number {
    return this.data.byteLength;
  }

  /** The vertex shader prelude for this drawer's features (see octosortFeatures). */
  get vertexPrelude(): string {
    return this.features.vertexPrelude;
  }

  /** Whether draws clip each source to its piece (option pieceClip and the extension exists). */
  get pieceClip(): boolean {
    return this.pieceClipWanted && this.features.clipDistance0 !== null;
  }

  /** Plans a frame: cells back to front, culled, each cell's passes. Allocates nothing; the plan is reused. */
  plan(view: SceneDrawView): SceneDrawPlan {
    const out = this.current;
    const v: ObjectView = out.clip.view.update(IDENTITY, view.viewMatrix, view.projectionMatrix);
    planScene(this.tree, { camera: v.cameraModel, viewProjection: v.mvp, options: this.planOptions, plainSinglePass: this.plainSinglePass, outside: this.options.outside ?? true }, out.scene);
    out.clip.clipped = out.scene.clippedCells > 0;
    const vp = view.viewport;
    if (out.clip.clipped) out.clip.clipMarginPerW = windowToRayMatrix(v.modelView, view.projectionMatrix, vp[2], vp[3], this.clipMarginPx, out.clip.windowToRay, vp[0], vp[1]);
    // pieceClip pushes its clip distances out by its own on-screen band, in plain cells too.
    out.pieceMarginPerW = this.pieceClip ? windowToRayMatrix(v.modelView, view.projectionMatrix, vp[2], vp[3], this.pieceClipMarginPx, this.pieceRayScratch, vp[0], vp[1]) : 0;
    return out;
  }

  /** Issues a plan with the app's program and the scene's vertex array bound. Returns the draw calls. */
  draw(plan: SceneDrawPlan = this.current, options: SceneDrawOptions = {}): number {
    const gl = this.gl;
    if (this.disposed) throw new Error(`${this.label}: draw after dispose`);
    const s = plan.scene;
    if (s.count === 0 || !this.buffer) return 0;
    const previousElements = gl.getParameter(gl.ELEMENT_ARRAY_BUFFER_BINDING) as WebGLBuffer | null;
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, this.buffer);
    let calls = 0;
    // pieceClip: CLIP_DISTANCE3..5 on for the whole draw, each put back as the app had it.
    const piece0 = this.pieceClip ? (this.features.clipDistance0 as number) + 3 : -1;
    // As last known per context, not asked each frame (a synchronous GPU wait in Chrome).
    const pieceWasEnabled = piece0 >= 0 ? enableClipDistances(gl, piece0, 3) : 0;
    try {
      let i = 0;
      while (i < s.count) {
        if (s.clipped[s.cells[i]]) {
          options.beforeClipped?.();
          calls += this.drawClippedCell(plan, s.cells[i], options.rayTest !== false);
          i++;
          continue;
        }
        // A run of plain cells: one range each, in tree order.
        let n = 0;
        for (; i < s.count && !s.clipped[s.cells[i]]; i++) {
          const c = s.cells[i];
          const pass = s.plans[c].passes[0];
          this.counts[n] = pass.count * 3;
          this.offsets[n] = scenePassOffset(this.tree.cells[c], pass) * this.indexBytes;
          n++;
        }
        options.beforePlain?.();
        calls += this.drawPlainRun(n, plan);
      }
    } finally {
      gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, previousElements);
      if (piece0 >= 0) restoreClipDistances(gl, piece0, 3, pieceWasEnabled);
    }
    return calls;
  }

  /** Plans and draws in one call; returns the plan (for its counters). */
  planAndDraw(view: SceneDrawView, options?: SceneDrawOptions): SceneDrawPlan {
    const p = this.plan(view);
    this.draw(p, options);
    return p;
  }

  private drawPlainRun(n: number, plan: SceneDrawPlan): number {
    const gl = this.gl;
    const program = gl.getParameter(gl.CURRENT_PROGRAM) as WebGLProgram | null;
    if (!program) throw new Error(`${this.label}: draw needs the app's program in use (gl.useProgram)`);
    const loc = this.locations.of(gl, program);
    // pieceClip: the piece clip distances need the margin in plain and clipped cells alike.
    if (this.pieceClip && loc.pieceMarginPerW) gl.uniform1f(loc.pieceMarginPerW, plan.pieceMarginPerW);
    if (loc.rayTest) gl.uniform1i(loc.rayTest, 0);
    const multi = this.features.multiDrawExtension;
    if (multi && n > 1) {
      multi.multiDrawElementsWEBGL(gl.TRIANGLES, this.counts, 0, this.indexType, this.offsets, 0, n);
      return 1;
    }
    for (let k = 0; k < n; k++) gl.drawElements(gl.TRIANGLES, this.counts[k], this.indexType, this.offsets[k]);
    return n;
  }

  private drawClippedCell(plan: SceneDrawPlan, cell: number, rayTest: boolean): number {
    const gl = this.gl;
    const program = gl.getParameter(gl.CURRENT_PROGRAM) as WebGLProgram | null;
    if (!program) throw new Error(`${this.label}: draw needs the app's program in use (gl.useProgram)`);
    const loc = this.locations.of(gl, program);
    // pieceClip: the piece clip distances need the margin in plain and clipped cells alike.
    if (this.pieceClip && loc.pieceMarginPerW) gl.uniform1f(loc.pieceMarginPerW, plan.pieceMarginPerW);
    const cellPlan: PassPlan = plan.scene.plans[cell];
    const c = this.tree.cells[cell];
    // PassDraws lays a plan's passes out from a base offset: the cell's block.
    const view = { passes: cellPlan, view: plan.clip.view, clipped: true, windowToRay: plan.clip.windowToRay, clipMarginPerW: plan.clip.clipMarginPerW, triangles: cellPlan.trianglesSubmitted } as DrawPlan;
    const n = this.draws.layOut(view, { triangleCount: c.count, indexBytes: this.indexBytes, indexType: this.indexType, baseBytes: scenePassOffset(c, { octant: 0, first: 0, count: 0 }) * this.indexBytes });
    return this.draws.drawClipped(gl, this.features, loc, view, n, this.indexType, this.label, rayTest);
  }

  /** Recreates the index buffer (after context loss) and looks the extensions up again. */
  restore(): void {
    const gl = this.gl;
    // Every enable is back to its default (off) in the restored context.
    clipDistanceStateChanged(gl);
    this.features = octosortFeatures(gl, this.options);
    const b = gl.createBuffer();
    if (!b) {
      if (gl.isContextLost()) return;
      throw new Error(`${this.label}: createBuffer failed`);
    }
    this.buffer = b;
    const vao = gl.getParameter(gl.VERTEX_ARRAY_BINDING) as WebGLVertexArrayObject | null;
    gl.bindVertexArray(null);
    const previous = gl.getParameter(gl.ELEMENT_ARRAY_BUFFER_BINDING) as WebGLBuffer | null;
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, b);
    gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, this.data, gl.STATIC_DRAW);
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, previous);
    gl.bindVertexArray(vao);
  }

  /** Frees the index buffer. Idempotent. */
  dispose(): void {
    if (this.disposed) return;
    this.disposed = true;
    if (this.buffer) this.gl.deleteBuffer(this.buffer);
    this.buffer = null;
  }
}

// The vertex data is pure (no GL): core, shared with octosort/webgpu's scope=scene.
export { SCENE_VERTEX_FLOATS, sceneVertexData } from '../core/scene-tree/vertex-data';
