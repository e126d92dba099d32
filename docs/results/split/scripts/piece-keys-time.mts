// Issue 17 (a8v): what pieceKeys 'chosen' adds to prepare=all: the choice's time (its own clock,
// SplitReport.pieceKeys.ms) beside the split's, and the triangle count (it must add none).
//   npx tsx docs/results/split/scripts/piece-keys-time.mts SCENE|MODEL-FILE...
import { readFileSync } from 'node:fs';
import { basename } from 'node:path';
import { loadScene } from '../../../../src/io/scenes';
import { loadModelFile } from '../../../../src/io/load';
import { singleModelScene } from '../../../../src/core/scenes/default-scene';
import { prepareMesh } from '../../../../src/core/split/index';

for (const arg of process.argv.slice(2)) {
  const scene = /\.(obj|stl|ply|glb|gltf)$/.test(arg)
    ? singleModelScene(await loadModelFile(basename(arg), readFileSync(arg).buffer as ArrayBuffer))
    : await loadScene(arg);
  let tin = 0, own = 0, chosen = 0, splitMs = 0, keyMs = 0, inherited = 0, sets = 0, lines = 0;
  for (const o of scene.objects) {
    const m = o.model.mesh;
    tin += m.indices.length / 3;
    const a = prepareMesh(m, { mode: 'all' });
    const b = prepareMesh(m, { mode: 'all', pieceKeys: 'chosen' });
    own += a.mesh.indices.length / 3; chosen += b.mesh.indices.length / 3; splitMs += a.report.ms;
    const k = b.report.pieceKeys;
    if (k) { keyMs += k.ms; inherited += k.inherited; sets += 22 * k.splitSources; lines += k.lines; }
  }
  console.log(`${arg}: ${tin} triangles -> ${own} (own keys) / ${chosen} (chosen keys), growth x${(own / tin).toFixed(4)} / x${(chosen / tin).toFixed(4)}; ` +
    `split ${splitMs.toFixed(0)} ms, choice +${keyMs.toFixed(0)} ms (${lines} lines, ${inherited}/${sets} (source, key set) inherited)`);
}
