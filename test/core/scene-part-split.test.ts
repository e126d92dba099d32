// The cross-part at-risk split of scope=scene (src/core/split/parts-at-risk.ts, issue 15): from
// inside the assembly, the pairs left misordered are two triangles of different parts in one
// pass of one cell (a small bunny triangle behind a larger housing triangle whose centroid is
// farther in the octant's key). Bisecting the larger triangle of the pairs of different parts
// that an octant's key can misorder removes most of that view's error. Here with the method's
// default (scope=scene: the preset PART_SPLIT_SETTINGS, down to a quarter of the median edge,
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
    expect(r.crossCell + r.crossPass).toBe(0);
    return r.badPixels / r.covered;
  };

  // About 15 s of CPU on an idle machine (two builds of the assembly, one with the split, and
  // two rank images); the timeout is for a loaded one.
  it("the method's default (the preset split, half-size cells) takes a bad inside view under the issue's 0.1%; with the split off it is over 3x that", { timeout: 300_000 }, () => {
    // View 3 of the notes' 8 inside views (camera by the bunny's side, inside the housing):
    // the bunny's pieces behind the sphere's in the camera's cell.
    const view = insideViews(scene, 8, 11)[3];
    const off = buildSceneTree(parts, sceneTreeOptionsOf(octosortOptions({ scope: 'scene', scenePartRounds: '0' })));
    const on = buildSceneTree(parts, sceneTreeOptionsOf(octosortOptions({ scope: 'scene' })));
    expect(off.report.partsSplit).toBe(0);
    expect(on.report.partsSplit).toBeGreaterThan(0);
    expect(on.report.partRounds).toBe(PART_SPLIT_SETTINGS.maxRounds);
    // The split's default leaf is half the scene's (PART_SPLIT_LEAF_DIVISOR): more, smaller cells.
    expect(on.cells.length).toBeGreaterThan(off.cells.length);
    const b = misordered(off, view), a = misordered(on, view);
    console.log(`cross-part split (method default): ${off.triangleCount} -> ${on.triangleCount} triangles, ${off.cells.length} -> ${on.cells.length} cells; misordered ${(100 * b).toFixed(3)}% -> ${(100 * a).toFixed(3)}%`);
    expect(b).toBeGreaterThan(0.003);
    expect(a).toBeLessThan(0.001);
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
    expect(defaultLeafTriangles(58_000, true)).toBe(defaultLeafTriangles(58_000) / 2);
    expect(() => octosortOptions({ scenePartRounds: '-1' })).toThrow(/scenePartRounds=-1 is not an integer in 0..16/);
    expect(() => buildSceneTree(parts.slice(3), { partSplit: { ...PART_SPLIT_SETTINGS, maxRounds: 1.5 } })).toThrow(/maxRounds/);
    expect(() => buildSceneTree(parts.slice(3), { partSplit: { ...PART_SPLIT_SETTINGS, minEdgeOfMedian: -1 } })).toThrow(/minEdgeOfMedian/);
    expect(() => buildSceneTree(parts.slice(3), { prepare: 'none', partSplit: PART_SPLIT_SETTINGS })).toThrow(/partSplit needs a preprocessing/);
  });
});
