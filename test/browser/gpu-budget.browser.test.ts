// The demo's GPU memory budget (?gpuBudget=MB): before uploading, the pipeline computes what
// the scene's meshes and the methods will allocate (src/methods/gpu-budget.ts), refuses what
// would not fit with what it needs and what to try, and keeps showing the previous scene. The
// estimate must be what the methods then really hold.
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { HeadlessSession } from '../../cli/headless';

let s: HeadlessSession;
beforeAll(async () => {
  s = await HeadlessSession.start();
  await s.page.setViewportSize({ width: 320, height: 240 });
});
afterAll(async () => {
  await s?.close();
});

const demo = <T>(expr: string) => s.page.evaluate(`window.octosortDemo.${expr}`) as Promise<T>;
const change = (key: string, value: unknown) => demo<boolean>(`change(${JSON.stringify(key)}, ${JSON.stringify(value)})`);
const idle = () => s.page.waitForFunction(() => !(window as unknown as { octosortDemo: { state(): { loading: boolean } } }).octosortDemo.state().loading, null, { timeout: 120_000 });
const frames = () => demo<number>('frameCount()');

describe('the GPU memory budget', () => {
  it('estimates exactly what each method then holds', async () => {
    await s.open('/index.html?scene=teapot&method=octosort');
    await idle();
    for (const method of ['octosort', 'sort', 'mcfo', 'none']) {
      expect(await change('method', method)).toBe(true);
      const e = await demo<{ estimate: number; held: number }>('gpuEstimate()');
      expect(e.held, method).toBeGreaterThan(0);
      expect(e.estimate, method).toBe(e.held);
    }
  });

  it('counts the piece stream of a split mesh drawn raster-neutrally (prepare=all)', async () => {
    await s.open('/index.html?scene=teapot&method=octosort&prepare=all');
    await idle();
    expect(await demo<Array<{ drawnAsPieces: boolean }>>('rasterNeutral()')).toMatchObject([{ drawnAsPieces: true }]);
    const split = await demo<{ estimate: number; held: number }>('gpuEstimate()');
    expect(split.estimate).toBe(split.held);
    // The other methods draw the split mesh as it is: no piece stream.
    expect(await change('method', 'sort')).toBe(true);
    const sorted = await demo<{ estimate: number; held: number }>('gpuEstimate()');
    expect(sorted.estimate).toBe(sorted.held);
  });

  it('refuses a scene over the budget with what it needs and what to try, and keeps the previous one', async () => {
    await s.open('/index.html?scene=sphere&method=octosort&gpuBudget=64');
    await idle();
    await change('scene', 'sphere@1m');
    await idle();
    const error = s.page.locator('#load-error');
    await error.waitFor({ state: 'visible', timeout: 60_000 });
    const text = (await error.textContent())!;
    expect(text).toMatch(/sphere@1m with octosort needs about 1\d\d MB of GPU memory \(the meshes \d+ MB, octosort \d+ MB\), over the 64 MB budget/);
    expect(text).toMatch(/outsideSlots=1/);
    expect(text.length).toBeLessThan(400);
    const st = await demo<{ settings: { scene: string } }>('state()');
    expect(st.settings.scene).toBe('sphere');
    const f0 = await frames();
    await s.page.waitForTimeout(400);
    expect(await frames()).toBeGreaterThan(f0);
    // Under the budget (method none holds only the shared mesh) the same mesh loads, in the worker.
    expect(await change('method', 'none')).toBe(true);
    await change('scene', 'sphere@1m');
    await idle();
    expect((await demo<{ settings: { scene: string } }>('state()')).settings.scene).toBe('sphere@1m');
    const e = await demo<{ estimate: number; held: number }>('gpuEstimate()');
    expect(e.estimate).toBe(e.held);
    expect(e.held).toBeLessThanOrEqual(64e6);
    // And switching to octosort there is refused the same way, leaving none running.
    expect(await change('method', 'octosort')).toBe(false);
    expect((await demo<{ settings: { method: string } }>('state()')).settings.method).toBe('none');
    expect(s.errors).toEqual([]);
  });
});
