import { emptyCounters, type FrameCounters } from '../core/counters';
import { ObjectView } from '../core/object-view';
import type { OctosortOptions } from '../core/octosort-options';
import type { Bounds } from '../core/mesh';
import { buildSceneTree, type SceneBuildStage, type SceneTree, type SceneTreeOptions } from '../core/scene-tree/build';
import { drawnSceneTree, neededSceneTree, sceneObjectsBounds, sceneTreeOptionsOf, wholeSceneTreeOptionsOf, type SceneTreeKind } from '../core/scene-tree/whole';
import { checkSceneObjects, MAX_SCENE_OBJECTS } from '../core/scene-tree/check-input';
import { sceneFrameExtra } from '../core/scene-tree/counters';
import type { SceneTreeObject } from '../core/scene-tree/world-geometry';
import { workerSceneBuilder, type SceneTreeBuilder } from '../worker/scene-builder';
import { OctosortMethod } from './octosort';
import { SceneSet } from './scene-set';
import { sceneTrees } from './scene-tree-cache';
import { scenePieceLayout } from '../core/scene-tree/pieces';
import type { GlContext, Restorable } from '../gl/context';
import { GpuBuffer } from '../gl/buffer';
import { Program } from '../gl/program';
import { applyPassState, premultipliedOver } from '../gl/state';
import shadeGlsl from '../gl/shaders/shade.glsl?raw';
import sceneVert from '../gl/shaders/scene.vert?raw';
import pieceClipDistancesGlsl from '../gl/shaders/piece-clip-distances.glsl?raw';
import colorFrag from '../gl/shaders/color.frag?raw';
import octosortFrag from '../gl/shaders/octosort.frag?raw';
import octosortPieceFrag from '../gl/shaders/octosort-piece.frag?raw';
import scenePieceFrag from '../gl/shaders/scene-piece.frag?raw';
import shadeFragmentGlsl from '../gl/shaders/shade-fragment.glsl?raw';
import { OCTOSORT_FRAGMENT_CHUNK, OCTOSORT_VERTEX_CHUNK } from '../webgl/chunks';
import { octosortFeatures } from '../webgl/features';
import { OCTOSORT_PIECE_FRAGMENT_CHUNK, OCTOSORT_PIECE_VERTEX_CHUNK } from '../webgl/pieces';
import { SCENE_VERTEX_FLOATS, SceneDrawer, sceneVertexData } from '../webgl/scene-drawer';
import { SCENE_PIECE_VERTEX_LAYOUT, scenePieceEdgeScales, scenePieceVertexData } from '../webgl/scene-pieces';
import type { GpuMesh } from '../gl/gpu-mesh';
import { bindTarget } from './mesh-indices';
import { setShadingUniforms } from './object-uniforms';
import type { Frame, RenderObject, RenderTarget, TransparencyMethod } from './types';

// The objects one scene may hold: core (check-input.ts), shared with WebGPU's scope=scene.
export { MAX_SCENE_OBJECTS } from '../core/scene-tree/check-input';

const IDENTITY = new Float32Array([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]);

/** Where a scope=scene partition stands (sceneBuild=worker: the demo shows it while the page keeps drawing). */
export interface SceneBuildStatus {
  readonly state: 'none' | 'building' | 'ready' | 'failed';
  readonly stage: SceneBuildStage | null;
  /** Of the stage, 0..1. */
  readonly fraction: number;
  /** Why the build failed (state 'failed'); the method then keeps drawing with scope=object. */
  readonly message: string | null;
  /** Source triangles of the scene being built. */
  readonly triangles: number;
}

/** One module worker (octosort/worker) for every scope=scene method of the page, made on first use. */
let sharedBuilder: SceneTreeBuilder | null = null;
/** The page's scene builder in octosort/worker (shared with the demo's WebGPU scope=scene, app/webgpu-view.ts). */
export function sceneBuilder(): SceneTreeBuilder {
  return (sharedBuilder ??= workerSceneBuilder(() => new Worker(new URL('../worker/worker.ts', import.meta.url), { type: 'module', name: 'octosort:scene' }), 'octosort:scope=scene'));
}

