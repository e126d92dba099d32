// octosort/three draws a split mesh raster-neutrally (headless Chromium, SwiftShader, three
// r187): with prepare=all in the adapter's worker, and for a prepare=all bake through the
// GLTFLoader plugin, each piece is drawn as its source triangle with octosort/webgl's piece
// test injected into three's own material. Count shading shows the coverage is the unsplit
// mesh's exactly (the re-tessellated drawing differs at the same views, so the test can
// fail), and the image is the project's WebGL2 octosort:prepare=all (raster-neutral).
import { describe, expect, it } from 'vitest';
import type { GltfCheckRequest, GltfCheckResult, ThreeRenderRequest, ThreeRenderResult } from '../../app/three-api';
import type { RenderResult } from '../../app/render-api';
import { coverageMask } from '../../src/core/metrics';
import type { RgbaImage } from '../../src/core/image';
import type { ViewSpec } from '../../src/core/view';
import { decodePixels, useRenderPage, useThreePage } from '../support/browser';

const { session } = useRenderPage();
const { page: threePage, call } = useThreePage(session);
const SIZE = 256;
const ALPHA = 0.5;

const renderThree = (r: ThreeRenderRequest) => call<ThreeRenderResult>((api, req: ThreeRenderRequest) => api.render(req), r);
const image = (b64: string): RgbaImage => ({ width: SIZE, height: SIZE, data: decodePixels(b64) }) as RgbaImage;

/** Share (0..1) of the covered pixels whose largest channel difference exceeds `limit`. */
function shareOver(a: RgbaImage, b: RgbaImage, mask: Uint8Array, limit: number): number {
  let n = 0, over = 0;
  for (let p = 0; p < mask.length; p++) {
    if (!mask[p]) continue;
    n++;
    let worst = 0;
    for (let c = 0; c < 3; c++) worst = Math.max(worst, Math.abs(a.data[p * 4 + c] - b.data[p * 4 + c]));
    if (worst > limit) over++;
  }
  expect(n).toBeGreaterThan(1000);
  return over / n;
}

/** Pixels whose red channel (the fragment count in count shading) differs. */
function countsDiffer(a: ThreeRenderResult, b: ThreeRenderResult): number {
  const x = decodePixels(a.pixels), y = decodePixels(b.pixels);
  let n = 0;
  for (let i = 0; i < x.length; i += 4) if (x[i] !== y[i]) n++;
  return n;
}

async function projectSplit(view: ViewSpec): Promise<RgbaImage> {
  const r: RenderResult = await session().render({ method: 'octosort', scene: 'teapot', prepare: 'all', view, width: SIZE, height: SIZE, alpha: ALPHA, background: 'dark', shading: 'position' });
  return image(r.pixels);
}

// The views of split-raster-neutral.browser.test.ts: two orbits (contours of the whole mesh,
// where split edges bend the silhouette when re-tessellated) and one inside the box.
const VIEWS: ViewSpec[] = [
  { kind: 'orbit', yaw: 30, pitch: 20, distance: 2.6 },
  { kind: 'orbit', yaw: 200, pitch: -35, distance: 2.4 },
  { kind: 'look', eye: [0.1, 0.05, 0.12], target: [1, 0.4, 0.3] },
];

