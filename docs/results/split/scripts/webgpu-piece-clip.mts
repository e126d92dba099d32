// Issue 15/17: option pieceClip on WebGPU, the fragments rasterised over `none`, before (the
// piece test alone, pieceClip=false) and after (pieceClip, the default 1/16-px band). Count
// shading (every fragment adds 1/255 to red) on the WebGPU page (webgpu.html, SwiftShader's
// WebGPU adapter in headless Chromium), per view:
//   none    WebGPU `none` on the unsplit mesh (scope=object) or scene: the reference count
//   before  octosort prepare=all (scope=scene: the scene's pieces) with pieceClip=false and
//           the piece test skipped (countKeepsPieceTest=false): every fragment rasterised
//   after   the same with pieceClip (the default)
//   kept    pieceClip with the piece test on: pixels whose count differs from none's ("off")
// The ray test is kept in count shading (countKeepsRayTest), so octant passes do not overlap.
//   npx tsx docs/results/split/scripts/webgpu-piece-clip.mts OUT.jsonl SIZE VIEWS SCENE...
// SCOPE=scene (env): octosort:scope=scene (wholeOutside as by default) instead of prepare=all;
// OPTIONS='{"wholeOutside":"off"}' (env, JSON): more method options for every octosort kind.
import { appendFileSync } from 'node:fs';
import type { RenderRequest, RenderResult } from '../../../../app/render-api';
import type { OctosortWebGpuApi } from '../../../../app/webgpu-api';
import { HeadlessSession } from '../../../../cli/headless';
import { sceneFields } from '../../../../cli/scene-arg';
import { insideViews, testPathViews, type ViewSpec } from '../../../../src/core/view';

const [out, size, nViews, ...scenes] = process.argv.slice(2);
const n = Number(size);
const scope = process.env.SCOPE === 'scene' ? 'scene' : 'object';
const extraOptions = JSON.parse(process.env.OPTIONS ?? '{}') as Record<string, unknown>;

const session = await HeadlessSession.start();
await session.openRenderPage();
const page = await session.openExtraPage('/webgpu.html');
type Win = { octosortWebGpu: OctosortWebGpuApi };
const render = (req: RenderRequest): Promise<RenderResult> => page.evaluate((r) => (window as unknown as Win).octosortWebGpu.render(r), req);
try {
  for (const scene of scenes) {
    const t0 = Date.now();
    const fields = sceneFields(scene);
    const desc = await session.describeScene(fields);
    const views: ViewSpec[] = [
      ...testPathViews(Number(nViews)),
      ...insideViews({ objects: desc.objects.map((x) => ({ modelMatrix: new Float32Array(x.modelMatrix) })) }, Number(nViews)),
    ];
    const base = scope === 'scene' ? { method: 'octosort', methodOptions: { scope: 'scene', countKeepsRayTest: true, ...extraOptions } } : { method: 'octosort', methodOptions: { countKeepsRayTest: true, ...extraOptions }, prepare: 'all' as const };
    const kinds: Record<string, Pick<RenderRequest, 'method' | 'methodOptions' | 'prepare'>> = {
      none: { method: 'none', methodOptions: {} },
      before: { ...base, methodOptions: { ...base.methodOptions, countKeepsPieceTest: false, pieceClip: false } },
      after: { ...base, methodOptions: { ...base.methodOptions, countKeepsPieceTest: false } },
      kept: base,
    };
    const sums: Record<string, number> = { none: 0, before: 0, after: 0, kept: 0 };
    const perView: Array<Record<string, number>> = [];
    let saturated = 0, off = 0, renderer = '', pieceClip: unknown = null;
    for (const view of views) {
      const reds: Record<string, Uint8Array> = {};
      const row: Record<string, number> = {};
      for (const [k, r] of Object.entries(kinds)) {
        const res = await render({ ...fields, ...r, view, width: n, height: n, alpha: 1, background: 'dark', shading: 'count' });
        renderer = res.info.renderer;
        if (k === 'after') pieceClip = res.info.counters.extra?.pieceClip;
        const px = new Uint8Array(Buffer.from(res.pixels, 'base64'));
        const red = new Uint8Array(n * n);
        let s = 0;
        for (let i = 0; i < red.length; i++) {
          red[i] = px[i * 4];
          s += red[i];
          if (red[i] === 255) saturated++;
        }
        sums[k] += s;
        row[k] = s;
        reds[k] = red;
      }
      let viewOff = 0;
      for (let i = 0; i < n * n; i++) if (reds.kept[i] !== reds.none[i]) viewOff++;
      off += viewOff;
      perView.push({ ...row, off: viewOff });
    }
    const result = {
      scene, scope, options: extraOptions, size: n, views: views.length, renderer, pieceClip, fragments: sums, saturated, off,
      beforeOverNone: sums.before / sums.none, afterOverNone: sums.after / sums.none, perView, seconds: (Date.now() - t0) / 1000,
    };
    appendFileSync(out, JSON.stringify(result) + '\n');
    console.log(scene, scope, `before ${result.beforeOverNone.toFixed(4)}x`, `after ${result.afterOverNone.toFixed(4)}x`, `off ${off}`, `sat ${saturated}`, `pieceClip ${String(pieceClip)}`, `${result.seconds}s`);
  }
  if (session.errors.length) throw new Error(session.errors.join('\n'));
} finally {
  await session.close();
}
