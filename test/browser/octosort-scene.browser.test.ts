// octosort:scope=scene on the GPU path (headless Chromium, SwiftShader, 256x256): the whole
// static scene in one kd-tree partition matches peel (the exact GPU truth) on the assembly and
// the default scene, from outside and inside, at alpha 0.5 and 1; scope=object (objects by
// centre) is measurably wrong on the assembly.
import { beforeAll, describe, expect, it } from 'vitest';
import type { RenderRequest, RenderResult } from '../../app/render-api';
import type { Scene } from '../../src/core/scene';
import { generateBuiltin } from '../../src/core/scenes/builtins';
import { assemblyScene } from '../../src/core/scenes/assembly-scene';
import { formatViewSpec, insideViews, testPathViews, type ViewSpec } from '../../src/core/view';
import type { MethodOptions } from '../../src/methods/types';
import { coveredPixels, decodePixels, useRenderPage } from '../support/browser';

const { session } = useRenderPage();
const SIZE = 256;
let assembly: Scene;

beforeAll(() => {
  assembly = assemblyScene({ sponge: generateBuiltin('sponge'), sphere: generateBuiltin('sphere'), teapot: generateBuiltin('teapot'), bunny: generateBuiltin('bunny') });
});

function render(scene: string, view: ViewSpec, method: string, alpha: number, methodOptions?: MethodOptions): Promise<RenderResult> {
  const req: RenderRequest = {
    method, ...(methodOptions ? { methodOptions } : {}), scene, view, width: SIZE, height: SIZE, alpha, background: 'dark', shading: 'position',
  };
  if (method !== 'peel') return session().render(req);
  // Peel (the truth) keeps no state between requests: one image per request, rendered once in
  // this file (the assembly's Test-path view 5 at alpha 0.5 is the truth of two tests). The
  // octosort requests are never reused: their counters say which trees exist so far.
  const key = JSON.stringify(req);
  let truth = peelTruths.get(key);
  if (!truth) {
    truth = session().render(req);
    peelTruths.set(key, truth);
    truth.catch(() => peelTruths.delete(key));
  }
  return truth;
}
const peelTruths = new Map<string, Promise<RenderResult>>();

/** Covered pixels (lit in either image) and those whose largest RGB difference exceeds 1/255. */
function diff(a: RenderResult, b: RenderResult): { covered: number; off: number } {
  const pa = decodePixels(a.pixels), pb = decodePixels(b.pixels);
  let covered = 0, off = 0;
  for (let i = 0; i < pa.length; i += 4) {
    if (!(pa[i] || pa[i + 1] || pa[i + 2] || pb[i] || pb[i + 1] || pb[i + 2])) continue;
    covered++;
    if (Math.max(Math.abs(pa[i] - pb[i]), Math.abs(pa[i + 1] - pb[i + 1]), Math.abs(pa[i + 2] - pb[i + 2])) > 1) off++;
  }
  return { covered, off };
}

/**
 * scope=scene against peel on a scene's views, held at the levels measured (docs/notes/issue-15.md).
 * The target is 1/255 on >= 99.9% of covered pixels; measured over 8 Test-path views at
 * alpha 0.5 with the cut scene drawn raster-neutrally (the default) it is 0.007% (default scene;
 * scope=object 0.005%) and 0.062% (assembly, worst view 0.10%) of pixels over 1/255; drawn
 * re-tessellated (raster=retess: cut vertices snap to the rasteriser's grid on their own) 0.039%
 * and 0.094%. Hence 0.2% from outside here, 2% from inside (see below). With `objectWorse`,
 * scope=object must be at least 10x worse at alpha 0.5 on those views.
 */
