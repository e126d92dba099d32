// One fast-check property per seed: any list of edits applied to the seed gives an input that
// passes `violation` (check.ts). Shared by the short run in `npm test` and `npm run fuzz`.
import fc from 'fast-check';
import { violation } from './check';
import { applyEdits, editsFor, type Edit } from './mutate';
import type { Seed } from './seeds';

export class FuzzFailure extends Error {
  constructor(readonly seed: Seed, readonly input: Uint8Array, readonly problem: string) {
    super(`${seed.name}: ${problem} (input: ${input.length} bytes, base64 ${Buffer.from(input).toString('base64').slice(0, 2000)})`);
    this.name = 'FuzzFailure';
  }
}

/** `onInput` sees each input before it is loaded, and is awaited (the runner's hang watchdog). */
export function seedProperty(seed: Seed, onInput?: (input: Uint8Array) => Promise<void>): fc.IAsyncPropertyWithHooks<[Edit[]]> {
  return fc.asyncProperty(editsFor(seed), async (edits) => {
    const input = applyEdits(seed, edits);
    await onInput?.(input);
    const problem = await violation(seed.name, input);
    if (problem !== null) throw new FuzzFailure(seed, input, problem);
  });
}

/** Runs the property; on failure returns the shrunk input and what is wrong with it. */
export async function fuzzSeed(seed: Seed, runs: number, rngSeed: number, onInput?: (input: Uint8Array) => Promise<void>): Promise<FuzzFailure | null> {
  const details = await fc.check(seedProperty(seed, onInput), { numRuns: runs, seed: rngSeed, endOnFailure: false });
  if (!details.failed) return null;
  const edits = details.counterexample?.[0];
  if (!edits) return new FuzzFailure(seed, seed.bytes, String(details.errorInstance ?? 'failed without a counterexample'));
  const input = applyEdits(seed, edits);
  return new FuzzFailure(seed, input, (await violation(seed.name, input)) ?? 'passes when re-run (flaky: timing?)');
}
