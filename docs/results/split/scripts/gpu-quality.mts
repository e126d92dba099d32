// Issue 17's GPU measurement: prepare=none against prepare=all (raster-neutral, the default,
// and re-tessellated) on the GPU renderer (SwiftShader in headless Chromium), against peel of
// the UNSPLIT mesh, per scene, alpha and view set, through the project's `octosort quality`
// (runQuality) in one browser session. Also the split's triangle growth and its raster-neutral
// fragment cost (area-weighted: sum over pieces of the source's area / the unsplit mesh's area,
// the fragments rasterised per frame relative to an unsplit draw of the same view, on average).
//   npx tsx docs/results/split/scripts/gpu-quality.mts OUT SIZE VIEWS SCENE...
// e.g. OUT=/tmp/q 512 8 teapot stress:thin-shell ../shared/models/cow.obj
import { appendFileSync, mkdirSync } from 'node:fs';
import { basename, join } from 'node:path';
import { HeadlessSession } from '../../../../cli/headless';
import { runQuality } from '../../../../cli/quality';
import { sceneFields } from '../../../../cli/scene-arg';
import { prepareForOrdering } from '../../../../src/core/prepared-model';
import { loadScene } from '../../../../src/io/scenes';
import { loadModelFile } from '../../../../src/io/load';
import { singleModelScene } from '../../../../src/core/scenes/default-scene';
import { parseMethodSpec } from '../../../../src/methods/method-spec';
import { readFileSync } from 'node:fs';
import type { Mesh } from '../../../../src/core/mesh';

const [out, size, views, ...scenes] = process.argv.slice(2);
mkdirSync(out, { recursive: true });
const n = Number(size);
// METHODS (comma-separated method specs) replaces the default list, e.g. to compare order repair:
// METHODS=octosort,octosort:orders=repaired,octosort:prepare=all,octosort:prepare=all/orders=repaired
const METHODS = process.env.METHODS ? process.env.METHODS.split(',') : ['octosort', 'octosort:prepare=all', 'octosort:prepare=all/raster=retess'];

function area(m: Mesh, t: number): number {
  const p = m.positions, i = m.indices;
  const a = i[t * 3] * 3, b = i[t * 3 + 1] * 3, c = i[t * 3 + 2] * 3;
  const ux = p[b] - p[a], uy = p[b + 1] - p[a + 1], uz = p[b + 2] - p[a + 2];
  const vx = p[c] - p[a], vy = p[c + 1] - p[a + 1], vz = p[c + 2] - p[a + 2];
  return 0.5 * Math.hypot(uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx);
}

async function growth(scene: string): Promise<{ tin: number; tout: number; cost: number }> {
  const s = scene.endsWith('.obj')
    ? singleModelScene(await loadModelFile(basename(scene), readFileSync(scene).buffer as ArrayBuffer))
    : await loadScene(scene);
  let tin = 0, tout = 0, src = 0, drawn = 0;
  for (const o of s.objects) {
    const p = prepareForOrdering(o.model, 'all');
    const m = o.model.mesh, T = m.indices.length / 3;
    tin += T; tout += p.mesh.indices.length / 3;
    for (let t = 0; t < T; t++) src += area(m, t);
    if (!p.pieces) { drawn += src; continue; }
    for (const st of p.pieces.source) drawn += area(m, st);
  }
  return { tin, tout, cost: drawn / src };
}

const session = await HeadlessSession.start();
await session.openRenderPage();
try {
  for (const scene of scenes) {
    const g = await growth(scene);
    appendFileSync(join(out, 'growth.jsonl'), JSON.stringify({ scene, ...g }) + '\n');
    for (const alpha of [1, 0.5]) {
      for (const v of [views, `inside:${views}`]) {
        const t0 = Date.now();
        const r = await runQuality({
          methods: METHODS.map(parseMethodSpec), truth: parseMethodSpec('peel'), scene: sceneFields(scene), views: v,
          width: n, height: n, alpha, background: 'dark', shading: 'position', strips: 0,
          out: join(out, 'runs'), prepare: 'none', cpuCheck: false,
        }, session);
        const row = { scene, alpha, views: v, renderer: r.renderer, s: (Date.now() - t0) / 1000, summary: r.summary.map((x) => ({ method: x.method, pctOver2: x.pctOver2, pctOver8: x.pctOver8, maxError: x.maxError })) };
        appendFileSync(join(out, 'quality.jsonl'), JSON.stringify(row) + '\n');
        console.log(scene, alpha, v, row.s.toFixed(0) + 's', row.summary.map((x) => `${x.method} ${x.pctOver2.toFixed(4)}`).join(' | '));
      }
    }
  }
} finally {
  await session.close();
}