async function checkScene(scene: string, outside: ViewSpec[], inside: ViewSpec[], objectWorse: boolean): Promise<Map<string, RenderResult>> {
  // The scope=scene frames by view and alpha, for the caller's own counter checks on them.
  const frames = new Map<string, RenderResult>();
  for (const [kind, views] of [['outside', outside], ['inside', inside]] as const) {
    for (const view of views) {
      for (const alpha of [0.5, 1]) {
        const truth = await render(scene, view, 'peel', alpha);
        const result = await render(scene, view, 'octosort', alpha, { scope: 'scene' });
        frames.set(frameKey(view, alpha), result);
        const d = diff(truth, result);
        const label = `${scene} ${kind} ${formatViewSpec(view)} alpha ${alpha}: ${d.off}/${d.covered} off`;
        expect(coveredPixels(truth), label).toBeGreaterThan(1000);
        // From inside, the 99.9% is NOT met on every view (docs/notes/issue-15.md): what
        // is left is the cells' centroid orders misordering large triangles of different parts
        // close to the camera (0-1.7% of pixels over 1/255 on the assembly's inside views, the
        // same with the outside orders off and with the long-edge/close-layer split on). The
        // bound holds the measured level so a regression shows.
        expect(d.off / d.covered, label).toBeLessThanOrEqual(kind === 'outside' ? 0.002 : 0.02);
        expect(result.info.counters.extra).toMatchObject({ scope: 'scene', multiDraw: true, clip: 'distance' });
        if (kind === 'outside') expect(result.info.counters.extra).toMatchObject({ clippedCells: 0 });
        if (objectWorse && alpha === 0.5) {
          const o = diff(truth, await render(scene, view, 'octosort', alpha));
          expect(o.off, `${label}; scope=object ${o.off} off`).toBeGreaterThan(10 * Math.max(1, d.off));
          expect(o.off / o.covered, label).toBeGreaterThan(0.01);
        }
      }
    }
  }
  expect(session().errors).toEqual([]);
  return frames;
}
const frameKey = (view: ViewSpec, alpha: number): string => `${formatViewSpec(view)} alpha ${alpha}`;

describe('octosort:scope=scene', () => {
  it('assembly: matches peel from outside, holds the measured level from inside, scope=object far worse', async () => {
    // Inside the core sphere's box (1) and the rabbit's (3): views where scope=object is wrong.
    const inside = insideViews(assembly, 4, 3);
    const frames = await checkScene('assembly', [testPathViews(24)[5], testPathViews(24)[17]], [inside[1], inside[3]], true);
    // The camera's cell (and only cells near it) drawn clipped; cells behind the camera culled.
    // (checkScene's own frame of this request: both trees were built by then, as they are now.)
    const r = frames.get(frameKey(inside[3], 0.5))!;
    const extra = r.info.counters.extra as Record<string, number>;
    expect(extra.clippedCells).toBeGreaterThanOrEqual(1);
    expect(extra.clippedCells).toBeLessThan(extra.cellsDrawn);
    expect(extra.culledCells).toBeGreaterThan(0);
    // An outside view: every cell one plain range, all of them one multi-draw.
    // (Rendered again here: now with both trees built, the one cell still draws from outside.)
    expect((await render('assembly', testPathViews(24)[5], 'octosort', 0.5, { scope: 'scene' })).info.counters.drawCalls).toBe(1);
  });

  it('wholeOutside: from outside one whole-scene cell, fewer triangles and within the outside bound of peel; from inside the kd cells', async () => {
    // docs/notes/issue-15.md (x15a): the plane cuts are pure cost from outside the scene's box.
    const outside = testPathViews(24)[5], inside = insideViews(assembly, 4, 3)[3];
    const opts = { scope: 'scene', wholeOutside: 'one' };
    const truth = await render('assembly', outside, 'peel', 0.5);
    const whole = await render('assembly', outside, 'octosort', 0.5, opts);
    const cells = await render('assembly', outside, 'octosort', 0.5, { scope: 'scene', wholeOutside: 'off' });
    // The default is the one-cell tree (raster=neutral: 'one').
    expect((await render('assembly', outside, 'octosort', 0.5, { scope: 'scene' })).info.counters.triangles).toBe(whole.info.counters.triangles);
    // Each tree is built on the first frame that needs it: from outside only the one cell so far,
    // and wholeOutside=off never builds it.
    expect(whole.info.counters.extra).toMatchObject({ scope: 'scene', wholeCell: true, cells: 1, clippedCells: 0, sceneTrees: 'whole' });
    expect(cells.info.counters.extra).toMatchObject({ wholeCell: false, sceneTrees: 'kd' });
    expect(whole.info.counters.triangles).toBeGreaterThan(0);
    expect(whole.info.counters.triangles).toBeLessThan(cells.info.counters.triangles);
    const d = diff(truth, whole), dc = diff(truth, cells);
    console.log(`[scene wholeOutside] assembly Test path 5: triangles ${whole.info.counters.triangles} (kd cells ${cells.info.counters.triangles}); ` +
      `off peel ${d.off}/${d.covered} (kd cells ${dc.off}/${dc.covered})`);
    expect(d.off / d.covered).toBeLessThanOrEqual(0.002);
    const r = await render('assembly', inside, 'octosort', 0.5, opts);
    // The camera inside: the kd tree built now, beside the one cell.
    expect(r.info.counters.extra).toMatchObject({ wholeCell: false, sceneTrees: 'kd+whole' });
    expect((r.info.counters.extra as Record<string, number>).cells).toBeGreaterThan(1);
    // The kd tree built late draws what the kd tree of wholeOutside=off draws, pixel for pixel.
    const cellsInside = await render('assembly', inside, 'octosort', 0.5, { scope: 'scene', wholeOutside: 'off' });
    expect(diff(cellsInside, r).off).toBe(0);
    expect(r.pixels).toBe(cellsInside.pixels);
    expect(r.info.counters.triangles).toBe(cellsInside.info.counters.triangles);
    // Back outside: the one cell again (not rebuilt), the same image as its first frame.
    const again = await render('assembly', outside, 'octosort', 0.5, opts);
    expect(again.info.counters.extra).toMatchObject({ wholeCell: true, cells: 1, sceneTrees: 'kd+whole' });
    expect(again.pixels).toBe(whole.pixels);
    expect(again.info.methodBytes).toBeGreaterThan(whole.info.methodBytes);
    expect(session().errors).toEqual([]);
  });

  // After the wholeOutside test, not before: the method of { scope: 'scene' } then moves to the
  // default scene only once the assembly's tests are done, so the assembly's trees stay held by
  // a method (the page-wide tree cache holds them weakly) for the wholeOutside test's methods,
  // and the default scene's trees stay held for the count tests below: each tree built once.
  it('default scene: matches peel from outside, holds the measured level from inside the sphere', async () => {
    await checkScene('default', [testPathViews(24)[9]], [{ kind: 'look', eye: [-2.0, 0.1, 2.3], target: [-1.2, -0.2, 1.5] }], false);
  });

  it('rejects a bad option with a clear message', async () => {
    await expect(render('assembly', testPathViews(24)[5], 'octosort', 0.5, { scope: 'world' })).rejects.toThrow(/scope=world/);
  });
});

