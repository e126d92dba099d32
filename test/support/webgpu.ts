import type { Page } from 'playwright-core';
import { afterAll, beforeAll } from 'vitest';
import { HeadlessSession } from '../../cli/headless';
import type { RenderRequest, RenderResult } from '../../app/render-api';
import type { OctosortWebGpuApi, RadixCheckRequest, RadixCheckResult, WebGpuStatus } from '../../app/webgpu-api';
import type { OptionalFeature } from '../../src/webgpu/device';

/** The WebGPU page's API as the tests call it. */
export interface WebGpuPage {
  page: Page;
  status(): Promise<WebGpuStatus>;
  render(req: RenderRequest): Promise<RenderResult>;
  restart(disable: OptionalFeature[]): Promise<WebGpuStatus>;
  destroyDevice(): Promise<WebGpuStatus>;
  radixCheck(req: RadixCheckRequest): Promise<RadixCheckResult>;
}

type Win = { octosortWebGpu: OctosortWebGpuApi };

export function webGpuPage(page: Page): WebGpuPage {
  return {
    page,
    status: () => page.evaluate(() => (window as unknown as Win).octosortWebGpu.status()),
    render: (req) => page.evaluate((r) => (window as unknown as Win).octosortWebGpu.render(r), req),
    restart: (disable) => page.evaluate((d) => (window as unknown as Win).octosortWebGpu.restart({ disable: d }), disable),
    destroyDevice: () => page.evaluate(() => (window as unknown as Win).octosortWebGpu.destroyDevice()),
    radixCheck: (req) => page.evaluate((r) => (window as unknown as Win).octosortWebGpu.radixCheck(r), req),
  };
}

/**
 * One headless Chromium per test file with render.html (WebGL2, `session().render`) and
 * webgpu.html (`gpu()`) open side by side. The test fails, not skips, when WebGPU has no
 * adapter: the flags in cli/chromium.ts give SwiftShader's.
 */
export function useWebGpuPages(): { session: () => HeadlessSession; gpu: () => WebGpuPage } {
  let s: HeadlessSession | null = null;
  let g: WebGpuPage | null = null;
  beforeAll(async () => {
    s = await HeadlessSession.start();
    await s.openRenderPage();
    g = webGpuPage(await s.openExtraPage('/webgpu.html'));
    const st = await g.status();
    if (st.unavailable) throw new Error(`WebGPU unavailable in the test browser: ${st.unavailable}`);
  });
  afterAll(async () => {
    await s?.close();
  });
  return {
    session: () => {
      if (!s) throw new Error('headless session did not start');
      return s;
    },
    gpu: () => {
      if (!g) throw new Error('WebGPU page did not open');
      return g;
    },
  };
}

/** An init script that takes navigator.gpu away before any page script runs: a browser without WebGPU. */
export const NO_WEBGPU = "Object.defineProperty(Navigator.prototype, 'gpu', { get: () => undefined, configurable: true });";
