// The cross-part at-risk split of scope=scene (src/core/split/parts-at-risk.ts, issue 15): from
// inside the assembly, the pairs left misordered are two triangles of different parts in one
// pass of one cell (a small bunny triangle behind a larger housing triangle whose centroid is
// farther in the octant's key). Bisecting the larger triangle of the pairs of different parts
// that an octant's key can misorder removes most of that view's error. Here with the method's
// default (scope=scene: the preset PART_SPLIT_SETTINGS, 3 rounds down to a quarter of the median edge,
// and cells of half the leaf size, docs/notes/issue-15.md, z15r) against the split off.
import { mat4 } from 'gl-matrix';
import { describe, expect, it } from 'vitest';
import { cameraForView, insideViews, type ViewSpec } from '../../src/core/view';
import { generateBuiltin } from '../../src/core/scenes/builtins';
import { assemblyScene } from '../../src/core/scenes/assembly-scene';
import { buildSceneTree, defaultLeafTriangles, planScene, PART_SPLIT_SETTINGS, sceneTreeOptionsOf, type SceneTree, type SceneTreeObject } from '../../src/core/scene-tree/index';
import { splitPartsAtRisk } from '../../src/core/split/parts-at-risk';
import { OrderRisk } from '../../src/core/split/order-risk';
import { sceneDrawRanks } from '../support/scene-draw-ranks';
import { octosortOptions } from '../../src/core/octosort-options';

const SIZE = 128;

