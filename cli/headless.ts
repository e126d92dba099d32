import type { Page } from 'playwright-core';
import type { OctosortWebGpuApi, WebGpuStatus } from '../app/webgpu-api';
import type { OctosortPageApi, RenderRequest, RenderResult, SceneDescription, SceneRequest } from '../app/render-api';
import type { LaunchedBrowser } from './chromium';
import { startServer } from './server';

/**
 * A running headless session: dev server + Chromium + one page. Collects console errors and
 * page errors so callers (tests above all) can assert there were none.
 */
export class HeadlessSession {
  readonly errors: string[] = [];
  /** Console warnings (degraded modes, e.g. a worker that fell back to the page's thread). */
  readonly warnings: string[] = [];

  private constructor(
    readonly url: string,
    private readonly closeServer: () => Promise<void>,
    private readonly launched: LaunchedBrowser,
    readonly page: Page,
    private readonly initScript?: string,
  ) {
    this.listen(page);
  }

  private listen(page: Page): void {
    page.on('console', (m) => {
      if (m.type() === 'error') this.errors.push(m.text());
      if (m.type() === 'warning') this.warnings.push(m.text());
    });
    page.on('pageerror', (e) => this.errors.push(String(e)));
  }

  /**
   * A second page in the same browser (e.g. webgpu.html beside render.html, so one test
   * renders a request on both backends), its errors collected with the first page's.
   */
  async openExtraPage(path: string, readyTitle = /ready/): Promise<Page> {
    const page = await this.launched.browser.newPage();
    if (this.initScript) await page.addInitScript(this.initScript);
    this.listen(page);
    await page.goto(this.url + path);
    await page.waitForFunction((re) => new RegExp(re).test(document.title), readyTitle.source, { timeout: 120_000 });
    return page;
  }

  /**
   * `initScript` runs in every page of the session before the page's own scripts (tests use
   * it to take navigator.gpu away and see how the project reports a browser without WebGPU).
   * `extraArgs` are Chromium flags beyond CHROMIUM_FLAGS (e.g. WEBGPU_CANVAS_FLAGS).
   */
  static async start(options: { initScript?: string; extraArgs?: string[] } = {}): Promise<HeadlessSession> {
    const { url, close } = await devServer();
    let launched: LaunchedBrowser | null = null;
    try {
      // playwright-core takes about 1.5 s to import: only a run that starts a browser pays it,
      // not one that ends at an argument error (the CLI imports this module for every command).
      const { launchChromium } = await import('./chromium');
      launched = await launchChromium(options.extraArgs);
      const page = await launched.browser.newPage();
      if (options.initScript) await page.addInitScript(options.initScript);
      return new HeadlessSession(url, close, launched, page, options.initScript);
    } catch (e) {
      await launched?.close();
      await close();
      throw e;
    }
  }

  /** Opens a project page (e.g. '/render.html') and waits for its `ready` title. */
  async open(path: string, readyTitle = /ready/): Promise<void> {
    await this.page.goto(this.url + path);
    await this.page.waitForFunction((re) => new RegExp(re).test(document.title), readyTitle.source, { timeout: 120_000 });
  }

  async openRenderPage(): Promise<void> {
    await this.open('/render.html');
  }

  /** Opens webgpu.html (the WebGPU twin of render.html) on this session's page. */
  async openWebGpuPage(): Promise<void> {
    await this.open('/webgpu.html');
  }

  webGpuStatus(): Promise<WebGpuStatus> {
    return this.page.evaluate(() => (window as unknown as { octosortWebGpu: OctosortWebGpuApi }).octosortWebGpu.status());
  }

  renderWebGpu(req: RenderRequest): Promise<RenderResult> {
    return this.page.evaluate((r) => (window as unknown as { octosortWebGpu: OctosortWebGpuApi }).octosortWebGpu.render(r), req);
  }

  render(req: RenderRequest): Promise<RenderResult> {
    return this.page.evaluate((r) => (window as unknown as { octosort: OctosortPageApi }).octosort.render(r), req);
  }

  describeScene(req: SceneRequest): Promise<SceneDescription> {
    return this.page.evaluate((r) => (window as unknown as { octosort: OctosortPageApi }).octosort.describeScene(r), req);
  }

  evaluate<T>(fn: (api: OctosortPageApi) => T | Promise<T>): Promise<T> {
    return this.page.evaluate(`(${fn.toString()})(window.octosort)`) as Promise<T>;
  }

  async close(): Promise<void> {
    await this.launched.close();
    await this.closeServer();
  }
}

/**
 * The dev server a session talks to: the one named by $OCTOSORT_DEV_SERVER_URL when set (the
 * browser tests' global setup starts one for the whole run, so each test file neither pays a
 * server start nor re-transforms the same ~200 modules), else a fresh one owned and closed by
 * the session. The shared one is closed by whoever started it, never by a session.
 */
async function devServer(): Promise<{ url: string; close: () => Promise<void> }> {
  const shared = process.env[DEV_SERVER_URL_ENV];
  if (shared) return { url: shared, close: async () => {} };
  const { url, server } = await startServer();
  return { url, close: () => server.close() };
}

/** The environment variable naming an already running dev server of this project. */
export const DEV_SERVER_URL_ENV = 'OCTOSORT_DEV_SERVER_URL';