/**
 * `octosort:scope=scene`: the whole static scene as one kd-tree partition (core/scene-tree),
 * drawn by octosort/webgl's SceneDrawer: cells back to front by walking the tree, each plain
 * cell one range of one fixed order, all consecutive plain cells in one multi-draw, the
 * camera's cell as clipped octant passes. Exact across objects that nest, touch and
 * interpenetrate, where scope=object orders whole objects by their centres.
 *
 * The partition is built for the first frame that shows a given set of objects (meshes and
 * model matrices: a static scene), and rebuilt if that set changes; a build takes seconds for
 * 100k triangles (the intersection cut and 26 orders per cell), so this is for static scenes.
 * With `sceneBuild=worker` the build runs in octosort/worker and, until the tree arrives (or
 * if the build fails: `buildStatus` says why), the frames are drawn by a scope=object octosort
 * made for that time only; with 'thread' (the default) that first frame builds it.
 *
 * With wholeOutside the scene has two trees (core/scene-tree/whole.ts), and each is built only
 * when a frame first needs it (`neededSceneTree`): a camera that stays outside the scene's box
 * never builds the kd cells, one that stays inside never the one cell. The second tree is built
 * like the first (on that frame with 'thread'; in the worker with 'worker', the frames drawing
 * the tree already there meanwhile: both are exact from everywhere).
 */
export class SceneOctosortMethod implements TransparencyMethod {
  readonly id = 'octosort';
  private readonly plainProgram: Program;
  private readonly clippedProgram: Program;
  /** The trees of the current set of objects (each null until a frame needs it). */
  private trees: SceneTrees | null = null;
  /** The objects the current (or pending) partition is for. */
  private set: SceneSet<GpuMesh> | null = null;
  private readonly treeOptions: SceneTreeOptions;
  /** wholeOutside's one-cell tree options, null with wholeOutside=off. */
  private readonly wholeOptions: SceneTreeOptions | null;
  /** The camera of this frame (world space), copied: the ObjectView's own is overwritten per object. */
  private readonly camera = new Float64Array(3);
  /** Bumped by every new build: a tree arriving for an older set is dropped. */
  private generation = 0;
  private status: SceneBuildStatus = { state: 'none', stage: null, fraction: 0, message: null, triangles: 0 };
  /** scope=object octosort, only while a worker build is pending or after it failed. */
  private fallback: OctosortMethod | null = null;
  private disposed = false;
  private readonly view = new ObjectView();
  private readonly viewport = new Int32Array(4);

  /** raster=neutral: the cut scene drawn as pieces of its source triangles (scenePieceVertexData). */
  private readonly pieces: boolean;
  /** Option pieceClip with raster=neutral, where clip distances exist: each source clipped to its piece (SceneDrawer pieceClip). */
  private readonly pieceClip: boolean;

