// The scenes a benchmark run draws, shared by the WebGL2 and WebGPU harnesses: one load per
// preprocessing mode in use (`sort` and `sort:prepare=all` draw different meshes), each
// uploaded by the backend's own scene class.
import { base64ToBytes } from '../app/base64';
import type { SplitMode } from '../src/core/prepared-model';
import type { Scene } from '../src/core/scene';
import { loadScene } from '../src/io/scenes';
import type { MethodSpec } from '../src/methods/method-spec';
import type { BenchConfig } from './types';

export interface BenchScene<T> {
  scene: T;
  /** Load + split time of a prepared mode (0 for 'none': loading is not preprocessing). */
  splitMs: number;
}

export async function loadBenchScenes<T>(
  config: BenchConfig,
  specs: readonly MethodSpec[],
  upload: (scene: Scene) => T,
  progress: (message: string) => void,
): Promise<Map<SplitMode, BenchScene<T>>> {
  // A file (a baked .glb above all) goes through the loader as a dropped file does.
  const file = config.file ? { name: config.file.name, data: base64ToBytes(config.file.base64).buffer as ArrayBuffer } : undefined;
  const scenes = new Map<SplitMode, BenchScene<T>>();
  for (const mode of new Set(specs.map((s) => s.prepare ?? 'none'))) {
    progress(`loading scene ${config.scene}${mode === 'none' ? '' : ` (prepare ${mode})`}`);
    const t0 = performance.now();
    const loaded = await loadScene(config.scene, file, { prepare: mode });
    const splitMs = mode === 'none' ? 0 : performance.now() - t0;
    scenes.set(mode, { scene: upload(loaded), splitMs });
  }
  return scenes;
}
