import type { Model } from '../core/mesh';
import { prepareForOrdering, type SplitMode } from '../core/prepared-model';
import type { Scene } from '../core/scene';
import { BUILTIN_MODELS, generateBuiltin, parseBuiltinName } from '../core/scenes/builtins';
import { defaultScene, singleModelScene } from '../core/scenes/default-scene';
import { STRESS_KINDS, stressModel, type StressKind } from '../core/scenes/stress';
import { assemblyScene } from '../core/scenes/assembly-scene';
import { subdivideModel } from '../core/subdivide';
import { loadModelFile } from './load';
import { loadSuzanne } from './suzanne';
// The repo's pages and workers load Suzanne and dropped files through here: give them the decoder.
import './draco-vite';

/**
 * Scene names as every front end takes them: 'default' (the original evaluation's four
 * objects), a built-in model name (optionally with a resolution suffix such as
 * 'sphere@100k'), or a user file passed alongside.
 */
export const DEFAULT_SCENE = 'default';

/** Nested, touching and interpenetrating parts (core/scenes/assembly-scene.ts): where only octosort:scope=scene is exact. */
export const ASSEMBLY_SCENE = 'assembly';

export function sceneNames(): string[] {
  return [DEFAULT_SCENE, ASSEMBLY_SCENE, ...Object.keys(BUILTIN_MODELS)];
}

const cache = new Map<string, Promise<Model>>();

/** A built-in model by name; generated or decoded once per page and then cached. */
export function loadBuiltinModel(name: string): Promise<Model> {
  let p = cache.get(name);
  if (!p) {
    p = buildBuiltin(name);
    cache.set(name, p);
    p.catch(() => cache.delete(name));
  }
  return p;
}

async function buildBuiltin(name: string): Promise<Model> {
  const { base, resolution } = parseBuiltinName(name);
  if (base !== 'suzanne') return generateBuiltin(name);
  const suzanne = await loadSuzanne();
  // Suzanne comes as data (3.9k triangles); higher resolutions are Loop subdivisions of it.
  if (!resolution) return suzanne;
  return subdivideModel(suzanne, resolution, name);
}

export interface SceneFile {
  name: string;
  data: ArrayBuffer;
}

export interface SceneOptions {
  /** Preprocessing for fixed orders applied to every model (default 'none'). */
  prepare?: SplitMode;
  /** PrepareMeshOptions.riskOutsideOrders for that preprocessing (default: the split's). */
  riskOutsideOrders?: boolean;
}

export async function loadScene(name: string, file?: SceneFile, options: SceneOptions = {}): Promise<Scene> {
  const tuning = options.riskOutsideOrders === undefined ? {} : { riskOutsideOrders: options.riskOutsideOrders };
  const prepare = (m: Model) => prepareForOrdering(m, options.prepare ?? 'none', tuning);
  if (file) return singleModelScene(prepare(await loadModelFile(file.name, file.data)));
  if (name === DEFAULT_SCENE) {
    const [sphere, sponge, teapot, suzanne] = (
      await Promise.all(['sphere', 'sponge', 'teapot', 'suzanne'].map((n) => loadBuiltinModel(n)))
    ).map(prepare);
    return defaultScene({ sphere, sponge, teapot, suzanne });
  }
  if (name.startsWith(STRESS_PREFIX)) return singleModelScene(prepare(stressSceneModel(name)));
  if (name === ASSEMBLY_SCENE) {
    const [sponge, sphere, teapot, bunny] = (
      await Promise.all(['sponge', 'sphere', 'teapot', 'bunny'].map((n) => loadBuiltinModel(n)))
    ).map(prepare);
    return assemblyScene({ sponge, sphere, teapot, bunny });
  }
  return singleModelScene(prepare(await loadBuiltinModel(name)));
}

/** Scene names of the seeded stress meshes (core/scenes/stress.ts): 'stress:KIND' or 'stress:KIND:SEED'. */
export const STRESS_PREFIX = 'stress:';

/** The stress mesh a 'stress:KIND[:SEED]' scene name stands for (seed 1 by default). */
export function stressSceneModel(name: string): Model {
  const [kind, seedText] = name.slice(STRESS_PREFIX.length).split(':');
  if (!(STRESS_KINDS as readonly string[]).includes(kind)) {
    throw new Error(`scene '${name}': stress kind '${kind}' is not one of ${STRESS_KINDS.join(', ')}`);
  }
  const seed = seedText === undefined ? 1 : Number(seedText);
  if (!Number.isInteger(seed) || seed < 0) throw new Error(`scene '${name}': seed '${seedText}' is not an integer >= 0`);
  return stressModel(kind as StressKind, seed);
}
