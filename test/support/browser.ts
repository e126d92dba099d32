import type { Page } from 'playwright-core';
import { afterAll, beforeAll } from 'vitest';
import type { ThreePageApi } from '../../app/three-api';
import { HeadlessSession } from '../../cli/headless';

/**
 * One headless Chromium session per test file, opened on the render page. A missing
 * Chromium fails the file with the finder's message (no silent skip).
 */
export function useRenderPage(): { session: () => HeadlessSession } {
  let s: HeadlessSession | null = null;
  beforeAll(async () => {
    s = await HeadlessSession.start();
    await s.openRenderPage();
  });
  afterAll(async () => {
    await s?.close();
  });
  return {
    session: () => {
      if (!s) throw new Error('headless session did not start');
      return s;
    },
  };
}

export function decodePixels(b64: string): Uint8Array {
  return new Uint8Array(Buffer.from(b64, 'base64'));
}

export function pixelAt(pixels: Uint8Array, width: number, x: number, yFromTop: number): [number, number, number, number] {
  const i = (yFromTop * width + x) * 4;
  return [pixels[i], pixels[i + 1], pixels[i + 2], pixels[i + 3]];
}

/** Pixels that are not black: a guard that a comparison compared something. */
export function coveredPixels(r: { pixels: string }): number {
  const p = decodePixels(r.pixels);
  let n = 0;
  for (let i = 0; i < p.length; i += 4) if (p[i] || p[i + 1] || p[i + 2]) n++;
  return n;
}

/**
 * three.html (the three.js adapter's test page) in a second page of the render session's
 * browser, opened once per file after `useRenderPage`'s session: its console errors go to the
 * session's `errors`, so a file's final `errors` check covers both pages. `call` runs `fn` on
 * the page's `window.octosortThree` with a JSON argument (a function source, so the test's
 * closures are not captured).
 */
export function useThreePage(session: () => HeadlessSession): {
  page: () => Page;
  call: <T>(fn: (api: ThreePageApi, arg: never) => Promise<T>, arg?: unknown) => Promise<T>;
} {
  let three: Page | null = null;
  beforeAll(async () => {
    const s = session();
    const browser = s.page.context().browser();
    if (!browser) throw new Error('no browser behind the session page');
    const p = await (await browser.newContext({ viewport: { width: 300, height: 300 } })).newPage();
    p.on('console', (m) => { if (m.type() === 'error') s.errors.push(`three.html: ${m.text()}`); });
    p.on('pageerror', (e) => s.errors.push(`three.html: ${String(e)}`));
    await p.goto(`${s.url}/three.html`);
    await p.waitForFunction(() => /ready/.test(document.title), undefined, { timeout: 120_000 });
    three = p;
  });
  const page = (): Page => {
    if (!three) throw new Error('three.html did not open');
    return three;
  };
  return {
    page,
    call: <T>(fn: (api: ThreePageApi, arg: never) => Promise<T>, arg?: unknown) =>
      page().evaluate(`(${fn.toString()})(window.octosortThree, ${JSON.stringify(arg ?? null)})`) as Promise<T>,
  };
}
