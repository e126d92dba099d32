import { BufferAttribute, BufferGeometry, InterleavedBuffer, InterleavedBufferAttribute, Mesh, Vector4, type Camera, type Group, type Material, type Object3D, type ShaderMaterial, type WebGLRenderer } from 'three';
import { ObjectView } from '../core/object-view';
import type { SceneTree, SplitRule } from '../core/scene-tree/build';
import type { SceneBuildStage } from '../core/scene-tree/build';
import { scenePieceLayout, type ScenePieceLayout } from '../core/scene-tree/pieces';
import type { ScenePartSplit, SceneTreeObject } from '../core/scene-tree/world-geometry';
import type { SplitMode } from '../core/split/index';
import type { OctosortFeatureOptions } from '../webgl/features';
import { SceneDrawer } from '../webgl/scene-drawer';
import { SCENE_PIECE_VERTEX_LAYOUT, scenePieceEdgeScales, scenePieceVertexData } from '../webgl/scene-pieces';
import { DEFAULT_PIECE_CLIP_MARGIN_PX } from '../core/octosort-options';
import { defaultScenePartSplit, drawsWholeCell, wholeSceneTreeOptions } from '../core/scene-tree/whole';
import type { OctosortWorker } from '../worker/client';
import { mainThreadSceneBuilder, workerSceneBuilder, type SceneTreeBuilder } from '../worker/scene-builder';
import { createDefaultWorker } from './default-worker';
import { OctosortThreeError } from './errors';
import { readGeometry } from './geometry';
import { featuresOf } from './octosort-mesh';
import { basicSceneMaterial, makeSceneMaterial, sceneUniforms, type SceneUniforms } from './scene-material';
import { validateMesh } from './validate';

/** Meshes one OctosortScene may hold: 4 vertex uniform vectors each (see shaders/scene-prelude.vert.glsl). */
export const MAX_SCENE_MESHES = 48;

export interface OctosortSceneOptions extends OctosortFeatureOptions {
  /**
   * The scene's material: a ShaderMaterial (glslVersion GLSL3) of yours, which gets the
   * prelude (shaders/scene-prelude.*.glsl: `position`/`normal` in each mesh's model space,
   * `octosortObjectIndex()`, `octosortClipPosition()`, `octosortModelView[]` in the vertex
   * stage, `octosortObjectId` and `octosortColor[]` in the fragment stage). By default a
   * basic one: each mesh's material.color and opacity, unlit. With raster 'neutral' the
   * piece test is added to it as the octant clipping is (nothing to write for it; see raster).
   */
  readonly material?: ShaderMaterial;
  /**
   * How the cut scene is rasterised, as octosort:scope=scene's option of that name: 'neutral'
   * (default) draws every piece of a cut triangle as its whole source triangle with an exact
   * per-fragment edge test (octosort/webgl's scenePieceVertexData and piece chunks, added to the
   * material by the adapter), so the coverage is the uncut meshes' exactly (no seams or double
   * blends along the cuts); 'retess' draws the cut triangles as they are (fewer vertex bytes,
   * no per-fragment test, but rasterised edges along every cut).
   */
  readonly raster?: 'neutral' | 'retess';
  /**
   * raster 'neutral' (default true): clip each source triangle to its piece plus a band of
   * pieceClipMarginPx with gl_ClipDistance[3..5] (SceneDrawer's pieceClip), so a source cut in
   * k pieces is no longer rasterised k times whole; the piece test still decides each fragment,
   * so the image is the same. Costs one vec3 attribute per piece vertex (36 B per piece). Where
   * WEBGL_clip_cull_distance is missing (or clip is 'discard') the piece test alone draws.
   */
  readonly pieceClip?: boolean;
  /** pieceClip's band in pixels on screen (default 1/16: it only has to cover vertex snapping). */
  readonly pieceClipMarginPx?: number;
  /** Where the tree is built: an OctosortWorker of yours, false for this thread, or by default one shared module worker. */
  readonly worker?: OctosortWorker | false;
  /** The tree's leaf size, split rule and preprocessing (SceneTreeOptions). */
  readonly leafTriangles?: number;
  readonly rule?: SplitRule;
  readonly prepare?: SplitMode;
  /**
   * The cross-part at-risk split (SceneTreeOptions.partSplit): absent, PART_SPLIT_SETTINGS (from
   * `octosort`; none with prepare 'none'), the methods' default, which with its smaller cells
   * meets the image and work targets inside the assembly (docs/notes/issue-15.md); null turns
   * it off (fewer triangles in the cells and a faster build, inside views less exact).
   */
  readonly partSplit?: ScenePartSplit | null;
  /**
   * As octosort:scope=scene's option of that name (core/scene-tree/whole.ts): 'both' or 'one'
   * also builds the whole scene as ONE cell (the intersection cut only, conforming or one-sided;
   * 'one' needs raster 'neutral'; never the cross-part split) and draws it, one plain range,
   * for a camera outside the scene's box; the kd cells draw from inside. Fewer triangles from
   * outside (the assembly's Test path 1.28x -> 1.06x with 'one'), a second tree's memory and
   * build. Its own scene object (`wholeObject`) beside `object`, so three issues one more empty
   * draw per frame. Default as the method's: 'one' with raster 'neutral', 'both' with 'retess'.
   */
  readonly wholeOutside?: 'off' | 'both' | 'one';
  /** Refuse a scene whose build is estimated over this many bytes (default 4 GB). */
  readonly memoryBudget?: number;
  readonly clipMarginPx?: number;
  readonly rayTest?: boolean;
  readonly onProgress?: (stage: SceneBuildStage, fraction: number) => void;
}

