// The WebGPU LSD radix sort (src/webgpu/radix-sort.ts) against a stable CPU sort of the same
// keys, made in the page from a seed (app/webgpu-radix-check.ts).
import { describe, expect, it } from 'vitest';
import type { RadixCheckRequest } from '../../app/webgpu-api';
import { useWebGpuPages } from '../support/webgpu';

const { gpu } = useWebGpuPages();

async function check(req: RadixCheckRequest) {
  const r = await gpu().radixCheck(req);
  expect(r.n).toBe(req.n);
  expect(r.permutation, JSON.stringify(r)).toBe(true);
  expect(r.unstable, JSON.stringify(r)).toBe(0);
  expect(r.mismatches, JSON.stringify(r)).toBe(0);
  return r;
}

describe('WebGPU radix sort', () => {
  // 4097 crosses a 4096-element block boundary (radix-common.wgsl).
  for (const n of [1, 255, 256, 257, 4097, 65537, 2 ** 20 + 3]) {
    it(`sorts ${n} random 32-bit keys like a stable CPU sort`, async () => {
      const r = await check({ n, kind: 'random', seed: n });
      if (n > 1000) expect(r.distinctKeys).toBeGreaterThan(n * 0.99);
    });
  }

  it('keeps all-equal keys in input order', async () => {
    const r = await check({ n: 10_000, kind: 'equal', seed: 1 });
    expect(r.distinctKeys).toBe(1);
  });

  it('sorts keys that differ only in their top bits (the last digit pass decides)', async () => {
    for (const bits of [1, 4, 7]) {
      const r = await check({ n: 20_001, kind: 'top', bits, seed: bits });
      expect(r.distinctKeys).toBe(2 ** bits);
    }
  });

  it('is stable on ties (few distinct keys across many blocks)', async () => {
    const r = await check({ n: 50_000, kind: 'few', seed: 9 });
    expect(r.distinctKeys).toBe(7);
  });

  it('reported no device error', async () => {
    expect((await gpu().status()).errors).toEqual([]);
  });
});
