// Triangle growth and split time of prepare=all per close-layer setting (issue 17's retuning of
// the close-layer split for raster-neutral drawing), every object of each scene.
//   npx tsx docs/results/split/scripts/close-growth.mts CONFIG[,CONFIG...] SCENE...
//     CONFIG  as neutral-configs.mts (all, noclose, close:F:M:R[:C[:P[:Q[:G[:O]]]]]); not none
//     SCENE   a scene name as loadScene takes it, or a model file (.obj, ...)
import { readFileSync } from 'node:fs';
import { basename } from 'node:path';
import { loadScene } from '../../../../src/io/scenes';
import { loadModelFile } from '../../../../src/io/load';
import { singleModelScene } from '../../../../src/core/scenes/default-scene';
import { prepareMesh, type PrepareMeshOptions } from '../../../../src/core/split/index';
import { configOptions } from './neutral-configs.mts';

const [configsS, ...scenes] = process.argv.slice(2);
function options(cfg: string): PrepareMeshOptions {
  const o = configOptions(cfg);
  if (!o) throw new Error('close-growth: config none has no growth to measure');
  return o;
}
for (const name of scenes) {
  const scene = /\.(obj|stl|ply|glb|gltf)$/.test(name)
    ? singleModelScene(await loadModelFile(basename(name), readFileSync(name).buffer as ArrayBuffer))
    : await loadScene(name);
  const cells: string[] = [];
  let tin = 0;
  for (const o of scene.objects) tin += o.model.mesh.indices.length / 3;
  for (const cfg of configsS.split(',')) {
    let tout = 0, ms = 0, closeMs = 0;
    for (const o of scene.objects) {
      const r = prepareMesh(o.model.mesh, options(cfg));
      tout += r.mesh.indices.length / 3; ms += r.report.ms; closeMs += r.report.closeMs;
    }
    cells.push(`${cfg} x${(tout / tin).toFixed(4)} (${Math.round(ms)} ms, close ${Math.round(closeMs)} ms)`);
  }
  console.log(`${basename(name)} ${tin} | ${cells.join(' | ')}`);
}
