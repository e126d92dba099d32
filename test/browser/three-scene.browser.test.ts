// octosort/three's OctosortScene (scene scope) in headless Chromium (SwiftShader), three r187,
// 256x256: the built-in assembly as a THREE.Group of 4 meshes drawn as ONE scene-scale
// octosort object matches the project's WebGL2 octosort:scope=scene with either raster
// (neutral, the default of both, and retess; one tree for both), and is far closer to it
// than octosort per mesh (three ordering the meshes by their centres) from inside the housing.
import { describe, expect, it } from 'vitest';
import type { RenderResult } from '../../app/render-api';
import type { SceneCheckRequest, SceneCheckResult, ThreePageApi } from '../../app/three-api';
import type { RgbaImage } from '../../src/core/image';
import { coverageMask } from '../../src/core/metrics';
import { assemblyScene } from '../../src/core/scenes/assembly-scene';
import { generateBuiltin } from '../../src/core/scenes/builtins';
import { insideViews, testPathViews, type ViewSpec } from '../../src/core/view';
import { decodePixels, useRenderPage, useThreePage } from '../support/browser';

const { session } = useRenderPage();
const { page: threePage } = useThreePage(session);
const SIZE = 256;
const ALPHA = 0.5;

const sceneCheck = (r: SceneCheckRequest) => threePage().evaluate((req) => (window as unknown as { octosortThree: ThreePageApi }).octosortThree.sceneCheck(req), r) as Promise<SceneCheckResult>;
const image = (b64: string): RgbaImage => ({ width: SIZE, height: SIZE, data: decodePixels(b64) }) as RgbaImage;

/** Share (0..1) of the covered pixels whose largest RGB difference exceeds 1/255. */
function shareOver(a: RgbaImage, b: RgbaImage): number {
  const mask = coverageMask([a, b], [0, 0, 0]);
  let n = 0, over = 0;
  for (let p = 0; p < mask.length; p++) {
    if (!mask[p]) continue;
    n++;
    let worst = 0;
    for (let c = 0; c < 3; c++) worst = Math.max(worst, Math.abs(a.data[p * 4 + c] - b.data[p * 4 + c]));
    if (worst > 1) over++;
  }
  expect(n).toBeGreaterThan(1000);
  return over / n;
}

async function project(view: ViewSpec, method = 'octosort', raster: 'neutral' | 'retess' = 'neutral'): Promise<RgbaImage> {
  const r: RenderResult = await session().render({ method, ...(method === 'octosort' ? { methodOptions: { scope: 'scene', wholeOutside: 'off', ...(raster === 'retess' ? { raster } : {}) } } : {}), scene: 'assembly', view, width: SIZE, height: SIZE, alpha: ALPHA, background: 'dark', shading: 'position' });
  return image(r.pixels);
}

