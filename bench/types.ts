// bench.json: a stable interface that other tools read. Keep these names; add fields freely.
export interface BenchEnv {
  renderer: string;
  vendor: string;
  browser: string;
  size: [number, number];
  devicePixelRatio: number;
  date: string;
  scene: string;
  sceneTriangles: number;
  frames: number;
  warmup: number;
  rounds: number;
  timerQuery: boolean;
  /** How each frame was waited for: the figure is the work, not the display rate. */
  sync: 'readPixels' | 'onSubmittedWorkDone';
  /** The renderer measured: 'webgl' when absent (reports from before WebGPU), 'webgpu', or 'three' for three.js (bench/three-harness.ts). */
  backend?: 'webgl' | 'webgpu' | 'three';
  /** three.REVISION, for three.js rows. */
  threeRevision?: string;
}

export interface BenchResult {
  method: string;
  scene: string;
  load: number;
  frames: number;
  wallMs: { median: number; p95: number };
  cpuMs: { median: number; p95: number };
  gpuMs: { median: number; p95: number } | null;
  /** 1000 / median wall ms. */
  fps: number;
  /** Median wall ms over `none`'s at the same scene and load, measured in the same run. */
  ratioToNone: number | null;
  /** Means per frame over the measured frames (deterministic for a given path and scene). */
  counters: { passes: number; drawCalls: number; triangles: number };
  /** WebGPU: means per frame of the method's numeric extra counters (e.g. gpusort:timing=on's sortMs). */
  extra?: Record<string, number>;
  /** GPU bytes: the method's own (orders, targets, dynamic buffers) plus the scene's meshes. */
  memoryBytes: number;
  methodBytes: number;
  /** One-time preprocessing of every mesh of the scene for this method. */
  prepareMs: number;
  prepareTrianglesPerSecond: number | null;
  prepare: Array<{ mesh: string; triangles: number; ms: number }>;
  /** For `ID:prepare=MODE`: the splitting of the scene's meshes (load + split time) and the triangles after it. */
  split: { mode: string; ms: number; triangles: number } | null;
  /**
   * Where the fixed orders of the meshes this method drew came from: 'baked' when every mesh
   * arrived with them from its file (OCTOSORT_fixed_orders, checked by the loader), so
   * `prepareMs` is only their upload; 'built' when at least one was built here (a method that
   * uses no orders, such as none, still says where they would have come from).
   */
  orders: 'baked' | 'built';
  /** Median wall ms over `unit`'s at the same scene and load, same run (three.js rows: the unit is three's single draw). */
  ratioToUnit?: number | null;
  unit?: string;
  /** Image error against the project's `peel` of the same geometry and cameras (position shading, load 1): % of covered pixels whose largest channel difference exceeds 1/255 and 2/255, mean over `views` views. */
  imageError?: { reference: string; views: number; pctOver1: number; pctOver2: number };
}

export interface BenchReport {
  env: BenchEnv;
  results: BenchResult[];
}

export interface BenchConfig {
  /** Method labels: `ID` or `ID:KEY=VALUE/KEY=VALUE`. */
  methods: string[];
  scene: string;
  /** A model file to bench instead of a named scene (`scene` is then its name), as in RenderRequest. */
  file?: { name: string; base64: string };
  loads: number[];
  frames: number;
  warmup: number;
  /** Each method is measured in this many interleaved rounds (A B A B ...). */
  rounds: number;
  width: number;
  height: number;
  alpha: number;
  /** 'webgpu' measures the WebGPU methods (octosort/webgpu) instead of the WebGL2 ones. */
  backend?: 'webgl' | 'webgpu';
}

export const DEFAULT_BENCH: BenchConfig = {
  methods: ['none', 'sort', 'wboit', 'mcfo', 'octosort', 'dualpeel'],
  scene: 'default',
  loads: [1, 10, 50],
  frames: 300,
  warmup: 10,
  rounds: 3,
  width: 1280,
  height: 720,
  alpha: 0.5,
};

/** The WebGPU methods a bench measures when none are named: gpusort per object and batched. */
export const DEFAULT_WEBGPU_BENCH_METHODS = ['none', 'octosort', 'gpusort', 'gpusort:batch=on', 'abuffer'];
