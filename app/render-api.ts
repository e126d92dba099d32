// The contract between the headless render page (render.html) and its drivers: the CLI and
// the browser tests. Plain JSON both ways so it crosses page.evaluate unchanged.
import type { FrameCounters } from '../src/core/counters';
import type { SplitMode } from '../src/core/prepared-model';
import type { ViewSpec } from '../src/core/view';
import type { MethodOptions, ShadingMode } from '../src/methods/types';

export type BackgroundName = 'dark' | 'light';

export interface RenderRequest {
  method: string;
  methodOptions?: MethodOptions;
  /** 'default', a built-in model name, or the name of `file` when one is given. */
  scene: string;
  file?: { name: string; base64: string };
  /**
   * Hand-made geometry for tests: used as given (no centring or scaling), each at its
   * model matrix (identity when omitted). Takes precedence over `scene`.
   */
  inline?: { radius: number; models: InlineModel[] };
  /** Preprocessing of every model for fixed orders (splitting); default 'none'. */
  prepare?: SplitMode;
  /** With `prepare`: PrepareMeshOptions.riskOutsideOrders (absent: the split's default). */
  riskOutsideOrders?: boolean;
  view: ViewSpec;
  width: number;
  height: number;
  alpha: number;
  background: BackgroundName;
  shading: ShadingMode;
  load?: number;
}

export interface InlineModel {
  name: string;
  positions: number[];
  indices: number[];
  modelMatrix?: number[];
}

export interface ObjectInfo {
  name: string;
  source: string;
  normalisation: { offset: [number, number, number]; scale: number };
  /** Model space -> world, column-major. */
  modelMatrix: number[];
  triangles: number;
  vertices: number;
  indexType: 'uint16' | 'uint32';
  /**
   * 'baked': the model's fixed orders came from its file (OCTOSORT_fixed_orders), so no
   * method built them; 'built': they are built when a method needs them.
   */
  orders: 'baked' | 'built';
  /**
   * The model carries its split's pieces (an in-memory split, or a baked file's piece table),
   * so octosort with raster=neutral draws each piece as its source triangle (WebGL2 page only).
   */
  pieces?: boolean;
  /** Present when the model was preprocessed: triangle growth and time. */
  split?: { mode: SplitMode; trianglesIn: number; trianglesOut: number; ms: number; intersectingPairs: number; coplanarPairs: number; longSplit: number };
}

export interface RenderInfo {
  method: string;
  size: [number, number];
  alpha: number;
  /** Background colour, 0..1. */
  background: [number, number, number];
  backgroundName: BackgroundName;
  shading: ShadingMode;
  view: ViewSpec;
  eye: [number, number, number];
  /** Column-major, 16 numbers each. */
  viewMatrix: number[];
  projectionMatrix: number[];
  objects: ObjectInfo[];
  counters: FrameCounters;
  renderer: string;
  /**
   * GPU bytes the method holds once this request is done. The page keeps methods across
   * requests; an inline scene's meshes are released from every method at its end.
   */
  methodBytes: number;
}

export interface RenderResult {
  info: RenderInfo;
  /** RGBA8, rows top to bottom, base64. */
  pixels: string;
}

/** The fields of a request that choose the scene (and so its cache entry in the page). */
export type SceneRequest = Pick<RenderRequest, 'scene' | 'file' | 'inline' | 'prepare' | 'riskOutsideOrders'>;

export interface SceneDescription {
  name: string;
  radius: number;
  triangles: number;
  objects: Array<{ name: string; modelMatrix: number[]; triangles: number }>;
}

export interface OctosortPageApi {
  render(request: RenderRequest): Promise<RenderResult>;
  /** Loads (and caches) the scene of a request and describes it, without rendering. */
  describeScene(request: SceneRequest): Promise<SceneDescription>;
  capabilities(): Record<string, unknown>;
  methods(): Array<{ id: string; label: string; reason: string | null }>;
  /** Forces a context loss and waits until the context is restored and rebuilt. */
  loseAndRestoreContext(): Promise<void>;
}

export const BACKGROUNDS: Record<BackgroundName, [number, number, number]> = {
  dark: [0, 0, 0],
  light: [1, 1, 1],
};
