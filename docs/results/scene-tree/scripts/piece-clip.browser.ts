// Measurement behind docs/notes/issue-15.md's pieceClip section (w15f), not a test: copy to
// test/browser/NAME.browser.test.ts (fix the imports back to ../../src) and run it with vitest.
// Per scene and view set: the counted fragment cost over `none` (count shading, ray test kept,
// piece test skipped: every fragment rasterised) of scope=scene raster=neutral without and with
// pieceClip, the coverage check (piece test kept: pixels whose count differs from none's), and
// the images against peel (256x256, position shading, % of covered pixels over 1/255).
// SIZE=512 renders at 512x512; IMAGES=0 measures the counts only.
import { beforeAll, it } from 'vitest';
import type { RenderRequest, RenderResult } from '../../../../app/render-api';
import type { Scene } from '../../../../src/core/scene';
import { generateBuiltin } from '../../../../src/core/scenes/builtins';
import { assemblyScene } from '../../../../src/core/scenes/assembly-scene';
import { defaultScene } from '../../../../src/core/scenes/default-scene';
import { loadSuzanne } from '../../../../src/io/suzanne';
import { insideViews, testPathViews, type ViewSpec } from '../../../../src/core/view';
import type { MethodOptions } from '../../../../src/methods/types';
import { decodePixels, useRenderPage } from '../../../../test/support/browser';
const { session } = useRenderPage();
const SIZE = Number(process.env.SIZE ?? 256);
const IMAGES = process.env.IMAGES !== '0';
const scenes: Record<string, Scene> = {};
beforeAll(async () => {
  scenes.assembly = assemblyScene({ sponge: generateBuiltin('sponge'), sphere: generateBuiltin('sphere'), teapot: generateBuiltin('teapot'), bunny: generateBuiltin('bunny') });
  scenes.default = defaultScene({ sphere: generateBuiltin('sphere'), sponge: generateBuiltin('sponge'), teapot: generateBuiltin('teapot'), suzanne: await loadSuzanne() });
});
const render = (scene: string, view: ViewSpec, method: string, alpha: number, shading: 'position' | 'count', methodOptions?: MethodOptions): Promise<RenderResult> =>
  session().render({ method, ...(methodOptions ? { methodOptions } : {}), scene, view, width: SIZE, height: SIZE, alpha, background: 'dark', shading } as RenderRequest);
function off(a: RenderResult, b: RenderResult): [number, number] {
  const pa = decodePixels(a.pixels), pb = decodePixels(b.pixels);
  let o = 0, c = 0;
  for (let i = 0; i < pa.length; i += 4) {
    if (!(pa[i] || pa[i + 1] || pa[i + 2] || pb[i] || pb[i + 1] || pb[i + 2])) continue;
    c++;
    if (Math.max(Math.abs(pa[i] - pb[i]), Math.abs(pa[i + 1] - pb[i + 1]), Math.abs(pa[i + 2] - pb[i + 2])) > 1) o++;
  }
  return [o, c];
}
const red = (r: RenderResult): Uint8Array => { const p = decodePixels(r.pixels); const out = new Uint8Array(p.length / 4); for (let i = 0; i < out.length; i++) out[i] = p[i * 4]; return out; };
const sum = (a: Uint8Array): number => a.reduce((n, x) => n + x, 0);
it('measure', { timeout: 900_000 }, async () => {
  const count = { scope: 'scene', countKeepsRayTest: true };
  for (const scene of ['default', 'assembly']) {
    for (const [kind, views] of [['test', testPathViews(8)], ['inside', insideViews(scenes[scene], 8, 11)]] as Array<[string, ViewSpec[]]>) {
      let none = 0, whole = 0, clipped = 0, coverageOff = 0, sat = 0;
      const img: Record<string, { off: number; cov: number; worst: number }> = {};
      for (const v of views) {
        const p = red(await render(scene, v, 'none', 1, 'count'));
        const a = red(await render(scene, v, 'octosort', 1, 'count', { ...count, countKeepsPieceTest: false }));
        const c = red(await render(scene, v, 'octosort', 1, 'count', { ...count, countKeepsPieceTest: false, pieceClip: true }));
        const k = red(await render(scene, v, 'octosort', 1, 'count', { ...count, pieceClip: true }));
        none += sum(p); whole += sum(a); clipped += sum(c);
        for (let i = 0; i < p.length; i++) { if (k[i] !== p[i]) coverageOff++; if (a[i] === 255) sat++; }
        for (const alpha of IMAGES ? [0.5, 1] : []) {
          const truth = await render(scene, v, 'peel', alpha, 'position');
          for (const [name, o] of [['neutral', { scope: 'scene' }], ['pieceClip', { scope: 'scene', pieceClip: true }]] as const) {
            const [n, cov] = off(truth, await render(scene, v, 'octosort', alpha, 'position', o));
            const e = (img[`${name} ${alpha}`] ??= { off: 0, cov: 0, worst: 0 });
            e.off += n; e.cov += cov; if (cov) e.worst = Math.max(e.worst, n / cov);
          }
        }
      }
      console.log(`COST ${scene} ${kind}: none ${none}, without ${(whole / none).toFixed(4)}x, pieceClip ${(clipped / none).toFixed(4)}x, coverage pixels off ${coverageOff}, saturated ${sat}`);
      for (const [k, e] of Object.entries(img)) console.log(`IMG ${scene} ${kind} ${k}: ${(100 * e.off / Math.max(1, e.cov)).toFixed(3)}% (worst ${(100 * e.worst).toFixed(2)}%)`);
    }
  }
});
