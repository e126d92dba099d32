// Issue 17 (w17s): build time of order repair for the 8 octant orders and for the 18 outside
// orders, per scene (Node, one core), and what each repaired. One line per scene and family.
//   npx tsx docs/results/split/scripts/outside-repair-times.mts SCENE...
import { readFileSync } from 'node:fs';
import { basename } from 'node:path';
import { loadScene } from '../../../../src/io/scenes';
import { loadModelFile } from '../../../../src/io/load';
import { singleModelScene } from '../../../../src/core/scenes/default-scene';
import { repairOctantKeys, repairOutsideKeys } from '../../../../src/core/order-repair';
import { weldByPosition } from '../../../../src/core/split/bvh';

for (const scene of process.argv.slice(2)) {
  const s = scene.endsWith('.obj')
    ? singleModelScene(await loadModelFile(basename(scene), readFileSync(scene).buffer as ArrayBuffer))
    : await loadScene(scene);
  for (const o of s.objects) {
    const m = o.model.mesh, T = m.indices.length / 3;
    const weld = weldByPosition(m.positions);
    for (const [family, repair] of [['octant', repairOctantKeys], ['outside', repairOutsideKeys]] as const) {
      const t0 = performance.now();
      const r = repair(m.positions, m.indices, { weld });
      console.log(scene, T, family, Math.round(performance.now() - t0), 'ms', JSON.stringify(r.report));
    }
  }
}