  constructor(private readonly ctx: GlContext, private readonly options: OctosortOptions) {
    const features = octosortFeatures(ctx.gl, { clip: options.clip, multiDraw: options.multiDraw });
    this.pieces = options.raster === 'neutral';
    this.pieceClip = this.pieces && options.pieceClip && features.clipDistance0 !== null;
    const defines = [`#define OCTOSORT_SCENE_OBJECTS ${MAX_SCENE_OBJECTS}`, ...(this.pieces ? ['#define OCTOSORT_SCENE_PIECES 1'] : [])];
    // The piece chunks (octosort/webgl) beside the scene's own stages, as an app would add them.
    const pieceVertex = this.pieces ? `${OCTOSORT_PIECE_VERTEX_CHUNK}\n${pieceClipDistancesGlsl}\n` : '';
    const pieceFragment = this.pieces ? `${OCTOSORT_PIECE_FRAGMENT_CHUNK}\n` : '';
    const fragmentPlain = `${shadeFragmentGlsl}\n${pieceFragment}${this.pieces ? scenePieceFrag : colorFrag}`;
    this.plainProgram = new Program(ctx, 'octosort:scene:plain', { vertex: `${this.pieceClip ? `${features.vertexPrelude}\n` : ''}${shadeGlsl}\n${pieceVertex}${sceneVert}`, fragment: fragmentPlain, defines });
    const vertex = `${features.vertexPrelude}\n#define OCTOSORT_SCENE_CLIPPED 1\n${shadeGlsl}\n${OCTOSORT_VERTEX_CHUNK}\n${pieceVertex}${sceneVert}`;
    const fragment = `${shadeFragmentGlsl}\nprecision highp int;\n${OCTOSORT_FRAGMENT_CHUNK}\n${pieceFragment}${this.pieces ? octosortPieceFrag : octosortFrag}`;
    this.clippedProgram = new Program(ctx, 'octosort:scene:clipped', { vertex, fragment, defines });
    this.treeOptions = sceneTreeOptionsOf(options);
    this.wholeOptions = wholeSceneTreeOptionsOf(options);
  }

  get byteLength(): number {
    const bytes = (d: SceneEntry | null): number => (d ? d.drawer.byteLength + d.vertices.byteLength + (d.edgeScales?.byteLength ?? 0) : 0);
    return bytes(this.trees?.kd ?? null) + bytes(this.trees?.whole ?? null) + (this.fallback?.byteLength ?? 0);
  }

  /** Where the partition stands (sceneBuild=worker: building, ready, or failed and why). */
  get buildStatus(): SceneBuildStatus {
    return this.status;
  }

  prepare(_mesh: GpuMesh): void {}

  release(mesh: GpuMesh): void {
    // A mesh going away changes the scene: the next frame rebuilds (or has nothing to draw).
    this.forgetScene();
    this.fallback?.release(mesh);
  }

  resize(): void {}

  /** The kd partition, once a frame needed it (tests and the benchmark read its report). */
  get tree(): SceneTree | null {
    return this.trees?.kd?.drawer.tree ?? null;
  }

  /** wholeOutside's one-cell tree, once a frame needed it (null with wholeOutside=off). */
  get wholeTree(): SceneTree | null {
    return this.trees?.whole?.drawer.tree ?? null;
  }

  render(frame: Frame, objects: readonly RenderObject[], target: RenderTarget): FrameCounters {
    const gl = this.ctx.gl;
    const counters = emptyCounters();
    if (objects.length === 0) return counters;
    const trees = this.treesFor(objects);
    const camera = this.camera;
    camera.set(this.view.update(IDENTITY, frame.view, frame.projection).cameraModel);
    // wholeOutside (core/scene-tree/whole.ts): the one-cell tree for a camera outside the scene's
    // box, the kd cells inside; the tree this camera needs is built now if it is not there yet.
    this.build(trees, neededSceneTree(camera, trees.whole?.drawer.tree.bounds ?? trees.kd?.drawer.tree.bounds ?? trees.bounds, this.wholeOptions !== null));
    const kind = drawnSceneTree(camera, trees.kd?.drawer.tree ?? null, trees.whole?.drawer.tree ?? null);
    if (!kind) return this.renderFallback(frame, objects, target);
    const entry = kind === 'whole' ? trees.whole! : trees.kd!;
    bindTarget(gl, target);
    applyPassState(gl, premultipliedOver(gl));
    this.viewport[2] = target.width;
    this.viewport[3] = target.height;
    // Each object's model-view exactly as every other method computes and uploads it.
    const mv = entry.modelViews;
    for (let k = 0; k < entry.set.size; k++) mv.set(this.view.update(entry.set.matrix(k), frame.view, frame.projection).modelView, k * 16);
    const plan = entry.drawer.plan({ viewMatrix: frame.view, projectionMatrix: frame.projection, viewport: this.viewport });
    const rayTest = frame.shading !== 'count' || this.options.countKeepsRayTest;
    const skipPieceTest = frame.shading === 'count' && !this.options.countKeepsPieceTest ? 1 : 0;
    const use = (p: Program) => () => {
      p.use();
      setShadingUniforms(p, frame, { modelView: IDENTITY });
      if (this.pieces) p.int('uSkipPieceTest', skipPieceTest);
      gl.uniformMatrix4fv(p.loc('uObjectModelView'), false, mv);
    };
    entry.vao.bind();
    counters.drawCalls += entry.drawer.draw(plan, { rayTest, beforePlain: use(this.plainProgram), beforeClipped: use(this.clippedProgram) });
    gl.bindVertexArray(null);
    counters.triangles += plan.triangles;
    counters.passes = 1;
    counters.extra = {
      ...sceneFrameExtra(entry.drawer.tree, plan.scene),
      multiDraw: entry.drawer.features.multiDraw, clip: entry.drawer.features.clipDistance ? 'distance' : 'discard',
      wholeCell: kind === 'whole',
      // Which trees exist so far (each is built on the first frame that needs it).
      sceneTrees: trees.kd && trees.whole ? 'kd+whole' : kind,
    };
    return counters;
  }

