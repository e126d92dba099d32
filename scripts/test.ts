// `npm test`: the two type checks and the Vitest run at the same time, one exit status.
// The type checks run at a lower CPU priority: they fill the time the tests leave idle (the
// browser files wait on Chromium and the dev server much of the time) instead of slowing the
// tests down. Their output is held back and printed after Vitest's, so the two never
// interleave. Arguments are passed to `vitest run`.
import { spawn, type ChildProcess } from 'node:child_process';
import { createRequire } from 'node:module';
import { setPriority } from 'node:os';
import { dirname, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = resolve(dirname(fileURLToPath(import.meta.url)), '..');
const require = createRequire(import.meta.url);
const tsc = require.resolve('typescript/bin/tsc');
const vitest = resolve(dirname(require.resolve('vitest/package.json')), 'vitest.mjs');

/** Exit status of a child (1 when it died of a signal). */
function exited(child: ChildProcess): Promise<number> {
  return new Promise((done, fail) => {
    child.on('error', fail);
    child.on('close', (code) => done(code ?? 1));
  });
}

async function typecheck(project: string): Promise<{ project: string; code: number; output: string }> {
  const child = spawn(process.execPath, [tsc, '-p', project, '--noEmit'], { cwd: root, stdio: ['ignore', 'pipe', 'pipe'] });
  // Niceness 10: below the tests, never starving them. Failing to lower it only costs time.
  try {
    if (child.pid !== undefined) setPriority(child.pid, 10);
  } catch {
    /* keep the default priority */
  }
  let output = '';
  child.stdout!.on('data', (d: Buffer) => (output += d.toString()));
  child.stderr!.on('data', (d: Buffer) => (output += d.toString()));
  return { project, code: await exited(child), output };
}

const checks = Promise.all(['tsconfig.json', 'tsconfig.core.json'].map(typecheck));
const tests = exited(spawn(process.execPath, [vitest, 'run', ...process.argv.slice(2)], { cwd: root, stdio: 'inherit' }));

const [vitestCode, results] = await Promise.all([tests, checks]);
let code = vitestCode;
for (const r of results) {
  if (r.code === 0) {
    console.log(`typecheck ${r.project}: ok`);
  } else {
    console.error(`typecheck ${r.project} failed:\n${r.output}`);
    code ||= r.code;
  }
}
process.exit(code);
