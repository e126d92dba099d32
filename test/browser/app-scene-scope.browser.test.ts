import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { PNG } from 'pngjs';
import { HeadlessSession } from '../../cli/headless';
import type { DemoTestHook } from '../../app/test-hook';

// The demo's menu entry for scene-scale octosort (issue 15): `octosort:scope=scene` is offered
// beside the method ids, created through the method-spec parser the CLI and the benchmark use,
// and the built-in `assembly` scene is in the scene list. Small viewport: SwiftShader.

const VIEW = { width: 640, height: 400 };
let s: HeadlessSession;

beforeAll(async () => {
  s = await HeadlessSession.start();
  await s.page.setViewportSize(VIEW);
});

afterAll(async () => {
  await s?.close();
});

type State = ReturnType<DemoTestHook['state']>;
type Stats = ReturnType<DemoTestHook['stats']>;
const demo = <T>(expr: string) => s.page.evaluate(`window.octosortDemo.${expr}`) as Promise<T>;

async function settle(n: number): Promise<void> {
  const start = await demo<number>('frameCount()');
  // The first scope=scene frame builds the scene's tree on the page's thread (seconds here).
  await s.page.waitForFunction((t) => (window as unknown as { octosortDemo: DemoTestHook }).octosortDemo.frameCount() >= t, start + n, { timeout: 90_000 });
}

/** Pixels right of the menu (x >= 310) whose colour differs by more than 6 (sum of RGB). */
function differingPixels(a: PNG, b: PNG): number {
  let n = 0;
  for (let y = 0; y < a.height; y++) {
    for (let x = 310; x < a.width; x++) {
      const o = (y * a.width + x) * 4;
      if (Math.abs(a.data[o] - b.data[o]) + Math.abs(a.data[o + 1] - b.data[o + 1]) + Math.abs(a.data[o + 2] - b.data[o + 2]) > 6) n++;
    }
  }
  return n;
}
const screenshot = async (): Promise<PNG> => PNG.sync.read(await s.page.screenshot());
const menuSelect = (name: string) => s.page.locator('#menu .lil-controller', { has: s.page.locator('.lil-name', { hasText: new RegExp(`^${name}$`) }) }).locator('select');

