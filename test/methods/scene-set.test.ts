// The per-frame "same static scene?" test of octosort:scope=scene (SceneSet.matches): mesh
// identity and matrix values, in any order, a matrix changed in place detected.
import { describe, expect, it } from 'vitest';
import { mat4 } from 'gl-matrix';
import { SceneSet } from '../../src/methods/scene-set';
import type { RenderObject } from '../../src/methods/types';

const mesh = (name: string) => ({ id: name }) as unknown as RenderObject['mesh'];
const at = (m: RenderObject['mesh'], x: number): RenderObject => ({ mesh: m, modelMatrix: mat4.fromTranslation(mat4.create(), [x, 0, 0]) as Float32Array }) as RenderObject;

describe('SceneSet', () => {
  const a = mesh('a'), b = mesh('b');
  it('matches the same meshes at the same places in any order, and copies the matrices', () => {
    const objects = [at(a, 0), at(b, 1), at(a, 2)];
    const set = new SceneSet(objects);
    expect(set.matches(objects)).toBe(true);
    expect(set.matches([objects[2], objects[0], objects[1]])).toBe(true);
    // Fresh objects with equal values are the same scene.
    expect(set.matches([at(a, 2), at(b, 1), at(a, 0)])).toBe(true);
    expect(Array.from(set.matrix(1))).toEqual(Array.from(objects[1].modelMatrix));
    // A matrix changed in place is a different scene (the copy still holds the old one).
    objects[1].modelMatrix[12] = 1.5;
    expect(set.matches(objects)).toBe(false);
    expect(set.matrix(1)[12]).toBe(1);
  });

  it('tells different sets apart: another mesh, a missing or extra object, a duplicate instead of another', () => {
    const set = new SceneSet([at(a, 0), at(b, 1)]);
    expect(set.matches([at(a, 0), at(mesh('b'), 1)])).toBe(false);
    expect(set.matches([at(a, 0)])).toBe(false);
    expect(set.matches([at(a, 0), at(b, 1), at(b, 1)])).toBe(false);
    expect(set.matches([at(a, 0), at(a, 0)])).toBe(false);
    const twice = new SceneSet([at(a, 0), at(a, 0), at(b, 1)]);
    expect(twice.matches([at(a, 0), at(b, 1), at(a, 0)])).toBe(true);
    expect(twice.matches([at(a, 0), at(b, 1), at(b, 1)])).toBe(false);
  });
});
