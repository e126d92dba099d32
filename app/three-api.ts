// The contract between the three.js test page (three.html) and the browser tests: plain JSON.
import type { ViewSpec } from '../src/core/view';

/** 'octosort': through octosort/three; 'double': three's DoubleSide (back faces, then front faces); 'plain': three's one draw in file order (DoubleSide, forceSinglePass). */
export type ThreeDrawMode = 'octosort' | 'double' | 'plain';

export interface ThreeRenderRequest {
  /** A built-in scene name, as render.html takes it (one model, or 'default'). */
  scene: string;
  mode: ThreeDrawMode;
  /** 'count': a ShaderMaterial adding 1/255 to red per fragment (ONE, ONE): red counts the fragments on each pixel. */
  /** 'position': vertex colours = the project's position shading, premultiplied, no depth test; 'standard': MeshStandardMaterial with a light. */
  material: 'position' | 'standard' | 'count';
  view: ViewSpec;
  width: number;
  height: number;
  alpha: number;
  /** Splitting of the models before the page builds three meshes of them (render.html's path). */
  prepare?: 'none' | 'long' | 'intersections' | 'all';
  /** Splitting by octosort/three itself (its `prepare` option, in its worker; colours interpolated). */
  adapterPrepare?: 'none' | 'long' | 'intersections' | 'all';
  /** octosort options for clip / multi-draw. */
  clip?: 'auto' | 'distance' | 'discard';
  multiDraw?: 'auto' | 'on' | 'off';
  /** octosort's fragment ray test (off: count what the clip planes let through). */
  rayTest?: boolean;
  /** octosort/three's `raster` option (a split drawn raster-neutrally or re-tessellated). */
  raster?: 'neutral' | 'retess';
  /** octosort/three's `pieceClip` option (default: the adapter's, on). */
  pieceClip?: boolean;
}

export interface ThreeRenderResult {
  /** RGBA8, rows top to bottom, base64. */
  pixels: string;
  calls: number;
  triangles: number;
  programs: number;
  /** OctosortMesh.frame.mode per object (mode 'octosort'). */
  frameModes: string[];
  /** Triangles of the three meshes drawn (after the adapter's split, if any). */
  meshTriangles: number;
  /** OctosortMesh.rasterNeutral per object (mode 'octosort'). */
  rasterNeutral: boolean[];
  /** OctosortMesh.pieceClip per object (mode 'octosort'): whether its last frame clipped each piece. */
  pieceClip: boolean[];
  /** gl.getError() after the frame. */
  glError: number;
  /** gl.isEnabled(CLIP_DISTANCE0..5) after the frame (null without the extension). */
  clipEnabled: boolean[] | null;
}

/** Four frames (RGBA8, rows bottom-up, base64) of the shadow scene: see ThreePageApi.shadowCheck. */
export interface ShadowCheckResult {
  /** three's own mesh casting the shadow. */
  three: string;
  /** The same mesh through octosort. */
  octosort: string;
  /** castShadow off: the receiver unshadowed. */
  noShadow: string;
  /** The receiver hidden: the caster alone, its screen footprint. */
  footprint: string;
  /** octosort's frame mode in its frame, and three's draw calls there. */
  mode: string;
  calls: number;
  glError: number;
}

export interface GltfCheckRequest {
  /** Damage before writing: 'octant' makes octant order 1 not a permutation, 'outside' outside order 2. */
  corrupt: 'none' | 'octant' | 'outside';
  /** The bake's --compress (meshopt: GLTFLoader gets meshoptimizer's decoder). */
  compress?: 'none' | 'meshopt';
  /** The bake's --prepare ('all': the file carries its split's piece table). */
  prepare?: 'none' | 'all';
  views: ViewSpec[];
  size: number;
  alpha: number;
}

export interface GltfCheckResult {
  /** The plugin's notices. */
  notices: string[];
  /** Worker builds while the file loaded with the plugin; and for octosort() of the plain mesh. */
  buildsByPlugin: number;
  buildsByAdapter: number;
  /** gltf.userData.octosort: meshes made octosort meshes, and how many with the file's orders (-1: none there). */
  octosortMeshes: number;
  fromFile: number;
  /** The file loaded without the plugin: any octosort result, its index count (3T: a plain mesh), T, its material's type. */
  plainHasOctosort: boolean;
  plainIndexCount: number;
  plainTriangles: number;
  plainMaterial: string;
  /** Per view (RGBA8 rows top to bottom, base64): the plugin's mesh, the adapter's on the plain mesh, the plain mesh by three. */
  views: Array<{ plugin: string; pluginCalls: number; pluginMode: string; adapter: string; plain: string }>;
  /** The plugin's meshes' OctosortMesh.rasterNeutral. */
  pluginRasterNeutral: boolean[];
  /** The plugin's meshes' OctosortMesh.pieceClip after the last view (the file's piece table has what the clip needs). */
  pluginPieceClip: boolean[];
  glError: number;
}

