// WebGPU none, octosort and gpusort against their WebGL2 twins, rendering the same requests in one
// browser (render.html and webgpu.html side by side), SwiftShader on both.
import { describe, expect, it } from 'vitest';
import type { RenderRequest } from '../../app/render-api';
import { insideViews } from '../../src/core/view';
import { useWebGpuPages } from '../support/webgpu';
import { agreement } from './compare';

const { session, gpu } = useWebGpuPages();

const base: Omit<RenderRequest, 'method' | 'view'> = { scene: 'default', width: 256, height: 256, alpha: 0.5, background: 'dark', shading: 'position' };

async function views(): Promise<RenderRequest['view'][]> {
  const d = await session().describeScene({ scene: 'default' });
  const inside = insideViews({ objects: d.objects.map((o) => ({ modelMatrix: new Float32Array(o.modelMatrix) })) }, 1, 3);
  return [{ kind: 'test', frame: 0 }, { kind: 'test', frame: 300 }, ...inside];
}

describe('WebGPU none, octosort and gpusort equal their WebGL2 twins', () => {
  it('reports the adapter and its features, with no error', async () => {
    const st = await gpu().status();
    expect(st.unavailable).toBeNull();
    expect(st.caps?.adapter).toMatch(/swiftshader/i);
    expect(st.caps?.clipDistances).toBe(true);
    expect(st.errors).toEqual([]);
  });

  // Each WebGPU method against its WebGL2 twin: gpusort sorts by the key of WebGL2's `sort`.
  for (const [method, twin] of [['none', 'none'], ['octosort', 'octosort'], ['gpusort', 'sort']] as const) {
    it(`${method}: within 1/255 of WebGL2 ${twin} on >= 99.9% of pixels, same work`, async () => {
      for (const view of await views()) {
        const req: RenderRequest = { ...base, method, view };
        const gl = await session().render({ ...req, method: twin });
        const wg = await gpu().render(req);
        const a = agreement(gl, wg);
        expect(a.covered, JSON.stringify(view)).toBeGreaterThan(0.03 * a.pixels);
        expect(a.within / a.pixels, `${JSON.stringify(view)} ${JSON.stringify(a)}`).toBeGreaterThanOrEqual(0.999);
        expect(wg.info.counters.passes).toBe(gl.info.counters.passes);
        expect(wg.info.counters.triangles).toBe(gl.info.counters.triangles);
        if (method === 'octosort') {
          for (const k of ['octantPasses', 'culledByBounds', 'culledByFrustum', 'culledByRange', 'singlePassObjects', 'outsideObjects']) {
            expect(wg.info.counters.extra?.[k], k).toBe(gl.info.counters.extra?.[k]);
          }
          expect(wg.info.counters.extra?.clip).toBe('distance');
        }
      }
      expect((await gpu().status()).errors).toEqual([]);
    });
  }

  it('lit shading (shade.wgsl) matches WebGL2 shade.glsl', async () => {
    for (const method of ['none', 'octosort']) {
      const req: RenderRequest = { ...base, method, view: { kind: 'test', frame: 300 }, shading: 'lit' };
      const a = agreement(await session().render(req), await gpu().render(req));
      expect(a.covered).toBeGreaterThan(2000);
      expect(a.within / a.pixels, `${method} ${JSON.stringify(a)}`).toBeGreaterThanOrEqual(0.999);
    }
  });

  it('gpusort really sorts (differs from none), batched draws the same image, both timed with timestamp-query', async () => {
    const req: RenderRequest = { ...base, method: 'gpusort', view: { kind: 'test', frame: 300 } };
    const sorted = await gpu().render(req);
    const unsorted = await gpu().render({ ...req, method: 'none' });
    const a = agreement(sorted, unsorted, 2);
    expect(a.within / a.pixels, JSON.stringify(a)).toBeLessThan(0.99);
    const timed = await gpu().render({ ...req, methodOptions: { timing: true } });
    expect(timed.pixels).toBe(sorted.pixels);
    expect(timed.info.counters.extra?.sorts).toBe(4);
    expect(Number.isFinite(timed.info.counters.extra?.sortMs)).toBe(true);
    // One sort for all four objects: the same per-object order, so the same pixels.
    const batched = await gpu().render({ ...req, methodOptions: { batch: true, timing: true } });
    expect(batched.info.counters.extra?.sorts).toBe(1);
    expect(batched.info.counters.triangles).toBe(sorted.info.counters.triangles);
    expect(batched.pixels).toBe(sorted.pixels);
    expect(Number.isFinite(batched.info.counters.extra?.sortMs)).toBe(true);
    expect((await gpu().status()).errors).toEqual([]);
  });

  it('octosort with resident outside-order slots builds them on first need, then draws as with all 18', async () => {
    const views = Array.from({ length: 12 }, (_, k) => ({ kind: 'test' as const, frame: k * 60 }));
    let view: RenderRequest['view'] | null = null;
    let all = null;
    for (const v of views) {
      const r = await gpu().render({ ...base, method: 'octosort', view: v });
      if (Number(r.info.counters.extra?.outsideObjects) > 0) {
        view = v;
        all = r;
        break;
      }
    }
    expect(view, 'a Test-path view with an object in a face or edge region').not.toBeNull();
    const req: RenderRequest = { ...base, method: 'octosort', view: view!, methodOptions: { outside: 'slots', outsideSlots: 1 } };
    const first = await gpu().render(req);
    expect(first.info.counters.extra?.outsideMissing).toBeGreaterThan(0);
    let later = first;
    for (let i = 0; i < 50 && Number(later.info.counters.extra?.outsideMissing) > 0; i++) {
      await new Promise((r) => setTimeout(r, 100));
      later = await gpu().render(req);
    }
    expect(later.info.counters.extra?.outsideMissing).toBe(0);
    expect(later.info.counters.extra?.outsideObjects).toBe(all!.info.counters.extra?.outsideObjects);
    expect(later.info.counters.triangles).toBe(all!.info.counters.triangles);
    expect(later.pixels).toBe(all!.pixels);
    const a = agreement(first, later);
    expect(a.within / a.pixels, JSON.stringify(a)).toBeGreaterThanOrEqual(0.999);
  });

  it('octosort rasterises about one plain draw of fragments with clip distances (count shading)', async () => {
    const [, , inside] = await views();
    const count = async (method: string, page: 'gl' | 'gpu', methodOptions?: RenderRequest['methodOptions']) => {
      const req: RenderRequest = { ...base, method, methodOptions, view: inside, shading: 'count', alpha: 1 };
      const r = page === 'gl' ? await session().render(req) : await gpu().render(req);
      const p = Buffer.from(r.pixels, 'base64');
      let n = 0;
      for (let i = 0; i < p.length; i += 4) n += p[i];
      return { n, r };
    };
    const none = await count('none', 'gpu');
    const clipped = await count('octosort', 'gpu');
    const glClipped = await count('octosort', 'gl');
    expect(clipped.r.info.counters.extra?.octantPasses).toBeGreaterThan(1);
    // Fragments outside the pass are clipped away, up to the quarter-pixel margin.
    expect(clipped.n / none.n).toBeLessThan(1.05);
    expect(clipped.n / glClipped.n).toBeGreaterThan(0.99);
    expect(clipped.n / glClipped.n).toBeLessThan(1.01);
  });
});

