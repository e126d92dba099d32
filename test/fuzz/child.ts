// The fuzz loop for one seed file, run in a child process by run.ts so that a loader that
// hangs for good (which no timer in its own thread can interrupt) or runs out of memory is
// caught: before each input the child sends it, and run.ts kills a child silent too long.
import { fuzzSeed, type FuzzFailure } from './property';
import { bakedSeed, dracoSeed, makeSeeds } from './seeds';

export interface ChildJob { seedName: string; runs: number; rngSeed: number }
export type ChildMessage =
  | { type: 'input'; bytes: Uint8Array }
  | { type: 'done'; failure: { problem: string; input: Uint8Array } | null };

const job = JSON.parse(process.argv[2] ?? '{}') as ChildJob;
const seed = job.seedName === 'suzanne.glb' ? await dracoSeed() : job.seedName === 'baked.glb' ? await bakedSeed() : makeSeeds().find((s) => s.name === job.seedName);
if (!seed) throw new Error(`no seed named ${job.seedName}`);
/**
 * Resolves once the message is written to the channel. Awaiting it before each load matters:
 * the loads resolve as microtasks, so without it the event loop never turns, the channel
 * stops flowing once its buffer is full, and the parent sees silence (a false hang) and,
 * on a real hang, an old input instead of the one that hangs.
 */
const post = (message: ChildMessage) => new Promise<void>((resolve, reject) => {
  process.send!(message, undefined, undefined, (error) => (error ? reject(error) : resolve()));
});
const failure: FuzzFailure | null = await fuzzSeed(seed, job.runs, job.rngSeed, (bytes) => post({ type: 'input', bytes }));
// No exit or disconnect here: either could drop the inputs still queued on the channel. The
// parent kills this process once it has read 'done'.
post({ type: 'done', failure: failure ? { problem: failure.problem, input: failure.input } : null });