describe('demo: octosort:scope=scene in the menu', () => {
  it('lists the assembly scene and the scope=scene entry, renders it from the menu, reports its counters, and builds the kd cells only once the camera goes inside', async () => {
    await s.open('/index.html?method=octosort&scene=assembly&camera=orbit&alpha=0.5');
    await s.page.waitForFunction(() => !(window as unknown as { octosortDemo: DemoTestHook }).octosortDemo.state().loading, null, { timeout: 90_000 });
    await settle(2);
    const before = await demo<State>('state()');
    expect(before.scenes).toContain('assembly');
    expect(before.settings.scene).toBe('assembly');
    const entry = (await demo<Array<{ id: string; disabled: boolean }>>('menuMethods()')).find((m) => m.id === 'octosort:scope=scene');
    expect(entry).toEqual(expect.objectContaining({ disabled: false }));
    const objectStats = await demo<Stats>('stats()');
    // scope=object draws the 4 parts one by one: no scene counters.
    expect(objectStats.extra?.scope).toBeUndefined();
    const objectImage = await screenshot();

    await menuSelect('Method').selectOption('octosort:scope=scene');
    // The tree is built in octosort/worker: frames go on meanwhile (drawn by scope=object),
    // with the build's progress in the bar, until the tree arrives.
    const seen = await s.page.evaluate(async () => {
      const hook = (window as unknown as { octosortDemo: DemoTestHook }).octosortDemo;
      const states: string[] = [];
      let framesWhileBuilding = 0, bar = '';
      const t0 = performance.now();
      while (performance.now() - t0 < 90_000) {
        const x = hook.stats().extra;
        const state = x?.cells !== undefined ? 'tree' : String(x?.sceneBuild);
        if (states.at(-1) !== state) states.push(state);
        if (state === 'building') {
          framesWhileBuilding = Math.max(framesWhileBuilding, hook.frameCount());
          const label = document.querySelector('.load-progress-label')?.textContent ?? '';
          if (label.includes('scene tree')) bar = label;
        }
        if (state === 'tree') break;
        await new Promise((r) => setTimeout(r, 30));
      }
      return { states, framesWhileBuilding, bar };
    });
    expect(seen.states.at(-1)).toBe('tree');
    expect(seen.states).toContain('building');
    expect(seen.framesWhileBuilding).toBeGreaterThan(0);
    expect(seen.bar).toMatch(/^Building the scene tree of [\d,]+ triangles in a worker/);
    await settle(3);
    const after = await demo<State>('state()');
    expect(after.settings.method).toBe('octosort:scope=scene');
    expect(after.error).toBeNull();
    const st = await demo<Stats>('stats()');
    const x = st.extra!;
    expect(x.scope).toBe('scene');
    // The orbit camera is outside the assembly's box: the default draws the one-cell tree
    // (wholeOutside=one, core/scene-tree/whole.ts), built in the worker; the kd cells are not
    // built until a frame needs them (below).
    expect(x.wholeCell).toBe(true);
    expect(x.cells).toBe(1);
    expect(x.sceneTrees).toBe('whole');
    expect(x.cellsDrawn as number).toBeGreaterThan(0);
    expect(x.cellsDrawn as number).toBeLessThanOrEqual(x.cells as number);
    // The orbit camera is outside the assembly: every drawn cell is one plain range, and a run
    // of plain cells is one multi-draw call.
    expect(x.clippedCells).toBe(0);
    expect(st.triangles).toBeGreaterThan(0);
    expect(st.triangles).toBeLessThanOrEqual(x.sceneTriangles as number);
    expect(st.drawCalls).toBe(x.multiDraw ? 1 : x.cellsDrawn);
    // The per-object order is visibly wrong on the assembly; the scene's order is not the same image.
    expect(differingPixels(objectImage, await screenshot())).toBeGreaterThan(200);
    await expect.poll(() => new URL(s.page.url()).searchParams.get('method')).toBe('octosort:scope=scene');

    // Zoomed into the middle of the assembly (the orbit's closest distance): now the kd cells are
    // needed and built in the worker, the frames meanwhile drawing the one cell from inside
    // (its camera cell clipped: exact, at more triangles), then the kd cells.
    await s.page.mouse.move(475, 200);
    await s.page.mouse.wheel(0, -5000);
    // Nothing from here on depends on the image size: a quarter of the pixels while the kd tree
    // builds in the worker, so SwiftShader's frames (the one cell's octant passes from inside)
    // take less of the 2 cores the build needs. The camera stays where the wheel put it.
    await s.page.setViewportSize({ width: VIEW.width / 2, height: VIEW.height / 2 });
    const inside = await s.page.evaluate(async () => {
      const hook = (window as unknown as { octosortDemo: DemoTestHook }).octosortDemo;
      const seen: string[] = [];
      const t0 = performance.now();
      while (performance.now() - t0 < 90_000) {
        const e = hook.stats().extra;
        const state = `${String(e?.sceneTrees)} ${e?.wholeCell ? 'whole' : 'kd'} clipped ${Number(e?.clippedCells) > 0}`;
        if (seen.at(-1) !== state) seen.push(state);
        if (e?.sceneTrees === 'kd+whole') break;
        await new Promise((r) => setTimeout(r, 30));
      }
      return seen;
    });
    expect(inside).toContain('whole whole clipped true');
    expect(inside.at(-1)).toBe('kd+whole kd clipped true');
    await settle(2);
    const inStats = await demo<Stats>('stats()');
    expect(inStats.extra).toMatchObject({ scope: 'scene', wholeCell: false, sceneTrees: 'kd+whole' });
    expect(inStats.extra!.cells as number).toBeGreaterThan(1);
    expect((await demo<State>('state()')).error).toBeNull();
    expect(s.errors).toEqual([]);
    await s.page.setViewportSize(VIEW);
  });

  it('a scene over the tree\'s memory budget shows why and keeps drawing with scope=object', async () => {
    await s.open('/index.html?method=octosort:scope=scene/sceneBudgetMB=1&scene=assembly&camera=orbit');
    await s.page.waitForFunction(() => !(window as unknown as { octosortDemo: DemoTestHook }).octosortDemo.state().loading, null, { timeout: 90_000 });
    await expect.poll(async () => (await demo<State>('state()')).error, { timeout: 30_000 })
      .toMatch(/^octosort:scope=scene could not build the scene tree: scene tree: [\d,]+ triangles need about \d+ MB to build, over the 1 MB memory budget.*Drawing per-object octosort \(scope=object\) instead\.$/);
    const frames = await demo<number>('frameCount()');
    await settle(3);
    const st = await demo<Stats>('stats()');
    expect(st.extra).toMatchObject({ scope: 'scene', sceneBuild: 'failed' });
    expect(st.triangles).toBeGreaterThan(50_000);
    expect(await demo<number>('frameCount()')).toBeGreaterThan(frames);
    expect(s.errors).toEqual([]);
  });

  it('starts from the URL with the spec', async () => {
    await s.open('/index.html?method=octosort:scope=scene&scene=assembly&camera=orbit');
    await s.page.waitForFunction(() => !(window as unknown as { octosortDemo: DemoTestHook }).octosortDemo.state().loading, null, { timeout: 90_000 });
    await settle(2);
    expect((await demo<State>('state()')).settings.method).toBe('octosort:scope=scene');
    expect((await demo<Stats>('stats()')).extra?.scope).toBe('scene');
    expect(s.errors).toEqual([]);
  });
});