/** What the scene submitted in its last rendered frame. */
export interface OctosortSceneFrameInfo {
  cellsDrawn: number;
  clippedCells: number;
  triangles: number;
  /** GL draw calls octosort issued (three's own draw of the scene object has 0 vertices). */
  calls: number;
  /** Option wholeOutside: whether this frame drew the one-cell tree (camera outside the scene's box). */
  wholeCell: boolean;
}

/** One tree drawn through one three object: its vertices in the object's geometry, its drawer made for the renderer. */
interface TreeDraw {
  readonly object: Mesh<BufferGeometry, ShaderMaterial>;
  tree: SceneTree | null;
  /** raster 'neutral': the piece stream's layout (the vertex data and the drawer's index data share it). */
  pieceLayout: ScenePieceLayout | undefined;
  drawer: SceneDrawer | null;
  /** This frame's plan is to be drawn in onAfterRender. */
  pending: boolean;
}

let sharedBuilder: SceneTreeBuilder | null = null;
const IDENTITY = [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1];

/**
 * A static group of meshes drawn as ONE scene-scale octosort object (core `buildSceneTree`,
 * octosort/webgl's SceneDrawer): exact back-to-front order across the meshes, also where they
 * nest and interpenetrate and from inside them, with each mesh's own colour and opacity (a
 * per-vertex object id picks its uniforms).
 *
 * How it draws (WebGLRenderer r187): `object`, a THREE.Mesh added to the group, holds the
 * scene's vertices (each mesh's model-space position and normal, the world position, the
 * object id; no index: SceneDrawer owns the index buffer of every cell's orders) and the scene
 * material. Its draw range is empty, so three binds the material's program, uniforms, vertex
 * array and blend state and draws nothing; `onAfterRender`, with that still bound, draws the
 * frame's plan: the cells back to front (tree walk), runs of plain cells as one multi-draw,
 * the camera's cell as clipped octant passes, cells outside the frustum skipped. The element
 * buffer binding and clip-distance enables are put back (SceneDrawer), so three's state
 * tracking stays right. The original meshes are hidden (visible = false) while the scene
 * draws them and shown again by `dispose()`. The scene is static: the meshes' world matrices
 * are read once (a moved mesh needs a new OctosortScene); colours and opacities are read
 * every frame.
 *
 * Supported: Mesh with one material and a triangle BufferGeometry (what octosort(mesh)
 * takes); the default material uses material.color and material.opacity only (no maps,
 * vertex colours, lights or fog: a custom ShaderMaterial can do its own shading from the
 * model-space position and normal); all meshes' materials must agree on transparent,
 * blending, premultipliedAlpha, depthTest, depthWrite and side (one draw state for the
 * scene). At most 48 meshes. Perspective cameras only.
 *
 * Raster-neutral by default (option raster): the cut pieces are drawn as their meshes'
 * source triangles with octosort/webgl's piece test, so the coverage is exactly that of the
 * meshes drawn uncut; the adapter adds the piece attributes and chunks to the material.
 */
