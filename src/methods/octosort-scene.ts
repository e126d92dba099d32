import { emptyCounters, type FrameCounters } from '../core/counters';
import { ObjectView } from '../core/object-view';
import type { OctosortOptions } from '../core/octosort-options';
import { buildSceneTree, type SceneTree } from '../core/scene-tree/build';
import type { GlContext, Restorable } from '../gl/context';
import { GpuBuffer } from '../gl/buffer';
import { Program } from '../gl/program';
import { applyPassState, premultipliedOver } from '../gl/state';
import shadeGlsl from '../gl/shaders/shade.glsl?raw';
import sceneVert from '../gl/shaders/scene.vert?raw';
import colorFrag from '../gl/shaders/color.frag?raw';
import octosortFrag from '../gl/shaders/octosort.frag?raw';
import shadeFragmentGlsl from '../gl/shaders/shade-fragment.glsl?raw';
import { OCTOSORT_FRAGMENT_CHUNK, OCTOSORT_VERTEX_CHUNK } from '../webgl/chunks';
import { octosortFeatures } from '../webgl/features';
import { SCENE_VERTEX_FLOATS, SceneDrawer, sceneVertexData } from '../webgl/scene-drawer';
import type { GpuMesh } from '../gl/gpu-mesh';
import { bindTarget } from './mesh-indices';
import { setShadingUniforms } from './object-uniforms';
import type { Frame, RenderObject, RenderTarget, TransparencyMethod } from './types';

/**
 * Objects one scene may hold: each takes a mat4 of the vertex stage's uniforms (4 of the 256
 * vectors WebGL2 guarantees), and the rest is shade.glsl's and octosort's.
 */
export const MAX_SCENE_OBJECTS = 48;

const IDENTITY = new Float32Array([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]);

/**
 * `octosort:scope=scene`: the whole static scene as one kd-tree partition (core/scene-tree),
 * drawn by octosort/webgl's SceneDrawer: cells back to front by walking the tree, each plain
 * cell one range of one fixed order, all consecutive plain cells in one multi-draw, the
 * camera's cell as clipped octant passes. Exact across objects that nest, touch and
 * interpenetrate, where scope=object orders whole objects by their centres.
 *
 * The partition is built on the first frame that shows a given set of objects (meshes and
 * model matrices: a static scene), and rebuilt if that set changes; a build takes seconds for
 * 100k triangles (the intersection cut and 26 orders per cell), so this is for static scenes.
 */
export class SceneOctosortMethod implements TransparencyMethod {
  readonly id = 'octosort';
  private readonly plainProgram: Program;
  private readonly clippedProgram: Program;
  private entry: SceneEntry | null = null;
  private readonly view = new ObjectView();
  private readonly viewport = new Int32Array(4);

  constructor(private readonly ctx: GlContext, private readonly options: OctosortOptions) {
    const features = octosortFeatures(ctx.gl, { clip: options.clip, multiDraw: options.multiDraw });
    const defines = [`#define OCTOSORT_SCENE_OBJECTS ${MAX_SCENE_OBJECTS}`];
    const fragmentPlain = `${shadeFragmentGlsl}\n${colorFrag}`;
    this.plainProgram = new Program(ctx, 'octosort:scene:plain', { vertex: `${shadeGlsl}\n${sceneVert}`, fragment: fragmentPlain, defines });
    const vertex = `${features.vertexPrelude}\n#define OCTOSORT_SCENE_CLIPPED 1\n${shadeGlsl}\n${OCTOSORT_VERTEX_CHUNK}\n${sceneVert}`;
    const fragment = `${shadeFragmentGlsl}\nprecision highp int;\n${OCTOSORT_FRAGMENT_CHUNK}\n${octosortFrag}`;
    this.clippedProgram = new Program(ctx, 'octosort:scene:clipped', { vertex, fragment, defines });
  }

  get byteLength(): number {
    return this.entry ? this.entry.drawer.byteLength + this.entry.vertices.byteLength : 0;
  }

  prepare(_mesh: GpuMesh): void {}

  release(_mesh: GpuMesh): void {
    // A mesh going away changes the scene: the next frame rebuilds (or has nothing to draw).
    this.disposeEntry();
  }

  resize(): void {}

  /** The partition in use (tests and the benchmark read its report). */
  get tree(): SceneTree | null {
    return this.entry?.drawer.tree ?? null;
  }

