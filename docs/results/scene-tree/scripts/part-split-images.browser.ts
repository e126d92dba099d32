// Measurement behind docs/notes/issue-15.md ("The cross-part at-risk split"), not a test: images
// of scope=scene against peel with the cross-part split off (the default) and in two settings (below),
// 8 Test-path and 8 inside views (insideViews(scene, 8, 11)), alpha 0.5 and 1, position shading.
// Copy to test/browser/NAME.browser.test.ts (fix the imports back to ../../src, ../support) and
// run it with vitest; SIZE=512 in the environment for 512x512 (default 256).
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
const size = Number(process.env.SIZE ?? 256);
const scenes: Record<string, Scene> = {};
beforeAll(async () => {
  scenes.assembly = assemblyScene({ sponge: generateBuiltin('sponge'), sphere: generateBuiltin('sphere'), teapot: generateBuiltin('teapot'), bunny: generateBuiltin('bunny') });
  scenes.default = defaultScene({ sphere: generateBuiltin('sphere'), sponge: generateBuiltin('sponge'), teapot: generateBuiltin('teapot'), suzanne: await loadSuzanne() });
});
const render = (scene: string, view: ViewSpec, method: string, alpha: number, methodOptions?: MethodOptions): Promise<RenderResult> =>
  session().render({ method, ...(methodOptions ? { methodOptions } : {}), scene, view, width: size, height: size, alpha, background: 'dark', shading: 'position' } as RenderRequest);
/** Covered pixels (either image not black) and those with an RGB difference over 1/255. */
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
it('measure', { timeout: 1_800_000 }, async () => {
  // off (the default), cheap (3 rounds, only triangles over the median edge) and fine (the
  // preset PART_SPLIT_SETTINGS: 2 rounds down to a quarter of the median edge).
  const runs: Record<string, MethodOptions> = {
    off: { scope: 'scene', scenePartRounds: 0 }, cheap: { scope: 'scene', scenePartRounds: 3, scenePartMinEdge: 1 }, fine: { scope: 'scene', scenePartRounds: 2 },
  };
  // RUNS=off,fine: only those; SCENES=assembly, KINDS=inside likewise.
  if (process.env.RUNS) for (const k of Object.keys(runs)) if (!process.env.RUNS.split(',').includes(k)) delete runs[k];
  const kinds = (process.env.KINDS ?? 'test,inside').split(',');
  for (const scene of (process.env.SCENES ?? 'assembly,default').split(',')) {
    for (const [kind, views] of [['test', testPathViews(8)], ['inside', insideViews(scenes[scene], 8, 11)]] as Array<[string, ViewSpec[]]>) {
      for (const alpha of [0.5, 1]) {
        if (!kinds.includes(kind)) continue;
        const sum: Record<string, number> = {}, worst: Record<string, number> = {};
        for (const k of Object.keys(runs)) { sum[k] = 0; worst[k] = 0; }
        let cc = 0;
        for (const v of views) {
          const t = await render(scene, v, 'peel', alpha);
          let c = 0;
          for (const [name, opts] of Object.entries(runs)) {
            const [a, covered] = off(t, await render(scene, v, 'octosort', alpha, opts));
            sum[name] += a; c = covered; worst[name] = Math.max(worst[name], covered ? a / covered : 0);
          }
          cc += c;
        }
        const f = (k: string) => `${(100 * sum[k] / Math.max(1, cc)).toFixed(3)}% (worst ${(100 * worst[k]).toFixed(2)}%)`;
        console.log(`RESULT ${size}x${size} ${scene} ${kind} alpha ${alpha}: ${Object.keys(runs).map((k) => `${k} ${f(k)}`).join(', ')}`);
      }
    }
  }
});