  /** The trees of these objects: kept while the same objects come, started over when they change. */
  private treesFor(objects: readonly RenderObject[]): SceneTrees {
    if (this.trees && this.set?.matches(objects)) return this.trees;
    this.forgetScene();
    const set = new SceneSet(objects);
    const input: SceneTreeObject[] = set.meshes.map((m, k) => ({ mesh: m.model.mesh, modelMatrix: set.matrix(k) }));
    const limits = { maxObjects: MAX_SCENE_OBJECTS, memoryBudget: this.options.sceneBudgetMB * 1e6 };
    const triangles = input.reduce((n, o) => n + o.mesh.indices.length / 3, 0);
    // Thread: a scene that fails the checks throws on every frame, as it should (nothing kept).
    if (this.options.sceneBuild === 'thread') checkSceneObjects(input, limits);
    this.set = set;
    this.trees = { set, input, limits, triangles, bounds: sceneObjectsBounds(input), generation: ++this.generation, kd: null, whole: null, kdBuild: 'none', wholeBuild: 'none' };
    this.status = { state: 'none', stage: null, fraction: 0, message: null, triangles };
    return this.trees;
  }

  /**
   * Builds one of the trees unless it is there or on its way: on this thread now ('thread'), or
   * in the worker ('worker': the frames draw the other tree meanwhile, or scope=object while
   * neither is there). Only the first tree of a set drives `buildStatus`: once one is drawn, a
   * failure of the second leaves the first drawing (the kd cells and the one cell are both exact
   * from everywhere), with one warning.
   */
  private build(trees: SceneTrees, kind: SceneTreeKind): void {
    const buildState = kind === 'whole' ? 'wholeBuild' : 'kdBuild';
    if (trees[buildState] !== 'none') return;
    const options = kind === 'whole' ? this.wholeOptions! : this.treeOptions;
    const first = !trees.kd && !trees.whole;
    const { set, input, limits, triangles } = trees;
    const current = () => trees === this.trees && trees.generation === this.generation && !this.disposed;
    const failed = (e: unknown) => {
      if (!current()) return;
      trees[buildState] = 'failed';
      const message = e instanceof Error ? e.message : String(e);
      if (!trees.kd && !trees.whole) this.status = { state: 'failed', stage: null, fraction: 0, message, triangles };
      else console.warn(`octosort:scope=scene: the ${kind === 'whole' ? 'one-cell (wholeOutside)' : 'kd'} tree could not be built (${message}); the other tree keeps drawing`);
    };
    // The same tree built on this page for another method (other drawing options) is taken as it is.
    const cached = sceneTrees.get(input, options);
    if (this.options.sceneBuild === 'thread' || cached) {
      if (cached && this.options.sceneBuild === 'worker') {
        // The worker would check the input against this method's own limits first: so do we.
        try {
          checkSceneObjects(input, limits);
        } catch (e) {
          failed(e);
          return;
        }
      }
      // A thread build that throws leaves the state 'none': the next frame throws again.
      const tree = cached ?? buildSceneTree(input, options);
      if (!cached) sceneTrees.put(input, options, tree);
      trees[kind] = this.makeEntry(set, tree);
      trees[buildState] = 'done';
      this.status = { state: 'ready', stage: null, fraction: 1, message: null, triangles };
      return;
    }
    trees[buildState] = 'building';
    if (first) this.status = { state: 'building', stage: null, fraction: 0, message: null, triangles };
    sceneBuilder()(input, { ...options, ...limits, onProgress: (stage, fraction) => {
      if (current() && this.status.state === 'building') this.status = { ...this.status, stage, fraction };
    } }).then((tree) => {
      sceneTrees.put(input, options, tree);
      if (!current()) return;
      try {
        trees[kind] = this.makeEntry(set, tree);
      } catch (e) {
        failed(e);
        return;
      }
      trees[buildState] = 'done';
      this.status = { state: 'ready', stage: null, fraction: 1, message: null, triangles };
      // The per-object orders were for the wait only.
      this.fallback?.dispose();
      this.fallback = null;
    }, failed);
  }

