// window.octosortDemo: what the browser tests read (and the settings they change) without
// scraping the menu. Plain JSON values only, so they cross page.evaluate unchanged.
import type { Demo } from './demo';
import { bytesToBase64 } from './base64';
import { loaderStats } from './model-loader';
import type { Notices } from './notices';
import { CAMERA_MODES, type CameraMode } from './settings';

export interface DemoTestHook {
  state(): {
    settings: Demo['settings'];
    camera: ReturnType<Demo['rig']['snapshot']>;
    scenes: string[];
    loading: boolean;
    error: string | null;
    compareFigure: string | null;
    compareError: Demo['loop']['lastCompare'];
  };
  frameCount(): number;
  stats(): ReturnType<Demo['stats']['snapshot']>;
  setCameraMode(mode: CameraMode): boolean;
  /** A setting change exactly as the menu makes it (false: refused). */
  change(key: string, value: unknown): boolean;
  /** GPU bytes held by every live resource of the context (the leak check). */
  gpuBytes(): number;
  /** Order builds the loader asked octosort/worker for so far. */
  orderBuilds(): number;
  /** The budget's estimate for what is shown, and what the scene and methods hold. */
  gpuEstimate(): { estimate: number; held: number } | null;
  prebuiltOrders(): ReturnType<Demo['prebuiltOrders']>;
  /** Per shown object: split pieces carried, and drawn from them (raster-neutral). */
  rasterNeutral(): ReturnType<Demo['rasterNeutral']>;
  /** The menu's method entries as shown: value, text, and whether disabled. */
  menuMethods(): Array<{ id: string; text: string; disabled: boolean; title: string }>;
  /** WebGPU: the last frame's pixels (rows top down, base64) or null; destroying the device (a loss). */
  webGpuPixels(): Promise<{ width: number; height: number; base64: string } | null>;
  loseWebGpu(): boolean;
}

export function installTestHook(demo: Demo, notices: Notices): void {
  const hook: DemoTestHook = {
    state: () => ({
      settings: { ...demo.settings },
      camera: demo.rig.snapshot(),
      scenes: demo.library.names(),
      loading: demo.loading,
      error: notices.errorShown,
      compareFigure: demo.compareFigure,
      compareError: demo.loop.lastCompare,
    }),
    frameCount: () => demo.loop.frames,
    stats: () => demo.stats.snapshot(performance.now()),
    prebuiltOrders: () => demo.prebuiltOrders(),
    rasterNeutral: () => demo.rasterNeutral(),
    setCameraMode: (mode) => (CAMERA_MODES as readonly string[]).includes(mode) && demo.change('camera', mode),
    change: (key, value) => demo.change(key as never, value as never),
    gpuBytes: () => demo.gpuBytes,
    orderBuilds: () => loaderStats.orderBuilds,
    gpuEstimate: () => demo.gpuEstimate(),
    menuMethods: () => {
      const select = document.querySelector<HTMLSelectElement>('#menu-gui select');
      return [...(select?.options ?? [])].map((o) => ({ id: o.value, text: o.text, disabled: o.disabled, title: o.title }));
    },
    webGpuPixels: async () => {
      const p = await demo.webGpuView?.pixels();
      return p ? { width: p.width, height: p.height, base64: bytesToBase64(p.data) } : null;
    },
    loseWebGpu: () => {
      if (!demo.webGpuView) return false;
      demo.webGpuView.ctx.destroy();
      return true;
    },
  };
  (window as unknown as { octosortDemo: DemoTestHook }).octosortDemo = hook;
}