describe('octosort/three draws a split raster-neutrally', () => {
  it("prepare=all in the adapter's worker: the unsplit mesh's fragment counts, the project's octosort:prepare=all image", async () => {
    const req = (view: ViewSpec, material: ThreeRenderRequest['material'], extra: Partial<ThreeRenderRequest> = {}): ThreeRenderRequest =>
      ({ scene: 'teapot', view, mode: 'octosort', material, width: SIZE, height: SIZE, alpha: material === 'count' ? 1 : ALPHA, ...extra });
    let retessDiffers = 0;
    for (const view of VIEWS) {
      const unsplit = await renderThree(req(view, 'count'));
      const neutral = await renderThree(req(view, 'count', { adapterPrepare: 'all' }));
      const retess = await renderThree(req(view, 'count', { adapterPrepare: 'all', raster: 'retess' }));
      expect([neutral.rasterNeutral, retess.rasterNeutral, unsplit.rasterNeutral]).toEqual([[true], [false], [false]]);
      expect(neutral.meshTriangles).toBeGreaterThan(unsplit.meshTriangles); // the teapot was split
      expect([neutral.glError, retess.glError]).toEqual([0, 0]);
      // pieceClip (the default) clipped the pieces, and left no clip distance on for three.
      expect(neutral.pieceClip).toEqual([true]);
      expect(neutral.clipEnabled).toEqual([false, false, false, false, false, false]);
      expect(countsDiffer(neutral, unsplit), JSON.stringify(view)).toBe(0);
      retessDiffers += countsDiffer(retess, unsplit);
    }
    // The re-tessellated mesh's new vertices snap on their own: some pixel counts change.
    expect(retessDiffers).toBeGreaterThan(0);

    for (const view of [VIEWS[0], VIEWS[2]]) {
      const ours = image((await renderThree(req(view, 'position', { adapterPrepare: 'all' }))).pixels);
      // Without pieceClip (the piece test alone, as without WEBGL_clip_cull_distance): the same image, pixel for pixel.
      const unclipped = await renderThree(req(view, 'position', { adapterPrepare: 'all', pieceClip: false }));
      expect(unclipped.pieceClip).toEqual([false]);
      expect(shareOver(ours, image(unclipped.pixels), coverageMask([ours], [0, 0, 0]), 0), `pieceClip off ${JSON.stringify(view)}`).toBe(0);
      const octo = await projectSplit(view);
      const mask = coverageMask([ours, octo], [0, 0, 0]);
      const any = shareOver(ours, octo, mask, 0), over = shareOver(ours, octo, mask, 1);
      console.log(`three prepare=all (raster-neutral) ${JSON.stringify(view)}: vs the project's octosort:prepare=all ${(100 * over).toFixed(4)}% of covered pixels over 1/255 (any difference ${(100 * any).toFixed(4)}%); re-tessellated count pixels differing from the unsplit mesh over 3 views: ${retessDiffers}`);
      expect(over).toBeLessThanOrEqual(0.0001);
    }
    expect(session().errors).toEqual([]);
  });

  it('a prepare=all bake through the GLTFLoader plugin: pieces from the file (no worker build), the project\'s octosort:prepare=all image', async () => {
    const views: ViewSpec[] = [VIEWS[0], VIEWS[2]];
    const r = await call<GltfCheckResult>((api, q: GltfCheckRequest) => api.gltfCheck(q), { corrupt: 'none', prepare: 'all', views, size: SIZE, alpha: ALPHA } satisfies GltfCheckRequest);
    expect(r.glError).toBe(0);
    expect(r.notices).toEqual([]);
    expect([r.octosortMeshes, r.fromFile, r.buildsByPlugin]).toEqual([1, 1, 0]);
    expect(r.pluginRasterNeutral).toEqual([true]);
    // pieceClip by default on the file's pieces too (their stored edge tests give the band's scales).
    expect(r.pluginPieceClip).toEqual([true]);
    for (let i = 0; i < views.length; i++) {
      const ours = image(r.views[i].plugin), plainAdapter = image(r.views[i].adapter);
      const octo = await projectSplit(views[i]);
      const mask = coverageMask([ours, octo], [0, 0, 0]);
      const over = shareOver(ours, octo, mask, 1), retessOver = shareOver(plainAdapter, octo, mask, 1);
      console.log(`three GLTF plugin, prepare=all bake, view ${i}: vs the project's octosort:prepare=all ${(100 * over).toFixed(4)}% over 1/255; the adapter on the file's plain (split) mesh, re-tessellated: ${(100 * retessOver).toFixed(4)}%`);
      expect(over).toBeLessThanOrEqual(0.0001);
    }
    expect(session().errors).toEqual([]);
  });
});
