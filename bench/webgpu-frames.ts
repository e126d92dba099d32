// Stop-gap WebGPU frame timing (issue 14) until `octosort bench --backend webgpu` exists:
//   npx tsx bench/webgpu-frames.ts [SIZE] [FRAMES] [LOADS] [SCENE]    e.g. 512x512 20 1,10 sphere@100k
// Each method's median frame time on one scene (submit, then queue idle), with the
// ratio to WebGPU `none` measured in the same run (DESIGN.md, Measuring).
import type { RenderRequest } from '../app/render-api';
import type { FrameTiming, OctosortWebGpuApi } from '../app/webgpu-api';
import { HeadlessSession } from '../cli/headless';

const [size = '512x512', framesArg = '20', loadsArg = '1,10', scene = 'default'] = process.argv.slice(2);
const [width, height] = size.split('x').map(Number);
const frames = Number(framesArg);
const loads = loadsArg.split(',').map(Number);
const methods: Array<[string, RenderRequest['methodOptions']]> = [['none', {}], ['octosort', {}], ['gpusort', {}], ['gpusort', { batch: true }], ['abuffer', {}]];

const session = await HeadlessSession.start();
try {
  await session.openWebGpuPage();
  const st = await session.webGpuStatus();
  if (st.unavailable) throw new Error(st.unavailable);
  console.log(`WebGPU adapter: ${st.caps?.adapter}; ${size}, ${frames} frames (median), scene ${scene}, test:120 view`);
  for (const load of loads) {
    const rows: Array<[string, FrameTiming]> = [];
    for (const [method, methodOptions] of methods) {
      const req: RenderRequest = { method, methodOptions, scene, view: { kind: 'test', frame: 120 }, width, height, alpha: 0.5, background: 'dark', shading: 'lit', load };
      const t = await session.page.evaluate(([r, n]) => (window as unknown as { octosortWebGpu: OctosortWebGpuApi }).octosortWebGpu.timeFrames(r, n, 3), [req, frames] as const);
      rows.push([methodOptions?.batch ? `${method}:batch` : method, t]);
    }
    const unit = rows[0][1].medianMs;
    for (const [m, t] of rows) {
      console.log(`load ${load}  ${m.padEnd(14)} ${t.medianMs.toFixed(2).padStart(9)} ms  ${(t.medianMs / unit).toFixed(2).padStart(6)}x none   cpu ${t.medianCpuMs.toFixed(2)} ms  triangles ${t.counters.triangles}`);
    }
  }
  const sorted = await session.page.evaluate(
    (r) => (window as unknown as { octosortWebGpu: OctosortWebGpuApi }).octosortWebGpu.render(r),
    { method: 'gpusort', methodOptions: { timing: true }, scene, view: { kind: 'test', frame: 120 }, width, height, alpha: 0.5, background: 'dark', shading: 'lit' } as RenderRequest,
  );
  console.log(`gpusort sort alone (timestamp-query, every object, one frame): ${Number(sorted.info.counters.extra?.sortMs).toFixed(3)} ms`);
} finally {
  await session.close();
}
