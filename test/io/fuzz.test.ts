// The short fuzz run inside `npm test`: a fixed fast-check seed, so a failure reproduces, and a
// few thousand mutated inputs per format (about 10 s in all here). Longer runs with other
// seeds: `npm run fuzz -- --runs N`. A failing input found either way is kept in
// test/fixtures/ with a regression test that checks its exact message.
import { describe, expect, it } from 'vitest';
import { loadModelFile } from '../../src/io/load';
import { violation } from '../fuzz/check';
import { fuzzSeed } from '../fuzz/property';
import { bakedSeed, dracoSeed, makeSeeds, type Seed } from '../fuzz/seeds';

const RNG_SEED = 16;
/**
 * Runs per seed: the glTF reader has the most fields to get wrong, so it gets the most. The
 * two scene seeds gave 300 runs each to the baked seed below (same total time, about).
 */
const runsFor = (seed: Seed): number => (seed.json !== undefined ? 2200 : 1200);

describe('fuzz: mutated files load or fail with our own ModelLoadError', () => {
  const seeds = makeSeeds();

  it.each(seeds.map((s) => [s.name, s] as const))('%s seed itself loads', async (_, seed) => {
    expect(await violation(seed.name, seed.bytes)).toBeNull();
  });

  it.each(seeds.map((s) => [s.name, s] as const))('%s mutations', async (_, seed) => {
    const failure = await fuzzSeed(seed, runsFor(seed), RNG_SEED);
    expect(failure?.message ?? null).toBeNull();
  });

  it('Draco GLB (suzanne) mutations', async () => {
    const seed = await dracoSeed();
    expect(await violation(seed.name, seed.bytes)).toBeNull();
    const failure = await fuzzSeed(seed, 250, RNG_SEED);
    expect(failure?.message ?? null).toBeNull();
  });

  it('baked GLB (OCTOSORT_fixed_orders) mutations', async () => {
    const seed = await bakedSeed();
    expect(await violation(seed.name, seed.bytes)).toBeNull();
    // The seed must reach the baked reader, or its mutations test nothing new.
    const model = await loadModelFile(seed.name, seed.bytes, { onNotice: () => {} });
    expect(model.fixedOrders).toBeDefined();
    expect(model.outsideOrders).toBeDefined();
    const failure = await fuzzSeed(seed, 600, RNG_SEED);
    expect(failure?.message ?? null).toBeNull();
  });
});
