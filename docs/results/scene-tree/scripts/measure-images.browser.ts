// Measurement behind docs/notes/issue-15.md (images against peel, fragments over none), not a test:
// copy to test/browser/NAME.browser.test.ts (fix the imports back to ../../src) and run it with vitest.
// A short run: MEASURE_SCENES=assembly MEASURE_VIEWS=4 MEASURE_ALPHAS=0.5 (defaults: both scenes, 8 views, alpha 0.5 and 1).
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
const scenes: Record<string, Scene> = {};
beforeAll(async () => {
  scenes.assembly = assemblyScene({ sponge: generateBuiltin('sponge'), sphere: generateBuiltin('sphere'), teapot: generateBuiltin('teapot'), bunny: generateBuiltin('bunny') });
  scenes.default = defaultScene({ sphere: generateBuiltin('sphere'), sponge: generateBuiltin('sponge'), teapot: generateBuiltin('teapot'), suzanne: await loadSuzanne() });
});
const render = (scene: string, view: ViewSpec, method: string, alpha: number, methodOptions?: MethodOptions): Promise<RenderResult> =>
  session().render({ method, ...(methodOptions ? { methodOptions } : {}), scene, view, width: 256, height: 256, alpha, background: 'dark', shading: 'position' } as RenderRequest);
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
const renderC = (scene: string, view: ViewSpec, method: string, methodOptions?: MethodOptions): Promise<RenderResult> =>
  session().render({ method, ...(methodOptions ? { methodOptions } : {}), scene, view, width: 256, height: 256, alpha: 0.5, background: 'dark', shading: 'count' } as RenderRequest);
const count = (r: RenderResult) => { const p = decodePixels(r.pixels); let n = 0, sat = 0; for (let i = 0; i < p.length; i += 4) { n += p[i]; if (p[i] === 255) sat++; } return [n, sat]; };
it('measure', { timeout: 900_000 }, async () => {
  const env = (globalThis as { process?: { env: Record<string, string | undefined> } }).process?.env ?? {};
  const nViews = Number(env.MEASURE_VIEWS ?? 8);
  const alphas = (env.MEASURE_ALPHAS ?? '0.5,1').split(',').map(Number);
  for (const scene of (env.MEASURE_SCENES ?? 'default,assembly').split(',')) {
    for (const [kind, views] of [] as Array<[string, ViewSpec[]]>) {
      let none = 0, sc = 0, ob = 0, sat = 0;
      for (const v of views) {
        const [a, s1] = count(await renderC(scene, v, 'none'));
        const [b, s2] = count(await renderC(scene, v, 'octosort', { scope: 'scene' }));
        const [c, s3] = count(await renderC(scene, v, 'octosort'));
        none += a; sc += b; ob += c; sat += s1 + s2 + s3;
      }
      console.log(`RESULT fragments ${scene} ${kind}: scene/none ${(sc / none).toFixed(4)} object/none ${(ob / none).toFixed(4)} saturated ${sat}`);
    }
    for (const alpha of alphas) for (const [kind, views] of [['test', testPathViews(8).slice(0, nViews)], ['inside', insideViews(scenes[scene], 8, 11).slice(0, nViews)]] as Array<[string, ViewSpec[]]>) {
      // scope=scene drawn raster-neutrally (the default) and re-tessellated, scope=object.
      const sum = { neutral: 0, one: 0, retess: 0, object: 0 }, worst = { neutral: 0, one: 0, retess: 0, object: 0 };
      let cc = 0;
      for (const v of views) {
        const t = await render(scene, v, 'peel', alpha);
        const runs = { neutral: { scope: 'scene' }, one: { scope: 'scene', cutSides: 'one' }, retess: { scope: 'scene', raster: 'retess' }, object: undefined } as const;
        let c = 0;
        for (const [name, opts] of Object.entries(runs) as Array<[keyof typeof sum, MethodOptions | undefined]>) {
          const [a, covered] = off(t, await render(scene, v, 'octosort', alpha, opts));
          sum[name] += a; c = covered; worst[name] = Math.max(worst[name], a / covered);
        }
        cc += c;
      }
      const f = (k: keyof typeof sum) => `${(100 * sum[k] / cc).toFixed(3)}% (${(100 * worst[k]).toFixed(2)}%)`;
      console.log(`RESULT image ${scene} ${kind} alpha ${alpha}: scene neutral ${f('neutral')}, scene neutral cutSides=one ${f('one')}, scene retess ${f('retess')}, object ${f('object')}`);
    }
  }
});
