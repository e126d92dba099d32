import { existsSync } from 'node:fs';
import { chromium, type Browser } from 'playwright-core';

/**
 * Finds Chromium: $OCTOSORT_CHROMIUM, then $CHROMIUM_PATH, then Debian's /usr/bin/chromium.
 * No silent skip: without a browser the caller gets one clear line saying how to get one.
 */
export function findChromium(): string {
  for (const p of [process.env.OCTOSORT_CHROMIUM, process.env.CHROMIUM_PATH, '/usr/bin/chromium']) {
    if (p && existsSync(p)) return p;
  }
  throw new Error(
    'Chromium not found: install Debian\'s chromium (apt-get install chromium) or set OCTOSORT_CHROMIUM to a Chromium/Chrome binary.',
  );
}

/**
 * Flags from DESIGN.md: SwiftShader WebGL2 with the extensions we need, WebGPU on the
 * SwiftShader adapter, and no background networking (this machine's network is closed).
 */
export const CHROMIUM_FLAGS = [
  '--headless=new',
  '--no-sandbox',
  '--use-angle=swiftshader',
  '--enable-unsafe-swiftshader',
  '--enable-unsafe-webgpu',
  '--enable-features=Vulkan',
  '--use-webgpu-adapter=swiftshader',
  '--ignore-gpu-blocklist',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
  '--disable-default-apps',
  '--disable-extensions',
  '--no-first-run',
  '--disable-quic',
];

/**
 * For pages that present a WebGPU canvas (the demo): without a Vulkan compositor, headless
 * Chromium's GPU process resets after a few presented WebGPU frames (every device is then
 * "destroyed"). Offscreen WebGPU (webgpu.html, bench.html) does not need it.
 */
export const WEBGPU_CANVAS_FLAGS = ['--use-vulkan=swiftshader'];

export interface LaunchedBrowser {
  browser: Browser;
  close(): Promise<void>;
}

export async function launchChromium(extraArgs: string[] = []): Promise<LaunchedBrowser> {
  const executablePath = findChromium();
  // playwright's launch() always starts Chromium on a fresh temporary profile (its own
  // --user-data-dir, deleted on close), which is what DESIGN.md asks for.
  const browser = await chromium.launch({ executablePath, args: [...CHROMIUM_FLAGS, ...extraArgs], headless: true });
  return {
    browser,
    async close() {
      await browser.close().catch(() => {});
    },
  };
}