/** OctosortScene checks (app/three-scene-check.ts): a built-in scene as one THREE.Group. */
export interface SceneCheckRequest {
  scene: string;
  /** 'scene': OctosortScene with the position shading; 'objects': octosort(mesh) per mesh; 'plain': three alone (DoubleSide); 'basic': OctosortScene's default material, a colour per mesh; 'opaque': three, those colours, opaque with depth test. */
  mode: 'scene' | 'objects' | 'plain' | 'basic' | 'opaque';
  views: ViewSpec[];
  size: number;
  alpha: number;
  /** false: build the tree on the page's thread. */
  worker?: boolean;
  /** Modes 'scene' and 'basic': the OctosortScene's raster, one scene per entry over ONE tree build (default ['neutral']); `shots` are the first's. */
  rasters?: Array<'neutral' | 'retess'>;
  /** OctosortScene's pieceClip option (default: the adapter's, on). */
  pieceClip?: boolean;
  /** OctosortScene's wholeOutside option (default: the adapter's, 'one' with raster neutral, 'both' with retess). */
  wholeOutside?: 'off' | 'both' | 'one';
}

export interface SceneShot { pixels: string; calls: number; cellsDrawn: number; clippedCells: number; triangles: number; wholeCell: boolean }

export interface SceneCheckResult {
  shots: SceneShot[];
  /** Per entry of the request's rasters, its shots (the first is `shots`). */
  rasterShots: Partial<Record<'neutral' | 'retess', SceneShot[]>>;
  glError: number;
  /** gl.isEnabled(CLIP_DISTANCE0..5) after the frames (null without the extension). */
  clipEnabled: boolean[] | null;
  /** The first scene's OctosortScene.pieceClip (whether its draws clipped each piece). */
  pieceClip: boolean;
  /** An element buffer bound after the frames (three binds none outside its vertex arrays). */
  elementBufferAfter: boolean;
  cells: number;
  sceneTriangles: number;
  hiddenMeshes: number;
  buildMs: number;
  visibleAfterDispose?: number;
  childrenAfterDispose?: number;
}

export interface ThreePageApi {
  /** A built-in scene as a THREE.Group, drawn as one OctosortScene or otherwise (see SceneCheckRequest). */
  sceneCheck(req: SceneCheckRequest): Promise<SceneCheckResult>;
  render(req: ThreeRenderRequest): Promise<ThreeRenderResult>;
  /** Renders `views` one after the other with the same objects; programs after each frame. */
  programsOver(req: ThreeRenderRequest, views: ViewSpec[]): Promise<{ programs: number[]; glError: number; modes: string[] }>;
  /** The error message octosort() gives for a bad input, by name; null when it accepts it. */
  badInput(kind: string): Promise<string | null>;
  loseAndRestoreContext(): Promise<void>;
  /**
   * Each kind of material (and an orthographic camera) on the teapot through octosort, from
   * inside and outside: the frame modes, covered pixels and gl.getError() per kind.
   */
  materialsCheck(size: number): Promise<Array<{ kind: string; modes: string[]; covered: number[]; glError: number; programs: number }>>;
  /**
   * Median ms per frame over `frames` frames of one view, each waited for with a 1-pixel
   * read (the work, not the display rate), after `warmup` frames. A measurement, not a test.
   */
  /** A transparent teapot casting a DirectionalLight shadow onto an opaque floor, with and without octosort (renderer.shadowMap on for this call only). */
  shadowCheck(size: number): Promise<ShadowCheckResult>;
  /** A baked GLB through GLTFLoader with octosort's plugin and without (see GltfCheckResult). */
  gltfCheck(req: GltfCheckRequest): Promise<GltfCheckResult>;
  /**
   * A GLB given by the caller (base64) through GLTFLoader with octosort's plugin: its notices,
   * how many meshes became octosort meshes and how many of them with the file's orders, and the
   * worker builds that loading caused (0 when every stored order was used).
   */
  gltfStoredCheck(glb: string): Promise<{ notices: string[]; octosortMeshes: number; fromFile: number; builds: number }>;
  timeFrames(req: ThreeRenderRequest, frames: number, warmup: number): Promise<{ medianMs: number; /** Median JS time of renderer.render alone. */ cpuMs: number; calls: number; triangles: number; modes: string[] }>;
}
