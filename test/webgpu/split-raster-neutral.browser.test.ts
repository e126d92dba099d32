// WebGPU octosort draws a split mesh raster-neutrally, as the WebGL2 method does
// (test/browser/split-raster-neutral.browser.test.ts is the WebGL2 side): with prepare=all
// and raster=neutral (the default) each piece is drawn as its source triangle with the WGSL
// piece test (octosort-piece.wgsl), so every pixel is covered exactly as often as by the
// unsplit mesh. Count shading (each fragment adds 1/255 to red) shows it pixel by pixel; the
// re-tessellated drawing (raster=retess) must differ somewhere at the same views, or the test
// could not fail. Its image is then WebGL2's raster-neutral image of the same request.
// Option pieceClip is on by default (as on WebGL2): each source is clipped to its piece plus a
// 1/16-px band by clip distances, so the rasteriser skips most of the source outside the piece;
// the counts must still equal none's, and the fragments rasterised (piece test skipped) drop to
// about none's.
// SwiftShader on both (render.html and webgpu.html side by side in one browser).
import { describe, expect, it } from 'vitest';
import type { RenderRequest } from '../../app/render-api';
import type { ViewSpec } from '../../src/core/view';
import type { MethodOptions } from '../../src/methods/types';
import { decodePixels } from '../support/browser';
import { useWebGpuPages } from '../support/webgpu';
import { agreement } from './compare';

const { session, gpu } = useWebGpuPages();
const SIZE = 256;

// The WebGL2 test's views: two outside orbits (contours of the whole mesh, where the split's
// new edge vertices bend the silhouette; single-pass or outside-order draws, the plain piece
// pipeline) and one from inside the box (octant passes, clipped: the clipped piece pipeline).
const VIEWS: ViewSpec[] = [
  { kind: 'orbit', yaw: 30, pitch: 20, distance: 2.6 },
  { kind: 'orbit', yaw: 200, pitch: -35, distance: 2.4 },
  { kind: 'look', eye: [0.1, 0.05, 0.12], target: [1, 0.4, 0.3] },
];

/** Count shading's red channel (fragments per pixel); `extra` is the frame's counters.extra. */
async function countsWith(scene: string, view: ViewSpec, method: string, methodOptions: MethodOptions, prepare?: 'all'): Promise<{ red: Uint8Array; extra: Record<string, unknown> }> {
  const r = await gpu().render({ scene, view, width: SIZE, height: SIZE, alpha: 1, background: 'dark', shading: 'count', method, methodOptions, prepare });
  const p = decodePixels(r.pixels);
  const red = new Uint8Array(SIZE * SIZE);
  for (let i = 0; i < red.length; i++) red[i] = p[i * 4];
  return { red, extra: (r.info.counters.extra ?? {}) as Record<string, unknown> };
}

async function counts(scene: string, view: ViewSpec, method: string, methodOptions: MethodOptions, prepare?: 'all'): Promise<Uint8Array> {
  return (await countsWith(scene, view, method, methodOptions, prepare)).red;
}

const sum = (a: Uint8Array): number => a.reduce((n, x) => n + x, 0);

function differing(a: Uint8Array, b: Uint8Array): number {
  let n = 0;
  for (let i = 0; i < a.length; i++) if (a[i] !== b[i]) n++;
  return n;
}

describe('WebGPU octosort, prepare=all, raster-neutral: fragment counts equal the unsplit mesh\'s', () => {
  for (const scene of ['stress:boxes', 'stress:thin-shell', 'teapot']) {
    it(`${scene}`, async () => {
      let retessDiffers = 0, covered = 0;
      for (const view of VIEWS) {
        // The ray test applied in count mode too: each pixel then counts none's fragments exactly.
        const opts = { countKeepsRayTest: true };
        const plain = await counts(scene, view, 'none', {});
        // pieceClip is the default: the clipped sources still count none's fragments.
        const { red: neutral, extra } = await countsWith(scene, view, 'octosort', opts, 'all');
        expect(extra.pieceClip, `${scene} ${JSON.stringify(view)}`).toBe(true);
        const retess = await counts(scene, view, 'octosort', { ...opts, raster: 'retess' }, 'all');
        for (const c of plain) if (c) covered++;
        expect(plain.reduce((m, c) => Math.max(m, c), 0)).toBeLessThan(255);
        expect(differing(plain, neutral), `${scene} ${JSON.stringify(view)}`).toBe(0);
        retessDiffers += differing(plain, retess);
      }
      expect(covered).toBeGreaterThan(1000);
      // The re-tessellated mesh's new vertices snap on their own: some pixel counts change.
      expect(retessDiffers).toBeGreaterThan(0);
      expect((await gpu().status()).errors).toEqual([]);
    });
  }
});

