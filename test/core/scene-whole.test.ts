import { describe, expect, it } from 'vitest';
import { buildSceneTree, PART_SPLIT_SETTINGS } from '../../src/core/scene-tree/build';
import { drawnSceneTree, drawsWholeCell, eyeInsideBounds, neededSceneTree, sceneObjectsBounds, sceneTreeOptionsOf, WHOLE_SCENE_LEAF, wholeSceneTreeOptions, wholeSceneTreeOptionsOf } from '../../src/core/scene-tree/whole';
import { octosortOptions } from '../../src/core/octosort-options';
import { sphereModel } from '../../src/core/scenes/sphere';

// wholeOutside's shared decision (core/scene-tree/whole.ts): which tree a frame draws, and the one-cell tree's options.
describe('wholeOutside in core', () => {
  const bounds = { min: [-1, -2, -3] as const, max: [1, 2, 3] as const } as unknown as Parameters<typeof eyeInsideBounds>[1];

  it('the eye test is closed at every face and open just past it, on each axis', () => {
    const ulp = 1e-6;
    expect(eyeInsideBounds([0, 0, 0], bounds)).toBe(true);
    for (let a = 0; a < 3; a++) {
      for (const side of ['min', 'max'] as const) {
        const face = bounds[side][a];
        const out = side === 'min' ? face - ulp : face + ulp;
        const into = side === 'min' ? face + ulp : face - ulp;
        const at = (v: number) => { const c = [0, 0, 0]; c[a] = v; return c; };
        expect(eyeInsideBounds(at(face), bounds), `axis ${a} ${side} face`).toBe(true);
        expect(eyeInsideBounds(at(into), bounds), `axis ${a} just inside ${side}`).toBe(true);
        expect(eyeInsideBounds(at(out), bounds), `axis ${a} just outside ${side}`).toBe(false);
      }
    }
    // A corner and an edge of the box are inside; outside on one axis alone is outside.
    expect(eyeInsideBounds([1, 2, 3], bounds)).toBe(true);
    expect(eyeInsideBounds([-1, 2, 0], bounds)).toBe(true);
    expect(eyeInsideBounds([0, 0, 3.001], bounds)).toBe(false);
    // A non-finite camera draws the kd cells (exact from everywhere); one at infinity is outside.
    expect(eyeInsideBounds([NaN, 0, 0], bounds)).toBe(true);
    expect(eyeInsideBounds([0, Infinity, 0], bounds)).toBe(false);
  });

  it('the whole tree: one cell, the cut side asked, never the cross-part split; drawn only from outside its box', () => {
    const kd = sceneTreeOptionsOf(octosortOptions({ scope: 'scene', scenePartRounds: '2', leafTriangles: '64', wholeOutside: 'one' }));
    expect(kd.partSplit).toEqual({ ...PART_SPLIT_SETTINGS, maxRounds: 2 });
    expect(kd.leafTriangles).toBe(64);
    const whole = wholeSceneTreeOptionsOf(octosortOptions({ scope: 'scene', scenePartRounds: '2', leafTriangles: '64', wholeOutside: 'one' }))!;
    expect(whole).toMatchObject({ partSplit: null, cutSides: 'one', leafTriangles: WHOLE_SCENE_LEAF, prepare: kd.prepare, orders: kd.orders });
    expect(wholeSceneTreeOptionsOf(octosortOptions({ scope: 'scene', wholeOutside: 'off' }))).toBeNull();
    // The default: the one-sided cut where the drawing is raster-neutral, the conforming one with retess.
    expect(wholeSceneTreeOptionsOf(octosortOptions({ scope: 'scene' }))).toMatchObject({ cutSides: 'one', partSplit: null });
    expect(wholeSceneTreeOptionsOf(octosortOptions({ scope: 'scene', raster: 'retess' }))).toMatchObject({ cutSides: 'both' });
    expect(() => wholeSceneTreeOptions({}, 'all' as 'one')).toThrow(/wholeOutside cutSides 'all' must be both or one/);

    // Two interpenetrating spheres (the second turned): intersection pairs and parts at risk; the trees of the method's options.
    const sphere = sphereModel(24, 12).mesh;
    const turned = [0, 0.6, 0, 0, -0.6, 0, 0, 0, 0, 0, 0.6, 0, 0.5, 0.2, 0.1, 1];
    const objects = [{ mesh: sphere, modelMatrix: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1] }, { mesh: sphere, modelMatrix: turned }];
    const kdTree = buildSceneTree(objects, kd);
    const wholeTree = buildSceneTree(objects, whole);
    expect(kdTree.report.partsSplit).toBeGreaterThan(0);
    expect(kdTree.cells.length).toBeGreaterThan(1);
    expect(wholeTree.cells.length).toBe(1);
    expect(wholeTree.report.partsSplit).toBe(0);
    const b0 = wholeTree.bounds;
    expect(drawsWholeCell([b0.max[0] + 1, 0.5, 0.5], wholeTree)).toBe(true);
    expect(drawsWholeCell([b0.max[0], 0.5, 0.5], wholeTree)).toBe(false);
    expect(drawsWholeCell([0.5, 0.5, 0.5], wholeTree)).toBe(false);
    expect(drawsWholeCell([9, 9, 9], null)).toBe(false);

    // Each tree built when a frame first needs it: before either exists the objects' own box
    // decides, and it is the box both trees get (the same float32 world vertices).
    const box = sceneObjectsBounds(objects);
    expect(box).toEqual({ min: [...b0.min], max: [...b0.max] });
    expect(box).toEqual({ min: [...kdTree.bounds.min], max: [...kdTree.bounds.max] });
    const outside = [b0.max[0] + 1, 0.5, 0.5], inside = [0.1, 0.1, 0.1], onFace = [b0.max[0], 0.5, 0.5];
    expect(neededSceneTree(outside, box, true)).toBe('whole');
    expect(neededSceneTree(onFace, box, true)).toBe('kd');
    expect(neededSceneTree(inside, box, true)).toBe('kd');
    expect(neededSceneTree(outside, box, false)).toBe('kd');
    // What a frame draws among the trees built: the one cell only from outside its box; the kd
    // cells otherwise; the one cell from inside only while the kd tree is not there yet.
    expect(drawnSceneTree(outside, kdTree, wholeTree)).toBe('whole');
    expect(drawnSceneTree(inside, kdTree, wholeTree)).toBe('kd');
    expect(drawnSceneTree(outside, kdTree, null)).toBe('kd');
    expect(drawnSceneTree(inside, null, wholeTree)).toBe('whole');
    expect(drawnSceneTree(outside, null, wholeTree)).toBe('whole');
    expect(drawnSceneTree(inside, null, null)).toBeNull();
  });

  it('the objects\' box counts only the vertices the triangles use, in world space', () => {
    const mesh = { positions: new Float32Array([0, 0, 0, 1, 0, 0, 0, 1, 0, 50, 50, 50]), normals: new Float32Array(12), indices: new Uint32Array([0, 1, 2]), bounds: { min: [0, 0, 0], max: [50, 50, 50] } };
    const moved = [2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 0.1, -3, 5, 1];
    const b = sceneObjectsBounds([{ mesh, modelMatrix: moved }] as unknown as Parameters<typeof sceneObjectsBounds>[0]);
    expect(b).toEqual({ min: [Math.fround(0.1), -3, 5], max: [Math.fround(2.1), -1, 5] });
  });
});
