// Order repair on scope=scene (docs/notes/issue-15.md): the assembly's inside views on the GPU
// renderer (SwiftShader in headless Chromium) against peel, the cells' key orders against
// repaired ones, through `octosort quality` (runQuality), as gpu-quality.mts does per mesh.
//   npx tsx docs/results/split/scripts/scene-repair-quality.mts OUT SIZE VIEWS
import { appendFileSync, mkdirSync } from 'node:fs';
import { join } from 'node:path';
import { HeadlessSession } from '../../../../cli/headless';
import { runQuality } from '../../../../cli/quality';
import { sceneFields } from '../../../../cli/scene-arg';
import { parseMethodSpec } from '../../../../src/methods/method-spec';

const [out, size = '256', views = 'inside:8'] = process.argv.slice(2);
mkdirSync(out, { recursive: true });
const METHODS = ['octosort:scope=scene', 'octosort:scope=scene/orders=repaired'];
const session = await HeadlessSession.start();
await session.openRenderPage();
try {
  for (const alpha of [0.5, 1]) {
    const t0 = Date.now();
    const r = await runQuality({
      methods: METHODS.map(parseMethodSpec), truth: parseMethodSpec('peel'), scene: sceneFields('assembly'), views,
      width: Number(size), height: Number(size), alpha, background: 'dark', shading: 'position', strips: 0,
      out: join(out, 'runs'), prepare: 'none', cpuCheck: false,
    }, session);
    const row = { scene: 'assembly', alpha, views, renderer: r.renderer, s: (Date.now() - t0) / 1000, summary: r.summary.map((x) => ({ method: x.method, pctOver2: x.pctOver2, pctOver8: x.pctOver8, maxError: x.maxError, worstView: x.worstView })) };
    appendFileSync(join(out, 'quality.jsonl'), JSON.stringify(row) + '\n');
    console.log(JSON.stringify(row));
  }
} finally {
  await session.close();
}
