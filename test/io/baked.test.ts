// The baked format's round trip and its reader's distrust: bake, load, compare with what the
// in-memory path builds; then corrupt each thing the reader must check and see it named and
// replaced by a build.
import { beforeAll, describe, expect, it } from 'vitest';
import { triangleDoubleArea, type Mesh, type Model } from '../../src/core/mesh';
import {
  buildFixedOrders, buildOutsideOrders, buildOutsideTriangleOrders, fixedOrdersFor, octantSign, OUTSIDE_DIRECTIONS, outsideOrdersFor,
} from '../../src/core/orders';
import { triangleCentroids } from '../../src/core/sort/triangle-keys';
import { prepareForOrdering, type SplitMode } from '../../src/core/prepared-model';
import { bakeModelFile } from '../../src/io/baked/write';
import { loadModelFile } from '../../src/io/load';
import {
  accessorValues, crossingGridsObj, expectCloseMesh, expectSameArray, expectSameOrders, expectSameOutside, expectSameTriangles,
  joinGlb, orderAccessor, splitGlb,
} from './baked-helpers';

const OBJ = crossingGridsObj();

async function inMemory(mode: SplitMode): Promise<Model> {
  return prepareForOrdering(await loadModelFile('grids.obj', OBJ), mode);
}

/**
 * The reference mesh restricted to the triangles `loaded` kept, after checking that they are
 * a subsequence of the reference's and that every one left out has (almost) no area.
 */
function withoutSlivers(reference: Mesh, loaded: Uint32Array, warnings: readonly string[]): Mesh {
  const ix = reference.indices;
  const kept: number[] = [];
  let j = 0, dropped = 0;
  for (let t = 0; t < ix.length; t += 3) {
    if (j < loaded.length && ix[t] === loaded[j] && ix[t + 1] === loaded[j + 1] && ix[t + 2] === loaded[j + 2]) {
      kept.push(ix[t], ix[t + 1], ix[t + 2]);
      j += 3;
    } else {
      dropped++;
      expect(triangleDoubleArea(reference.positions, ix[t], ix[t + 1], ix[t + 2]), `dropped triangle ${t / 3}`).toBeLessThan(1e-9);
    }
  }
  expect(j, 'every loaded triangle is one of the reference').toBe(loaded.length);
  if (dropped) expect(warnings.join('\n')).toMatch(new RegExp(`left out ${dropped} zero-area`));
  return { ...reference, indices: Uint32Array.from(kept) };
}

/** Every order of `model` has, rank by rank, the key the in-memory order has (to 1e-6); the stored halves are byte-equal. */
function expectSameKeysByRank(model: Model, reference: Mesh): void {
  const fixed = buildFixedOrders(reference), outside = buildOutsideTriangleOrders(reference);
  const T = reference.indices.length / 3;
  const centroids = triangleCentroids(reference);
  const key = (s: readonly number[], t: number) => s[0] * centroids[t * 3] + s[1] * centroids[t * 3 + 1] + s[2] * centroids[t * 3 + 2];
  const loadedOutside = outsideTriangleOrdersOf(model);
  for (let i = 0; i < 26; i++) {
    const s = i < 8 ? octantSign(i) : OUTSIDE_DIRECTIONS[i - 8];
    const got = i < 8 ? model.fixedOrders!.triangleOrder[i] : loadedOutside.subarray((i - 8) * T, (i - 7) * T);
    const want = i < 8 ? fixed.triangleOrder[i] : outside.subarray((i - 8) * T, (i - 7) * T);
    if (i < 4 || (i >= 8 && i < 17)) expectSameArray(got, want, `stored order ${i}`);
    let worst = 0;
    for (let r = 0; r < T; r++) worst = Math.max(worst, Math.abs(key(s, got[r]) - key(s, want[r])));
    expect(worst, `order ${i}: key difference by rank`).toBeLessThan(1e-6);
  }
}

/** The outside orders of a loaded model as rank -> triangle id (recovered from its index buffers). */
function outsideTriangleOrdersOf(model: Model): Uint32Array {
  const ix = model.mesh.indices, T = ix.length / 3;
  const byTriple = new Map<string, number>();
  for (let t = 0; t < T; t++) byTriple.set(`${ix[t * 3]},${ix[t * 3 + 1]},${ix[t * 3 + 2]}`, t);
  const o = model.outsideOrders!.indices;
  return Uint32Array.from({ length: o.length / 3 }, (_, r) => byTriple.get(`${o[r * 3]},${o[r * 3 + 1]},${o[r * 3 + 2]}`)!);
}

async function loadBaked(glb: Uint8Array): Promise<{ model: Model; notices: string[] }> {
  const notices: string[] = [];
  const model = await loadModelFile('grids.glb', glb, { onNotice: (m) => notices.push(m) });
  return { model, notices };
}

