// Issue 17 (x17f, z17r): CPU time of order repair, the fast path against the frozen reference
// (test/support/order-repair-reference.ts), on the same arrays in one process, and whether the
// keys are bit-identical. One line per object and family; with --no-reference the reference is
// skipped and the line gives the key-order build (buildMeshOrders, orders 'key') for scale and
// the process's peak resident memory (run one mesh per process for a clean peak).
//   npx tsx docs/results/split/scripts/repair-speed.mts [--family octant|outside] [--no-reference] [--staging PAIRS] SCENE|FILE.obj...
import { readFileSync } from 'node:fs';
import { basename } from 'node:path';
import { loadScene } from '../../../../src/io/scenes';
import { loadModelFile } from '../../../../src/io/load';
import { singleModelScene } from '../../../../src/core/scenes/default-scene';
import { buildMeshOrders } from '../../../../src/core/mesh-orders';
import { repairOctantKeys, repairOutsideKeys } from '../../../../src/core/order-repair';
import { weldByPosition } from '../../../../src/core/split/bvh';
import { referenceRepairOctantKeys, referenceRepairOutsideKeys } from '../../../../test/support/order-repair-reference';

const args = process.argv.slice(2);
const at = args.indexOf('--family');
const family = at >= 0 ? args.splice(at, 2)[1] : 'octant';
if (family !== 'octant' && family !== 'outside') throw new Error(`--family: octant or outside, not ${family}`);
const noRef = args.indexOf('--no-reference');
if (noRef >= 0) args.splice(noRef, 1);
// --staging N: OrderRepairOptions.rowStagingPairs (z17r; the fast path only).
const st = args.indexOf('--staging');
const rowStagingPairs = st >= 0 ? Number(args.splice(st, 2)[1]) : undefined;
const cpuMs = (): number => { const u = process.cpuUsage(); return (u.user + u.system) / 1000; };
const mib = (bytes: number): string => `${(bytes / 2 ** 20).toFixed(0)} MiB`;
for (const scene of args) {
  const s = scene.endsWith('.obj')
    ? singleModelScene(await loadModelFile(basename(scene), readFileSync(scene).buffer as ArrayBuffer))
    : await loadScene(scene);
  for (const [i, o] of s.objects.entries()) {
    const { positions: p, indices: ix } = o.model.mesh, T = ix.length / 3;
    const weld = weldByPosition(p);
    const rssBefore = process.memoryUsage().rss;
    const t0 = cpuMs();
    const fast = (family === 'octant' ? repairOctantKeys : repairOutsideKeys)(p, ix, rowStagingPairs === undefined ? { weld } : { weld, rowStagingPairs });
    const t1 = cpuMs();
    const head = `${scene}#${i} ${T} ${family} fast ${Math.round(t1 - t0)} ms (${((1000 * (t1 - t0)) / T).toFixed(1)} us/tri)`;
    if (noRef >= 0) {
      // Peak first (the key-order builds below allocate too), then the key orders for scale:
      // the same family alone, and buildMeshOrders' defaults (octant + outside orders as 'auto').
      const peak = process.resourceUsage().maxRSS * 1024;
      const k0 = cpuMs();
      buildMeshOrders(o.model.mesh, { outside: family === 'outside' ? 'all' : 'off' });
      const k1 = cpuMs();
      buildMeshOrders(o.model.mesh);
      const k2 = cpuMs();
      console.log(`${head}, key orders ${Math.round(k1 - k0)} ms (defaults: ${Math.round(k2 - k1)} ms), rss before ${mib(rssBefore)}, peak rss ${mib(peak)}, report ${JSON.stringify(fast.report)}`);
      continue;
    }
    const slow = (family === 'octant' ? referenceRepairOctantKeys : referenceRepairOutsideKeys)(p, ix, { weld });
    const t2 = cpuMs();
    const a = new Uint32Array(fast.keys.buffer), b = new Uint32Array(slow.keys.buffer);
    let differing = 0;
    for (let k = 0; k < a.length; k++) if (a[k] !== b[k]) differing++;
    const same = JSON.stringify({ ...fast.report, constraints: 0, neighbourEntries: 0 }) === JSON.stringify({ ...slow.report, constraints: 0, neighbourEntries: 0 });
    console.log(`${head} reference ${Math.round(t2 - t1)} ms, keys differing ${differing}, report ${same ? 'same' : 'DIFFERENT'}`);
  }
}
