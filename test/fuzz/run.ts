// Long fuzz runs: `npm run fuzz -- --runs N [--seed S] [--only NAME]`.
//
// Runs N mutated inputs per seed file (see seeds.ts) with fast-check seed S (default: the
// clock, printed so a run can be repeated). A failing input is shrunk by fast-check and written
// to test/fixtures/fuzz/, named after the seed file and the run's seed; the exit code is 1.
// Keep such a file with a regression test that checks its exact message.
import { mkdirSync, writeFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { fuzzSeed } from './property';
import { dracoSeed, makeSeeds } from './seeds';

function option(name: string): string | undefined {
  const i = process.argv.indexOf(`--${name}`);
  return i >= 0 ? process.argv[i + 1] : undefined;
}

const runs = Number(option('runs') ?? 10000);
const rngSeed = Number(option('seed') ?? Date.now() % 2 ** 31);
const only = option('only');
if (!Number.isSafeInteger(runs) || runs < 1 || !Number.isSafeInteger(rngSeed)) {
  console.error('usage: npm run fuzz -- --runs N [--seed S] [--only NAME]');
  process.exit(2);
}

const seeds = [...makeSeeds(), await dracoSeed()].filter((s) => !only || s.name.includes(only));
const outDir = fileURLToPath(new URL('../fixtures/fuzz/', import.meta.url));
console.log(`fuzz: ${runs} runs per seed, seed ${rngSeed}, ${seeds.length} seed files`);
let failed = 0;
for (const seed of seeds) {
  const started = performance.now();
  const failure = await fuzzSeed(seed, runs, rngSeed);
  const seconds = ((performance.now() - started) / 1000).toFixed(1);
  if (!failure) {
    console.log(`  ${seed.name}: ${runs} inputs pass (${seconds} s)`);
    continue;
  }
  failed++;
  mkdirSync(outDir, { recursive: true });
  const dot = seed.name.lastIndexOf('.');
  const path = `${outDir}${seed.name.slice(0, dot)}-${rngSeed}${seed.name.slice(dot)}`;
  writeFileSync(path, failure.input);
  console.log(`  ${seed.name}: FAILS after ${seconds} s: ${failure.problem}\n    minimised input (${failure.input.length} bytes) written to ${path}`);
}
process.exit(failed > 0 ? 1 : 0);