export class OctosortScene {
  /** Resolves once the scene draws (the tree built); rejects with the build's error (the meshes stay as they were). */
  readonly ready: Promise<this>;
  readonly label: string;
  /** The three object that draws the scene (a child of the group once ready). */
  readonly object: Mesh<BufferGeometry, ShaderMaterial>;
  /** Option wholeOutside: the object drawing the one-cell tree from outside (a child of the group once ready), else null. */
  readonly wholeObject: Mesh<BufferGeometry, ShaderMaterial> | null;
  readonly meshes: readonly Mesh[];
  readonly frame: OctosortSceneFrameInfo = { cellsDrawn: 0, clippedCells: 0, triangles: 0, calls: 0, wholeCell: false };
  /** The kd tree's draw (`object`) and, with wholeOutside, the one-cell tree's (`wholeObject`). */
  private readonly kd: TreeDraw;
  private readonly whole: TreeDraw | null;
  private readonly wholeCut: 'both' | 'one' | null;
  private readonly pieces: boolean;
  /** Option pieceClip with raster 'neutral' (the drawer turns it off where clip distances are missing). */
  private readonly pieceClipWanted: boolean;
  private readonly uniforms: SceneUniforms;
  private readonly matrices: Float32Array[];
  private readonly view = new ObjectView();
  /** The world camera (identity model), for wholeOutside's choice. */
  private readonly worldView = new ObjectView();
  private readonly viewport = new Vector4();
  private readonly viewportArray = [0, 0, 0, 0];
  private readonly features: OctosortFeatureOptions;
  private readonly ownMaterial: boolean;
  private disposed = false;
  private restoreListener: (() => void) | null = null;
  private renderer: WebGLRenderer | null = null;
  /** The render() (info.render.frame) and camera the object uniforms were last filled for. */
  private filledFrame = -1;
  private filledCamera: Camera | null = null;