describe('octosort:scope=scene drawn raster-neutrally: fragment counts equal the uncut scene\'s', () => {
  // Count shading (each fragment adds 1/255 to red), ray test kept in count mode, so every
  // pixel counts `none`'s fragments exactly when the cut scene covers what the uncut one
  // covers. raster=neutral draws each piece of the plane and intersection cuts as its source
  // triangle with the piece test; raster=retess (the cut mesh as it is) must differ somewhere
  // at the same views (its cut vertices snap on their own where cut edges reach a contour).
  async function counts(scene: string, view: ViewSpec, method: string, methodOptions: MethodOptions): Promise<Uint8Array> {
    const r = await session().render({ scene, view, width: SIZE, height: SIZE, alpha: 1, background: 'dark', shading: 'count', method, methodOptions });
    const p = decodePixels(r.pixels);
    const red = new Uint8Array(SIZE * SIZE);
    for (let i = 0; i < red.length; i++) red[i] = p[i * 4];
    return red;
  }
  const differing = (a: Uint8Array, b: Uint8Array): number => a.reduce((n, x, i) => n + (x !== b[i] ? 1 : 0), 0);

  for (const [scene, views] of [
    ['default', (): ViewSpec[] => [testPathViews(24)[9], { kind: 'look', eye: [-2.0, 0.1, 2.3], target: [-1.2, -0.2, 1.5] }]],
    ['assembly', (): ViewSpec[] => [testPathViews(24)[5]]],
  ] as const) {
    it(`${scene}: raster=neutral counts none's fragments pixel for pixel, raster=retess does not`, async () => {
      let retessDiffers = 0, covered = 0;
      for (const view of views()) {
        // The kd cells' plane cuts (wholeOutside=off), where retess differs; the default's one-cell
        // tree from outside is counted in the pieceClip test below (its neutral counts equal none's).
        const opts = { scope: 'scene', countKeepsRayTest: true, wholeOutside: 'off' };
        const plain = await counts(scene, view, 'none', {});
        const neutral = await counts(scene, view, 'octosort', opts);
        const retess = await counts(scene, view, 'octosort', { ...opts, raster: 'retess' });
        for (const c of plain) if (c) covered++;
        expect(plain.reduce((m, c) => Math.max(m, c), 0)).toBeLessThan(255);
        expect(differing(plain, neutral), `${scene} ${formatViewSpec(view)}`).toBe(0);
        retessDiffers += differing(plain, retess);
      }
      expect(covered).toBeGreaterThan(1000);
      expect(retessDiffers).toBeGreaterThan(0);
      expect(session().errors).toEqual([]);
    });
  }

  // pieceClip (the default): each source clipped to its piece plus a band of pieceClipMarginPx (clip distances
  // 3..5), the piece test deciding in the band. Images: count shading equals `none`'s pixel for
  // pixel (coverage unchanged). Cost: count shading with the piece test skipped
  // (countKeepsPieceTest=false) counts every fragment rasterised; its excess over `none`
  // must shrink to under half (measured over these views at 256x256, SwiftShader: default
  // 1.113x -> 1.013x, assembly 1.518x -> 1.033x with the old 0.25 px band, less at the default
  // 1/16 px; docs/notes/issue-15.md and issue-17.md have more views).
  for (const [scene, views] of [
    ['default', (): ViewSpec[] => [testPathViews(24)[9], { kind: 'look', eye: [-2.0, 0.1, 2.3], target: [-1.2, -0.2, 1.5] }]],
    ['assembly', (): ViewSpec[] => [testPathViews(24)[5], insideViews(assembly, 4, 3)[3]]],
  ] as const) {
    it(`${scene}: pieceClip counts none's fragments pixel for pixel and rasterises far fewer`, async () => {
      let none = 0, whole = 0, clipped = 0, below = 0;
      const sum = (a: Uint8Array): number => a.reduce((n, x) => n + x, 0);
      for (const view of views()) {
        const opts = { scope: 'scene', countKeepsRayTest: true };
        const plain = await counts(scene, view, 'none', {});
        const kept = await counts(scene, view, 'octosort', opts);
        expect(differing(plain, kept), `${scene} ${formatViewSpec(view)}`).toBe(0);
        // Without clip distances (clip=discard: the path of a context without the extension) the piece test alone: the same counts.
        expect(differing(plain, await counts(scene, view, 'octosort', { ...opts, clip: 'discard' })), `${scene} ${formatViewSpec(view)} fallback`).toBe(0);
        const all = await counts(scene, view, 'octosort', { ...opts, countKeepsPieceTest: false, pieceClip: false });
        // pieceClip is the default.
        const clip = await counts(scene, view, 'octosort', { ...opts, countKeepsPieceTest: false });
        // The counts with pieceClip never saturate (every pixel's count is exact); without it
        // the cross-part split's pieces (the default: many pieces of one source, each
        // rasterising the whole source) can reach 255 on the assembly, which only makes
        // `whole` a lower bound and the comparison below stricter.
        expect(clip.reduce((m, c) => Math.max(m, c), 0)).toBeLessThan(255);
        for (let i = 0; i < plain.length; i++) if (clip[i] < plain[i]) below++;
        none += sum(plain);
        whole += sum(all);
        clipped += sum(clip);
      }
      const cost = `${scene}: without pieceClip ${(whole / none).toFixed(3)}x none, with ${(clipped / none).toFixed(3)}x`;
      // Without the clip every piece rasterises its whole source (fails if uSkipPieceTest is not applied: equal sums).
      expect(whole, cost).toBeGreaterThan(1.04 * none);
      expect(below, cost).toBe(0);
      expect(clipped - none, cost).toBeLessThan((whole - none) / 2);
      expect(session().errors).toEqual([]);
    });
  }
});
