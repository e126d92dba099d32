// Issue 15/17: one view's count-shading pixels that differ from WebGL2 `none`'s, for WebGPU and
// WebGL2 `none`, octosort:prepare=all with pieceClip (the default) and with the piece test
// alone (pieceClip=false), ray test kept. To tell a pixel webgpu-piece-clip.mts finds "off"
// apart: the clip's, the piece test's, or the backend's.
//   npx tsx docs/results/split/scripts/webgpu-piece-clip-diag.mts SCENE VIEW_INDEX SIZE
// VIEW_INDEX into testPathViews(8) then insideViews(scene, 8), as webgpu-piece-clip.mts.
import type { RenderRequest, RenderResult } from '../../../../app/render-api';
import type { OctosortWebGpuApi } from '../../../../app/webgpu-api';
import { HeadlessSession } from '../../../../cli/headless';
import { sceneFields } from '../../../../cli/scene-arg';
import { insideViews, testPathViews, type ViewSpec } from '../../../../src/core/view';

const [scene, viewIndex, size] = process.argv.slice(2);
const n = Number(size);
const session = await HeadlessSession.start();
await session.openRenderPage();
const page = await session.openExtraPage('/webgpu.html');
type Win = { octosortWebGpu: OctosortWebGpuApi };
const gpu = (req: RenderRequest): Promise<RenderResult> => page.evaluate((r) => (window as unknown as Win).octosortWebGpu.render(r), req);
try {
  const fields = sceneFields(scene);
  const desc = await session.describeScene(fields);
  const views: ViewSpec[] = [...testPathViews(8), ...insideViews({ objects: desc.objects.map((x) => ({ modelMatrix: new Float32Array(x.modelMatrix) })) }, 8)];
  const view = views[Number(viewIndex)];
  const red = (r: RenderResult) => {
    const px = new Uint8Array(Buffer.from(r.pixels, 'base64'));
    return Uint8Array.from({ length: n * n }, (_, i) => px[i * 4]);
  };
  const base = { ...fields, view, width: n, height: n, alpha: 1, background: 'dark' as const, shading: 'count' as const };
  const kinds: Record<string, Pick<RenderRequest, 'method' | 'methodOptions' | 'prepare'>> = {
    none: { method: 'none', methodOptions: {} },
    clip: { method: 'octosort', methodOptions: { countKeepsRayTest: true }, prepare: 'all' },
    test: { method: 'octosort', methodOptions: { countKeepsRayTest: true, pieceClip: false }, prepare: 'all' },
  };
  const out: Record<string, Uint8Array> = {};
  for (const [k, r] of Object.entries(kinds)) {
    out[`webgpu ${k}`] = red(await gpu({ ...base, ...r }));
    out[`webgl2 ${k}`] = red(await session.render({ ...base, ...r }));
  }
  const truth = out['webgl2 none'];
  for (const k of Object.keys(out)) {
    const d: string[] = [];
    for (let i = 0; i < n * n; i++) if (out[k][i] !== truth[i]) d.push(`(${i % n},${Math.floor(i / n)}) ${truth[i]}->${out[k][i]}`);
    console.log(`${k}: ${d.length} pixels differ from webgl2 none`, d.slice(0, 6).join(' '));
  }
} finally {
  await session.close();
}
