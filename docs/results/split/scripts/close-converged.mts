// Issue 17 (a8t): after a close-layer config, how many triangles the close rule would still flag
// (factor 4 or 2.31, facing 0.5 or 0, riskOutside): whether the rounds or the factor stop the split.
//   npx tsx docs/results/split/scripts/close-converged.mts CONFIG...  (thin-shell)
import { loadScene } from '../../../../src/io/scenes';
import { prepareMesh } from '../../../../src/core/split/index';
import { flagCloseLayers } from '../../../../src/core/split/close-layers';
import { configOptions } from './neutral-configs.mts';
const scene = await loadScene('stress:thin-shell');
const m = scene.objects[0].model.mesh;
for (const cfg of process.argv.slice(2)) {
  const r = prepareMesh(m, configOptions(cfg)!);
  const o = r.mesh;
  for (const [f, fac, ro] of [[4, 0.5, false], [4, 0.5, true], [4, 0, true], [2.31, 0.5, true]] as const) {
    const q = flagCloseLayers(o.positions, o.indices, f, 0, fac, true, ro);
    console.log(cfg, `factor ${f} facing ${fac} riskOutside ${ro}: flagged ${q.flagged} of ${o.indices.length / 3}, safe ${q.safePairs}`);
  }
}
