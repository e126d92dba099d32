// Time and peak memory of each step from a file or a built-in to octosort's orders, at 1M and
// 5M triangles, in Node on one core (what the demo's worker does):
// `npx tsx --max-old-space-size=12000 scripts/measure-huge.ts [sphere@1m sphere@5m FILE.stl ...]`.
// Prints a Markdown table; the README quotes it. Peak memory is the process's resident set
// sampled every 20 ms (Node's own heap and the typed arrays together).
import { readFileSync } from 'node:fs';
import { buildMeshOrders } from '../src/core/mesh-orders';
import { generateBuiltin } from '../src/core/scenes/builtins';
import { loadModelFile } from '../src/io/load';

const steps: string[] = [];
let peak = 0;
const sampler = setInterval(() => (peak = Math.max(peak, process.memoryUsage().rss)), 20);
const mb = (n: number) => `${Math.round(n / 1e6).toLocaleString('en-US')} MB`;

async function step<T>(what: string, f: () => T | Promise<T>): Promise<T> {
  peak = process.memoryUsage().rss;
  const t0 = performance.now();
  const r = await f();
  const ms = performance.now() - t0;
  peak = Math.max(peak, process.memoryUsage().rss);
  steps.push(`| ${what} | ${(ms / 1000).toFixed(2)} s | ${mb(peak)} |`);
  return r;
}

const sources = process.argv.slice(2);
for (const source of sources.length ? sources : ['sphere@1m', 'sphere@5m']) {
  const model = await step(`${source}: ${source.endsWith('.stl') ? 'read + parse + weld' : 'generate'}`, async () =>
    source.endsWith('.stl') ? loadModelFile(source, readFileSync(source)) : generateBuiltin(source));
  const T = model.mesh.indices.length / 3;
  const orders = await step(`${source}: 8 octant orders (${T.toLocaleString('en-US')} triangles)`, () => buildMeshOrders(model.mesh, { outside: 'off' }));
  const bytes = orders.orders.indices.byteLength + orders.orders.reach.byteLength + orders.orders.triangleOrder.reduce((n, t) => n + t.byteLength, 0) / 8 * 8;
  steps.push(`| ${source}: the orders' arrays (indices, rank tables, range data) | — | ${mb(bytes)} held |`);
}
clearInterval(sampler);
console.log('| step | time | peak memory |\n|---|---:|---:|\n' + steps.join('\n'));
