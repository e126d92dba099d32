// The mirrored half of the baked orders is rebuilt, not stored (src/io/baked/mirror.ts): it
// must be exactly the order the builder makes, ties included, on meshes full of exact ties.
import { describe, expect, it } from 'vitest';
import { buildFixedOrders, buildOutsideTriangleOrders, octantSign, OUTSIDE_DIRECTIONS, OUTSIDE_ORDER_COUNT } from '../../src/core/orders';
import { triangleCentroids } from '../../src/core/sort/triangle-keys';
import { mirroredOrder } from '../../src/io/baked/mirror';
import { loadBuiltinModel } from '../../src/io/scenes';
import { expectSameArray } from './baked-helpers';

describe('mirrored orders', () => {
  it('both sign lists are symmetric under negation, in reverse', () => {
    for (let o = 0; o < 8; o++) expect(octantSign(7 - o)).toEqual(octantSign(o).map((v) => -v));
    for (let k = 0; k < OUTSIDE_ORDER_COUNT; k++) expect(OUTSIDE_DIRECTIONS[17 - k]).toEqual(OUTSIDE_DIRECTIONS[k].map((v) => -v + 0));
  });

  for (const name of ['sponge', 'sponge-flat', 'teapot']) {
    it(`${name}: the mirror of order i is the built order n - 1 - i, byte for byte`, async () => {
      const { mesh } = await loadBuiltinModel(name);
      const T = mesh.indices.length / 3;
      const centroids = triangleCentroids(mesh);
      const fixed = buildFixedOrders(mesh, { keepKeys: true });
      // The test means something only if there are ties to get wrong.
      let ties = 0;
      for (let r = 1; r < T; r++) if (fixed.keys![r] === fixed.keys![r - 1]) ties++;
      expect(ties, 'ties in octant 0').toBeGreaterThan(0);
      for (let o = 0; o < 4; o++) expectSameArray(mirroredOrder(fixed.triangleOrder[o], centroids, octantSign(o)), fixed.triangleOrder[7 - o], `octant ${7 - o}`);
      const outside = buildOutsideTriangleOrders(mesh);
      for (let k = 0; k < 9; k++) {
        const got = mirroredOrder(outside.subarray(k * T, (k + 1) * T), centroids, OUTSIDE_DIRECTIONS[k]);
        expectSameArray(got, outside.subarray((17 - k) * T, (18 - k) * T), `outside ${17 - k}`);
      }
    });
  }
});