  /** While the tree is built (or after its build failed): the objects as scope=object draws them. */
  private renderFallback(frame: Frame, objects: readonly RenderObject[], target: RenderTarget): FrameCounters {
    const f = (this.fallback ??= new OctosortMethod(this.ctx, { ...this.options, scope: 'object' }));
    for (const o of objects) f.prepare(o.mesh);
    const counters = f.render(frame, objects, target);
    const s = this.status;
    counters.extra = { ...counters.extra, scope: 'scene', sceneBuild: s.state, ...(s.stage ? { sceneBuildStage: s.stage, sceneBuildFraction: s.fraction } : {}) };
    return counters;
  }

  private makeEntry(set: SceneSet<GpuMesh>, tree: SceneTree): SceneEntry {
    const pieceLayout = this.pieces ? scenePieceLayout(tree) : undefined;
    const drawer = new SceneDrawer(this.ctx.gl, tree, {
      clip: this.options.clip, multiDraw: this.options.multiDraw,
      culling: { cullByBounds: this.options.cullByBounds, cullByFrustum: this.options.cullByFrustum, rangeLimit: this.options.rangeLimit },
      clipMarginPx: this.options.clipMarginPx, plainSinglePass: this.options.plainSinglePass, outside: this.options.outside !== 'off',
      raster: this.pieces ? 'neutral' : 'retess', pieceLayout, pieceClip: this.pieceClip, pieceClipMarginPx: this.options.pieceClipMarginPx,
    });
    const vertices = new GpuBuffer(this.ctx, 'octosort:scene:vertices', 'vertex', pieceLayout ? scenePieceVertexData(tree, pieceLayout) : sceneVertexData(tree));
    const edgeScales = pieceLayout && this.pieceClip ? new GpuBuffer(this.ctx, 'octosort:scene:edge-scales', 'vertex', scenePieceEdgeScales(tree, pieceLayout)) : null;
    const vao = new SceneVertexArray(this.ctx, vertices, this.pieces, edgeScales);
    const restorable = this.ctx.track({ label: 'octosort:scene:indices', get byteLength() { return drawer.byteLength; }, restore: () => drawer.restore() });
    return { set, drawer, vertices, edgeScales, vao, restorable, modelViews: new Float32Array(16 * set.size) };
  }

  /** Drops the partition (and any build in flight): the next frame starts over. */
  private forgetScene(): void {
    this.generation++;
    this.set = null;
    this.disposeEntry();
  }

  private disposeEntry(): void {
    const t = this.trees;
    if (!t) return;
    this.trees = null;
    for (const d of [t.kd, t.whole]) if (d) this.disposeDraw(d);
  }

