// Issue 17's GPU measurement: prepare=none against prepare=all (raster-neutral, the default,
// and re-tessellated) on the GPU renderer (SwiftShader in headless Chromium), against peel of
// the UNSPLIT mesh, per scene, alpha and view set, through the project's `octosort quality`
// (runQuality) in one browser session. Also the split's triangle growth and its raster-neutral
// fragment cost (area-weighted: sum over pieces of the source's area / the unsplit mesh's area,
// the fragments rasterised per frame relative to an unsplit draw of the same view, on average).
//   [METHODS=m1,m2] [VIEWSETS='8|inside:8|edges'] [GROWTH_OUTSIDE=1] \
//     npx tsx docs/results/split/scripts/gpu-quality.mts OUT SIZE VIEWS SCENE...
// VIEWSETS replaces the view sets (default VIEWS and inside:VIEWS); `edges` is 8 orbit views at
// the Test path's distance whose cameras lie in edge regions of a box that fills the scene
// (yaw 45+90k at pitch 0; yaw 0, 90, 180, 270 at pitch +-40), where an outside order is drawn.
// GROWTH_OUTSIDE=1 also measures the growth with riskOutsideOrders.
// e.g. OUT=/tmp/q 512 8 teapot stress:thin-shell ../shared/models/cow.obj
// BACKEND=webgpu renders the methods with WebGPU (`octosort quality --backend webgpu`; the
// truth stays WebGL2 peel of the unsplit mesh) and adds, per scene, WebGPU
// octosort:prepare=all against WebGL2's (--truth webgl:octosort:prepare=all) at alpha 0.5 on
// the Test path (agreement.jsonl).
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
import { fitDistance } from '../../../../src/core/view';
import { readFileSync } from 'node:fs';
import type { Mesh } from '../../../../src/core/mesh';

const [out, size, views, ...scenes] = process.argv.slice(2);
mkdirSync(out, { recursive: true });
const n = Number(size);
// METHODS (comma-separated method specs) replaces the default list, e.g. to compare order repair:
// METHODS=octosort,octosort:orders=repaired,octosort:prepare=all,octosort:prepare=all/orders=repaired
const METHODS = process.env.METHODS?.split(',') ?? ['octosort', 'octosort:prepare=all', 'octosort:prepare=all/raster=retess'];
const backend = process.env.BACKEND === 'webgpu' ? 'webgpu' : 'webgl';

function area(m: Mesh, t: number): number {
  const p = m.positions, i = m.indices;
  const a = i[t * 3] * 3, b = i[t * 3 + 1] * 3, c = i[t * 3 + 2] * 3;
  const ux = p[b] - p[a], uy = p[b + 1] - p[a + 1], uz = p[b + 2] - p[a + 2];
  const vx = p[c] - p[a], vy = p[c + 1] - p[a + 1], vz = p[c + 2] - p[a + 2];
  return 0.5 * Math.hypot(uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx);
}

async function growth(scene: string, riskOutsideOrders = false): Promise<{ tin: number; tout: number; cost: number; ms: number; radius: number }> {
  const s = scene.endsWith('.obj')
    ? singleModelScene(await loadModelFile(basename(scene), readFileSync(scene).buffer as ArrayBuffer))
    : await loadScene(scene);
  let tin = 0, tout = 0, src = 0, drawn = 0, ms = 0;
  for (const o of s.objects) {
    const p = prepareForOrdering(o.model, 'all', { riskOutsideOrders });
    ms += p.split?.ms ?? 0;
    const m = o.model.mesh, T = m.indices.length / 3;
    tin += T; tout += p.mesh.indices.length / 3;
    // This object's area (an unsplit object is drawn once; until w17m this added the running
    // total, which overstated the default scene's cost as 1.27x: it is 1.08x).
    let a = 0;
    for (let t = 0; t < T; t++) a += area(m, t);
    src += a;
    if (!p.pieces) { drawn += a; continue; }
    for (const st of p.pieces.source) drawn += area(m, st);
  }
  return { tin, tout, cost: drawn / src, ms, radius: s.radius };
}

const session = await HeadlessSession.start();
await session.openRenderPage();
try {
  for (const scene of scenes) {
    const g = await growth(scene);
    appendFileSync(join(out, 'growth.jsonl'), JSON.stringify({ scene, ...g }) + '\n');
    if (process.env.GROWTH_OUTSIDE === '1') appendFileSync(join(out, 'growth.jsonl'), JSON.stringify({ scene, riskOutsideOrders: true, ...(await growth(scene, true)) }) + '\n');
    const d = fitDistance(g.radius);
    const edges = [45, 135, 225, 315].map((y) => `orbit:${y},0,${d}`).concat([[0, 40], [90, -40], [180, 40], [270, -40]].map(([y, p]) => `orbit:${y},${p},${d}`)).join(';');
    const sets = process.env.VIEWSETS?.split('|') ?? [views, `inside:${views}`];
    for (const alpha of [1, 0.5]) {
      for (const set of sets) {
        const v = set === 'edges' ? edges : set;
        const t0 = Date.now();
        const r = await runQuality({
          methods: METHODS.map(parseMethodSpec), truth: parseMethodSpec('peel'), scene: sceneFields(scene), views: v,
          width: n, height: n, alpha, background: 'dark', shading: 'position', strips: 0,
          out: join(out, 'runs'), prepare: 'none', cpuCheck: false, backend, truthBackend: 'webgl',
        }, session);
        const row = { scene, alpha, views: set, backend, renderer: r.renderer, methodRenderer: r.methodRenderer, s: (Date.now() - t0) / 1000, summary: r.summary.map((x) => ({ method: x.method, pctOver2: x.pctOver2, pctOver8: x.pctOver8, maxError: x.maxError })) };
        appendFileSync(join(out, 'quality.jsonl'), JSON.stringify(row) + '\n');
        console.log(scene, alpha, set, row.s.toFixed(0) + 's', row.summary.map((x) => `${x.method} ${x.pctOver2.toFixed(4)}`).join(' | '));
      }
    }
    if (backend === 'webgpu') {
      const r = await runQuality({
        methods: [parseMethodSpec('octosort:prepare=all')], truth: parseMethodSpec('octosort:prepare=all'), scene: sceneFields(scene), views,
        width: n, height: n, alpha: 0.5, background: 'dark', shading: 'position', strips: 0,
        out: join(out, 'runs'), prepare: 'none', cpuCheck: false, backend, truthBackend: 'webgl',
      }, session);
      const x = r.summary[0];
      const row = { scene, alpha: 0.5, views, truth: r.truth, methodRenderer: r.methodRenderer, pctOver1: x.pctOver1, pctOver2: x.pctOver2, maxError: x.maxError, sameWorkViews: x.sameWorkViews };
      appendFileSync(join(out, 'agreement.jsonl'), JSON.stringify(row) + '\n');
      console.log(scene, 'webgpu vs webgl octosort:prepare=all', JSON.stringify(row));
    }
  }
} finally {
  await session.close();
}
