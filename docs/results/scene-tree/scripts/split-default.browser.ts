// Measurement behind docs/notes/issue-15.md ("The split by default (z15r)"), not a test:
// scope=scene's new default (the cross-part split preset, 2 rounds, cells of half the leaf
// size, wholeOutside=one) beside the previous default (scenePartRounds=0: wholeOutside=one,
// no split) and 3 rounds (scenePartRounds=3), same run, against peel. Per scene: 8 Test-path
// views (testPathViews(8)) and INSIDE (default 16) inside views insideViews(scene, INSIDE, 11),
// whose first 8 are the notes' inside views; position shading, % of covered pixels over 1/255
// (RESULT lines: all inside views; RESULT8: the first 8), worst view; fragments of the new
// default (count shading, ray test kept, piece test skipped) over `none`'s, coverage check.
// Copy to test/browser/NAME.browser.test.ts (fix the imports back to ../../src, ../support) and
// run it with vitest; SIZE=512 for 512x512 (default 256), SCENES=assembly to run one scene,
// COUNTS=0 for the images only, IMAGES=0 for the fragments only, COUNT_RUNS=split2,split3 (default) the runs counted, RUNS=before,split3 the image runs.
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
const counts = process.env.COUNTS !== '0';
const scenes: Record<string, Scene> = {};
beforeAll(async () => {
  scenes.assembly = assemblyScene({ sponge: generateBuiltin('sponge'), sphere: generateBuiltin('sphere'), teapot: generateBuiltin('teapot'), bunny: generateBuiltin('bunny') });
  scenes.default = defaultScene({ sphere: generateBuiltin('sphere'), sponge: generateBuiltin('sponge'), teapot: generateBuiltin('teapot'), suzanne: await loadSuzanne() });
});
const render = (scene: string, view: ViewSpec, method: string, alpha: number, shading: 'position' | 'count', methodOptions?: MethodOptions): Promise<RenderResult> =>
  session().render({ method, ...(methodOptions ? { methodOptions } : {}), scene, view, width: size, height: size, alpha, background: 'dark', shading } as RenderRequest);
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
/** Count shading writes the fragment count into red (saturating at 255). */
const red = (r: RenderResult): Uint8Array => { const p = decodePixels(r.pixels); const out = new Uint8Array(p.length / 4); for (let i = 0; i < out.length; i++) out[i] = p[i * 4]; return out; };
const total = (a: Uint8Array): number => a.reduce((n, x) => n + x, 0);

it('measure', { timeout: 1_800_000 }, async () => {
  const runs: Record<string, { method: string; options: MethodOptions }> = {
    before: { method: 'octosort', options: { scope: 'scene', scenePartRounds: 0 } },
    split2: { method: 'octosort', options: { scope: 'scene' } },
    split3: { method: 'octosort', options: { scope: 'scene', scenePartRounds: 3 } },
  };
  // RUNS=before,split3: only those image runs.
  for (const k of Object.keys(runs)) if (process.env.RUNS && !process.env.RUNS.split(',').includes(k)) delete runs[k];
  const countRuns = (process.env.COUNT_RUNS ?? 'split2,split3').split(',');
  const images = process.env.IMAGES !== '0';
  const inside = Number(process.env.INSIDE ?? 16);
  for (const scene of (process.env.SCENES ?? 'assembly,default').split(',')) {
    for (const [kind, views] of [['test', testPathViews(8)], ['inside', insideViews(scenes[scene], inside, 11)]] as Array<[string, ViewSpec[]]>) {
      const img: Record<string, { off: number; cov: number; worst: number; worstView: number }> = {};
      const img8: Record<string, { off: number; cov: number; worst: number }> = {};
      // Triangles the frames submitted (alpha 0.5 renders) and how many drew the whole cell.
      const tris: Record<string, { triangles: number; wholeCell: number }> = {};
      const frag: Record<string, { all: number; coverageOff: number; saturated: number }> = {};
      let none = 0;
      for (const [vi, v] of views.entries()) {
        for (const alpha of images ? [0.5, 1] : []) {
          const truth = await render(scene, v, 'peel', alpha, 'position');
          const perView: string[] = [];
          for (const [name, r] of Object.entries(runs)) {
            const result = await render(scene, v, r.method, alpha, 'position', r.options);
            const [n, cov] = off(truth, result);
            if (alpha === 0.5) {
              const t = (tris[name] ??= { triangles: 0, wholeCell: 0 });
              t.triangles += result.info.counters.triangles;
              if (result.info.counters.extra?.wholeCell === true) t.wholeCell++;
            }
            const e = (img[`${name} ${alpha}`] ??= { off: 0, cov: 0, worst: 0, worstView: -1 });
            e.off += n; e.cov += cov;
            const share = cov ? n / cov : 0;
            if (share > e.worst) { e.worst = share; e.worstView = vi; }
            if (vi < 8) { const e8 = (img8[`${name} ${alpha}`] ??= { off: 0, cov: 0, worst: 0 }); e8.off += n; e8.cov += cov; e8.worst = Math.max(e8.worst, share); }
            perView.push(`${name} ${(100 * share).toFixed(3)}% (${n}/${cov})`);
          }
          console.log(`VIEW ${size}x${size} ${scene} ${kind} ${vi} alpha ${alpha}: ${perView.join(', ')}`);
        }
        if (!counts) continue;
        const p = red(await render(scene, v, 'none', 1, 'count'));
        none += total(p);
        for (const name of countRuns) {
          const count = { ...runs[name].options, countKeepsRayTest: true };
          const all = red(await render(scene, v, 'octosort', 1, 'count', { ...count, countKeepsPieceTest: false }));
          const kept = red(await render(scene, v, 'octosort', 1, 'count', count));
          const f = (frag[name] ??= { all: 0, coverageOff: 0, saturated: 0 });
          f.all += total(all);
          for (let i = 0; i < p.length; i++) { if (kept[i] !== p[i]) f.coverageOff++; if (all[i] === 255) f.saturated++; }
        }
      }
      for (const [k, e] of Object.entries(img)) console.log(`RESULT ${size}x${size} ${scene} ${kind} ${k}: ${(100 * e.off / Math.max(1, e.cov)).toFixed(3)}% (worst ${(100 * e.worst).toFixed(2)}%, view ${e.worstView})`);
      for (const [k, e] of Object.entries(img8)) console.log(`RESULT8 ${size}x${size} ${scene} ${kind} ${k}: ${(100 * e.off / Math.max(1, e.cov)).toFixed(3)}% (worst ${(100 * e.worst).toFixed(2)}%)`);
      for (const [k, t] of Object.entries(tris)) console.log(`TRIS ${scene} ${kind} ${k}: mean ${Math.round(t.triangles / views.length)} triangles submitted, whole cell in ${t.wholeCell}/${views.length} views`);
      for (const [k, f] of Object.entries(frag)) console.log(`COST ${size}x${size} ${scene} ${kind} ${k}: none ${none}, fragments ${(f.all / Math.max(1, none)).toFixed(4)}x, coverage pixels off ${f.coverageOff}, saturated ${f.saturated}`);
    }
  }
});