describe('WebGPU fallbacks and loss', () => {
  it('without clip-distances octosort discards, says why, and draws the same image', async () => {
    const st = await gpu().restart(['clip-distances']);
    expect(st.caps?.clipDistances).toBe(false);
    expect(st.fallbacks.find((f) => f.feature === 'clip-distances')?.reason).toMatch(/turned off/);
    const view = (await views())[2];
    const req: RenderRequest = { ...base, method: 'octosort', view };
    const wg = await gpu().render(req);
    expect(wg.info.counters.extra?.clip).toBe('discard');
    const gl = await session().render({ ...req, methodOptions: { clip: 'discard' } });
    const a = agreement(gl, wg);
    expect(a.within / a.pixels, JSON.stringify(a)).toBeGreaterThanOrEqual(0.999);
    await expect(gpu().render({ ...req, methodOptions: { clip: 'distance' } })).rejects.toThrow(/clip=distance needs the clip-distances feature/);
    const st2 = await gpu().restart(['timestamp-query']);
    expect(st2.caps?.timestampQuery).toBe(false);
    expect(st2.fallbacks.map((f) => f.feature)).toEqual(['timestamp-query']);
    expect(st2.errors).toEqual([]);
  });

  it('a destroyed device is reported and the next render recovers with the same image', async () => {
    await gpu().restart([]);
    const req: RenderRequest = { ...base, method: 'octosort', view: { kind: 'test', frame: 120 } };
    const before = await gpu().render(req);
    const st = await gpu().destroyDevice();
    expect(st.losses).toHaveLength(1);
    expect(st.losses[0].reason).toBe('destroyed');
    const after = await gpu().render(req);
    expect(after.pixels).toBe(before.pixels);
    expect((await gpu().status()).errors).toEqual([]);
  });
});
