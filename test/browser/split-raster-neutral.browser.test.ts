// Raster-neutral drawing of a split mesh on the GPU path (headless Chromium, SwiftShader):
// method octosort with prepare=all draws each piece as its source triangle with the piece
// test of octosort/webgl (raster=neutral, the default), so every pixel is covered exactly as
// often as by the unsplit mesh. Count shading (each fragment adds 1/255 to red) shows it pixel
// by pixel; the re-tessellated drawing (raster=retess) must differ somewhere at the same
// views, or the test would not be able to fail.
import { describe, expect, it } from 'vitest';
import type { RenderRequest } from '../../app/render-api';
import type { RgbaImage } from '../../src/core/image';
import { compareImages, coverageMask } from '../../src/core/metrics';
import type { ViewSpec } from '../../src/core/view';
import type { MethodOptions } from '../../src/methods/types';
import { decodePixels, useRenderPage } from '../support/browser';

const { session } = useRenderPage();
const SIZE = 256;

// Outside views (contours of the whole mesh, where the split's new edge vertices bend the
// silhouette) and one from inside the box (octant passes, clipped).
const VIEWS: ViewSpec[] = [
  { kind: 'orbit', yaw: 30, pitch: 20, distance: 2.6 },
  { kind: 'orbit', yaw: 200, pitch: -35, distance: 2.4 },
  { kind: 'look', eye: [0.1, 0.05, 0.12], target: [1, 0.4, 0.3] },
];

async function counts(scene: string, view: ViewSpec, method: string, methodOptions: MethodOptions, prepare?: 'all'): Promise<Uint8Array> {
  const r = await session().render({ scene, view, width: SIZE, height: SIZE, alpha: 1, background: 'dark', shading: 'count', method, methodOptions, prepare });
  const p = decodePixels(r.pixels);
  const red = new Uint8Array(SIZE * SIZE);
  for (let i = 0; i < red.length; i++) red[i] = p[i * 4];
  return red;
}

function differing(a: Uint8Array, b: Uint8Array): number {
  let n = 0;
  for (let i = 0; i < a.length; i++) if (a[i] !== b[i]) n++;
  return n;
}

describe('raster-neutral split drawing: fragment counts equal the unsplit mesh\'s', () => {
  // 'test': the piece test alone (pieceClip off); 'clip': pieceClip as by default (each source
  // clipped to its piece plus pieceClipMarginPx, 1/16 px); 'fallback': the default options
  // where clip distances are missing (clip=discard takes the same path as a context without
  // WEBGL_clip_cull_distance: no clip-distance enum, so no piece clip), the piece test alone.
  const MODES = { test: { pieceClip: false }, clip: {}, fallback: { clip: 'discard' } } as const;
  const cases = [
    ['stress:boxes', 'test'], ['stress:thin-shell', 'test'], ['stress:crossing-planes', 'test'], ['teapot', 'test'],
    ['stress:boxes', 'clip'], ['stress:thin-shell', 'clip'], ['stress:crossing-planes', 'clip'], ['teapot', 'clip'],
    ['stress:boxes', 'fallback'],
  ] as const;
  for (const [scene, mode] of cases) {
    it(`${scene}, prepare=all, ${mode === 'test' ? 'the piece test alone' : mode === 'clip' ? 'pieceClip (the default: each source clipped to its piece)' : 'without clip distances (the fallback)'}`, async () => {
      let retessDiffers = 0, covered = 0;
      for (const view of VIEWS) {
        // The ray test applied in count mode too: each pixel then counts none's fragments exactly.
        const opts = { countKeepsRayTest: true, ...MODES[mode] };
        const plain = await counts(scene, view, 'none', {});
        const neutral = await counts(scene, view, 'octosort', opts, 'all');
        const retess = await counts(scene, view, 'octosort', { ...opts, raster: 'retess' }, 'all');
        for (const c of plain) if (c) covered++;
        expect(plain.reduce((m, c) => Math.max(m, c), 0)).toBeLessThan(255);
        expect(differing(plain, neutral), `${scene} ${JSON.stringify(view)}`).toBe(0);
        retessDiffers += differing(plain, retess);
      }
      expect(covered).toBeGreaterThan(1000);
      // The re-tessellated mesh's new vertices snap on their own: some pixel counts change.
      expect(retessDiffers).toBeGreaterThan(0);
      expect(session().errors).toEqual([]);
    });
  }
});

