// Issue 17 (x17f): CPU time of order repair, the fast path against the frozen reference
// (test/support/order-repair-reference.ts), on the same arrays in one process, and whether the
// keys are bit-identical. One line per object and family.
//   npx tsx docs/results/split/scripts/repair-speed.mts [--family octant|outside] SCENE|FILE.obj...
import { readFileSync } from 'node:fs';
import { basename } from 'node:path';
import { loadScene } from '../../../../src/io/scenes';
import { loadModelFile } from '../../../../src/io/load';
import { singleModelScene } from '../../../../src/core/scenes/default-scene';
import { repairOctantKeys, repairOutsideKeys } from '../../../../src/core/order-repair';
import { weldByPosition } from '../../../../src/core/split/bvh';
import { referenceRepairOctantKeys, referenceRepairOutsideKeys } from '../../../../test/support/order-repair-reference';

const args = process.argv.slice(2);
const at = args.indexOf('--family');
const family = at >= 0 ? args.splice(at, 2)[1] : 'octant';
if (family !== 'octant' && family !== 'outside') throw new Error(`--family: octant or outside, not ${family}`);
const cpuMs = (): number => { const u = process.cpuUsage(); return (u.user + u.system) / 1000; };
for (const scene of args) {
  const s = scene.endsWith('.obj')
    ? singleModelScene(await loadModelFile(basename(scene), readFileSync(scene).buffer as ArrayBuffer))
    : await loadScene(scene);
  for (const [i, o] of s.objects.entries()) {
    const { positions: p, indices: ix } = o.model.mesh, T = ix.length / 3;
    const weld = weldByPosition(p);
    const t0 = cpuMs();
    const fast = (family === 'octant' ? repairOctantKeys : repairOutsideKeys)(p, ix, { weld });
    const t1 = cpuMs();
    const slow = (family === 'octant' ? referenceRepairOctantKeys : referenceRepairOutsideKeys)(p, ix, { weld });
    const t2 = cpuMs();
    const a = new Uint32Array(fast.keys.buffer), b = new Uint32Array(slow.keys.buffer);
    let differing = 0;
    for (let k = 0; k < a.length; k++) if (a[k] !== b[k]) differing++;
    const same = JSON.stringify({ ...fast.report, constraints: 0 }) === JSON.stringify({ ...slow.report, constraints: 0 });
    console.log(`${scene}#${i} ${T} ${family} fast ${Math.round(t1 - t0)} ms (${((1000 * (t1 - t0)) / T).toFixed(1)} us/tri) reference ${Math.round(t2 - t1)} ms, keys differing ${differing}, report ${same ? 'same' : 'DIFFERENT'}`);
  }
}