  constructor(readonly group: Object3D, private readonly options: OctosortSceneOptions = {}) {
    this.label = `octosort/three scene(${group.name || group.uuid.slice(0, 8)})`;
    const meshes: Mesh[] = [];
    group.traverse((o) => { if ((o as Mesh).isMesh) meshes.push(o as Mesh); });
    if (meshes.length === 0) throw new OctosortThreeError(`${this.label}: the group holds no meshes`);
    if (meshes.length > MAX_SCENE_MESHES) throw new OctosortThreeError(`${this.label}: the group holds ${meshes.length} meshes, at most ${MAX_SCENE_MESHES} are supported (one model-view matrix uniform each)`);
    meshes.forEach((m, k) => validateMesh(m, `${this.label}: mesh ${k} (${m.name || m.uuid.slice(0, 8)})`));
    const first = meshes[0].material as Material;
    for (const [k, m] of meshes.entries()) {
      const x = m.material as Material;
      for (const p of ['transparent', 'blending', 'premultipliedAlpha', 'depthTest', 'depthWrite', 'side'] as const) {
        if (x[p] !== first[p]) throw new OctosortThreeError(`${this.label}: mesh ${k}'s material has ${p} = ${String(x[p])}, mesh 0's ${String(first[p])}; the scene is drawn with one draw state, so they must agree`);
      }
    }
    const margin = options.clipMarginPx ?? 0.25;
    if (!(margin >= 0) || !Number.isFinite(margin)) throw new OctosortThreeError(`${this.label}: clipMarginPx=${margin} is not a number >= 0`);
    const raster = options.raster ?? 'neutral';
    if (raster !== 'neutral' && raster !== 'retess') throw new OctosortThreeError(`${this.label}: raster '${String(raster)}' must be 'neutral' or 'retess'`);
    this.pieces = raster === 'neutral';
    this.pieceClipWanted = this.pieces && options.pieceClip !== false;
    const wholeOutside = options.wholeOutside ?? (this.pieces ? 'one' : 'both');
    if (wholeOutside !== 'off' && wholeOutside !== 'both' && wholeOutside !== 'one') throw new OctosortThreeError(`${this.label}: wholeOutside '${String(wholeOutside)}' must be 'off', 'both' or 'one'`);
    if (wholeOutside === 'one' && !this.pieces) throw new OctosortThreeError(`${this.label}: wholeOutside 'one' needs raster 'neutral' (the one-sided cut leaves T-junctions that a re-tessellated drawing shows as cracks)`);
    this.wholeCut = wholeOutside === 'off' ? null : wholeOutside;
    const pieceMargin = options.pieceClipMarginPx ?? DEFAULT_PIECE_CLIP_MARGIN_PX;
    if (!(pieceMargin >= 0) || !Number.isFinite(pieceMargin)) throw new OctosortThreeError(`${this.label}: pieceClipMarginPx=${pieceMargin} is not a number >= 0`);
    this.meshes = meshes;
    this.features = { ...(options.clip ? { clip: options.clip } : {}), ...(options.multiDraw ? { multiDraw: options.multiDraw } : {}) };
    group.updateMatrixWorld(true);
    this.matrices = meshes.map((m) => Float32Array.from(m.matrixWorld.elements));
    this.uniforms = sceneUniforms(meshes.length);
    this.ownMaterial = !options.material;
    const material = options.material ?? basicSceneMaterial(first);
    makeSceneMaterial(material, this.uniforms, meshes.length, this.pieces ? (this.pieceClipWanted ? 'clip' : 'test') : 'none', (r) => featuresOf(r, this.features), this.features, this.label);
    this.object = new Mesh(new BufferGeometry(), material);
    this.object.name = 'octosort scene';
    this.kd = { object: this.object, tree: null, pieceLayout: undefined, drawer: null, pending: false };
    // The one-cell tree shares the material (one program, its own geometry and vertex array).
    this.wholeObject = this.wholeCut ? new Mesh(new BufferGeometry(), material) : null;
    if (this.wholeObject) this.wholeObject.name = 'octosort scene (whole, from outside)';
    this.whole = this.wholeObject ? { object: this.wholeObject, tree: null, pieceLayout: undefined, drawer: null, pending: false } : null;
    const builder = options.worker === false ? mainThreadSceneBuilder
      : options.worker ? (objects: readonly SceneTreeObject[], o: Parameters<SceneTreeBuilder>[1]) => (options.worker as OctosortWorker).buildScene(objects, o)
      : (sharedBuilder ??= workerSceneBuilder(createDefaultWorker, 'octosort/three'));
    this.ready = this.build(builder).then(() => this);
  }

  private async build(builder: SceneTreeBuilder): Promise<void> {
    const objects: SceneTreeObject[] = this.meshes.map((m, k) => {
      const g = readGeometry(m.geometry);
      // A mesh without normals gets zero normals (the default material does not read them).
      return { mesh: { positions: g.positions, indices: g.indices, normals: g.normals ?? new Float32Array(g.positions.length) }, modelMatrix: this.matrices[k] };
    });
    const o = this.options;
    const treeOptions = {
      maxObjects: MAX_SCENE_MESHES,
      ...(o.leafTriangles !== undefined ? { leafTriangles: o.leafTriangles } : {}),
      ...(o.rule !== undefined ? { rule: o.rule } : {}),
      ...(o.prepare !== undefined ? { prepare: o.prepare } : {}),
      // Absent: the methods' default (core/scene-tree/whole.ts), so a three.js scene is cut as the demo's is.
      partSplit: o.partSplit !== undefined ? o.partSplit : defaultScenePartSplit(o.prepare ?? 'intersections'),
      ...(o.memoryBudget !== undefined ? { memoryBudget: o.memoryBudget } : {}),
    };
    // wholeOutside: the same build options as one cell, the intersection cut asked, no cross-part split (core/scene-tree/whole.ts).
    const [tree, wholeTree] = await Promise.all([
      builder(objects, { ...treeOptions, ...(o.onProgress ? { onProgress: o.onProgress } : {}) }),
      this.wholeCut ? builder(objects, wholeSceneTreeOptions(treeOptions, this.wholeCut)) : null,
    ]);
    if (this.disposed) return;
    this.attach(this.kd, tree);
    if (this.whole && wholeTree) this.attach(this.whole, wholeTree);
    for (const m of this.meshes) m.visible = false;
  }

