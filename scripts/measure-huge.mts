// Time and peak memory of each step from a built-in (or a binary STL file) to octosort's orders
// on the GPU, at 1M and 5M triangles, in Node, through the library's own code paths:
//   generate / read -> the worker's build (prepareOrders, what octosort/worker runs) ->
//   the transfer (structured clone with the worker protocol's transfer list) ->
//   the main thread's upload (OctosortDrawer on a byte-counting mock WebGL2 context) ->
//   what the process still holds afterwards.
//
//   npx tsx --import ./scripts/raw-import.mjs --expose-gc --max-old-space-size=12000 \
//     scripts/measure-huge.mts [sphere@1m sphere@5m FILE.stl ...] [--expanded]
//
// `--expanded` builds the orders with `indexData: 'expanded'` (the representation before the
// rank tables: every order's index data on the CPU) for a before/after on the same machine.
// Peak memory is the process's resident set sampled every 5 ms by a second thread (a step's
// own thread is busy, so a timer there would only see its end); "held" is the memory
// ArrayBuffers use after a full GC, i.e. what the step's results keep alive.
import { readFileSync } from 'node:fs';
import { Worker } from 'node:worker_threads';
import { meshOrdersBuildBytes, meshOrdersBytes } from '../src/core/mesh-orders';
import { prepareOrders } from '../src/core/prepare-orders';
import { generateBuiltin } from '../src/core/scenes/builtins';
import { loadModelFile } from '../src/io/load';
import { resultTransferables } from '../src/worker/protocol';
import { OctosortDrawer } from '../src/webgl/drawer';
import { MockGl } from '../test/support/mock-gl';
import { retainedBytes } from '../test/support/retained';

const args = process.argv.slice(2);
const expanded = args.includes('--expanded');
const sources = args.filter((a) => !a.startsWith('--'));
const gc = (globalThis as { gc?: () => void }).gc ?? (() => { throw new Error('run with --expose-gc'); });

// The sampler: a thread that keeps the largest RSS seen since the last reset in shared memory.
const shared = new BigInt64Array(new SharedArrayBuffer(8));
const sampler = new Worker(
  `const { workerData } = require('node:worker_threads');
   const peak = new BigInt64Array(workerData);
   setInterval(() => { const r = BigInt(process.memoryUsage.rss()); if (r > Atomics.load(peak, 0)) Atomics.store(peak, 0, r); }, 5);`,
  { eval: true, workerData: shared.buffer },
);
sampler.unref();

const mb = (n: number) => `${Math.round(n / 1e6).toLocaleString('en-US')} MB`;
const rows: string[] = [];

async function step<T>(what: string, f: () => T | Promise<T>): Promise<T> {
  gc();
  Atomics.store(shared, 0, BigInt(process.memoryUsage.rss()));
  await new Promise((r) => setTimeout(r, 20));
  const t0 = performance.now();
  const result = await f();
  const ms = performance.now() - t0;
  await new Promise((r) => setTimeout(r, 20));
  const peak = Math.max(Number(Atomics.load(shared, 0)), process.memoryUsage.rss());
  gc();
  rows.push(`| ${what} | ${(ms / 1000).toFixed(2)} s | ${mb(peak)} | ${mb(process.memoryUsage().arrayBuffers)} |`);
  return result;
}

for (const source of sources.length ? sources : ['sphere@1m', 'sphere@5m']) {
  const mode = expanded ? 'expanded' : 'ranks';
  let model: { mesh: { positions: Float32Array; indices: Uint32Array } } | null = await step(
    `${source}: ${source.endsWith('.stl') ? 'read + parse + weld' : 'generate'}`,
    async () => (source.endsWith('.stl') ? loadModelFile(source, readFileSync(source)) : generateBuiltin(source)),
  );
  const T = model.mesh.indices.length / 3;
  // The demo's loader gives the worker its arrays (transferInput: true): the mesh moves, no copy.
  const input = { positions: model.mesh.positions, indices: model.mesh.indices };
  model = null;
  const built = await step(`${source}: worker: orders (${T.toLocaleString('en-US')} triangles, ${mode})`, () =>
    prepareOrders(input, { outside: 'auto', indexData: mode }));
  const V = input.positions.length / 3;
  const options = { outside: 'auto', indexData: mode } as const;
  rows.push(`| ${source}: the accounting (meshOrdersBuildBytes, meshOrdersBytes) | — | build ${mb(meshOrdersBuildBytes(T, V, options))} more | ${mb(meshOrdersBytes(T, V, options))} kept |`);
  const received = await step(`${source}: transfer to the page`, () => structuredClone(built, { transfer: resultTransferables(built) }));
  const gl = new MockGl({ keepContents: false });
  const drawer = await step(`${source}: page: upload (OctosortDrawer)`, () => new OctosortDrawer(gl.asWebGl, received.orders, { label: source }));
  const gpu = gl.buffers.reduce((n, b) => n + b.size, 0);
  const vertexBuffer = (received.positions.length / 3) * 24 + received.indices.byteLength;
  rows.push(`| ${source}: held after upload | — | ${mb(process.memoryUsage.rss())} | ${mb(process.memoryUsage().arrayBuffers)} (orders held by the drawer ${mb(retainedBytes(drawer, [gl, received.indices, received.positions]))}, mesh ${mb(received.positions.byteLength + received.indices.byteLength)}) |`);
  rows.push(`| ${source}: GPU | — | — | index buffer ${mb(gpu)} in ${gl.writes.length} writes, largest ${mb(Math.max(...gl.writes))}; the app's mesh ${mb(vertexBuffer)} |`);
  drawer.dispose();
}
await sampler.terminate();
console.log(`Node ${process.version}, ${expanded ? 'expanded' : 'rank tables'}\n| step | time | peak (process RSS) | held (ArrayBuffers after GC) |\n|---|---:|---:|---:|\n${rows.join('\n')}`);
