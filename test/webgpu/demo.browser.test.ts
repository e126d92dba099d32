// The demo with the WebGPU methods: listed where navigator.gpu gives an adapter, drawn on the
// WebGPU canvas with the same scene and camera as WebGL2 (same pixels as WebGL2 octosort),
// falling back to WebGL2 when the device is lost, and listed disabled with the reason where
// there is no WebGPU (where the bench and quality commands say why, too). Small viewport: SwiftShader renders every frame on the CPU.
import { writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { PNG } from 'pngjs';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import type { DemoTestHook } from '../../app/test-hook';
import { WEBGPU_DEMO_METHODS } from '../../app/webgpu-view';
import { WEBGPU_CANVAS_FLAGS } from '../../cli/chromium';
import { parseBenchFlags, runBenchInPage } from '../../cli/bench';
import { HeadlessSession } from '../../cli/headless';
import { parseQualityFlags, runQuality } from '../../cli/quality';
import { NO_WEBGPU } from '../support/webgpu';

const VIEW = { width: 400, height: 300 };
type State = ReturnType<DemoTestHook['state']>;

function demoOf(s: HeadlessSession) {
  const call = <T>(expr: string) => s.page.evaluate(`window.octosortDemo.${expr}`) as Promise<T>;
  return {
    call,
    state: () => call<State>('state()'),
    async settle(n = 2) {
      const start = await call<number>('frameCount()');
      await s.page.waitForFunction((t) => (window as unknown as { octosortDemo: DemoTestHook }).octosortDemo.frameCount() >= t, start + n, { timeout: 60_000 });
    },
    async open(query: string) {
      await s.page.setViewportSize(VIEW);
      await s.open(`/index.html${query}`);
    },
    /** The page as shown, with the menu's box painted out (its statistics change by themselves). */
    async screenshot(): Promise<PNG> {
      const png = PNG.sync.read(await s.page.screenshot());
      const box = (await s.page.locator('#menu-gui').boundingBox())!;
      for (let y = 0; y < png.height; y++) {
        for (let x = 0; x < png.width; x++) {
          if (x <= box.x + box.width + 2 && y <= box.y + box.height + 2) png.data.fill(0, (y * png.width + x) * 4, (y * png.width + x) * 4 + 4);
        }
      }
      return png;
    },
  };
}

/** Fraction of pixels whose largest channel difference is at most 1, and the lit pixels of `a`. */
function agreement(a: PNG, b: PNG): { within: number; lit: number } {
  let within = 0, lit = 0;
  for (let o = 0; o < a.data.length; o += 4) {
    const d = Math.max(Math.abs(a.data[o] - b.data[o]), Math.abs(a.data[o + 1] - b.data[o + 1]), Math.abs(a.data[o + 2] - b.data[o + 2]));
    if (d <= 1) within++;
    if (a.data[o] + a.data[o + 1] + a.data[o + 2] > 30) lit++;
  }
  return { within: within / (a.data.length / 4), lit };
}

describe('demo with WebGPU (SwiftShader adapter)', () => {
  let s: HeadlessSession;
  beforeAll(async () => {
    s = await HeadlessSession.start({ extraArgs: WEBGPU_CANVAS_FLAGS });
  });
  afterAll(async () => {
    await s?.close();
  });

  it('lists the WebGPU methods, and WebGPU octosort shows the same image and work as WebGL2 octosort', async () => {
    const d = demoOf(s);
    await d.open('?method=octosort&camera=orbit&scene=default');
    await d.settle(3);
    const entries = await d.call<ReturnType<DemoTestHook['menuMethods']>>('menuMethods()');
    const gpu = entries.filter((e) => e.id.startsWith('webgpu:'));
    expect(gpu.map((e) => e.id)).toEqual(WEBGPU_DEMO_METHODS);
    expect(gpu.every((e) => !e.disabled)).toBe(true);
    const glShot = await d.screenshot();
    const glStats = await d.call<{ triangles: number; passes: number }>('stats()');

    expect(await d.call<boolean>(`change('method', 'webgpu:octosort')`)).toBe(true);
    await d.settle(3);
    const gpuShot = await d.screenshot();
    writeFileSync(join(tmpdir(), 'octosort-demo-webgpu-octosort.png'), PNG.sync.write(gpuShot));
    const a = agreement(glShot, gpuShot);
    expect(a.lit).toBeGreaterThan(5000);
    expect(a.within).toBeGreaterThanOrEqual(0.999);
    // What is shown is the WebGPU canvas (over the WebGL2 one), presenting the method's target.
    expect(await s.page.locator('#view-webgpu').isVisible()).toBe(true);
    const px = (await d.call<{ width: number; height: number; base64: string }>('webGpuPixels()'))!;
    const target = new PNG({ width: px.width, height: px.height });
    Buffer.from(px.base64, 'base64').copy(target.data);
    const box = (await s.page.locator('#menu-gui').boundingBox())!;
    let same = 0, counted = 0;
    for (let y = Math.ceil(box.y + box.height + 3); y < px.height; y++) {
      for (let x = 0; x < px.width; x++) {
        const o = (y * px.width + x) * 4;
        counted++;
        if (Math.max(...[0, 1, 2].map((k) => Math.abs(target.data[o + k] - gpuShot.data[o + k]))) <= 1) same++;
      }
    }
    expect(same / counted).toBeGreaterThanOrEqual(0.999);
    const gpuStats = await d.call<{ triangles: number; passes: number }>('stats()');
    expect(gpuStats.triangles).toBe(glStats.triangles);
    expect(gpuStats.passes).toBe(glStats.passes);
    expect(new URL(s.page.url()).searchParams.get('method')).toBe('webgpu:octosort');
    expect((await d.state()).error).toBeNull();
    expect(s.errors).toEqual([]);
  });

  it('WebGPU octosort:scope=scene builds its tree in the worker and shows WebGL2 scope=scene\'s image and work', async () => {
    const d = demoOf(s);
    type Stats = { triangles: number; extra: Record<string, number | string | boolean> | null };
    // Both entries build the tree in octosort/worker: wait for the scene path's own counters.
    const sceneFrame = async (multiDraw: boolean): Promise<Stats> => {
      await s.page.waitForFunction((md) => {
        const e = (window as unknown as { octosortDemo: DemoTestHook }).octosortDemo.stats().extra;
        return e?.scope === 'scene' && typeof e.cells === 'number' && e.multiDraw === md;
      }, multiDraw, { timeout: 120_000 });
      await d.settle(2);
      return d.call<Stats>('stats()');
    };
    // The sphere (9,800 triangles): a quick build; the scenes that need the tree are
    // compared pixel for pixel in octosort-scene.browser.test.ts.
    await d.open('?method=octosort:scope=scene&camera=orbit&scene=sphere');
    const glStats = await sceneFrame(true);
    const glShot = await d.screenshot();
    expect(await d.call<boolean>(`change('method', 'webgpu:octosort:scope=scene')`)).toBe(true);
    const gpuStats = await sceneFrame(false);
    const a = agreement(glShot, await d.screenshot());
    expect(a.lit).toBeGreaterThan(5000);
    expect(a.within).toBeGreaterThanOrEqual(0.999);
    expect(gpuStats.triangles).toBe(glStats.triangles);
    for (const k of ['cells', 'cellsDrawn', 'clippedCells', 'sceneTriangles']) expect(gpuStats.extra?.[k], k).toBe(glStats.extra?.[k]);
    expect((await d.state()).error).toBeNull();
    expect(s.errors).toEqual([]);
  });

  it('WebGPU octosort draws prepare=all raster-neutrally, with WebGL2 octosort\'s image', async () => {
    const d = demoOf(s);
    await d.open('?method=octosort&camera=orbit&scene=teapot&prepare=all');
    await s.page.waitForFunction(() => (window as unknown as { octosortDemo: DemoTestHook }).octosortDemo.rasterNeutral().some((o) => o.drawnAsPieces), null, { timeout: 60_000 });
    await d.settle(3);
    const glShot = await d.screenshot();
    expect(await d.call<boolean>(`change('method', 'webgpu:octosort')`)).toBe(true);
    await d.settle(3);
    expect(await d.call<ReturnType<DemoTestHook['rasterNeutral']>>('rasterNeutral()')).toEqual([{ name: 'teapot', pieces: true, drawnAsPieces: true }]);
    const a = agreement(glShot, await d.screenshot());
    expect(a.lit).toBeGreaterThan(2000);
    expect(a.within).toBeGreaterThanOrEqual(0.999);
    expect((await d.state()).error).toBeNull();
    expect(s.errors).toEqual([]);
  });

  it('every WebGPU method renders; abuffer shows WebGL2 peel\'s image', async () => {
    const d = demoOf(s);
    await d.open('?method=peel&camera=orbit&scene=teapot');
    await d.settle(2);
    const peel = await d.screenshot();
    for (const id of WEBGPU_DEMO_METHODS) {
      expect(await d.call<boolean>(`change('method', '${id}')`), id).toBe(true);
      await d.settle(2);
      const shot = await d.screenshot();
      const a = agreement(shot, peel);
      expect(a.lit, id).toBeGreaterThan(2000);
      if (id === 'webgpu:abuffer') expect(a.within, id).toBeGreaterThanOrEqual(0.999);
    }
    // The compare view is WebGL2's: refused with a reason while a WebGPU method shows.
    expect(await d.call<boolean>(`change('compare', true)`)).toBe(false);
    expect((await d.state()).error).toMatch(/compare view runs on WebGL2/);
    expect(s.errors).toEqual([]);
  });

  it('a lost device is reported and the demo falls back to WebGL2; choosing WebGPU again restores it', async () => {
    const d = demoOf(s);
    await d.open('?method=webgpu:gpusort&camera=orbit&scene=sphere');
    await d.settle(2);
    expect(await d.call<boolean>('loseWebGpu()')).toBe(true);
    await expect.poll(async () => (await d.state()).settings.method, { timeout: 20_000 }).toBe('sort');
    expect((await d.state()).error).toMatch(/WebGPU device was lost .*Showing WebGL2 sort instead/);
    await d.settle(2);
    expect(await d.call<boolean>(`change('method', 'webgpu:octosort')`)).toBe(true);
    await d.settle(2);
    const px = await d.call<{ width: number } | null>('webGpuPixels()');
    expect(px?.width).toBe(VIEW.width);
    expect((await d.state()).settings.method).toBe('webgpu:octosort');
  });
});

describe('without WebGPU', () => {
  it('the demo lists the WebGPU methods disabled with the reason; bench and quality say why', async () => {
    const s = await HeadlessSession.start({ initScript: NO_WEBGPU });
    try {
      const d = demoOf(s);
      await d.open('?method=webgpu:octosort&camera=orbit&scene=sphere');
      await d.settle(2);
      // The URL's WebGPU method cannot run: the demo starts on a WebGL2 one instead.
      expect((await d.state()).settings.method).toBe('octosort');
      const gpu = (await d.call<ReturnType<DemoTestHook['menuMethods']>>('menuMethods()')).filter((e) => e.id.startsWith('webgpu:'));
      expect(gpu).toHaveLength(WEBGPU_DEMO_METHODS.length);
      for (const e of gpu) {
        expect(e.disabled).toBe(true);
        expect(e.text).toMatch(/unavailable: WebGPU is not available: navigator\.gpu is missing/);
      }
      expect(await d.call<boolean>(`change('method', 'webgpu:octosort')`)).toBe(false);
      expect((await d.state()).error).toMatch(/not available in this browser: WebGPU is not available/);
      // The commands on the same browser: bench and quality --backend webgpu say why, not hang.
      await s.open('/bench.html');
      const { config } = parseBenchFlags(['--backend', 'webgpu', '--scene', 'sphere', '--load', '1', '--frames', '1', '--size', '64x64', '--out', tmpdir()]);
      await expect(runBenchInPage(s, config, () => {})).rejects.toThrow(/WebGPU is not available: navigator\.gpu is missing/);
      await s.openRenderPage();
      const o = parseQualityFlags(['--backend', 'webgpu', '--views', '1', '--size', '64x64', '--out', tmpdir()]);
      await expect(runQuality(o, s)).rejects.toThrow(/--backend webgpu: WebGPU is not available: navigator\.gpu is missing/);
    } finally {
      await s.close();
    }
  });
});