  private attach(d: TreeDraw, tree: SceneTree): void {
    d.tree = tree;
    const g = d.object.geometry;
    if (this.pieces) {
      // One interleaved buffer in octosort/webgl's piece layout (the method's vertex buffer).
      const layout = (d.pieceLayout = scenePieceLayout(tree));
      const L = SCENE_PIECE_VERTEX_LAYOUT;
      const data = new InterleavedBuffer(scenePieceVertexData(tree, layout), L.floats);
      const at = (size: number, offset: number) => new InterleavedBufferAttribute(data, size, offset);
      g.setAttribute('position', at(3, L.position));
      g.setAttribute('normal', at(3, L.normal));
      g.setAttribute('octosortWorld', at(3, L.world));
      g.setAttribute('octosortObject', at(1, L.object));
      g.setAttribute('octosortPieceEdge0', at(4, L.edge0));
      g.setAttribute('octosortPieceEdge1', at(4, L.edge1));
      g.setAttribute('octosortPieceEdge2', at(4, L.edge2));
      // pieceClip: each edge test's gradient length, for the clip distances' band (a buffer of its own, as the method's).
      if (this.pieceClipWanted) g.setAttribute('octosortPieceEdgeScale', new BufferAttribute(scenePieceEdgeScales(tree, layout), 3));
    } else {
      g.setAttribute('position', new BufferAttribute(tree.modelPositions, 3));
      g.setAttribute('normal', new BufferAttribute(tree.normals, 3));
      g.setAttribute('octosortWorld', new BufferAttribute(tree.positions, 3));
      g.setAttribute('octosortObject', new BufferAttribute(Float32Array.from(tree.objectIds), 1));
    }
    g.setDrawRange(0, 0);
    const obj = d.object;
    // The scene's vertices are in each mesh's space and the world: the object itself is never moved.
    obj.matrixAutoUpdate = false;
    obj.matrixWorldAutoUpdate = false;
    obj.matrixWorld.identity();
    // SceneDrawer culls whole cells by the frustum; three's test by a bounding sphere adds nothing.
    obj.frustumCulled = false;
    obj.renderOrder = Math.max(...this.meshes.map((m) => m.renderOrder));
    obj.onBeforeRender = (renderer, _scene, camera) => this.beforeRender(d, renderer, camera);
    obj.onAfterRender = (renderer) => this.afterRender(d, renderer);
    this.group.add(obj);
  }

  /** Each of the two objects asks this every frame: the one-cell tree draws from outside its box, the kd tree otherwise (the other draws nothing). */
  private beforeRender(d: TreeDraw, renderer: WebGLRenderer, camera: Camera): void {
    const tree = d.tree;
    d.pending = false;
    if (!tree || this.disposed) return;
    if (!(camera as { isPerspectiveCamera?: boolean }).isPerspectiveCamera) throw new OctosortThreeError(`${this.label}: only perspective cameras are supported`);
    const view = camera.matrixWorldInverse.elements, projection = camera.projectionMatrix.elements;
    const wholeCell = drawsWholeCell(this.worldView.update(IDENTITY, view, projection).cameraModel, this.whole?.tree ?? null);
    // Filled once per render() and camera, by whichever object three draws first: both share the
    // material, and three uploads a material's uniforms only for the first object of a run drawn
    // with it (info.render.frame counts render() calls, also with autoReset off).
    const frame = renderer.info.render.frame;
    if (frame !== this.filledFrame || camera !== this.filledCamera) this.fillObjectUniforms(view, projection);
    this.filledFrame = frame;
    this.filledCamera = camera;
    if (wholeCell !== (d === this.whole)) return;
    if (!d.drawer || this.renderer !== renderer) this.makeDrawers(renderer);
    const drawer = d.drawer!;
    renderer.getCurrentViewport(this.viewport);
    this.viewport.toArray(this.viewportArray);
    const plan = drawer.plan({ viewMatrix: view, projectionMatrix: projection, viewport: this.viewportArray });
    const s = plan.scene;
    this.frame.cellsDrawn = s.count;
    this.frame.clippedCells = s.clippedCells;
    this.frame.triangles = plan.triangles;
    this.frame.calls = 0;
    this.frame.wholeCell = wholeCell;
    d.pending = s.count > 0;
  }

