// Resident outside order slots (src/core/outside-order-cache.ts) and the single-order builder
// they use (buildOutsideOrder, MainThreadOutsideOrderSource), in Node.
import { describe, expect, it } from 'vitest';
import { allOutsideOrdersFit, buildOutsideOrder, buildOutsideOrders, OUTSIDE_ORDER_COUNT } from '../../src/core/orders';
import { OutsideOrderCache } from '../../src/core/outside-order-cache';
import { RadixSorter } from '../../src/core/sort/radix';
import { triangleCentroids } from '../../src/core/sort/triangle-keys';
import { seededRandom } from '../../src/core/view';
import { MainThreadOutsideOrderSource } from '../../src/methods/outside-order-source';
import { meshFrom } from '../support/meshes';

/** A build the test resolves (or rejects) by hand. */
interface Pending {
  k: number;
  resolve: (i: Uint32Array) => void;
  reject: (e: Error) => void;
}

function harness(slots: number) {
  const pending: Pending[] = [];
  const uploads: Array<[number, number]> = [];
  const errors: string[] = [];
  const cache = new OutsideOrderCache(
    slots,
    (k) => new Promise((resolve, reject) => pending.push({ k, resolve, reject })),
    (slot, indices) => uploads.push([slot, indices[0]]),
    (m) => errors.push(m),
  );
  /** Finishes the oldest build; the order's first index carries k so uploads show which. */
  const finish = async () => {
    const p = pending.shift()!;
    p.resolve(new Uint32Array([p.k, 0, 0]));
    await Promise.resolve();
    await Promise.resolve();
  };
  return { cache, pending, uploads, errors, finish };
}

describe('OutsideOrderCache', () => {
  it('requests a missing order once, one build at a time, and serves it from a slot when built', async () => {
    const h = harness(2);
    expect(h.cache.lookup(3)).toBe(-1);
    expect(h.cache.lookup(3)).toBe(-1);
    expect(h.cache.lookup(5)).toBe(-1); // dropped: 3 is in flight
    expect(h.pending.map((p) => p.k)).toEqual([3]);
    expect(h.cache.inFlight).toBe(3);
    await h.finish();
    expect(h.cache.inFlight).toBe(-1);
    expect(h.uploads).toEqual([[0, 3]]);
    expect(h.cache.lookup(3)).toBe(0);
    expect(h.cache.builds).toBe(1);
    expect(h.cache.lookup(5)).toBe(-1); // asked again, now it is built
    await h.finish();
    expect(h.cache.lookup(5)).toBe(1);
    expect(h.cache.resident).toEqual([3, 5]);
  });

  it('replaces the least recently used order when the slots are full', async () => {
    const h = harness(2);
    for (const k of [1, 2]) {
      h.cache.lookup(k);
      await h.finish();
    }
    h.cache.lookup(1); // 1 used after 2: 2 is the least recently used
    h.cache.lookup(7);
    await h.finish();
    expect(h.cache.resident).toEqual([1, 7]);
    expect(h.uploads.at(-1)).toEqual([1, 7]);
    expect(h.cache.lookup(2)).toBe(-1);
    expect(h.cache.lookup(1)).toBe(0);
  });

  it('stops building after a failure and reports it once; the caller keeps drawing octant passes', async () => {
    const h = harness(2);
    h.cache.lookup(4);
    h.pending.shift()!.reject(new Error('worker died'));
    await Promise.resolve();
    await Promise.resolve();
    expect(h.cache.error).toBe('worker died');
    expect(h.errors).toEqual(['outside orders: worker died; drawing octant passes instead']);
    expect(h.cache.lookup(4)).toBe(-1);
    expect(h.pending).toEqual([]);
  });

  it('ignores a build that finishes after dispose', async () => {
    const h = harness(1);
    h.cache.lookup(0);
    h.cache.dispose();
    await h.finish();
    expect(h.uploads).toEqual([]);
    expect(h.cache.lookup(0)).toBe(-1);
    expect(h.pending).toEqual([]);
  });

  it('rejects slot counts outside 1..18', () => {
    for (const bad of [0, 19, 1.5]) expect(() => new OutsideOrderCache(bad, () => Promise.reject(new Error()), () => {})).toThrow(/slots/);
  });
});

describe('one outside order at a time', () => {
  const r = seededRandom(11);
  const pos = Array.from({ length: 3 * 3 * 400 }, () => r() * 2 - 1);
  const mesh = meshFrom(pos);
  const T = mesh.indices.length / 3;

  it('buildOutsideOrder gives order k of buildOutsideOrders', () => {
    const all = buildOutsideOrders(mesh).indices;
    const c = triangleCentroids(mesh);
    const sorter = new RadixSorter();
    for (let k = 0; k < OUTSIDE_ORDER_COUNT; k++) {
      const one = buildOutsideOrder(mesh.indices, c, k, sorter, new Uint32Array(3 * T));
      expect(one).toEqual(all.subarray(k * 3 * T, (k + 1) * 3 * T));
    }
    expect(() => buildOutsideOrder(mesh.indices, c, 18, sorter, new Uint32Array(3 * T))).toThrow(/outside order 18/);
  });

  it('the page-thread source builds the same orders, after the current task', async () => {
    const all = buildOutsideOrders(mesh).indices;
    const source = new MainThreadOutsideOrderSource();
    let done = false;
    const built = source.build(1, mesh, 9).then((i) => ((done = true), i));
    expect(done).toBe(false);
    expect(await built).toEqual(all.subarray(9 * 3 * T, 10 * 3 * T));
    source.dispose();
    await expect(source.build(1, mesh, 2)).rejects.toThrow(/disposed/);
  });

  it('all 18 fit the budget up to 621k triangles with 16-bit indices, 310k with 32-bit', () => {
    expect(allOutsideOrdersFit(621378, 2)).toBe(true);
    expect(allOutsideOrdersFit(621379, 2)).toBe(false);
    expect(allOutsideOrdersFit(310689, 4)).toBe(true);
    expect(allOutsideOrdersFit(310690, 4)).toBe(false);
  });
});