  render(frame: Frame, objects: readonly RenderObject[], target: RenderTarget): FrameCounters {
    const gl = this.ctx.gl;
    const counters = emptyCounters();
    if (objects.length === 0) return counters;
    const entry = this.entryFor(objects);
    bindTarget(gl, target);
    applyPassState(gl, premultipliedOver(gl));
    this.viewport[2] = target.width;
    this.viewport[3] = target.height;
    // Each object's model-view exactly as every other method computes and uploads it.
    const mv = entry.modelViews;
    entry.objects.forEach((o, k) => mv.set(this.view.update(o.modelMatrix, frame.view, frame.projection).modelView, k * 16));
    const plan = entry.drawer.plan({ viewMatrix: frame.view, projectionMatrix: frame.projection, viewport: this.viewport });
    const rayTest = frame.shading !== 'count' || this.options.countKeepsRayTest;
    const use = (p: Program) => () => {
      p.use();
      setShadingUniforms(p, frame, { modelView: IDENTITY });
      gl.uniformMatrix4fv(p.loc('uObjectModelView'), false, mv);
    };
    entry.vao.bind();
    counters.drawCalls += entry.drawer.draw(plan, { rayTest, beforePlain: use(this.plainProgram), beforeClipped: use(this.clippedProgram) });
    gl.bindVertexArray(null);
    const s = plan.scene;
    counters.triangles += plan.triangles;
    let passes = 0;
    for (let i = 0; i < s.count; i++) passes += s.plans[s.cells[i]].passes.length;
    counters.passes = 1;
    counters.extra = {
      scope: 'scene', cells: entry.drawer.tree.cells.length, cellsDrawn: s.count, culledCells: s.culledCells,
      clippedCells: s.clippedCells, cellPasses: passes, sceneTriangles: entry.drawer.tree.triangleCount,
      multiDraw: entry.drawer.features.multiDraw, clip: entry.drawer.features.clipDistance ? 'distance' : 'discard',
    };
    return counters;
  }

  private entryFor(objects: readonly RenderObject[]): SceneEntry {
    // A static scene is the same meshes at the same places, whatever order the caller lists them in.
    const keyed = objects.map((o) => ({ o, key: `${o.mesh.id}:${Array.from(o.modelMatrix).join(',')}` })).sort((a, b) => (a.key < b.key ? -1 : a.key > b.key ? 1 : 0));
    const key = keyed.map((k) => k.key).join('|');
    if (this.entry?.key === key) return this.entry;
    this.disposeEntry();
    if (keyed.length > MAX_SCENE_OBJECTS) throw new Error(`octosort:scope=scene: the scene has ${keyed.length} objects, at most ${MAX_SCENE_OBJECTS} are supported`);
    const ordered = keyed.map((k) => k.o);
    const tree = buildSceneTree(ordered.map((o) => ({ mesh: o.mesh.model.mesh, modelMatrix: o.modelMatrix })), { leafTriangles: this.options.leafTriangles, prepare: this.options.scenePrepare, orders: this.options.orders });
    const drawer = new SceneDrawer(this.ctx.gl, tree, {
      clip: this.options.clip, multiDraw: this.options.multiDraw,
      culling: { cullByBounds: this.options.cullByBounds, cullByFrustum: this.options.cullByFrustum, rangeLimit: this.options.rangeLimit },
      clipMarginPx: this.options.clipMarginPx, plainSinglePass: this.options.plainSinglePass, outside: this.options.outside !== 'off',
    });
    const vertices = new GpuBuffer(this.ctx, 'octosort:scene:vertices', 'vertex', sceneVertexData(tree));
    const vao = new SceneVertexArray(this.ctx, vertices);
    const restorable = this.ctx.track({ label: 'octosort:scene:indices', get byteLength() { return drawer.byteLength; }, restore: () => drawer.restore() });
    this.entry = { key, objects: ordered, drawer, vertices, vao, restorable, modelViews: new Float32Array(16 * ordered.length) };
    return this.entry;
  }

  private disposeEntry(): void {
    const e = this.entry;
    if (!e) return;
    this.entry = null;
    e.drawer.dispose();
    this.ctx.untrack(e.restorable);
    e.vao.dispose();
    e.vertices.dispose();
  }

  dispose(): void {
    this.disposeEntry();
    this.plainProgram.dispose();
    this.clippedProgram.dispose();
  }
}

interface SceneEntry {
  readonly key: string;
  readonly objects: readonly RenderObject[];
  readonly drawer: SceneDrawer;
  readonly vertices: GpuBuffer;
  readonly vao: SceneVertexArray;
  readonly restorable: Restorable;
  readonly modelViews: Float32Array;
}

/** The vertex array over sceneVertexData's layout (locations 0-3 as in scene.vert). */
class SceneVertexArray implements Restorable {
  vao!: WebGLVertexArrayObject;
  readonly label = 'octosort:scene:vao';
  readonly byteLength = 0;

  constructor(private readonly ctx: GlContext, private readonly vertices: GpuBuffer) {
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
    const stride = SCENE_VERTEX_FLOATS * 4;
    const sizes = [3, 3, 3, 1];
    let offset = 0;
    sizes.forEach((size, location) => {
      gl.enableVertexAttribArray(location);
      gl.vertexAttribPointer(location, size, gl.FLOAT, false, stride, offset);
      offset += size * 4;
    });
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
