// The scenes the menu offers: the built-in ones, then each file the user loaded, as a
// single-model scene under its file name. Each (scene, preprocessing) pair is built once and
// kept: switching back and forth costs nothing after the first time.
import type { SplitMode } from '../src/core/prepared-model';
import type { Scene } from '../src/core/scene';
import { loadScene, sceneNames } from '../src/io/scenes';
import { builtinNames } from '../src/core/scenes/builtins';
import { loadInWorker, type LoadProgress } from './model-loader';

export type ProgressListener = (p: LoadProgress) => void;

export class SceneLibrary {
  /**
   * The default scene, each built-in model, then every larger variant ('sphere@100k' ..
   * 'sphere@5m'): the huge ones are how the demo shows the worker, the memory budget and the
   * methods at millions of triangles.
   */
  private readonly builtins = [...new Set([...sceneNames(), ...builtinNames()])];
  /** The user's files, kept to build them again with another preprocessing. */
  private readonly files = new Map<string, File>();
  private readonly cache = new Map<string, Promise<Scene>>();

  names(): string[] {
    return [...this.builtins, ...this.files.keys()];
  }

  has(name: string): boolean {
    return this.builtins.includes(name) || this.files.has(name);
  }

  /**
   * Reads a user's file in the worker and adds it as a scene, returning the scene's name: the
   * file name, with a counter when that is taken (the same file dropped twice). A file that
   * does not load rejects and adds nothing.
   */
  async addFile(file: File, prepare: SplitMode, onProgress: ProgressListener, onNotice?: (message: string) => void): Promise<string> {
    const scene = await loadInWorker({ kind: 'file', file, prepare }, onProgress, onNotice);
    let name = file.name;
    for (let k = 2; this.has(name); k++) name = `${file.name} (${k})`;
    this.files.set(name, file);
    this.cache.set(key(name, prepare), Promise.resolve({ ...scene, name }));
    return name;
  }

  /**
   * A scene with its models preprocessed by `prepare`. Small built-in scenes without
   * preprocessing are generated here (about 10k-100k triangles each, cached by src/io);
   * everything else runs in the worker, because splitting, parsing and generating a million
   * triangles or more (`@1m`, `@5m`) take long enough to freeze the page.
   */
  load(name: string, prepare: SplitMode, onProgress: ProgressListener): Promise<Scene> {
    const k = key(name, prepare);
    let p = this.cache.get(k);
    if (p) return p;
    const file = this.files.get(name);
    if (file) p = loadInWorker({ kind: 'file', file, prepare }, onProgress).then((s) => ({ ...s, name }));
    else if (!this.builtins.includes(name)) p = Promise.reject(new Error(`unknown scene '${name}'`));
    else if (prepare === 'none' && !/@\d+m$/i.test(name)) p = loadScene(name);
    else p = loadInWorker({ kind: 'scene', name, prepare }, onProgress);
    this.cache.set(k, p);
    p.catch(() => this.cache.delete(k));
    return p;
  }
}

const key = (name: string, prepare: SplitMode) => `${prepare}\n${name}`;
