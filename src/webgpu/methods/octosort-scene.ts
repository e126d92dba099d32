import { emptyCounters, type FrameCounters } from '../../core/counters';
import { ObjectMatrices } from '../../core/object-matrices';
import { ObjectView } from '../../core/object-view';
import type { Bounds } from '../../core/mesh';
import type { OctosortOptions } from '../../core/octosort-options';
import { ALL_CULLING, type PlanOptions } from '../../core/plan';
import { windowToRayMatrix } from '../../core/ray-matrix';
import { buildSceneTree, sceneOrderIndices, type SceneTree, type SceneTreeOptions } from '../../core/scene-tree/build';
import { checkSceneObjects, MAX_SCENE_OBJECTS } from '../../core/scene-tree/check-input';
import { sceneFrameExtra } from '../../core/scene-tree/counters';
import { scenePassOffset } from '../../core/scene-tree/draw-ranges';
import { scenePieceLayout, scenePieceOrderIndices } from '../../core/scene-tree/pieces';
import { ScenePlan, planScene } from '../../core/scene-tree/plan';
import { drawnSceneTree, neededSceneTree, sceneObjectsBounds, sceneTreeOptionsOf, wholeSceneTreeOptionsOf, type SceneTreeKind } from '../../core/scene-tree/whole';
import { SCENE_PIECE_VERTEX_LAYOUT, SCENE_VERTEX_FLOATS, scenePieceEdgeScales, scenePieceVertexData, sceneVertexData } from '../../core/scene-tree/vertex-data';
import type { SceneTreeObject } from '../../core/scene-tree/world-geometry';
import { SceneSet } from '../../methods/scene-set';
import { sceneTrees } from '../../methods/scene-tree-cache';
import type { SceneTreeBuilder } from '../../worker/scene-builder';
import { createBufferWith } from '../buffers';
import type { WebGpuContext } from '../device';
import { DrawUniforms } from '../draw-uniforms';
import type { WebGpuMesh } from '../mesh';
import { meshPipeline, overTarget } from '../pipelines';
import pieceEdgeWgsl from '../shaders/piece-edge.wgsl?raw';
import sceneWgsl from '../shaders/octosort-scene.wgsl?raw';
import type { Frame, WebGpuMethod, WebGpuObject, WebGpuTarget } from '../types';
import { edgeScaleBuffer, octosortModule, PIECE_CLIP_FALLBACK, pieceClipMissing } from './octosort-pieces';

const IDENTITY = new Float32Array([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]);
/** Bytes of the per-object model-view array (octosort-scene.wgsl's sceneObjects). */
const OBJECTS_BYTES = MAX_SCENE_OBJECTS * 64;

/**
 * The scene's vertex buffer as octosort-scene.wgsl reads it: core/scene-tree/vertex-data.ts's
 * layouts, the first 10 floats shared (model position, model normal, world position, object
 * id), the piece stream's edge tests after them.
 */
function sceneVertexBuffers(pieces: boolean, pieceClip: boolean): GPUVertexBufferLayout[] {
  const L = SCENE_PIECE_VERTEX_LAYOUT;
  const attributes: GPUVertexAttribute[] = [
    { shaderLocation: 0, offset: L.position * 4, format: 'float32x3' },
    { shaderLocation: 1, offset: L.normal * 4, format: 'float32x3' },
    { shaderLocation: 2, offset: L.world * 4, format: 'float32x3' },
    { shaderLocation: 3, offset: L.object * 4, format: 'float32' },
  ];
  if (pieces) {
    attributes.push(
      { shaderLocation: 4, offset: L.edge0 * 4, format: 'float32x4' },
      { shaderLocation: 5, offset: L.edge1 * 4, format: 'float32x4' },
      { shaderLocation: 6, offset: L.edge2 * 4, format: 'float32x4' },
    );
  }
  const stream: GPUVertexBufferLayout = { arrayStride: (pieces ? L.floats : SCENE_VERTEX_FLOATS) * 4, attributes };
  // pieceClip: scenePieceEdgeScales in a buffer of its own (12 bytes per stream vertex), as WebGL2's location 7.
  return pieceClip ? [stream, edgeScaleBuffer(7)] : [stream];
}

/** A partition on the device: the tree, its index data (26 orders per cell) and vertex stream. */
interface SceneEntry {
  readonly set: SceneSet<WebGpuMesh>;
  readonly tree: SceneTree;
  readonly indices: GPUBuffer;
  readonly format: GPUIndexFormat;
  readonly vertices: GPUBuffer;
  /** Option pieceClip: scenePieceEdgeScales (vertex buffer 1), else null. */
  readonly edgeScales: GPUBuffer | null;
  /** 16 floats per object, in the tree's object-id order, written every frame. */
  readonly modelViews: Float32Array;
}

