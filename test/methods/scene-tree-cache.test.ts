import { describe, expect, it } from 'vitest';
import type { SceneTree } from '../../src/core/scene-tree/build';
import type { SceneTreeObject } from '../../src/core/scene-tree/world-geometry';
import { SceneTreeCache } from '../../src/methods/scene-tree-cache';

// The page's cache of built scene trees (src/methods/scene-tree-cache.ts): a method with other
// drawing options takes the tree another one built for the same objects and build options,
// and nothing else: any other mesh, matrix value, order or build option misses.
describe('SceneTreeCache', () => {
  const mesh = (): SceneTreeObject['mesh'] => ({ positions: new Float32Array(9), normals: new Float32Array(9), indices: new Uint32Array([0, 1, 2]) }) as unknown as SceneTreeObject['mesh'];
  const a = mesh(), b = mesh();
  const I = [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1];
  const moved = [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0.5, 1];
  const tree = { cells: [] } as unknown as SceneTree;

  it('hits only for the same meshes, order, matrix values and build options', () => {
    const cache = new SceneTreeCache();
    const objects = [{ mesh: a, modelMatrix: I }, { mesh: b, modelMatrix: moved }];
    const options = { leafTriangles: 64, cutSides: 'one' as const, partSplit: null };
    expect(cache.get(objects, options)).toBeNull();
    cache.put(objects, options, tree);
    // Fresh arrays with equal values (a float32 copy of the matrix, as SceneSet keeps), a callback added: the same tree.
    expect(cache.get([{ mesh: a, modelMatrix: Float32Array.from(I) }, { mesh: b, modelMatrix: Float32Array.from(moved) }], { ...options, onProgress: () => {} })).toBe(tree);
    expect(cache.get([objects[1], objects[0]], options)).toBeNull();
    expect(cache.get([{ mesh: a, modelMatrix: I }, { mesh: mesh(), modelMatrix: moved }], options)).toBeNull();
    expect(cache.get([{ mesh: a, modelMatrix: I }, { mesh: b, modelMatrix: I }], options)).toBeNull();
    expect(cache.get([objects[0]], options)).toBeNull();
    expect(cache.get(objects, { ...options, cutSides: 'both' })).toBeNull();
    expect(cache.get(objects, { ...options, partSplit: undefined as unknown as null, leafTriangles: 65 })).toBeNull();
    expect(cache.get(objects, { leafTriangles: 64, cutSides: 'one', partSplit: null, prepare: 'all' })).toBeNull();
  });

  it('keeps at most its capacity, dropping the oldest', () => {
    const cache = new SceneTreeCache(2);
    const trees = [0, 1, 2].map(() => ({ cells: [] }) as unknown as SceneTree);
    trees.forEach((t, k) => cache.put([{ mesh: a, modelMatrix: I }], { leafTriangles: k }, t));
    expect(cache.get([{ mesh: a, modelMatrix: I }], { leafTriangles: 0 })).toBeNull();
    expect(cache.get([{ mesh: a, modelMatrix: I }], { leafTriangles: 1 })).toBe(trees[1]);
    expect(cache.get([{ mesh: a, modelMatrix: I }], { leafTriangles: 2 })).toBe(trees[2]);
  });
});
