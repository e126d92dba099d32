// Split time with and without the outside orders in the risk test (issue 17, w17m), one core,
// alternating the two settings so load on a shared machine hits both alike; median of RUNS.
//   npx tsx docs/results/split/scripts/risk-outside-speed.mts RUNS SCENE...
import { readFileSync } from 'node:fs';
import { basename } from 'node:path';
import { prepareMesh } from '../../../../src/core/split/index';
import { singleModelScene } from '../../../../src/core/scenes/default-scene';
import { loadModelFile } from '../../../../src/io/load';
import { loadScene } from '../../../../src/io/scenes';

const [runs, ...scenes] = process.argv.slice(2);
for (const scene of scenes) {
  const s = scene.endsWith('.obj')
    ? singleModelScene(await loadModelFile(basename(scene), readFileSync(scene).buffer as ArrayBuffer))
    : await loadScene(scene);
  const mesh = s.objects[0].model.mesh;
  prepareMesh(mesh, { mode: 'all' }); // warm-up (JIT)
  const t: Record<'octant' | 'outside', number[]> = { octant: [], outside: [] };
  const out: Record<string, number> = {};
  for (let i = 0; i < Number(runs); i++) {
    for (const k of ['octant', 'outside'] as const) {
      const r = prepareMesh(mesh, { mode: 'all', riskOutsideOrders: k === 'outside' }).report;
      t[k].push(r.ms);
      out[k] = r.trianglesOut;
    }
  }
  const med = (a: number[]) => a.sort((x, y) => x - y)[Math.floor(a.length / 2)];
  console.log(JSON.stringify({ scene, triangles: mesh.indices.length / 3, octant: { out: out.octant, ms: Math.round(med(t.octant)) }, outside: { out: out.outside, ms: Math.round(med(t.outside)) } }));
}