describe('octosort/three: OctosortScene', () => {
  const assembly = assemblyScene({ sponge: generateBuiltin('sponge'), sphere: generateBuiltin('sphere'), teapot: generateBuiltin('teapot'), bunny: generateBuiltin('bunny') });
  // Outside (Test path), and inside the housing in the core sphere's box: scope=object is wrong there.
  const views: ViewSpec[] = [testPathViews(24)[5], insideViews(assembly, 4, 3)[1]];

  it('the assembly as one scene object equals the project\'s scope=scene (raster neutral and retess); per-mesh octosort is far worse from inside', async () => {
    const scene = await sceneCheck({ scene: 'assembly', mode: 'scene', views, size: SIZE, alpha: ALPHA, rasters: ['neutral', 'retess'], wholeOutside: 'off' });
    const retess = scene.rasterShots.retess!;
    expect(scene.rasterShots.neutral).toEqual(scene.shots);
    // pieceClip is on by default (SwiftShader has the extension), and off gives the same image, pixel for pixel.
    expect(scene.pieceClip).toBe(true);
    const unclipped = await sceneCheck({ scene: 'assembly', mode: 'scene', views, size: SIZE, alpha: ALPHA, pieceClip: false, wholeOutside: 'off' });
    expect(unclipped.pieceClip).toBe(false);
    for (const [i, shot] of unclipped.shots.entries()) expect(shot.pixels === scene.shots[i].pixels, `pieceClip off, view ${i}`).toBe(true);
    const objects = await sceneCheck({ scene: 'assembly', mode: 'objects', views, size: SIZE, alpha: ALPHA });
    const figures: string[] = [];
    for (const [i, view] of views.entries()) {
      const truth = await project(view);
      const s = shareOver(truth, image(scene.shots[i].pixels));
      const o = shareOver(truth, image(objects.shots[i].pixels));
      // Against the exact truth (peel), the adapter holds the project's own level (0.2% outside, 2% inside: octosort-scene.browser.test.ts).
      const peel = await project(view, 'peel');
      const sp = shareOver(peel, image(scene.shots[i].pixels)), op = shareOver(peel, image(objects.shots[i].pixels));
      // raster=retess: the cut triangles as they are, against the project's raster=retess.
      const truthRetess = await project(view, 'octosort', 'retess');
      const r = shareOver(truthRetess, image(retess[i].pixels));
      const nr = shareOver(truth, truthRetess);
      figures.push(`view ${i}: scene ${(100 * s).toFixed(4)}% (retess ${(100 * r).toFixed(4)}%; the project's neutral vs retess ${(100 * nr).toFixed(4)}%), per mesh ${(100 * o).toFixed(3)}% off the project's scope=scene; against peel scene ${(100 * sp).toFixed(3)}%, per mesh ${(100 * op).toFixed(3)}%, the project's ${(100 * shareOver(peel, truth)).toFixed(3)}%`);
      expect(sp, figures.at(-1)).toBeLessThanOrEqual(i === 0 ? 0.002 : 0.02);
      console.log(figures.at(-1));
      expect(s, figures.at(-1)).toBeLessThanOrEqual(0.001);
      expect(r, figures.at(-1)).toBeLessThanOrEqual(0.001);
      if (i === 1) {
        expect(o, figures.at(-1)).toBeGreaterThan(0.01);
        expect(o, figures.at(-1)).toBeGreaterThan(10 * Math.max(s, 1e-4));
      }
    }
    expect(scene.cells).toBeGreaterThan(1);
    // Outside: every cell one plain range, all in one multi-draw (plus three's own empty draw).
    expect(scene.shots[0].clippedCells).toBe(0);
    expect(scene.shots[0].calls).toBe(2);
    expect(scene.shots[0].triangles).toBe(scene.sceneTriangles);
    for (const [i, shot] of retess.entries()) expect({ ...shot, pixels: '' }, `retess view ${i}`).toEqual({ ...scene.shots[i], pixels: '' });
    // Inside: the camera's cell clipped, cells behind the camera culled.
    expect(scene.shots[1].clippedCells).toBeGreaterThanOrEqual(1);
    expect(scene.shots[1].cellsDrawn).toBeLessThan(scene.cells);
    // three's state as it expects it: no error, no clip distance left on, no element buffer left bound.
    expect(scene.glError).toBe(0);
    expect(scene.clipEnabled?.some(Boolean) ?? false).toBe(false);
    expect(scene.elementBufferAfter).toBe(false);
    // The meshes are hidden while the scene draws them, and given back by dispose().
    expect(scene.hiddenMeshes).toBe(4);
    expect(scene.visibleAfterDispose).toBe(4);
    expect(scene.childrenAfterDispose).toBe(4);
    expect(session().errors).toEqual([]);
  });

  it('wholeOutside=one: from outside the one-cell tree (one range) equals the project\'s wholeOutside image; from inside the kd cells', async () => {
    const whole = await sceneCheck({ scene: 'assembly', mode: 'scene', views, size: SIZE, alpha: ALPHA, wholeOutside: 'one' });
    const [out, ins] = whole.shots;
    // Outside: the whole cell, one plain range (one call) plus three's two empty draws (the kd object and the whole object).
    expect(out).toMatchObject({ wholeCell: true, cellsDrawn: 1, clippedCells: 0, calls: 3 });
    expect(out.triangles).toBeLessThan(whole.sceneTriangles);
    // Inside the housing: the kd cells, the camera's cell clipped.
    expect(ins.wholeCell).toBe(false);
    expect(ins.clippedCells).toBeGreaterThanOrEqual(1);
    const r: RenderResult = await session().render({ method: 'octosort', methodOptions: { scope: 'scene', wholeOutside: 'one' }, scene: 'assembly', view: views[0], width: SIZE, height: SIZE, alpha: ALPHA, background: 'dark', shading: 'position' });
    expect(r.info.counters.extra).toMatchObject({ wholeCell: true, cells: 1 });
    expect(r.info.counters.triangles).toBe(out.triangles);
    const s = shareOver(image(r.pixels), image(out.pixels));
    console.log(`three wholeOutside=one outside: ${out.triangles} triangles (kd tree ${whole.sceneTriangles}), ${(100 * s).toFixed(4)}% off the project's wholeOutside=one`);
    expect(s).toBeLessThanOrEqual(0.001);
    expect(whole.glError).toBe(0);
    expect(whole.visibleAfterDispose).toBe(4);
    expect(whole.childrenAfterDispose).toBe(4);
    expect(session().errors).toEqual([]);
  });

  it('the default material keeps each mesh\'s colour: opaque, it draws what three\'s depth test draws', async () => {
    const basic = await sceneCheck({ scene: 'assembly', mode: 'basic', views, size: SIZE, alpha: 1 });
    const opaque = await sceneCheck({ scene: 'assembly', mode: 'opaque', views, size: SIZE, alpha: 1 });
    for (const i of [0, 1]) {
      const s = shareOver(image(opaque.shots[i].pixels), image(basic.shots[i].pixels));
      console.log(`basic vs opaque view ${i}: ${(100 * s).toFixed(3)}%`);
      expect(s).toBeLessThan(0.01);
    }
    expect(basic.glError).toBe(0);
    expect(session().errors).toEqual([]);
  });
});
