import { describe, expect, it } from 'vitest';
import type { RenderRequest } from '../../app/render-api';
import type { RgbaImage } from '../../src/core/image';
import { compareImages, coverageMask } from '../../src/core/metrics';
import { decodePixels, useRenderPage } from '../support/browser';

const { session } = useRenderPage();

const base: Omit<RenderRequest, 'method'> = {
  scene: 'default',
  view: { kind: 'test', frame: 60 },
  width: 160,
  height: 120,
  alpha: 0.5,
  background: 'dark',
  shading: 'position',
};

async function image(req: RenderRequest): Promise<RgbaImage> {
  const r = await session().render(req);
  return { width: req.width, height: req.height, data: decodePixels(r.pixels) };
}

describe('every method on the default scene', () => {
  it('renders without GL or console errors, with sane counters, lit and position', async () => {
    const methods = await session().evaluate((api) => api.methods());
    expect(methods.filter((m) => m.reason)).toEqual([]); // SwiftShader has every extension we use
    for (const m of methods) {
      for (const shading of ['lit', 'position'] as const) {
        const r = await session().render({ ...base, method: m.id, shading });
        expect(r.info.counters.triangles, m.id).toBeGreaterThan(0);
        expect(r.info.counters.drawCalls, m.id).toBeGreaterThan(0);
        const px = decodePixels(r.pixels);
        let lit = 0;
        for (let i = 0; i < px.length; i += 4) if (px[i] + px[i + 1] + px[i + 2] > 0) lit++;
        expect(lit, `${m.id} draws something`).toBeGreaterThan(500);
      }
    }
    expect(session().errors).toEqual([]);
  });

  it('orders the errors against peel: sort and the fixed orders close, none and wboit clearly worse', async () => {
    // A view where the sponge and Suzanne overlap themselves heavily.
    for (const view of [{ kind: 'test' as const, frame: 60 }, { kind: 'test' as const, frame: 300 }]) {
      const truth = await image({ ...base, view, method: 'peel' });
      const imgs: Record<string, RgbaImage> = {};
      for (const m of ['none', 'sort', 'mcfo', 'octosort', 'wboit', 'dualpeel']) imgs[m] = await image({ ...base, view, method: m });
      const mask = coverageMask([truth, ...Object.values(imgs)], [0, 0, 0]);
      const err = Object.fromEntries(Object.entries(imgs).map(([m, im]) => [m, compareImages(truth, im, mask)]));
      for (const m of ['sort', 'mcfo', 'octosort']) {
        expect(err[m].pctOver8, m).toBeLessThan(1);
        expect(err[m].mae * 10, `${m} is ten times better than none`).toBeLessThan(err.none.mae);
      }
      expect(err.none.pctOver8).toBeGreaterThan(10);
      expect(err.wboit.mae).toBeGreaterThan(err.sort.mae * 5);
      // The sponge's cubes meet in coplanar faces: peel keeps both fragments at equal depth
      // (as sort and the fixed orders draw both), classic peeling merges them (measured here:
      // sort 0.77% of pixels over 2/255 off classic peel, 0.000% off peel). dualpeel is
      // classic, so it equals peel:ties=merge.
      expect(err.sort.pctOver2).toBeLessThan(0.1);
      const classic = await image({ ...base, view, method: 'peel', methodOptions: { ties: 'merge' } });
      expect(compareImages(classic, imgs.dualpeel, mask).pctOver2).toBeLessThan(0.1);
      expect(compareImages(classic, imgs.sort, mask).pctOver2).toBeGreaterThan(0.1);
    }
  });

  it('ground truth: peel matches dualpeel to convergence on a second scene (the teapot)', async () => {
    const view = { kind: 'orbit' as const, yaw: 35, pitch: 15, distance: 3.6 };
    const truth = await image({ ...base, scene: 'teapot', view, method: 'peel' });
    const dual = await image({ ...base, scene: 'teapot', view, method: 'dualpeel' });
    const e = compareImages(truth, dual);
    expect(e.maxError).toBeLessThanOrEqual(1);
  });
});

describe('per-mesh resources', () => {
  // The page keeps methods across requests; an inline scene is uploaded for one request and
  // released from every method at its end. Without release each request leaked the method's
  // index buffers (sort, mcfo, octosort) or triangle soups (peel) for its meshes.
  it('an inline scene leaves nothing behind in any method', async () => {
    const inline = (z: number) => ({
      radius: 2,
      models: [{ name: `quad${z}`, positions: [-1, -1, z, 1, -1, z, 1, 1, z, -1, 1, z], indices: [0, 1, 2, 0, 2, 3] }],
    });
    const methods = await session().evaluate((api) => api.methods());
    for (const { id } of methods) {
      const req = (z: number): RenderRequest => ({ ...base, scene: 'inline', inline: inline(z), view: { kind: 'orbit', yaw: 0, pitch: 0, distance: 4 }, method: id });
      // The default scene stays cached in the page, and so do the method's buffers for it.
      const before = (await session().render({ ...base, method: id })).info.methodBytes;
      const first = await session().render(req(0));
      const second = await session().render(req(0.5));
      expect(first.info.methodBytes, id).toBe(before);
      expect(second.info.methodBytes, id).toBe(before);
      if (['sort', 'mcfo', 'octosort'].includes(id)) expect(before, id).toBeGreaterThan(0);
    }
    expect(session().errors).toEqual([]);
  });
});