describe('raster-neutral split drawing: its fragment cost, counted', () => {
  it('countKeepsPieceTest=false keeps every fragment of every piece drawn as its source', async () => {
    // stress:boxes: 24 triangles cut into 284 pieces, so most sources are rasterised many times.
    const view = VIEWS[0];
    const plain = await counts('stress:boxes', view, 'octosort', {});
    const all = await counts('stress:boxes', view, 'octosort', { countKeepsPieceTest: false, pieceClip: false }, 'all');
    const kept = await counts('stress:boxes', view, 'octosort', {}, 'all');
    let sumPlain = 0, sumAll = 0, below = 0;
    for (let i = 0; i < plain.length; i++) {
      sumPlain += plain[i];
      sumAll += all[i];
      if (all[i] < plain[i]) below++;
    }
    expect(all.reduce((m, c) => Math.max(m, c), 0)).toBeLessThan(255);
    expect(differing(plain, kept)).toBe(0);
    // Each source is rasterised once per piece: never fewer fragments than the unsplit mesh's,
    // and several times as many here (measured 12.9x over 16 views at 512x512).
    expect(below).toBe(0);
    expect(sumAll).toBeGreaterThan(4 * sumPlain);
    // pieceClip (the default) clips each source to its piece plus a band: far fewer fragments,
    // still every one the unsplit mesh has. Without clip distances (the fallback) every source
    // is rasterised whole again.
    const clipped = await counts('stress:boxes', view, 'octosort', { countKeepsPieceTest: false }, 'all');
    const fallback = await counts('stress:boxes', view, 'octosort', { countKeepsPieceTest: false, clip: 'discard' }, 'all');
    expect(differing(all, fallback)).toBe(0);
    let sumClipped = 0;
    for (let i = 0; i < clipped.length; i++) {
      sumClipped += clipped[i];
      if (clipped[i] < plain[i]) below++;
    }
    expect(below).toBe(0);
    expect(sumClipped).toBeLessThan(sumAll / 2);
    expect(session().errors).toEqual([]);
  });
});

describe('raster-neutral split drawing: the teapot seen through the spout', () => {
  const base: Omit<RenderRequest, 'method'> = {
    scene: 'teapot', view: { kind: 'look', eye: [0.35, -0.2, -0.05], target: [0.53, -0.16, 0] },
    width: SIZE, height: SIZE, alpha: 1, background: 'dark', shading: 'position',
  };
  const image = async (method: string, methodOptions: MethodOptions = {}, prepare?: 'all'): Promise<RgbaImage> => {
    const r = await session().render({ ...base, method, methodOptions, prepare });
    return { width: SIZE, height: SIZE, data: decodePixels(r.pixels) };
  };
  const over2 = (truth: RgbaImage, test: RgbaImage) => {
    const e = compareImages(truth, test, coverageMask([truth, test], [0, 0, 0]));
    return Math.round((e.pctOver2 * e.pixels) / 100);
  };

  it('is exact against peel of the unsplit mesh, at least as good as the re-tessellated drawing', async () => {
    const truth = await image('peel');
    const before = over2(truth, await image('octosort'));
    const retess = over2(truth, await image('octosort', { raster: 'retess' }, 'all'));
    const neutral = over2(truth, await image('octosort', {}, 'all'));
    // Measured (SwiftShader): 59 pixels before the split; see the README for the others.
    expect(before).toBeGreaterThanOrEqual(30);
    expect(neutral).toBeLessThanOrEqual(retess);
    expect(neutral).toBeLessThanOrEqual(2);
    expect(session().errors).toEqual([]);
  });
});