describe('WebGPU octosort, prepare=all, raster-neutral: the image is WebGL2\'s', () => {
  // The teapot only (the thin shell and two more meshes at 512x512 in docs/notes/issue-17.md).
  it('within 1/255 of WebGL2 octosort:prepare=all on every covered pixel, alpha 0.5 (teapot)', async () => {
    for (const scene of ['teapot']) {
      for (const view of [VIEWS[0], VIEWS[2]]) {
        const req: RenderRequest = { scene, view, width: SIZE, height: SIZE, alpha: 0.5, background: 'dark', shading: 'position', method: 'octosort', prepare: 'all' };
        const gl = await session().render(req);
        const wg = await gpu().render(req);
        // Both with pieceClip (the default), each its own backend's clip distances.
        expect(wg.info.counters.extra?.pieceClip).toBe(true);
        const a = agreement(gl, wg);
        const where = `${scene} ${JSON.stringify(view)} ${JSON.stringify(a)}`;
        expect(a.covered, where).toBeGreaterThan(0.03 * a.pixels);
        expect(a.coveredWithin, where).toBe(a.covered);
        expect(wg.info.counters.triangles, where).toBe(gl.info.counters.triangles);
        expect(wg.info.counters.extra?.octantPasses, where).toBe(gl.info.counters.extra?.octantPasses);
      }
    }
    expect(session().errors).toEqual([]);
    expect((await gpu().status()).errors).toEqual([]);
  });
});

describe('WebGPU octosort, prepare=all, pieceClip: the fragments rasterised', () => {
  // countKeepsPieceTest=false: every fragment the rasteriser produces is counted (the piece
  // test skipped), the ray test kept (so octant passes do not overlap): the fragment cost.
  // Without the clip every piece rasterises its whole source (stress:boxes: 24 triangles cut
  // into 284 pieces; WebGL2's 12.8x over 20 views); with it about none's (the band's excess).
  for (const [scene, views, without] of [['stress:boxes', [VIEWS[0], VIEWS[2]], 4], ['teapot', [VIEWS[0], VIEWS[2]], 1.2]] as const) {
    it(`${scene}: at most 1.02x none's fragments with pieceClip, over ${without}x without; never fewer than none's at a pixel`, async () => {
      let none = 0, whole = 0, clipped = 0, below = 0;
      for (const view of views) {
        const opts = { countKeepsRayTest: true, countKeepsPieceTest: false };
        const plain = await counts(scene, view, 'none', {});
        const all = await counts(scene, view, 'octosort', { ...opts, pieceClip: false }, 'all');
        const { red: clip, extra } = await countsWith(scene, view, 'octosort', opts, 'all');
        expect(extra.pieceClip).toBe(true);
        // The counts compared exactly must not saturate (8-bit red). Without pieceClip a pixel of
        // the teapot can pass 255 since the close-layer split refines to the gap (a source drawn
        // once per piece); a saturated count only lowers `whole`, so "over Nx without" stays a
        // lower bound.
        expect(clip.reduce((m, c) => Math.max(m, c), 0)).toBeLessThan(255);
        expect(plain.reduce((m, c) => Math.max(m, c), 0)).toBeLessThan(255);
        for (let i = 0; i < plain.length; i++) if (clip[i] < plain[i] || all[i] < plain[i]) below++;
        none += sum(plain);
        whole += sum(all);
        clipped += sum(clip);
      }
      const cost = `${scene}: without pieceClip ${(whole / none).toFixed(4)}x none, with ${(clipped / none).toFixed(4)}x`;
      expect(none, cost).toBeGreaterThan(1000);
      expect(whole, cost).toBeGreaterThan(without * none);
      expect(clipped, cost).toBeLessThanOrEqual(1.02 * none);
      expect(below, cost).toBe(0);
      expect((await gpu().status()).errors).toEqual([]);
    });
  }
});

describe('WebGPU octosort, prepare=all: the method\'s GPU bytes count the piece stream', () => {
  it('raster=neutral holds 216 bytes per piece more than raster=retess, 252 with pieceClip\'s edge scales (Suzanne)', async () => {
    // Explicit raster options: method instances of their own (the page keeps one per method and
    // options), so each holds the mesh's buffers alone. Suzanne, not the teapot: since the
    // close-layer split refines to the gap the teapot has 24,734 pieces, past 16-bit indices.
    const req: RenderRequest = { scene: 'suzanne', view: VIEWS[0], width: 64, height: 64, alpha: 0.5, background: 'dark', shading: 'position', method: 'octosort', prepare: 'all' };
    const neutral = await gpu().render({ ...req, methodOptions: { raster: 'neutral', pieceClip: false } });
    const clipped = await gpu().render({ ...req, methodOptions: { raster: 'neutral' } });
    const retess = await gpu().render({ ...req, methodOptions: { raster: 'retess' } });
    const pieces = neutral.info.objects[0].triangles;
    // Measured split: about 8,000 pieces of 3,936 triangles; under 65,536 piece vertices both
    // index the same 16-bit orders, so the piece stream is the whole difference.
    expect(3 * pieces).toBeLessThanOrEqual(65536);
    expect(pieces).toBeGreaterThan(3936);
    expect(neutral.info.methodBytes - retess.info.methodBytes).toBe(216 * pieces);
    // pieceClip (the default): 36 bytes per piece more, as WebGL2 counts (PIECE_EDGE_SCALE_BYTES_PER_PIECE).
    expect(clipped.info.counters.extra?.pieceClip).toBe(true);
    expect(clipped.info.methodBytes - neutral.info.methodBytes).toBe(36 * pieces);
  });
});

