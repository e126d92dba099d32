import type { SceneTree, SceneTreeOptions } from '../core/scene-tree/build';
import type { SceneTreeObject } from '../core/scene-tree/world-geometry';

/**
 * The scene trees built on this page, for the methods that draw the same objects with other
 * drawing options (clip mode, pieceClip, culling, count-shading switches: none of them changes
 * the tree): such a method takes the tree already built instead of spending seconds on the
 * same build again (the demo's method switches between scope=scene variants, the render page's
 * one method per option set). A tree is held weakly: it stays findable only while some method
 * still draws it (or until the garbage collector takes it), so the cache never keeps memory
 * alive on its own. Trees are never modified once built (every drawer copies what it uploads).
 *
 * The key is exact: the same mesh objects in the same order (identity, as SceneSet matches
 * them), the same 16 matrix values each, the same build options (every value but callbacks).
 */
export class SceneTreeCache {
  private entries: CacheEntry[] = [];

  constructor(private readonly capacity = 16) {}

  /** The tree built for these objects with these options, if a method still holds it. */
  get(objects: readonly SceneTreeObject[], options: SceneTreeOptions): SceneTree | null {
    const key = optionsKey(options);
    this.prune();
    for (const e of this.entries) {
      if (e.options !== key || !sameObjects(e, objects)) continue;
      const tree = e.tree.deref();
      if (tree) return tree;
    }
    return null;
  }

  /** Remembers a tree just built (weakly); the oldest entry goes past `capacity`. */
  put(objects: readonly SceneTreeObject[], options: SceneTreeOptions, tree: SceneTree): void {
    this.prune();
    const matrices = new Float64Array(16 * objects.length);
    objects.forEach((o, k) => { for (let i = 0; i < 16; i++) matrices[16 * k + i] = o.modelMatrix[i]; });
    this.entries.push({ meshes: objects.map((o) => new WeakRef(o.mesh)), matrices, options: optionsKey(options), tree: new WeakRef(tree) });
    if (this.entries.length > this.capacity) this.entries.shift();
  }

  /** Entries whose tree or a mesh was collected. */
  private prune(): void {
    this.entries = this.entries.filter((e) => e.tree.deref() !== undefined && e.meshes.every((m) => m.deref() !== undefined));
  }
}

interface CacheEntry {
  /** Weak too: an entry must not keep a scene's meshes alive. */
  readonly meshes: readonly WeakRef<SceneTreeObject['mesh']>[];
  readonly matrices: Float64Array;
  readonly options: string;
  readonly tree: WeakRef<SceneTree>;
}

function sameObjects(e: CacheEntry, objects: readonly SceneTreeObject[]): boolean {
  if (e.meshes.length !== objects.length) return false;
  for (let k = 0; k < objects.length; k++) {
    if (e.meshes[k].deref() !== objects[k].mesh) return false;
    const m = objects[k].modelMatrix;
    for (let i = 0; i < 16; i++) if (e.matrices[16 * k + i] !== m[i]) return false;
  }
  return true;
}

/** The options as a string: JSON drops callbacks (onProgress); the key order is the option builders' own (sceneTreeOptionsOf). */
function optionsKey(options: SceneTreeOptions): string {
  return JSON.stringify(options);
}

/** The page's trees, shared by WebGL2's and WebGPU's scope=scene. */
export const sceneTrees = new SceneTreeCache();