/**
 * One set of objects and its trees (core/scene-tree/whole.ts): the kd tree and, with
 * wholeOutside, the one-cell tree, each built when a frame first needs it.
 */
interface SceneTrees {
  readonly set: SceneSet<WebGpuMesh>;
  readonly input: readonly SceneTreeObject[];
  /** The objects' world box (sceneObjectsBounds): which tree the first frame needs. */
  readonly bounds: Bounds;
  kd: SceneEntry | null;
  whole: SceneEntry | null;
  /** Builds in flight; cleared when one fails, so the next frame that needs it tries again. */
  readonly pending: { kd: Promise<SceneEntry | null> | null; whole: Promise<SceneEntry | null> | null };
}

/**
 * WebGPU `octosort:scope=scene`, the twin of src/methods/octosort-scene.ts on the same core:
 * the scene's kd-tree partition (core buildSceneTree: intersection split, plane cuts, 26 orders
 * per cell), the same per-frame plan (core planScene: cells back to front by walking the tree,
 * frustum culling, a plain range of an outside or corner order for every cell the camera is
 * outside of, clipped octant passes for the camera's cell), the same index data and vertex
 * bytes (sceneOrderIndices / scenePieceOrderIndices, sceneVertexData / scenePieceVertexData:
 * raster=neutral by default, each piece drawn as its source triangle with the piece test) and
 * the same per-object colours by object id (each vertex picks its object's model-view).
 *
 * WebGPU has no multi-draw: every planned range is one drawIndexed, in plan order (a plain
 * cell one, a clipped cell one per octant pass, its octant in firstInstance, clipped with
 * clip distances where the device has `clip-distances`, else by the ray test's discard, as
 * WebGPU octosort does).
 *
 * The tree is built for the first frame that shows a set of objects (meshes and model
 * matrices) and kept while the set stays the same (seconds for 100k triangles: a static
 * scene): on the page's thread by default; with `sceneBuild=worker` by the `builder` given
 * (e.g. an OctosortWorker's `buildScene`, octosort/worker), and that frame's `render` resolves
 * once the tree has arrived (the page keeps running meanwhile). After a device loss the method
 * is made again, and the tree with it. Option wholeOutside as on WebGL2 (core/scene-tree/whole.ts):
 * a second, one-cell tree drawn for a camera outside the scene's box (`extra.wholeCell`). Each
 * of the two trees is built when a frame first needs it (the first frame outside, the first
 * inside), that frame's `render` resolving once it is there, as for the first tree.
 * Option pieceClip (default on, raster=neutral) as on WebGL2: each source clipped to its piece
 * plus a band of pieceClipMarginPx by three more clip distances (piece-clip-distances.wgsl,
 * scenePieceEdgeScales), in plain and clipped cells alike; without `clip-distances` (or with
 * clip=discard) the piece test alone, the same image (`extra.pieceClip` false, one warning).
 */
export class WebGpuSceneOctosortMethod implements WebGpuMethod {
  readonly id = 'octosort';
  readonly useClipDistance: boolean;
  private readonly pieces: boolean;
  /** Option pieceClip with raster=neutral, where the device clips (clip-distances, not clip=discard). */
  readonly pieceClip: boolean;
  private readonly draws: DrawUniforms;
  private readonly plain: GPURenderPipeline;
  private readonly clipped: GPURenderPipeline;
  private readonly objectsLayout: GPUBindGroupLayout;
  private readonly objects: GPUBuffer;
  private readonly objectsGroup: GPUBindGroup;
  private readonly planOptions: PlanOptions;
  /** The frame's world-space view (model = identity): the camera and the clipped cells' ray test. */
  private readonly world = new ObjectMatrices();
  /** Per object's model-view, computed as WebGL2's scope=scene computes it. */
  private readonly objectView = new ObjectView();
  private readonly plan = new ScenePlan();
  private readonly windowToRay = new Float32Array(9);
  private readonly pieceRayScratch = new Float32Array(9);
  /** wholeOutside's one-cell tree options, null with wholeOutside=off. */
  private readonly wholeOptions: SceneTreeOptions | null;
  /** The current set of objects and its trees. */
  private scene: SceneTrees | null = null;
  private destroyed = false;