describe('WebGPU octosort, prepare=all, raster-neutral, outside orders in resident slots', () => {
  it('the worker builds them over the piece stream: the image of all 18 resident (teapot, a face region)', async () => {
    // On the +z axis outside the box: a face region, drawn with one outside order.
    const req: RenderRequest = { scene: 'teapot', view: { kind: 'orbit', yaw: 0, pitch: 0, distance: 2.6 }, width: SIZE, height: SIZE, alpha: 0.5, background: 'dark', shading: 'position', method: 'octosort', prepare: 'all' };
    const all = await gpu().render(req);
    expect(all.info.counters.extra?.outsideObjects).toBe(1);
    const slotted = { ...req, methodOptions: { outside: 'slots', outsideSlots: 1 } };
    let later = await gpu().render(slotted);
    // Built on first need (by the worker, from the piece soup): missing at first.
    expect(later.info.counters.extra?.outsideMissing).toBeGreaterThan(0);
    for (let i = 0; i < 50 && Number(later.info.counters.extra?.outsideMissing) > 0; i++) {
      await new Promise((r) => setTimeout(r, 100));
      later = await gpu().render(slotted);
    }
    expect(later.info.counters.extra?.outsideMissing).toBe(0);
    expect(later.info.counters.extra?.outsideObjects).toBe(1);
    const a = agreement(all, later, 0);
    expect(a.covered, JSON.stringify(a)).toBeGreaterThan(0.03 * a.pixels);
    expect(a.coveredWithin, JSON.stringify(a)).toBe(a.covered);
  });
});

describe('WebGPU octosort, prepare=all, raster-neutral, without clip-distances', () => {
  it('the piece pipelines discard by the ray test and draw WebGL2 clip=discard\'s image (teapot, inside); no piece clip: the fallback', async () => {
    // With clip-distances first: pieceClip's image and the fragments rasterised without the clip.
    const base: RenderRequest = { scene: 'teapot', view: VIEWS[2], width: SIZE, height: SIZE, alpha: 0.5, background: 'dark', shading: 'position', method: 'octosort', prepare: 'all' };
    const withClip = await gpu().render(base);
    expect(withClip.info.counters.extra?.pieceClip).toBe(true);
    const costOpts = { countKeepsRayTest: true, countKeepsPieceTest: false };
    const unclipped = await counts('teapot', VIEWS[2], 'octosort', { ...costOpts, pieceClip: false }, 'all');
    const warnings: string[] = [];
    const onConsole = (m: { type(): string; text(): string }) => {
      if (m.type() === 'warning') warnings.push(m.text());
    };
    gpu().page.on('console', onConsole);
    const st = await gpu().restart(['clip-distances']);
    expect(st.caps?.clipDistances).toBe(false);
    const req: RenderRequest = { scene: 'teapot', view: VIEWS[2], width: SIZE, height: SIZE, alpha: 0.5, background: 'dark', shading: 'position', method: 'octosort', prepare: 'all' };
    const wg = await gpu().render(req);
    expect(wg.info.counters.extra?.clip).toBe('discard');
    const gl = await session().render({ ...req, methodOptions: { clip: 'discard' } });
    const a = agreement(gl, wg);
    expect(a.covered, JSON.stringify(a)).toBeGreaterThan(0.03 * a.pixels);
    expect(a.coveredWithin, JSON.stringify(a)).toBe(a.covered);
    // The fallback: no piece clip, the same image as with it, every source rasterised whole
    // again (exactly pieceClip=false's fragments), and one clear notice on the console.
    expect(wg.info.counters.extra?.pieceClip).toBe(false);
    const same = agreement(withClip, wg);
    expect(same.coveredWithin, JSON.stringify(same)).toBe(same.covered);
    const fallbackCost = await countsWith('teapot', VIEWS[2], 'octosort', costOpts, 'all');
    expect(fallbackCost.extra.pieceClip).toBe(false);
    expect(differing(unclipped, fallbackCost.red)).toBe(0);
    gpu().page.off('console', onConsole);
    expect(warnings.filter((w) => /pieceClip needs the clip-distances feature/.test(w)).length).toBeGreaterThanOrEqual(1);
    const back = await gpu().restart([]);
    expect(back.caps?.clipDistances).toBe(true);
    expect(back.errors).toEqual([]);
  });
});
