import { readFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { bakeModelFile } from '../../src/io/baked/write';
import { layersObj } from '../io/baked-helpers';
import { accessorValues, joinGlb, orderAccessor, splitGlb } from '../io/baked-helpers';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { PNG } from 'pngjs';
import { HeadlessSession } from '../../cli/headless';
import type { DemoTestHook } from '../../app/test-hook';

// The demo page as a user meets it: menu, statistics, URL state, dropped files, the compare
// view, and the failure cases (a lost context, a method or WebGL2 the browser lacks).
// Small viewport: SwiftShader renders a default-scene frame in 50-200 ms.

const VIEW = { width: 640, height: 400 };
let s: HeadlessSession;
const warnings: string[] = [];

beforeAll(async () => {
  s = await HeadlessSession.start();
  s.page.on('console', (m) => {
    if (m.type() === 'warning') warnings.push(m.text());
  });
  await s.page.setViewportSize(VIEW);
});

afterAll(async () => {
  await s?.close();
});

type State = ReturnType<DemoTestHook['state']>;
const demo = <T>(expr: string, page = s.page) => page.evaluate(`window.octosortDemo.${expr}`) as Promise<T>;
const state = () => demo<State>('state()');
const frames = () => demo<number>('frameCount()');

async function open(query = ''): Promise<void> {
  await s.open(`/index.html${query}`);
}

async function settle(n = 2, page = s.page): Promise<void> {
  const start = await demo<number>('frameCount()', page);
  await page.waitForFunction((t) => (window as unknown as { octosortDemo: DemoTestHook }).octosortDemo.frameCount() >= t, start + n, { timeout: 60_000 });
}

/** RGBA pixels of the page as shown (menu included). */
async function screenshot(): Promise<PNG> {
  return PNG.sync.read(await s.page.screenshot());
}

/** Pixels right of the menu (x >= 310) that are not the black background. */
function litPixels(png: PNG): number {
  let n = 0;
  for (let y = 0; y < png.height; y++) {
    for (let x = 310; x < png.width; x++) {
      const o = (y * png.width + x) * 4;
      if (png.data[o] + png.data[o + 1] + png.data[o + 2] > 30) n++;
    }
  }
  return n;
}

type Box = { x: number; y: number; width: number; height: number };

/** Pixels right of the menu (whose statistics change by themselves) that differ, outside `skip` (a notice). */
function differingPixels(a: PNG, b: PNG, skip: Box | null = null): number {
  let n = 0;
  for (let y = 0; y < a.height; y++) {
    for (let x = 310; x < a.width; x++) {
      // The box's fractional edges are blended into the pixels around it: skip one more pixel.
      if (skip && x >= Math.floor(skip.x) - 1 && x <= Math.ceil(skip.x + skip.width) && y >= Math.floor(skip.y) - 1 && y <= Math.ceil(skip.y + skip.height)) continue;
      const o = (y * a.width + x) * 4;
      if (Math.abs(a.data[o] - b.data[o]) + Math.abs(a.data[o + 1] - b.data[o + 1]) + Math.abs(a.data[o + 2] - b.data[o + 2]) > 6) n++;
    }
  }
  return n;
}

/** The page's URL parameter; URL writes are batched (250 ms), so read it with expect.poll. */
const urlParam = (k: string) => new URL(s.page.url()).searchParams.get(k);

const menuSelect = (name: string) => s.page.locator('#menu .lil-controller', { has: s.page.locator('.lil-name', { hasText: new RegExp(`^${name}$`) }) }).locator('select');
const menuCheckbox = (name: string) => s.page.locator('#menu .lil-controller', { has: s.page.locator('.lil-name', { hasText: new RegExp(`^${name}$`) }) }).locator('input[type=checkbox]');

/** Drops files on the page the way a browser delivers a drag from the desktop. */
async function dropFiles(files: Array<{ name: string; text: string }>): Promise<void> {
  await s.page.evaluate((fs) => {
    const dt = new DataTransfer();
    for (const f of fs) dt.items.add(new File([f.text], f.name, { type: 'application/octet-stream' }));
    const target = document.getElementById('view')!;
    target.dispatchEvent(new DragEvent('dragenter', { dataTransfer: dt, bubbles: true, cancelable: true }));
    target.dispatchEvent(new DragEvent('dragover', { dataTransfer: dt, bubbles: true, cancelable: true }));
    target.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
  }, files);
}

/** An octahedron: 6 vertices, 8 faces, big and bright in the middle of the view. */
const OCTAHEDRON = [
  'v 1 0 0', 'v -1 0 0', 'v 0 1 0', 'v 0 -1 0', 'v 0 0 1', 'v 0 0 -1',
  'f 1 3 5', 'f 3 2 5', 'f 2 4 5', 'f 4 1 5', 'f 3 1 6', 'f 2 3 6', 'f 4 2 6', 'f 1 4 6',
].join('\n');

describe('demo page', () => {
  it('loads with no console errors and shows statistics after a second of rendering', async () => {
    await open();
    await s.page.waitForTimeout(1200);
    await settle();
    const st = await demo<ReturnType<DemoTestHook['stats']>>('stats()');
    expect(st.fps).toBeGreaterThan(0);
    expect(st.cpuMs).toEqual(expect.any(Number));
    expect(st.triangles).toBeGreaterThan(1000);
    expect(st.drawCalls).toBeGreaterThan(0);
    expect(st.bytes).toBeGreaterThan(100_000);
    // What the menu shows, refreshed every 200 ms.
    await s.page.waitForTimeout(300);
    const cell = (k: string) => s.page.locator(`#stats [data-stat=${k}]`).textContent();
    expect(Number(await cell('fps'))).toBeGreaterThan(0);
    expect(await cell('cpu')).toMatch(/^\d+\.\d\d ms$/);
    expect(await cell('gpu')).toMatch(/^(\d+\.\d\d ms|n\/a|\u2013)$/);
    expect(await cell('memory')).toMatch(/^\d+\.\d+ MB$/);
    expect(Number((await cell('triangles'))!.replace(/,/g, ''))).toBe(st.triangles);
    expect(s.errors).toEqual([]);
  });

  it('changing the method in the menu changes the image', async () => {
    await open('?method=none&camera=orbit');
    await settle(3);
    const a = await screenshot();
    await settle(2);
    // The control: with nothing changed, the image is the same.
    expect(differingPixels(a, await screenshot())).toBe(0);
    await menuSelect('Method').selectOption('sort');
    await settle(3);
    expect((await state()).settings.method).toBe('sort');
    const b = await screenshot();
    expect(differingPixels(a, b)).toBeGreaterThan(500);
    await expect.poll(() => urlParam('method')).toBe('sort');
    expect(s.errors).toEqual([]);
  });

  it('the load multiplier draws the scene that many times per frame', async () => {
    await open('?method=none&scene=sphere&load=1');
    await settle(2);
    const one = await demo<ReturnType<DemoTestHook['stats']>>('stats()');
    const field = s.page.locator('#menu .lil-controller', { has: s.page.locator('.lil-name', { hasText: /^Load multiplier$/ }) }).locator('input');
    await field.fill('4');
    await field.press('Enter');
    await settle(3);
    const four = await demo<ReturnType<DemoTestHook['stats']>>('stats()');
    expect((await state()).settings.load).toBe(4);
    expect(four.triangles).toBe(4 * one.triangles);
    expect(four.drawCalls).toBe(4 * one.drawCalls);
    await expect.poll(() => urlParam('load')).toBe('4');
  });

  it('the menu collapses to one small button and opens again', async () => {
    await open();
    const title = s.page.locator('#menu-gui > .lil-title');
    await title.click();
    // lil-gui animates the height; on a loaded machine that takes longer than its nominal time.
    const box = async () => (await s.page.locator('#menu-gui').boundingBox())!;
    await expect.poll(async () => { const b = await box(); return b.width < 140 && b.height < 40; }, { timeout: 10_000 }).toBe(true);
    await title.click();
    await expect.poll(async () => (await box()).height, { timeout: 10_000 }).toBeGreaterThan(200);
    expect(await s.page.locator('#menu a[href="bench.html"]').textContent()).toMatch(/Benchmark/);
  });

  it('starts from the URL, writes changes back, and ignores invalid values with a warning', async () => {
    const query = '?method=mcfo&camera=test&alpha=0.25&load=3&scene=sphere&shading=position&bg=light&compare=0';
    await open(query);
    await settle();
    expect((await state()).settings).toMatchObject({
      method: 'mcfo', camera: 'test', alpha: 0.25, load: 3, scene: 'sphere', shading: 'position', bg: 'light', compare: false,
    });
    expect(await menuSelect('Method').inputValue()).toBe('mcfo');
    await menuSelect('Shading').selectOption('lit');
    await menuCheckbox('Dark background').check();
    await expect.poll(() => urlParam('shading')).toBe('lit');
    await expect.poll(() => urlParam('bg')).toBe('dark');
    expect(urlParam('method')).toBe('mcfo');
    expect(urlParam('load')).toBe('3');
    expect(urlParam('camera')).toBe('test');

    warnings.length = 0;
    await open('?method=bogus&alpha=7&load=0&camera=spin&scene=nowhere');
    const st = await state();
    expect(st.settings).toMatchObject({ method: 'octosort', alpha: 0.5, load: 1, camera: 'orbit', scene: 'default' });
    for (const k of ['method', 'alpha', 'load', 'camera', 'scene']) expect(warnings.some((w) => w.includes(`${k}=`))).toBe(true);
    expect(s.errors).toEqual([]);
  });

  it('a dropped OBJ becomes a scene in the list and is rendered', async () => {
    await open('?method=octosort&scene=default');
    await s.page.locator('#menu-gui > .lil-title').click(); // collapse the menu: the model is centred
    await dropFiles([{ name: 'octahedron.obj', text: OCTAHEDRON }]);
    await s.page.waitForFunction(() => (window as unknown as { octosortDemo: DemoTestHook }).octosortDemo.state().settings.scene === 'octahedron.obj', null, { timeout: 60_000 });
    await settle(3);
    const st = await state();
    expect(st.scenes).toContain('octahedron.obj');
    expect(await menuSelect('Scene').locator('option', { hasText: 'octahedron.obj' }).count()).toBe(1);
    const st2 = await demo<ReturnType<DemoTestHook['stats']>>('stats()');
    expect(st2.triangles).toBe(8);
    // The worker built the 8 octant orders and, the mesh being small, all 18 outside orders.
    expect(await demo('prebuiltOrders()')).toMatchObject([{ fixed: true, outside: true }]);
    expect(litPixels(await screenshot())).toBeGreaterThan(2000);
    expect(await s.page.locator('#load-error').isHidden()).toBe(true);
    expect(s.errors).toEqual([]);
  });

  it('the file picker button loads a model too (ASCII STL)', async () => {
    await open('?method=none&scene=sphere');
    const tetra = ['solid t', ...[[0, 0, 0, 1, 0, 0, 0, 1, 0], [0, 0, 0, 0, 0, 1, 1, 0, 0], [0, 0, 0, 0, 1, 0, 0, 0, 1], [1, 0, 0, 0, 0, 1, 0, 1, 0]].map(
      (v) => `facet normal 0 0 0\nouter loop\nvertex ${v.slice(0, 3).join(' ')}\nvertex ${v.slice(3, 6).join(' ')}\nvertex ${v.slice(6).join(' ')}\nendloop\nendfacet`,
    ), 'endsolid t'].join('\n');
    const chooser = s.page.waitForEvent('filechooser');
    await s.page.locator('#menu button', { hasText: /Load model/ }).click();
    await (await chooser).setFiles({ name: 'tetra.stl', mimeType: 'model/stl', buffer: Buffer.from(tetra) });
    await s.page.waitForFunction(() => (window as unknown as { octosortDemo: DemoTestHook }).octosortDemo.state().settings.scene === 'tetra.stl', null, { timeout: 60_000 });
    await settle(2);
    expect((await demo<ReturnType<DemoTestHook['stats']>>('stats()')).triangles).toBe(4);
    expect(s.errors).toEqual([]);
  });

  it('a file that loads with notices (animations ignored) shows them, and renders', async () => {
    await open('?scene=sphere');
    await settle();
    const text = readFileSync(resolve(__dirname, '../fixtures/gltf/malformed-animations.gltf'), 'utf8');
    await dropFiles([{ name: 'malformed-animations.gltf', text }]);
    const notice = s.page.locator('#load-notice');
    await notice.waitFor({ state: 'visible', timeout: 60_000 });
    expect(await notice.textContent()).toBe('malformed-animations.gltf: 2 animations ignored (the mesh is drawn at rest)');
    await expect.poll(async () => (await state()).settings.scene, { timeout: 30_000 }).toBe('malformed-animations.gltf');
    expect(await s.page.locator('#load-error').isHidden()).toBe(true);
    expect(s.errors).toEqual([]);
  });

  it('a dropped baked .glb uses its stored orders: no order building, no notice', async () => {
    await open('?scene=sphere&method=octosort');
    await settle();
    const obj = readFileSync(resolve(__dirname, '../../examples/webgl/teapot.obj'));
    const baked = await bakeModelFile('teapot.obj', new Uint8Array(obj), { outside: true });
    const before = await demo<number>('orderBuilds()');
    await s.page.evaluate(([name, b64]) => {
      const dt = new DataTransfer();
      dt.items.add(new File([Uint8Array.from(atob(b64), (c) => c.charCodeAt(0))], name));
      const target = document.getElementById('view')!;
      for (const type of ['dragenter', 'dragover', 'drop']) target.dispatchEvent(new DragEvent(type, { dataTransfer: dt, bubbles: true, cancelable: true }));
    }, ['teapot-baked.glb', Buffer.from(baked.glb).toString('base64')] as const);
    await expect.poll(async () => (await state()).settings.scene, { timeout: 60_000 }).toBe('teapot-baked.glb');
    await settle(2);
    expect(await demo<number>('orderBuilds()')).toBe(before);
    expect(await demo<Array<{ fixed: boolean; outside: boolean }>>('prebuiltOrders()')).toEqual([{ name: 'teapot-baked', fixed: true, outside: true, repaired: false }]);
    expect(await s.page.locator('#load-notice').isHidden()).toBe(true);
    expect(await s.page.locator('#load-error').isHidden()).toBe(true);
    // A repaired bake (--orders repaired): its repaired orders arrive with it, checked, and nothing is built.
    const repaired = await bakeModelFile('layers.obj', layersObj(3, 0.15), { orders: 'repaired' });
    await s.page.evaluate(([name, b64]) => {
      const dt = new DataTransfer();
      dt.items.add(new File([Uint8Array.from(atob(b64), (c) => c.charCodeAt(0))], name));
      const target = document.getElementById('view')!;
      for (const type of ['dragenter', 'dragover', 'drop']) target.dispatchEvent(new DragEvent(type, { dataTransfer: dt, bubbles: true, cancelable: true }));
    }, ['layers-repaired.glb', Buffer.from(repaired.glb).toString('base64')] as const);
    await expect.poll(async () => (await state()).settings.scene, { timeout: 60_000 }).toBe('layers-repaired.glb');
    await settle(2);
    expect(await demo<number>('orderBuilds()')).toBe(before);
    expect(await demo<Array<{ fixed: boolean; outside: boolean }>>('prebuiltOrders()')).toEqual([{ name: 'layers-repaired', fixed: true, outside: true, repaired: true }]);
    expect(await s.page.locator('#load-notice').isHidden()).toBe(true);
    expect(await s.page.locator('#load-error').isHidden()).toBe(true);
    expect(s.errors).toEqual([]);
  });

  it('a baked .glb draws the image of its unbaked file; a corrupted one shows the notice, builds, and draws it too', async () => {
    await open('?scene=sphere&method=octosort&camera=orbit');
    await settle();
    const obj = readFileSync(resolve(__dirname, '../../examples/webgl/teapot.obj'));
    const baked = (await bakeModelFile('teapot.obj', new Uint8Array(obj), { outside: true })).glb;
    // Corrupted in the test: octant 2's first and last triangles swapped (not sorted by its key).
    const bad = splitGlb(baked);
    const v = accessorValues(bad.json, bad.bin, orderAccessor(bad.json, 'octants', 2));
    [v[0], v[v.length - 1]] = [v[v.length - 1], v[0]];
    const drop = async (name: string, bytes: Uint8Array) => {
      await s.page.evaluate(([n, b64]) => {
        const dt = new DataTransfer();
        dt.items.add(new File([Uint8Array.from(atob(b64), (c) => c.charCodeAt(0))], n));
        const target = document.getElementById('view')!;
        for (const type of ['dragenter', 'dragover', 'drop']) target.dispatchEvent(new DragEvent(type, { dataTransfer: dt, bubbles: true, cancelable: true }));
      }, [name, Buffer.from(bytes).toString('base64')] as const);
      await expect.poll(async () => (await state()).settings.scene, { timeout: 60_000 }).toBe(name);
      await settle(3);
    };
    const builds = () => demo<number>('orderBuilds()');
    const b0 = await builds();
    await drop('teapot.obj', obj);
    expect(await builds()).toBe(b0 + 1);
    const unbaked = await screenshot();
    expect(litPixels(unbaked)).toBeGreaterThan(2000);
    await drop('teapot-baked.glb', baked);
    expect(await builds()).toBe(b0 + 1);
    expect(differingPixels(unbaked, await screenshot())).toBe(0);
    await drop('teapot-bad.glb', joinGlb(bad.json, bad.bin));
    const notice = s.page.locator('#load-notice');
    await notice.waitFor({ state: 'visible', timeout: 60_000 });
    expect(await notice.textContent()).toMatch(/^teapot-bad\.glb: .*accessor \d+ \(octant 2\) is not sorted farthest first/);
    expect(await builds()).toBe(b0 + 2);
    expect(await demo<Array<{ fixed: boolean }>>('prebuiltOrders()')).toMatchObject([{ name: 'teapot-bad' }]);
    const box = await notice.boundingBox();
    expect(differingPixels(unbaked, await screenshot(), box)).toBe(0);
    expect(await s.page.locator('#load-error').isHidden()).toBe(true);
    expect(s.errors).toEqual([]);
  });

  it('a dropped prepare=all bake is drawn from its pieces (raster-neutral), also when its orders are refused', async () => {
    await open('?scene=sphere&method=octosort');
    await settle();
    const obj = readFileSync(resolve(__dirname, '../../examples/webgl/teapot.obj'));
    const baked = (await bakeModelFile('teapot.obj', new Uint8Array(obj), { prepare: 'all', outside: true })).glb;
    const bad = splitGlb(baked);
    const v = accessorValues(bad.json, bad.bin, orderAccessor(bad.json, 'octants', 2));
    [v[0], v[v.length - 1]] = [v[v.length - 1], v[0]];
    const drop = async (name: string, bytes: Uint8Array) => {
      await s.page.evaluate(([n, b64]) => {
        const dt = new DataTransfer();
        dt.items.add(new File([Uint8Array.from(atob(b64), (c) => c.charCodeAt(0))], n));
        const target = document.getElementById('view')!;
        for (const type of ['dragenter', 'dragover', 'drop']) target.dispatchEvent(new DragEvent(type, { dataTransfer: dt, bubbles: true, cancelable: true }));
      }, [name, Buffer.from(bytes).toString('base64')] as const);
      await expect.poll(async () => (await state()).settings.scene, { timeout: 60_000 }).toBe(name);
      await settle(2);
    };
    await drop('teapot-all.glb', baked);
    expect(await demo<ReturnType<DemoTestHook['rasterNeutral']>>('rasterNeutral()')).toEqual([{ name: 'teapot-all', pieces: true, drawnAsPieces: true }]);
    const good = await screenshot();
    // Orders refused: built in the worker from the transferred vertices; the pieces stay the file's.
    await drop('teapot-all-bad.glb', joinGlb(bad.json, bad.bin));
    expect(await demo<ReturnType<DemoTestHook['rasterNeutral']>>('rasterNeutral()')).toEqual([{ name: 'teapot-all-bad', pieces: true, drawnAsPieces: true }]);
    const box = await s.page.locator('#load-notice').boundingBox();
    expect(differingPixels(good, await screenshot(), box)).toBe(0);
    expect(s.errors).toEqual([]);
  });

  it('a malformed file shows its error and the previous scene keeps rendering', async () => {
    await open('?scene=sphere');
    await settle();
    const evil = '<img src=x onerror="window.__pwned=1">.obj';
    await dropFiles([{ name: evil, text: 'v 1 2\nf 1 2 3\n' }]);
    const error = s.page.locator('#load-error');
    await error.waitFor({ state: 'visible', timeout: 60_000 });
    const text = (await error.textContent())!;
    expect(text).toContain(evil); // shown as text, file name and all
    expect(text).toMatch(/line 1/);
    expect(await s.page.locator('#load-error img').count()).toBe(0);
    const f0 = await frames();
    await s.page.waitForTimeout(500);
    await settle(3);
    expect(await frames()).toBeGreaterThan(f0 + 2);
    const st = await state();
    expect(st.settings.scene).toBe('sphere');
    expect(st.scenes).not.toContain(evil);
    expect(await s.page.evaluate(() => (window as unknown as { __pwned?: number }).__pwned)).toBeUndefined();
    expect(s.errors).toEqual([]);
  });

  it('a 1M-triangle file loads in the worker with progress while the page keeps rendering', async () => {
    await open('?method=none&scene=sphere');
    await settle();
    const r = await s.page.evaluate(async () => {
      // A binary STL height field, n x n quads of 2 triangles: 1,008,200 triangles, 50 MB.
      const n = 710;
      const count = n * n * 2;
      const dv = new DataView(new ArrayBuffer(84 + 50 * count));
      dv.setUint32(80, count, true);
      let o = 84;
      const put = (x: number, z: number) => {
        dv.setFloat32(o, x, true);
        dv.setFloat32(o + 4, Math.sin(x * 0.05) * Math.cos(z * 0.05) * 10, true);
        dv.setFloat32(o + 8, z, true);
        o += 12;
      };
      for (let i = 0; i < n; i++) {
        for (let j = 0; j < n; j++) {
          o += 12; put(i, j); put(i + 1, j); put(i + 1, j + 1); o += 2;
          o += 12; put(i, j); put(i + 1, j + 1); put(i, j + 1); o += 2;
        }
      }
      const demo = (window as unknown as { octosortDemo: DemoTestHook }).octosortDemo;
      // Frames rendered while each progress label was up.
      const seen: Array<{ label: string; frame: number }> = [];
      const label = document.querySelector('.load-progress-label')!;
      new MutationObserver(() => seen.push({ label: label.textContent ?? '', frame: demo.frameCount() })).observe(label, { childList: true, characterData: true, subtree: true });
      const dt = new DataTransfer();
      dt.items.add(new File([dv.buffer], 'field.stl'));
      window.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
      const t0 = performance.now();
      while (demo.state().settings.scene !== 'field.stl' && !demo.state().error && performance.now() - t0 < 120_000) await new Promise((res) => setTimeout(res, 50));
      return { seen, state: demo.state(), frame: demo.frameCount() };
    });
    expect(r.state.error).toBeNull();
    expect(r.state.settings.scene).toBe('field.stl');
    const first = (re: RegExp) => r.seen.find((e) => re.test(e.label));
    const reading = first(/^Reading field\.stl/), parsing = first(/^Parsing field\.stl/), preparing = first(/^Preparing field\.stl/);
    expect(reading && parsing && preparing).toBeTruthy();
    // The page rendered frames while the worker parsed: nothing froze it.
    expect(preparing!.frame - parsing!.frame).toBeGreaterThanOrEqual(2);
    await settle(2);
    expect((await demo<ReturnType<DemoTestHook['stats']>>('stats()')).triangles).toBe(1_008_200);
    // Octant orders from the worker; outside orders over the memory budget are left to
    // octosort's resident slots (built one at a time when the camera needs them).
    expect(await demo<Array<{ fixed: boolean; outside: boolean }>>('prebuiltOrders()')).toMatchObject([{ fixed: true, outside: false }]);
    expect(s.errors).toEqual([]);
  });

  it('preprocessing (splitting) is a setting: from the URL, in the menu, run in the worker', async () => {
    await open('?method=octosort&scene=teapot&prepare=none');
    await settle(2);
    const plain = (await demo<ReturnType<DemoTestHook['stats']>>('stats()')).triangles;
    // Unsplit: no pieces, drawn as it is.
    expect(await demo<ReturnType<DemoTestHook['rasterNeutral']>>('rasterNeutral()')).toEqual([{ name: 'teapot', pieces: false, drawnAsPieces: false }]);
    await s.page.evaluate(() => {
      const label = document.querySelector('.load-progress-label')!;
      const seen: string[] = ((window as unknown as { labels: string[] }).labels = []);
      new MutationObserver(() => seen.push(label.textContent ?? '')).observe(label, { childList: true, characterData: true, subtree: true });
    });
    await menuSelect('Preprocess').selectOption({ label: 'split both' });
    await s.page.waitForFunction(() => (window as unknown as { octosortDemo: DemoTestHook }).octosortDemo.state().settings.prepare === 'all', null, { timeout: 60_000 });
    await settle(2);
    // The teapot's handle, spout and lid cross its body: splitting adds triangles.
    expect((await demo<ReturnType<DemoTestHook['stats']>>('stats()')).triangles).toBeGreaterThan(plain);
    await expect.poll(() => urlParam('prepare')).toBe('all');
    // The worker reports its splitting stage.
    const labels = await s.page.evaluate(() => (window as unknown as { labels: string[] }).labels);
    expect(labels.some((l) => /^Preprocessing teapot \(split both\)/.test(l))).toBe(true);
    // The split's pieces came back from the worker: octosort draws it raster-neutrally, as
    // the render page and the CLI do.
    expect(await demo<ReturnType<DemoTestHook['rasterNeutral']>>('rasterNeutral()')).toEqual([{ name: 'teapot', pieces: true, drawnAsPieces: true }]);
    expect(s.errors).toEqual([]);
  });

  it('compare view: split screen with the live error against the ground truth', async () => {
    // The sphere: peeling the default scene's sponge takes SwiftShader most of a second.
    await open('?method=none&scene=sphere&compare=1');
    const measured = (method: string) =>
      s.page.waitForFunction((m) => (window as unknown as { octosortDemo: DemoTestHook }).octosortDemo.state().compareError?.method === m, method, { timeout: 60_000 });
    await measured('none');
    const none = (await state()).compareError!.error;
    expect(await s.page.locator('#compare-figure').textContent()).toMatch(/MAE \d+\.\d+\/255, [\d.<]+% of [\d,]+ covered pixels/);
    expect(await s.page.locator('.compare-heat').isVisible()).toBe(true);
    await menuSelect('Method').selectOption('sort');
    await measured('sort');
    const sorted = (await state()).compareError!.error;
    // The unsorted draw is far from the truth; a per-frame sort is close.
    expect(none.pctOver2).toBeGreaterThan(5);
    expect(sorted.mae).toBeLessThan(none.mae / 3);
    // The heat map marks exactly the pixels the figure counts (over 2/255), opaque, and is
    // transparent everywhere else, so the image under it stays clean.
    const heat = () => s.page.evaluate(() => {
      const c = document.querySelector('.compare-heat') as HTMLCanvasElement;
      const d = c.getContext('2d')!.getImageData(0, 0, c.width, c.height).data;
      let opaque = 0, partial = 0;
      for (let i = 3; i < d.length; i += 4) if (d[i] === 255) opaque++; else if (d[i] !== 0) partial++;
      return { opaque, partial };
    });
    await expect.poll(async () => {
      const e = (await state()).compareError!.error;
      const h = await heat();
      return h.partial === 0 && h.opaque === Math.round((e.pctOver2 / 100) * e.pixels);
    }, { timeout: 10_000 }).toBe(true);
    await menuSelect('Method').selectOption('none');
    await measured('none');
    const marked = await heat();
    expect(marked.opaque).toBeGreaterThan(1000);
    await menuCheckbox('Split view').uncheck();
    await settle();
    expect((await state()).compareFigure).toBeNull();
    expect(await s.page.locator('.compare').isHidden()).toBe(true);
    await expect.poll(() => urlParam('compare')).toBe('0');
    expect(s.errors).toEqual([]);
  });

  it('a lost context pauses rendering and it resumes on restore', async () => {
    await open('?method=octosort&scene=sphere');
    await settle();
    await s.page.evaluate(() => {
      const gl = (document.getElementById('view') as HTMLCanvasElement).getContext('webgl2')!;
      (window as unknown as { lose: WEBGL_lose_context }).lose = gl.getExtension('WEBGL_lose_context')!;
      (window as unknown as { lose: WEBGL_lose_context }).lose.loseContext();
    });
    await s.page.locator('#message').waitFor({ state: 'visible' });
    await s.page.waitForTimeout(200);
    const paused = await frames();
    await s.page.waitForTimeout(500);
    expect(await frames()).toBe(paused);
    await s.page.evaluate(() => (window as unknown as { lose: WEBGL_lose_context }).lose.restoreContext());
    await settle(3);
    expect(await s.page.locator('#message').isHidden()).toBe(true);
    expect(litPixels(await screenshot())).toBeGreaterThan(2000);
    expect(s.errors).toEqual([]);
  });

  it('fills the window at devicePixelRatio and follows resizes', async () => {
    await open('?scene=sphere');
    await settle();
    const size = () => s.page.evaluate(() => [(document.getElementById('view') as HTMLCanvasElement).width, (document.getElementById('view') as HTMLCanvasElement).height, devicePixelRatio]);
    const [w, h, dpr] = await size();
    expect([w, h]).toEqual([Math.round(VIEW.width * dpr), Math.round(VIEW.height * dpr)]);
    await s.page.setViewportSize({ width: 500, height: 300 });
    await settle(3);
    expect((await size()).slice(0, 2)).toEqual([Math.round(500 * dpr), Math.round(300 * dpr)]);
    await s.page.setViewportSize(VIEW);
    expect(s.errors).toEqual([]);
  });
});

describe('demo page without features', () => {
  it('shows a method the browser cannot run as unavailable and refuses to switch to it', async () => {
    const context = await s.page.context().browser()!.newContext();
    const page = await context.newPage();
    try {
      await page.setViewportSize(VIEW);
      // Take EXT_float_blend away (dual depth peeling needs it), and the timer queries.
      await page.addInitScript(() => {
        const get = WebGL2RenderingContext.prototype.getExtension;
        WebGL2RenderingContext.prototype.getExtension = function (this: WebGL2RenderingContext, name: string) {
          // (the cast: @types/webxr, which @types/three brings, adds an overload that .call would pick)
          return name === 'EXT_float_blend' || name === 'EXT_disjoint_timer_query_webgl2' ? null : (get as (this: WebGL2RenderingContext, n: string) => unknown).call(this, name);
        } as typeof get;
      });
      await page.goto(`${s.url}/index.html?method=dualpeel`);
      await page.waitForFunction(() => /ready/.test(document.title), null, { timeout: 120_000 });
      // The URL asked for it; the page fell back to the default.
      expect((await demo<State>('state()', page)).settings.method).toBe('octosort');
      const option = page.locator('#menu select option', { hasText: /^dualpeel \(unavailable: / });
      expect(await option.count()).toBe(1);
      expect(await option.evaluate((o) => (o as HTMLOptionElement).disabled)).toBe(true);
      // Choosing it anyway (as a script could) is refused with a visible message.
      await option.evaluate((o) => {
        const select = o.parentElement as HTMLSelectElement;
        select.selectedIndex = (o as HTMLOptionElement).index;
        select.dispatchEvent(new Event('change'));
      });
      await page.locator('#load-error').waitFor({ state: 'visible' });
      expect(await page.locator('#load-error').textContent()).toMatch(/dualpeel is not available.*float/i);
      expect((await demo<State>('state()', page)).settings.method).toBe('octosort');
      expect(await page.locator('#menu select').first().inputValue()).toBe('octosort');
      // Without timer queries the GPU time is n/a, not an error.
      await settle(2, page);
      await page.waitForTimeout(300);
      expect((await demo<ReturnType<DemoTestHook['stats']>>('stats()', page)).gpuMs).toBeNull();
      expect(await page.locator('#stats [data-stat=gpu]').textContent()).toBe('n/a');
      expect(await page.locator('#stats [data-stat=cpu]').textContent()).toMatch(/ms$/);
    } finally {
      await context.close();
    }
  });

  it('without WebGL2 the page says so', async () => {
    const context = await s.page.context().browser()!.newContext();
    const page = await context.newPage();
    try {
      await page.addInitScript(() => {
        const get = HTMLCanvasElement.prototype.getContext;
        HTMLCanvasElement.prototype.getContext = function (this: HTMLCanvasElement, type: string, ...rest: unknown[]) {
          return type === 'webgl2' ? null : (get as (...a: unknown[]) => unknown).call(this, type, ...rest);
        } as typeof get;
      });
      await page.goto(`${s.url}/index.html`);
      await page.waitForFunction(() => /failed/.test(document.title), null, { timeout: 60_000 });
      const message = page.locator('#message');
      expect(await message.isVisible()).toBe(true);
      expect(await message.textContent()).toMatch(/needs WebGL2/);
    } finally {
      await context.close();
    }
  });
});