  /**
   * `builder`: where the tree is built with `sceneBuild=worker` (required then; e.g.
   * `(objects, o) => worker.buildScene(objects, o)` with an OctosortWorker); unused otherwise.
   */
  constructor(private readonly ctx: WebGpuContext, private readonly options: OctosortOptions, format: GPUTextureFormat, private readonly builder?: SceneTreeBuilder) {
    if (options.clip === 'distance' && !ctx.caps.clipDistances) throw new Error('octosort (WebGPU): clip=distance needs the clip-distances feature');
    if (options.sceneBuild === 'worker' && !builder) throw new Error('octosort (WebGPU): sceneBuild=worker needs a scene builder (an OctosortWorker\'s buildScene) passed to WebGpuSceneOctosortMethod; the method spec alone builds on the page thread (sceneBuild=thread)');
    this.useClipDistance = options.clip !== 'discard' && ctx.caps.clipDistances;
    this.pieces = options.raster === 'neutral';
    this.pieceClip = this.pieces && options.pieceClip && this.useClipDistance;
    if (this.pieces && pieceClipMissing(options, ctx)) console.warn(PIECE_CLIP_FALLBACK);
    this.wholeOptions = wholeSceneTreeOptionsOf(options);
    this.planOptions = { ...ALL_CULLING, cullByBounds: options.cullByBounds, cullByFrustum: options.cullByFrustum, rangeLimit: options.rangeLimit };
    const device = ctx.device;
    this.draws = new DrawUniforms(device, 'octosort:scene');
    this.objectsLayout = device.createBindGroupLayout({
      label: 'octosort:scene:objects-layout',
      entries: [{ binding: 0, visibility: GPUShaderStage.VERTEX, buffer: { type: 'uniform', minBindingSize: OBJECTS_BYTES } }],
    });
    this.objects = device.createBuffer({ label: 'octosort:scene:objects', size: OBJECTS_BYTES, usage: GPUBufferUsage.UNIFORM | GPUBufferUsage.COPY_DST });
    this.objectsGroup = device.createBindGroup({ layout: this.objectsLayout, entries: [{ binding: 0, resource: { buffer: this.objects } }] });
    const body = `${pieceEdgeWgsl}\nconst SCENE_OBJECTS: u32 = ${MAX_SCENE_OBJECTS}u;\n${sceneWgsl}`;
    const flags = { pieces: this.pieces, pieceClip: this.pieceClip };
    const clippedModule = octosortModule(device, 'octosort:scene', body, this.useClipDistance, flags);
    const plainModule = this.useClipDistance ? octosortModule(device, 'octosort:scene:plain', body, false, flags) : clippedModule;
    const layouts = [this.draws.layout, this.objectsLayout];
    const buffers = sceneVertexBuffers(this.pieces, this.pieceClip);
    this.clipped = meshPipeline(device, 'octosort:scene', clippedModule, layouts, format, undefined, undefined, buffers);
    this.plain = meshPipeline(device, 'octosort:scene:plain', plainModule, layouts, format, undefined, undefined, buffers);
  }

  get byteLength(): number {
    const bytes = (d: SceneEntry | null | undefined): number => (d ? d.indices.size + d.vertices.size + (d.edgeScales?.size ?? 0) : 0);
    return this.draws.byteLength + this.objects.size + bytes(this.scene?.kd) + bytes(this.scene?.whole);
  }

  /** The kd partition (tests read its report), null until a frame needed it. */
  get tree(): SceneTree | null {
    return this.scene?.kd?.tree ?? null;
  }

  /** wholeOutside's one-cell tree, null until a frame needed it (or with wholeOutside=off). */
  get wholeTree(): SceneTree | null {
    return this.scene?.whole?.tree ?? null;
  }

  prepare(_mesh: WebGpuMesh): void {}

  release(mesh: WebGpuMesh): void {
    // A mesh going away changes the scene: the next frame rebuilds.
    if (this.scene?.set.meshes.includes(mesh)) this.dropScene();
  }