  private disposeDraw(e: SceneEntry): void {
    e.drawer.dispose();
    this.ctx.untrack(e.restorable);
    e.vao.dispose();
    e.vertices.dispose();
    e.edgeScales?.dispose();
  }

  dispose(): void {
    this.disposed = true;
    this.forgetScene();
    this.fallback?.dispose();
    this.fallback = null;
    this.plainProgram.dispose();
    this.clippedProgram.dispose();
  }
}

interface SceneEntry {
  readonly set: SceneSet<GpuMesh>;
  readonly drawer: SceneDrawer;
  readonly vertices: GpuBuffer;
  /** pieceClip: scenePieceEdgeScales at location 7, else null. */
  readonly edgeScales: GpuBuffer | null;
  readonly vao: SceneVertexArray;
  readonly restorable: Restorable;
  readonly modelViews: Float32Array;
}

/** A tree's build: not asked for yet, in the worker, there, or failed (not asked again for this set). */
type TreeBuild = 'none' | 'building' | 'done' | 'failed';

/** One set of objects and its two trees, each built when a frame first needs it. */
interface SceneTrees {
  readonly set: SceneSet<GpuMesh>;
  readonly input: readonly SceneTreeObject[];
  readonly limits: { readonly maxObjects: number; readonly memoryBudget: number };
  readonly triangles: number;
  /** The objects' world box (sceneObjectsBounds): which tree the first frame needs. */
  readonly bounds: Bounds;
  /** `generation` when made: a tree arriving for an older set is dropped. */
  readonly generation: number;
  /** The kd cells, drawn from inside the scene's box (and from outside with wholeOutside=off). */
  kd: SceneEntry | null;
  /** wholeOutside: the scene as one cell (its own drawer and vertex data), drawn from outside its box. */
  whole: SceneEntry | null;
  kdBuild: TreeBuild;
  wholeBuild: TreeBuild;
}

/** The vertex array over sceneVertexData's layout (locations 0-3 as in scene.vert), or scenePieceVertexData's (0-6; with pieceClip, scenePieceEdgeScales at 7). */
class SceneVertexArray implements Restorable {
  vao!: WebGLVertexArrayObject;
  readonly label = 'octosort:scene:vao';
  readonly byteLength = 0;

  constructor(private readonly ctx: GlContext, private readonly vertices: GpuBuffer, private readonly pieces: boolean, private readonly edgeScales: GpuBuffer | null) {
    this.restore();
    ctx.track(this);
  }

  restore(): void {
    const gl = this.ctx.gl;
    const vao = gl.createVertexArray();
    if (!vao) throw new Error(`${this.label}: createVertexArray failed`);
    this.vao = vao;
    gl.bindVertexArray(vao);
    gl.bindBuffer(gl.ARRAY_BUFFER, this.vertices.buffer);
    // Both layouts start with the same 10 floats; the piece stream adds 3 edge tests (locations 4-6).
    const stride = (this.pieces ? SCENE_PIECE_VERTEX_LAYOUT.floats : SCENE_VERTEX_FLOATS) * 4;
    const sizes = this.pieces ? [3, 3, 3, 1, 4, 4, 4] : [3, 3, 3, 1];
    let offset = 0;
    sizes.forEach((size, location) => {
      gl.enableVertexAttribArray(location);
      gl.vertexAttribPointer(location, size, gl.FLOAT, false, stride, offset);
      offset += size * 4;
    });
    if (this.edgeScales) {
      gl.bindBuffer(gl.ARRAY_BUFFER, this.edgeScales.buffer);
      gl.enableVertexAttribArray(7);
      gl.vertexAttribPointer(7, 3, gl.FLOAT, false, 12, 0);
    }
    gl.bindVertexArray(null);
    gl.bindBuffer(gl.ARRAY_BUFFER, null);
  }

  bind(): void {
    this.ctx.gl.bindVertexArray(this.vao);
  }

  dispose(): void {
    this.ctx.gl.deleteVertexArray(this.vao);
    this.ctx.untrack(this);
  }
}
