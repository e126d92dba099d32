// Issue 17 (w17m): a cheaper raster-neutral drawing, estimated (area-weighted, nothing drawn).
// Where an order lists pieces of one source consecutively (a run), drawing the source once
// without the piece test at the run's place gives the same image: nothing is drawn between
// them, the pieces are coplanar and disjoint, so their mutual order cannot matter, and the
// union of their kept fragments is exactly the source's coverage. A stream with one extra
// entry per split source ("whole source", the test (0,0,1,1) on all three edges) and orders over
// it with every run of >= 2 pieces replaced by that entry would rasterise each run once.
// Per order: cost = sum over runs of the source's area / the mesh's area; reported as the mean
// and the worst over the 8 octant orders, beside the raster-neutral cost (each piece once).
//   npx tsx docs/results/split/scripts/merge-runs-estimate.mts OUT.jsonl SCENE...
import { appendFileSync, readFileSync } from 'node:fs';
import { basename } from 'node:path';
import type { Mesh } from '../../../../src/core/mesh';
import { buildFixedOrders } from '../../../../src/core/orders';
import { singleModelScene } from '../../../../src/core/scenes/default-scene';
import { prepareMesh } from '../../../../src/core/split/index';
import { loadModelFile } from '../../../../src/io/load';
import { loadScene } from '../../../../src/io/scenes';

const [out, ...scenes] = process.argv.slice(2);

function area(m: Mesh, t: number): number {
  const p = m.positions, i = m.indices;
  const a = i[t * 3] * 3, b = i[t * 3 + 1] * 3, c = i[t * 3 + 2] * 3;
  const ux = p[b] - p[a], uy = p[b + 1] - p[a + 1], uz = p[b + 2] - p[a + 2];
  const vx = p[c] - p[a], vy = p[c + 1] - p[a + 1], vz = p[c + 2] - p[a + 2];
  return 0.5 * Math.hypot(uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx);
}

for (const scene of scenes) {
  const sc = scene.endsWith('.obj')
    ? singleModelScene(await loadModelFile(basename(scene), readFileSync(scene).buffer as ArrayBuffer))
    : await loadScene(scene);
  const m = sc.objects[0].model.mesh;
  const { mesh: split, source } = prepareMesh(m, { mode: 'all' });
  if (split === m) continue;
  const T = m.indices.length / 3;
  let total = 0;
  const srcArea = new Float64Array(T);
  for (let t = 0; t < T; t++) total += (srcArea[t] = area(m, t));
  let neutral = 0;
  for (const s of source) neutral += srcArea[s];
  // The split mesh's own orders list pieces (the piece stream's orders are the same ranks).
  const orders = buildFixedOrders(split);
  const perOrder: number[] = [];
  for (const order of orders.triangleOrder) {
    let cost = 0;
    for (let r = 0; r < order.length; r++) {
      const s = source[order[r]];
      if (r > 0 && source[order[r - 1]] === s) continue; // still in the run: drawn with it
      cost += srcArea[s];
    }
    perOrder.push(cost / total);
  }
  const row = { scene, triangles: T, pieces: source.length, neutralCost: neutral / total, mergedMean: perOrder.reduce((a, b) => a + b, 0) / 8, mergedWorst: Math.max(...perOrder) };
  appendFileSync(out, JSON.stringify(row) + '\n');
  console.log(scene, `neutral ${row.neutralCost.toFixed(2)}x, runs merged: mean ${row.mergedMean.toFixed(2)}x, worst order ${row.mergedWorst.toFixed(2)}x`);
}