  async render(frame: Frame, objects: readonly WebGpuObject[], target: WebGpuTarget): Promise<FrameCounters> {
    const counters = emptyCounters();
    if (this.destroyed) throw new Error('octosort:scope=scene (WebGPU): render after destroy');
    if (objects.length === 0) return counters;
    const scene = this.sceneFor(objects);
    // wholeOutside (core/scene-tree/whole.ts): the tree this camera needs, built now if it is not there yet.
    const needed = neededSceneTree(this.world.update(IDENTITY, frame.view, frame.projection).cameraModel, scene.whole?.tree.bounds ?? scene.kd?.tree.bounds ?? scene.bounds, this.wholeOptions !== null);
    if (!scene[needed]) await this.build(scene, needed);
    // Destroyed, or the objects changed while this frame waited (its tree is not kept): nothing drawn.
    if (this.destroyed || this.scene !== scene) return counters;
    const device = this.ctx.device;
    // The world-space view (model = identity): the camera for wholeOutside's choice and the plan
    // (again: another frame may have updated it while this one waited).
    const w = this.world.update(IDENTITY, frame.view, frame.projection);
    const kind = drawnSceneTree(w.cameraModel, scene.kd?.tree ?? null, scene.whole?.tree ?? null)!;
    const entry = kind === 'whole' ? scene.whole! : scene.kd!;
    const mv = entry.modelViews;
    for (let k = 0; k < entry.set.size; k++) mv.set(this.objectView.update(entry.set.matrix(k), frame.view, frame.projection).modelView, k * 16);
    device.queue.writeBuffer(this.objects, 0, mv.buffer as ArrayBuffer, mv.byteOffset, mv.byteLength);

    // The plan exactly as SceneDrawer.plan makes it (world view, model = identity).
    const s = planScene(entry.tree, { camera: w.cameraModel, viewProjection: w.mvp, options: this.planOptions, plainSinglePass: this.options.plainSinglePass, outside: this.options.outside !== 'off' }, this.plan);
    this.draws.begin();
    // pieceClip's band in world units per clip w (the edge scales are world lengths), plain and clipped cells alike.
    const pieceMarginPerW = this.pieceClip ? windowToRayMatrix(w.modelView, frame.projection, target.width, target.height, this.options.pieceClipMarginPx, this.pieceRayScratch) : 0;
    const pieceExtras = { pieceMarginPerW, skipPieceTest: frame.shading === 'count' && !this.options.countKeepsPieceTest };
    const plainRecord = this.draws.push(frame, w, target, pieceExtras);
    let clippedRecord = -1;
    if (s.clippedCells > 0) {
      const margin = windowToRayMatrix(w.modelView, frame.projection, target.width, target.height, this.options.clipMarginPx, this.windowToRay);
      const rayTest = frame.shading !== 'count' || this.options.countKeepsRayTest;
      clippedRecord = this.draws.push(frame, w, target, { windowToRay: this.windowToRay, clipMarginPerW: margin, rayTest, ...pieceExtras });
    }
    const group = this.draws.upload();

    const encoder = device.createCommandEncoder({ label: 'octosort:scene' });
    const pass = overTarget(encoder, target.view, 'octosort:scene');
    pass.setBindGroup(1, this.objectsGroup);
    pass.setVertexBuffer(0, entry.vertices);
    if (entry.edgeScales) pass.setVertexBuffer(1, entry.edgeScales);
    pass.setIndexBuffer(entry.indices, entry.format);
    let current: GPURenderPipeline | null = null;
    for (let i = 0; i < s.count; i++) {
      const c = s.cells[i];
      const cell = entry.tree.cells[c];
      const passes = s.plans[c].passes;
      const clipped = s.clipped[c] === 1;
      const pipeline = clipped ? this.clipped : this.plain;
      if (pipeline !== current) {
        pass.setPipeline((current = pipeline));
        pass.setBindGroup(0, group, [clipped ? clippedRecord : plainRecord]);
      }
      // A plain cell is one range of one order (SceneDrawer draws its passes[0] too).
      const n = clipped ? passes.length : 1;
      for (let k = 0; k < n; k++) {
        const p = passes[k];
        // firstInstance = the octant of a clipped pass (octosort-octant.wgsl); plain draws carry 0.
        pass.drawIndexed(p.count * 3, 1, scenePassOffset(cell, p), 0, clipped ? p.octant : 0);
        counters.drawCalls++;
        counters.triangles += p.count;
      }
    }
    pass.end();
    device.queue.submit([encoder.finish()]);
    counters.passes = 1;
    counters.extra = { ...sceneFrameExtra(entry.tree, s), multiDraw: false, clip: this.useClipDistance ? 'distance' : 'discard', wholeCell: kind === 'whole', pieceClip: this.pieceClip,
      sceneTrees: scene.kd && scene.whole ? 'kd+whole' : kind };
    return counters;
  }

