// Preprocessing speed, one core (Node runs prepareMesh on its main thread):
// npx tsx docs/results/split/scripts/split-speed.mts [runs]
import { readFileSync } from 'node:fs';
import { generateBuiltin } from '../../../../src/core/scenes/builtins';
import { loadModelFile } from '../../../../src/io/load';
import { prepareMesh } from '../../../../src/core/split/index';
import type { Mesh } from '../../../../src/core/mesh';
const runs = Number(process.argv[2] ?? 3);
const cases: Array<[string, () => Promise<Mesh>]> = [
  ['sponge@1m', async () => generateBuiltin('sponge@1m').mesh],
  ['stanford-bunny', async () => (await loadModelFile('stanford-bunny.obj', readFileSync('../shared/models/stanford-bunny.obj'))).mesh],
];
for (const [name, load] of cases) {
  const mesh = await load();
  const t: number[] = [];
  let last;
  for (let i = 0; i < runs; i++) {
    const t0 = performance.now();
    last = prepareMesh(mesh, { mode: 'all' });
    t.push(performance.now() - t0);
  }
  t.sort((a, b) => a - b);
  const med = t[Math.floor(t.length / 2)];
  const r = last!.report;
  console.log(`${name}: ${r.trianglesIn} -> ${r.trianglesOut} triangles (x${(r.trianglesOut / r.trianglesIn).toFixed(3)}), ` +
    `median ${med.toFixed(0)} ms of ${runs} (${t.map((x) => x.toFixed(0)).join(', ')}), ${(r.trianglesIn / (med / 1000) / 1e6).toFixed(2)} M triangles/s; ` +
    `last run: long ${r.longMs.toFixed(0)} ms, intersections ${r.intersectMs.toFixed(0)} ms, close layers ${r.closeMs.toFixed(0)} ms (${r.closeSplit} split, ${r.closeRounds} rounds), ${r.candidatePairs} box pairs, ${r.intersectingPairs} intersecting pairs, ${r.longSplit} long-split`);
}