  /** Each mesh's model-view and colour into the shared uniforms (the camera's view this render). */
  private fillObjectUniforms(view: ArrayLike<number>, projection: ArrayLike<number>): void {
    const mv = this.uniforms.octosortModelView.value, colour = this.uniforms.octosortColor.value;
    this.meshes.forEach((m, k) => {
      mv.set(this.view.update(this.matrices[k], view, projection).modelView, 16 * k);
      const mat = m.material as Material & { color?: { r: number; g: number; b: number } };
      const c = mat.color;
      colour[4 * k] = c ? c.r : 1;
      colour[4 * k + 1] = c ? c.g : 1;
      colour[4 * k + 2] = c ? c.b : 1;
      colour[4 * k + 3] = mat.opacity;
    });
  }

  private afterRender(d: TreeDraw, renderer: WebGLRenderer): void {
    if (!d.pending || !d.drawer) return;
    d.pending = false;
    const gl = renderer.getContext() as WebGL2RenderingContext;
    if (!gl.getParameter(gl.CURRENT_PROGRAM)) return;
    const calls = d.drawer.draw(undefined, { rayTest: this.options.rayTest !== false });
    this.frame.calls = calls;
    renderer.info.render.calls += calls;
    renderer.info.render.triangles += this.frame.triangles;
  }

  /** Both trees' drawers for this renderer (a drawer per tree, one context-restore listener for both). */
  private makeDrawers(renderer: WebGLRenderer): void {
    this.releaseDrawers();
    const gl = renderer.getContext() as WebGL2RenderingContext;
    const draws = this.whole ? [this.kd, this.whole] : [this.kd];
    for (const d of draws) {
      if (!d.tree) continue;
      d.drawer = new SceneDrawer(gl, d.tree, {
        ...this.features, clipMarginPx: this.options.clipMarginPx ?? 0.25, label: d === this.whole ? `${this.label} whole` : this.label,
        raster: this.pieces ? 'neutral' : 'retess', ...(d.pieceLayout ? { pieceLayout: d.pieceLayout } : {}),
        pieceClip: this.pieceClipWanted, pieceClipMarginPx: this.options.pieceClipMarginPx ?? DEFAULT_PIECE_CLIP_MARGIN_PX,
      });
    }
    const restore = () => { for (const d of draws) d.drawer?.restore(); };
    renderer.domElement.addEventListener('webglcontextrestored', restore);
    this.renderer = renderer;
    this.restoreListener = restore;
  }

  private releaseDrawers(): void {
    if (this.restoreListener && this.renderer) this.renderer.domElement.removeEventListener('webglcontextrestored', this.restoreListener);
    for (const d of this.whole ? [this.kd, this.whole] : [this.kd]) {
      d.drawer?.dispose();
      d.drawer = null;
    }
    this.restoreListener = null;
  }

  /** Whether the draws clip each cut source to its piece (option pieceClip, raster 'neutral' and clip distances on this context); false until the first frame. */
  get pieceClip(): boolean {
    return this.kd.drawer?.pieceClip ?? false;
  }

  /** The partition drawn (null until ready): its report has the cut triangles, the cells, the build time. */
  get sceneTree(): SceneTree | null {
    return this.kd.tree;
  }

  /** Option wholeOutside: the one-cell tree drawn from outside the scene's box (null until ready, or without the option). */
  get wholeSceneTree(): SceneTree | null {
    return this.whole?.tree ?? null;
  }

  /** Removes the scene object, frees its buffers and shows the original meshes again. Idempotent. */
  dispose(): void {
    if (this.disposed) return;
    this.disposed = true;
    this.releaseDrawers();
    for (const d of this.whole ? [this.kd, this.whole] : [this.kd]) {
      d.object.removeFromParent();
      d.object.geometry.dispose();
    }
    if (this.ownMaterial) this.object.material.dispose();
    if (this.kd.tree) for (const m of this.meshes) m.visible = true;
  }
}

/** `await octosort.scene(group)`-style: draws a static group of meshes as one scene-scale octosort object (see OctosortScene). */
export async function octosortScene(group: Group | Object3D, options?: OctosortSceneOptions): Promise<OctosortScene> {
  return new OctosortScene(group, options).ready;
}

