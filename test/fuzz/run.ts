// Long fuzz runs: `npm run fuzz -- --runs N [--seed S] [--only NAME]`.
//
// Runs N mutated inputs per seed file (see seeds.ts) with fast-check seed S (default: the
// clock, printed so a run can be repeated), each seed in its own child process. A failing
// input is shrunk by fast-check and written to test/fixtures/fuzz/, named after the seed file
// and the run's seed; an input that hangs (no progress for HANG_MS) is written the same way.
// The exit code is 1 if anything failed. Keep such a file with a regression test that checks
// its exact message.
import { fork } from 'node:child_process';
import { mkdirSync, writeFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { SLOW_MS } from './check';
import { makeSeeds } from './seeds';
import type { ChildJob, ChildMessage } from './child';

/** A child silent this long is stuck in one input: well past the property's own limit. */
const HANG_MS = 4 * SLOW_MS;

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

/** Fuzzes one seed in a child process; resolves with what failed, or null. */
function fuzzInChild(seedName: string): Promise<{ problem: string; input: Uint8Array } | null> {
  return new Promise((resolve, reject) => {
    const job: ChildJob = { seedName, runs, rngSeed };
    // A child process rather than a worker thread: Node 20 applies `--import tsx` to a process's
    // entry file but not to a worker's, and a process can be killed whatever it is doing.
    const child = fork(fileURLToPath(new URL('./child.ts', import.meta.url)), [JSON.stringify(job)], {
      execArgv: ['--import', 'tsx'], serialization: 'advanced', stdio: ['ignore', 'inherit', 'inherit', 'ipc'],
    });
    let last: Uint8Array = new Uint8Array(0);
    let lastSeen = performance.now();
    let settled = false;
    const finish = (result: { problem: string; input: Uint8Array } | null) => {
      if (settled) return;
      settled = true;
      clearInterval(watchdog);
      child.kill('SIGKILL');
      resolve(result);
    };
    const watchdog = setInterval(() => {
      if (performance.now() - lastSeen >= HANG_MS) finish({ problem: `no progress for ${HANG_MS / 1000} s on one input (hang)`, input: last });
    }, 500);
    child.on('message', (message: ChildMessage) => {
      lastSeen = performance.now();
      if (message.type === 'input') last = message.bytes;
      else finish(message.failure);
    });
    // The child never exits by itself (see child.ts), so an exit before 'done' is a death.
    child.on('exit', (code, signal) => {
      if (!settled) finish({ problem: `the fuzz process died (exit ${code}, ${signal ?? 'no signal'}): out of memory or a crash`, input: last });
    });
    child.on('error', (error) => { if (!settled) { settled = true; clearInterval(watchdog); reject(error); } });
  });
}

const names = [...makeSeeds().map((s) => s.name), 'suzanne.glb', 'baked.glb'].filter((n) => !only || n.includes(only));
const outDir = fileURLToPath(new URL('../fixtures/fuzz/', import.meta.url));
console.log(`fuzz: ${runs} runs per seed, seed ${rngSeed}, ${names.length} seed files`);
let failed = 0;
for (const name of names) {
  const started = performance.now();
  const failure = await fuzzInChild(name);
  const seconds = ((performance.now() - started) / 1000).toFixed(1);
  if (!failure) {
    console.log(`  ${name}: ${runs} inputs pass (${seconds} s)`);
    continue;
  }
  failed++;
  mkdirSync(outDir, { recursive: true });
  const dot = name.lastIndexOf('.');
  const path = `${outDir}${name.slice(0, dot)}-${rngSeed}${name.slice(dot)}`;
  writeFileSync(path, failure.input);
  console.log(`  ${name}: FAILS after ${seconds} s: ${failure.problem}\n    input (${failure.input.length} bytes) written to ${path}`);
}
process.exit(failed > 0 ? 1 : 0);
