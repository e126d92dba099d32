// The node tree, read from the JSON: world matrices (TRS composed, `matrix` kept as written)
// and the tree rules that bound the instance count.
import { describe, expect, it } from 'vitest';
import { readScene } from '../../src/io/gltf-scene';
import { FieldError } from '../../src/io/json-fields';

const s = Math.SQRT1_2;
const apply = (m: Float64Array, [x, y, z]: number[]) => [0, 1, 2].map((r) => m[r] * x + m[4 + r] * y + m[8 + r] * z + m[12 + r]);

describe('readScene', () => {
  it('composes translation * rotation * scale down the tree, parent first', () => {
    const { instances } = readScene({
      scenes: [{ nodes: [0] }],
      // Parent: rotate 90 degrees about z, then move by (10, 0, 0). Child: scale x by 2.
      nodes: [{ translation: [10, 0, 0], rotation: [0, 0, s, s], children: [1] }, { mesh: 0, scale: [2, 1, 1] }],
    }, 1);
    expect(instances).toHaveLength(1);
    // (1, 0, 0) -> scaled (2, 0, 0) -> rotated (0, 2, 0) -> moved (10, 2, 0).
    apply(instances[0].matrix, [1, 0, 0]).forEach((v, a) => expect(v).toBeCloseTo([10, 2, 0][a], 12));
  });

  it('keeps a node matrix exactly, shear included (a TRS decomposition would lose it)', () => {
    const shear = [1, 0, 0, 0, 0.5, 1, 0, 0, 0, 0, 1, 0, 1, 2, 3, 1];
    const { instances } = readScene({ scenes: [{ nodes: [0] }], nodes: [{ mesh: 0, matrix: shear }] }, 1);
    expect(Array.from(instances[0].matrix)).toEqual(shear);
  });

  it('without scenes, draws every mesh once untransformed', () => {
    const { instances } = readScene({}, 3);
    expect(instances.map((i) => i.mesh)).toEqual([0, 1, 2]);
  });

  it('walks a 20,000-deep chain (iteratively: no call stack per level) without overflowing the stack', () => {
    const n = 20000;
    const nodes = Array.from({ length: n }, (_, i) => (i + 1 < n ? { children: [i + 1], translation: [1, 0, 0] } : { mesh: 0 }));
    const { instances } = readScene({ scenes: [{ nodes: [0] }], nodes }, 1);
    expect(instances[0].matrix[12]).toBe(n - 1);
  });

  it('refuses a zero quaternion and a child with two parents', () => {
    expect(() => readScene({ scenes: [{ nodes: [0] }], nodes: [{ mesh: 0, rotation: [0, 0, 0, 0] }] }, 1))
      .toThrow(new FieldError('nodes[0].rotation', 'is a zero quaternion; expected a unit quaternion'));
    // Listed twice under one parent is the same fault: 2^k instances from k levels otherwise.
    expect(() => readScene({ scenes: [{ nodes: [0] }], nodes: [{ children: [1, 1] }, { mesh: 0 }] }, 1))
      .toThrow('nodes[0].children[1] is 1, already a child of nodes[0] (nodes must form trees)');
  });
});