describe('baked round trip', () => {
  for (const mode of ['none', 'all'] as const) {
    it(`prepare=${mode}: the loaded model has the in-memory path's triangles and orders, byte for byte`, async () => {
      const reference = await inMemory(mode);
      const { glb, report } = await bakeModelFile('grids.obj', OBJ, { prepare: mode });
      if (mode === 'all') expect(report.triangles, 'the split had something to cut').toBeGreaterThan(report.trianglesIn);
      const { model, notices } = await loadBaked(glb);
      expect(notices).toEqual([]);
      expect(model.fixedOrders, 'orders come from the file').toBeDefined();
      // The bake leaves out split pieces of zero area (the loader would drop them): only
      // those, i.e. the loaded triangles are the reference's in order, minus slivers.
      const expected = withoutSlivers(reference.mesh, model.mesh.indices, report.warnings);
      // Unsplit, positions are the file's own floats; split vertices went to source units and back.
      expectCloseMesh(model.mesh, expected, mode === 'none' ? 0 : 1e-6);
      if (mode === 'none') {
        expectSameOrders(model.fixedOrders!, buildFixedOrders(expected));
        expectSameOutside(model.outsideOrders, buildOutsideOrders(expected));
      } else {
        // Split vertices went to source units and back, so the loaded positions differ by
        // float32 rounding: the stored orders are the in-memory ones byte for byte, and the
        // mirrored ones (rebuilt from the loaded positions' keys) may order differently only
        // triangles whose keys tie to within that rounding.
        expectSameKeysByRank(model, expected);
      }
    });
  }

  it('mirrored (the default) stores half the orders; unmirrored all 26; both load to the same orders', async () => {
    const half = await bakeModelFile('grids.obj', OBJ);
    const full = await bakeModelFile('grids.obj', OBJ, { mirrored: false });
    const ext = (glb: Uint8Array) => splitGlb(glb).json.meshes[0].primitives[0].extensions!.OCTOSORT_fixed_orders;
    expect([ext(half.glb).octants.length, ext(half.glb).outside!.length, ext(half.glb).mirrored]).toEqual([4, 9, true]);
    expect([ext(full.glb).octants.length, ext(full.glb).outside!.length, ext(full.glb).mirrored]).toEqual([8, 18, undefined]);
    expect(half.glb.length).toBeLessThan(full.glb.length * 0.7);
    const a = await loadBaked(half.glb), b = await loadBaked(full.glb);
    expect([...a.notices, ...b.notices]).toEqual([]);
    expectSameOrders(a.model.fixedOrders!, b.model.fixedOrders!);
    expectSameOutside(a.model.outsideOrders, b.model.outsideOrders!);
  });

  it('splitting a loaded baked model again drops its stored orders (they belong to the old mesh)', async () => {
    const { model } = await loadBaked((await bakeModelFile('grids.obj', OBJ)).glb);
    expect(model.fixedOrders).toBeDefined();
    const split = prepareForOrdering(model, 'all');
    expect(split.mesh.indices.length).toBeGreaterThan(model.mesh.indices.length);
    expect(split.fixedOrders).toBeUndefined();
    expect(split.outsideOrders).toBeUndefined();
    expect(fixedOrdersFor(split).triangleCount).toBe(split.mesh.indices.length / 3);
  });

  it('a baked (meshopt) file bakes again with other options, leaving no old order behind', async () => {
    const first = (await bakeModelFile('grids.obj', OBJ, { compress: 'meshopt' })).glb;
    const again = (await bakeModelFile('grids.glb', first, { outside: false })).glb;
    const fresh = (await bakeModelFile('grids.obj', OBJ, { outside: false })).glb;
    expect(splitGlb(again).json.accessors.length).toBe(splitGlb(fresh).json.accessors.length);
    const a = await loadBaked(again), b = await loadBaked(fresh);
    expect(a.notices).toEqual([]);
    expect(a.model.outsideOrders).toBeUndefined();
    expectSameTriangles(a.model.mesh.indices, b.model.mesh.indices, 'mesh indices');
    expectSameOrders(a.model.fixedOrders!, b.model.fixedOrders!, { rotated: true });
  });

  it('--outside off stores the octant orders only', async () => {
    const { glb } = await bakeModelFile('grids.obj', OBJ, { outside: false });
    const { json } = splitGlb(glb);
    expect(json.meshes[0].primitives[0].extensions!.OCTOSORT_fixed_orders.outside).toBeUndefined();
    const { model, notices } = await loadBaked(glb);
    expect(notices).toEqual([]);
    expect(model.fixedOrders).toBeDefined();
    expect(model.outsideOrders).toBeUndefined();
  });

  it('declares the extension used, never required', async () => {
    const { json } = splitGlb((await bakeModelFile('grids.obj', OBJ)).glb);
    expect(json.extensionsUsed).toContain('OCTOSORT_fixed_orders');
    expect(json.extensionsRequired ?? []).not.toContain('OCTOSORT_fixed_orders');
  });

  // meshopt's index codec may rotate a triangle's corners (same triangle, same winding): the
  // orders are triangle ids, so they come back exactly all the same.
  it('meshopt: the orders come back exactly, the triangles up to a rotation of corners, and the file is smaller', async () => {
    const plain = await bakeModelFile('grids.obj', OBJ);
    const packed = await bakeModelFile('grids.obj', OBJ, { compress: 'meshopt' });
    expect(splitGlb(packed.glb).json.extensionsRequired).toContain('EXT_meshopt_compression');
    expect(packed.glb.length).toBeLessThan(plain.glb.length);
    const a = await loadBaked(plain.glb), b = await loadBaked(packed.glb);
    expect(b.notices).toEqual([]);
    expectSameTriangles(b.model.mesh.indices, a.model.mesh.indices, 'mesh indices');
    expectSameArray(b.model.mesh.positions, a.model.mesh.positions, 'positions');
    expectSameOrders(b.model.fixedOrders!, a.model.fixedOrders!, { rotated: true });
    expectSameOutside(b.model.outsideOrders, a.model.outsideOrders!, true);
  });
});

