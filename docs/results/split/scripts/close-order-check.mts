// Issue 17: how many close-layer bisections leave an unsplit facing layer definitely misordered
// (split/close-order-check.ts) that the key ordered right unsplit, per mesh; and what
// CloseLayerSettings.orderCheck then keeps. One round of the default rule, on the raw mesh.
//
//   npx tsx docs/results/split/scripts/close-order-check.mts SCENE [SCENE...]   (scene names or model files)
import { readFileSync } from 'node:fs';
import { basename } from 'node:path';
import { loadScene } from '../../../../src/io/scenes';
import { loadModelFile } from '../../../../src/io/load';
import { singleModelScene } from '../../../../src/core/scenes/default-scene';
import { defaultCloseMinEdge, splitCloseLayers } from '../../../../src/core/split/close-layers';
import { introducedMisorders } from '../../../../src/core/split/close-order-check';

for (const name of process.argv.slice(2)) {
  const scene = /\.(obj|stl|ply|glb|gltf)$/.test(name)
    ? singleModelScene(await loadModelFile(basename(name), readFileSync(name).buffer as ArrayBuffer))
    : await loadScene(name);
  for (const [k, o] of scene.objects.entries()) {
    const { positions: p, normals: n, indices: ix } = o.model.mesh;
    for (const partners of [false, true]) {
      const base = { factor: 4, minEdge: defaultCloseMinEdge(p, ix), maxRounds: 1, minFacing: 0.5, onlyAtRisk: true, splitPartners: partners };
      const plain = splitCloseLayers(p, n, ix, base);
      const bad = introducedMisorders(p, ix, plain.positions, plain.indices, plain.origin, 0.5);
      const t0 = Date.now();
      const checked = splitCloseLayers(p, n, ix, { ...base, orderCheck: 'reject' as const });
      const ms = Date.now() - t0;
      console.log(`${name}#${k}${partners ? ' partners' : ''}: ${ix.length / 3} tris; split ${plain.split}, of them misordering an unsplit layer ${bad.length / 2}; ` +
        `orderCheck: split ${checked.split}, flags cleared ${checked.rejected}, ${checked.indices.length / 3} tris (${ms} ms)`);
    }
  }
}