  /** The trees of these objects: kept while the set matches, else a new set with none built yet. */
  private sceneFor(objects: readonly WebGpuObject[]): SceneTrees {
    if (this.scene?.set.matches(objects)) return this.scene;
    this.dropScene();
    const set = new SceneSet<WebGpuMesh>(objects);
    const input: SceneTreeObject[] = set.meshes.map((m, k) => ({ mesh: m.model.mesh, modelMatrix: set.matrix(k) }));
    return (this.scene = { set, input, bounds: sceneObjectsBounds(input), kd: null, whole: null, pending: { kd: null, whole: null } });
  }

  /** One tree of the scene on the device (page thread, or awaited from the builder); frames needing it meanwhile share the build. */
  private build(scene: SceneTrees, kind: SceneTreeKind): Promise<SceneEntry | null> {
    const inFlight = scene.pending[kind];
    if (inFlight) return inFlight;
    const limits = { maxObjects: MAX_SCENE_OBJECTS, memoryBudget: this.options.sceneBudgetMB * 1e6 };
    // The same trees as WebGL2's scope=scene builds (core/scene-tree/whole.ts).
    const options = kind === 'whole' ? this.wholeOptions! : sceneTreeOptionsOf(this.options);
    // The same tree built on this page for another method (WebGL2's or WebGPU's, other drawing options) is taken as it is.
    const cached = sceneTrees.get(scene.input, options);
    let tree: Promise<SceneTree>;
    if (this.options.sceneBuild === 'worker' && !cached) {
      tree = this.builder!(scene.input, { ...options, ...limits }).then((t) => (sceneTrees.put(scene.input, options, t), t));
    } else {
      // On this thread: checked (a cached tree too: against this method's own limits) and built before render returns its promise.
      checkSceneObjects(scene.input, limits);
      const t = cached ?? buildSceneTree(scene.input, options);
      if (!cached) sceneTrees.put(scene.input, options, t);
      tree = Promise.resolve(t);
    }
    const entry = tree.then((t) => {
      // A scene dropped meanwhile (other objects, a released mesh, destroy) gets nothing on the device.
      if (this.scene !== scene || this.destroyed) return null;
      return (scene[kind] = this.upload(scene.set, t));
    }).finally(() => {
      // The next frame builds again after a failure (a bad scene throws on every frame, as on WebGL2).
      scene.pending[kind] = null;
    });
    scene.pending[kind] = entry;
    return entry;
  }

  /** The tree's index and vertex data on the device (the bytes WebGL2's scope=scene uploads). */
  private upload(set: SceneSet<WebGpuMesh>, tree: SceneTree): SceneEntry {
    const layout = this.pieces ? scenePieceLayout(tree) : null;
    const indexData = layout ? scenePieceOrderIndices(tree, layout) : sceneOrderIndices(tree);
    const vertexData = layout ? scenePieceVertexData(tree, layout) : sceneVertexData(tree);
    const edgeScaleData = layout && this.pieceClip ? scenePieceEdgeScales(tree, layout) : null;
    const device = this.ctx.device;
    const max = device.limits.maxBufferSize;
    for (const [what, bytes] of [['index data (26 orders per cell)', indexData.byteLength], ['vertex data', vertexData.byteLength]] as const) {
      if (bytes > max) throw new RangeError(`octosort:scope=scene (WebGPU): the scene's ${what} needs ${bytes.toLocaleString('en-US')} bytes, over this device's maxBufferSize (${max.toLocaleString('en-US')}); try fewer triangles or scope=object`);
    }
    const indices = createBufferWith(device, 'octosort:scene:orders', indexData, GPUBufferUsage.INDEX);
    const vertices = createBufferWith(device, 'octosort:scene:vertices', vertexData, GPUBufferUsage.VERTEX);
    const edgeScales = edgeScaleData ? createBufferWith(device, 'octosort:scene:edge-scales', edgeScaleData, GPUBufferUsage.VERTEX) : null;
    return { set, tree, indices, format: indexData.BYTES_PER_ELEMENT === 2 ? 'uint16' : 'uint32', vertices, edgeScales, modelViews: new Float32Array(16 * set.size) };
  }

  private dropScene(): void {
    const e = this.scene;
    if (!e) return;
    this.scene = null;
    for (const d of [e.kd, e.whole]) {
      d?.indices.destroy();
      d?.vertices.destroy();
      d?.edgeScales?.destroy();
    }
  }

  destroy(): void {
    if (this.destroyed) return;
    this.destroyed = true;
    this.dropScene();
    this.objects.destroy();
    this.draws.destroy();
  }
}