describe('the reader trusts nothing', () => {
  let glb: Uint8Array;
  let T: number;
  let reference: Model;
  beforeAll(async () => {
    glb = (await bakeModelFile('grids.obj', OBJ)).glb;
    reference = await inMemory('none');
    T = reference.mesh.indices.length / 3;
  });

  /** Loads a corrupted copy; the message must name the accessor, and the model must still get correct orders. */
  async function expectRejected(corrupt: (c: ReturnType<typeof splitGlb>) => void, message: RegExp, keepsOctants = false) {
    const copy = splitGlb(glb);
    corrupt(copy);
    const { model, notices } = await loadBaked(joinGlb(copy.json, copy.bin));
    expect(notices.length, notices.join('\n')).toBe(1);
    expect(notices[0]).toMatch(message);
    // Falls back: nothing wrong is attached, and what the methods then build is the right thing.
    if (keepsOctants) expect(model.fixedOrders).toBeDefined();
    else expect(model.fixedOrders).toBeUndefined();
    expect(model.outsideOrders).toBeUndefined();
    expectSameOrders(fixedOrdersFor(model), buildFixedOrders(reference.mesh));
    expectSameOutside(outsideOrdersFor(model), buildOutsideOrders(reference.mesh));
    return notices[0];
  }

  it('an order of the wrong length', async () => {
    let a = -1;
    await expectRejected(({ json }) => { a = orderAccessor(json, 'octants', 2); json.accessors[a].count = T - 1; },
      // Refused by the glTF reader's shape check (gltf-shape.ts), before any order is read.
      new RegExp(`accessors\\[\\d+\\]\\.count is ${T - 1}; an order of mesh 'grids' primitive 0 needs one entry per triangle \\(${T}\\)`));
    expect(a).toBeGreaterThan(0);
  });

  it('an index out of range', async () => {
    await expectRejected(({ json, bin }) => { accessorValues(json, bin, orderAccessor(json, 'octants', 1))[7] = T; },
      new RegExp(`accessor \\d+ \\(octant 1\\)\\[7\\] = ${T} is not a triangle of the primitive`));
  });

  it('an order that is not a permutation', async () => {
    await expectRejected(({ json, bin }) => {
      const v = accessorValues(json, bin, orderAccessor(json, 'octants', 0));
      v[10] = v[11];
    }, /accessor \d+ \(octant 0\) is not a permutation: triangle \d+ appears twice/);
  });

  it('a permutation whose key order does not hold', async () => {
    await expectRejected(({ json, bin }) => {
      const v = accessorValues(json, bin, orderAccessor(json, 'octants', 2));
      const first = v[0];
      v[0] = v[T - 1];
      v[T - 1] = first;
    }, /accessor \d+ \(octant 2\) is not sorted farthest first/);
  });

  it('an order reversed: each step climbs a little, the whole climbs a lot', async () => {
    await expectRejected(({ json, bin }) => { accessorValues(json, bin, orderAccessor(json, 'octants', 3)).reverse(); },
      /accessor \d+ \(octant 3\) is not sorted farthest first/);
  });

  it('a reference that is not an accessor', async () => {
    await expectRejected(({ json }) => { json.meshes[0].primitives[0].extensions!.OCTOSORT_fixed_orders.octants[3] = 9999; },
      /OCTOSORT_fixed_orders\.octants\[3\] is 9999 but accessors has \d+ entries/);
  });

  it('a mirrored file with all 8 octant orders listed', async () => {
    await expectRejected(({ json }) => {
      const ext = json.meshes[0].primitives[0].extensions!.OCTOSORT_fixed_orders;
      ext.octants = [...ext.octants, ...ext.octants];
    }, /8 octant orders, expected 4 \(mirrored\)/);
  });

  it('an order stored as floats', async () => {
    await expectRejected(({ json }) => { json.accessors[orderAccessor(json, 'octants', 1)].componentType = 5126; },
      /accessors\[\d+\]\.componentType is 5126 \(SCALAR\); an order needs SCALAR UNSIGNED_SHORT \(5123\) or UNSIGNED_INT \(5125\)/);
  });

  it('a bad outside order loses the outside orders only', async () => {
    await expectRejected(({ json, bin }) => { accessorValues(json, bin, orderAccessor(json, 'outside', 7)).fill(0); },
      /outside orders not used: accessor \d+ \(outside 7\) is not a permutation/, true);
  });
});
