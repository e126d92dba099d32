// Stop-gap agreement measurement (issue 14 targets): WebGPU abuffer against WebGL2 peel and
// WebGPU octosort against WebGL2 octosort, per scene, on outside (Test path) and inside views.
//   npx tsx bench/webgpu-agreement.ts [SIZE] [SCENE ...]    e.g. 256x256 default teapot ../shared/models/stanford-bunny.obj
import type { RenderRequest, RenderResult } from '../app/render-api';
import type { OctosortWebGpuApi } from '../app/webgpu-api';
import { HeadlessSession } from '../cli/headless';
import { sceneFields } from '../cli/scene-arg';
import { insideViews, testPathViews } from '../src/core/view';

const [size = '256x256', ...scenesArg] = process.argv.slice(2);
const scenes = scenesArg.length ? scenesArg : ['default'];
const [width, height] = size.split('x').map(Number);

function agreement(a: RenderResult, b: RenderResult) {
  const pa = Buffer.from(a.pixels, 'base64'), pb = Buffer.from(b.pixels, 'base64');
  let covered = 0, coveredWithin = 0, within = 0, exact = 0;
  for (let i = 0; i < pa.length; i += 4) {
    let d = 0, bg = true;
    for (let k = 0; k < 3; k++) {
      d = Math.max(d, Math.abs(pa[i + k] - pb[i + k]));
      if (pa[i + k] || pb[i + k]) bg = false;
    }
    if (d <= 1) within++;
    if (d === 0) exact++;
    if (!bg) {
      covered++;
      if (d <= 1) coveredWithin++;
    }
  }
  const n = pa.length / 4;
  return { within: within / n, exact: exact / n, covered, coveredWithin: coveredWithin / covered };
}

const session = await HeadlessSession.start();
try {
  await session.openRenderPage();
  const gpuPage = await session.openExtraPage('/webgpu.html');
  const gpu = (r: RenderRequest) => gpuPage.evaluate((q) => (window as unknown as { octosortWebGpu: OctosortWebGpuApi }).octosortWebGpu.render(q), r);
  for (const scene of scenes) {
    const fields = sceneFields(scene);
    const d = await session.describeScene(fields);
    const views = [...testPathViews(3), ...insideViews({ objects: d.objects.map((o) => ({ modelMatrix: new Float32Array(o.modelMatrix) })) }, 3, 1)];
    for (const [wgMethod, glMethod] of [['abuffer', 'peel'], ['octosort', 'octosort']]) {
      let worst = 1, worstCovered = 1, counterMismatch = 0, empty = 0;
      for (const view of views) {
        const req: RenderRequest = { method: wgMethod, ...fields, view, width, height, alpha: 0.5, background: 'dark', shading: 'position' };
        const wg = await gpu(req);
        const gl = await session.render({ ...req, method: glMethod });
        const a = agreement(gl, wg);
        if (process.env.DEBUG) console.log(JSON.stringify(view), a, gl.info.counters.extra, wg.info.counters.extra);
        worst = Math.min(worst, a.within);
        if (a.covered > 0) worstCovered = Math.min(worstCovered, a.coveredWithin);
        else empty++;
        if (wgMethod === 'octosort' && (wg.info.counters.passes !== gl.info.counters.passes || wg.info.counters.triangles !== gl.info.counters.triangles)) counterMismatch++;
        if (wgMethod === 'abuffer' && wg.info.counters.extra?.layers !== gl.info.counters.extra?.layers) counterMismatch++;
      }
      console.log(`${scene.padEnd(12)} ${wgMethod} vs ${glMethod}: worst of ${views.length} views within 1/255: ${(worst * 100).toFixed(3)}% of pixels, ${(worstCovered * 100).toFixed(3)}% of covered; counter mismatches ${counterMismatch}; views showing nothing ${empty}`);
    }
  }
} finally {
  await session.close();
}