describe('scope=scene: the cross-part at-risk split', () => {
  const scene = assemblyScene({ sponge: generateBuiltin('sponge'), sphere: generateBuiltin('sphere'), teapot: generateBuiltin('teapot'), bunny: generateBuiltin('bunny') });
  const parts: SceneTreeObject[] = scene.objects.map((o) => ({ mesh: o.model.mesh, modelMatrix: o.modelMatrix }));
  /** Share of covered pixels with a fragment pair drawn out of depth order (CPU reference of the GPU's ranks), from inside view `view`. */
  const misordered = (tree: SceneTree, view: ViewSpec) => {
    const cam = cameraForView(view, scene.radius, 1);
    const vpm = mat4.multiply(mat4.create(), cam.projection, cam.view);
    const r = sceneDrawRanks(tree, planScene(tree, { camera: cam.eye, viewProjection: vpm }), cam.eye, vpm, SIZE);
    expect(r.notDrawn).toBe(0);
    // The cell walk and the passes are exact: no pair across cells or passes, except two
    // triangles with a common corner on the cell's plane, whose snapped (1/16 px, as the GPU)
    // window positions let both cover one sample beside that corner at nearly equal depth
    // (seen once: view 6, 128x128, two sponge pieces meeting at one point on a plane).
    const corner = (t: number): string[] => [0, 1, 2].map((k) => Array.from(tree.positions.subarray(tree.indices[t * 3 + k] * 3, tree.indices[t * 3 + k] * 3 + 3)).join());
    const across = r.pairs.filter((q) => q.cellFar !== q.cellNear || q.passFar !== q.passNear);
    for (const q of across) expect(corner(q.far).some((c) => corner(q.near).includes(c)), JSON.stringify(q)).toBe(true);
    expect(across.length).toBeLessThanOrEqual(2);
    return r.badPixels / r.covered;
  };

  // About 20 s of CPU on an idle machine (two builds of the assembly, one with the split, and
  // 16 rank images at 128x128); the timeout is for a loaded one.
  it("the method's default (the preset split, half-size cells) takes the issue's inside views under 0.1% misordered, and a bad one; with the split off both are over it", { timeout: 400_000 }, () => {
    const views = insideViews(scene, 8, 11);
    const off = buildSceneTree(parts, sceneTreeOptionsOf(octosortOptions({ scope: 'scene', scenePartRounds: '0' })));
    const on = buildSceneTree(parts, sceneTreeOptionsOf(octosortOptions({ scope: 'scene' })));
    expect(off.report.partsSplit).toBe(0);
    expect(on.report.partsSplit).toBeGreaterThan(0);
    expect(on.report.partRounds).toBe(PART_SPLIT_SETTINGS.maxRounds);
    // The split's default leaf is half the scene's (PART_SPLIT_LEAF_DIVISOR): more, smaller cells.
    expect(on.cells.length).toBeGreaterThan(off.cells.length);
    const b = views.map((v) => misordered(off, v)), a = views.map((v) => misordered(on, v));
    // Every view covers nearly the whole image here, so the plain mean is the pixel mean's proxy.
    const mean = (x: number[]): number => x.reduce((n, y) => n + y, 0) / x.length;
    console.log(`cross-part split (method default): ${off.triangleCount} -> ${on.triangleCount} triangles, ${off.cells.length} -> ${on.cells.length} cells; misordered, mean of 8 views ${(100 * mean(b)).toFixed(3)}% -> ${(100 * mean(a)).toFixed(3)}%; ` +
      `per view ${b.map((x, i) => `${(100 * x).toFixed(3)}->${(100 * a[i]).toFixed(3)}`).join(' ')}`);
    expect(mean(b)).toBeGreaterThan(0.001);
    expect(mean(a)).toBeLessThan(0.001);
    // View 7 (camera by the bunny inside the housing: bunny pieces behind the sphere's in the
    // camera's cell) alone: over 0.1% off, under it on.
    expect(b[7]).toBeGreaterThan(0.001);
    expect(a[7]).toBeLessThan(0.001);
    // The worst view (6) improves by more than 5x, though it stays over 0.1% at this size.
    expect(a[6]).toBeLessThan(b[6] / 5);
  });

  it('leaves no pair of different parts at risk after enough rounds, away from the minimum size, and keeps every piece on its source', () => {
    // Two parallel squares of different parts, 0.3 apart, each two triangles of size 1: every
    // pair across is at risk (radii far over the gap). Bisected to below the gap, none is left.
    const positions = Float32Array.from([0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0.3, 0.2, 0.3, 1.3, 0.2, 0.3, 1.3, 1.2, 0.3, 0.3, 1.2, 0.3]);
    const normals = new Float32Array(positions.length).fill(0).map((_, i) => (i % 3 === 2 ? 1 : 0));
    const indices = Uint32Array.from([0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7]);
    const part = Uint32Array.from([0, 0, 1, 1]);
    const r = splitPartsAtRisk(positions, normals, indices, part, { maxRounds: 16, minEdge: 0 });
    expect(r.pairsAtRisk).toBeGreaterThan(0);
    expect(r.remaining).toBe(0);
    const n = r.indices.length / 3;
    expect(n).toBeGreaterThan(4);
    const risk = new OrderRisk(r.positions, r.indices);
    for (let t = 0; t < n; t++) for (let u = t + 1; u < n; u++) {
      if (part[r.origin[t]] !== part[r.origin[u]]) expect(risk.pairAtRisk(t, u)).toBe(false);
    }
    // A round bound stops it with pairs left (counted), and a minimum edge above the squares' does nothing.
    expect(splitPartsAtRisk(positions, normals, indices, part, { maxRounds: 1, minEdge: 0 }).remaining).toBeGreaterThan(0);
    expect(splitPartsAtRisk(positions, normals, indices, part, { maxRounds: 4, minEdge: 2 }).indices).toBe(indices);
  });

  it('rejects bad settings', () => {
    expect(octosortOptions({ scope: 'scene', scenePartRounds: '3' }).scenePartRounds).toBe(3);
    expect(octosortOptions({}).scenePartRounds).toBeUndefined();
    // scope=scene's default is the preset; 0 turns it off; the leaf halves only with the split.
    expect(sceneTreeOptionsOf(octosortOptions({ scope: 'scene' })).partSplit).toEqual(PART_SPLIT_SETTINGS);
    expect(sceneTreeOptionsOf(octosortOptions({ scope: 'scene', scenePartRounds: '0' })).partSplit).toBeNull();
    // scenePrepare=none leaves nothing to split along: off by default there, an error when asked for.
    expect(sceneTreeOptionsOf(octosortOptions({ scope: 'scene', scenePrepare: 'none' })).partSplit).toBeNull();
    expect(() => buildSceneTree(parts.slice(3), sceneTreeOptionsOf(octosortOptions({ scope: 'scene', scenePrepare: 'none', scenePartRounds: '2' })))).toThrow(/partSplit needs a preprocessing/);
    expect(defaultLeafTriangles(58_000, true)).toBe(defaultLeafTriangles(58_000) / 2);
    expect(() => octosortOptions({ scenePartRounds: '-1' })).toThrow(/scenePartRounds=-1 is not an integer in 0..16/);
    expect(() => buildSceneTree(parts.slice(3), { partSplit: { ...PART_SPLIT_SETTINGS, maxRounds: 1.5 } })).toThrow(/maxRounds/);
    expect(() => buildSceneTree(parts.slice(3), { partSplit: { ...PART_SPLIT_SETTINGS, minEdgeOfMedian: -1 } })).toThrow(/minEdgeOfMedian/);
    expect(() => buildSceneTree(parts.slice(3), { prepare: 'none', partSplit: PART_SPLIT_SETTINGS })).toThrow(/partSplit needs a preprocessing/);
  });
});
