// A long session as a restless user has it: 2,000 frames of the demo while method, scene,
// preprocessing, camera mode, load and the compare view change at random (seeded, so a
// failure replays), good and bad files are dropped, and the context is lost twice. Nothing
// may go wrong: no GL error, no uncaught exception or console error, the page keeps
// rendering, and once the session is back on its first scene and method the GPU holds exactly
// the bytes it held at the start (every scene, method and target made meanwhile was freed).
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { HeadlessSession } from '../../cli/headless';
import { seededRandom } from '../../src/core/view';

const FRAMES = 2000;
let s: HeadlessSession;

beforeAll(async () => {
  s = await HeadlessSession.start();
  await s.page.setViewportSize({ width: 240, height: 160 });
});

afterAll(async () => {
  await s?.close();
});

const demo = <T>(expr: string) => s.page.evaluate(`window.octosortDemo.${expr}`) as Promise<T>;
const frames = () => demo<number>('frameCount()');
const change = (key: string, value: unknown) => demo<boolean>(`change(${JSON.stringify(key)}, ${JSON.stringify(value)})`);

async function waitFrames(n: number): Promise<void> {
  const target = (await frames()) + n;
  await s.page.waitForFunction((t) => (window as unknown as { octosortDemo: { frameCount(): number } }).octosortDemo.frameCount() >= t, target, { timeout: 90_000 });
}

async function idle(): Promise<void> {
  await s.page.waitForFunction(() => !(window as unknown as { octosortDemo: { state(): { loading: boolean } } }).octosortDemo.state().loading, null, { timeout: 90_000 });
}

/** The page's pending GL error (read on the demo's own context), 0 when none. */
const glError = () => s.page.evaluate(() => (document.getElementById('view') as HTMLCanvasElement).getContext('webgl2')!.getError());

async function drop(name: string, text: string): Promise<void> {
  await s.page.evaluate(([n, t]) => {
    const dt = new DataTransfer();
    dt.items.add(new File([t], n));
    const target = document.getElementById('view')!;
    for (const type of ['dragenter', 'dragover', 'drop']) target.dispatchEvent(new DragEvent(type, { dataTransfer: dt, bubbles: true, cancelable: true }));
  }, [name, text]);
}

async function loseAndRestore(): Promise<void> {
  await s.page.evaluate(() => {
    const gl = (document.getElementById('view') as HTMLCanvasElement).getContext('webgl2')!;
    const ext = gl.getExtension('WEBGL_lose_context')!;
    (window as unknown as { lose: WEBGL_lose_context }).lose = ext;
    ext.loseContext();
  });
  await s.page.waitForTimeout(150);
  await s.page.evaluate(() => (window as unknown as { lose: WEBGL_lose_context }).lose.restoreContext());
  await s.page.waitForFunction(() => !(document.getElementById('view') as HTMLCanvasElement).getContext('webgl2')!.isContextLost(), null, { timeout: 30_000 });
  // The loss itself is reported once by getError (CONTEXT_LOST_WEBGL): read it away.
  await glError();
}

const OCTAHEDRON = ['v 1 0 0', 'v -1 0 0', 'v 0 1 0', 'v 0 -1 0', 'v 0 0 1', 'v 0 0 -1', 'f 1 3 5', 'f 3 2 5', 'f 2 4 5', 'f 4 1 5', 'f 3 1 6', 'f 2 3 6', 'f 4 2 6', 'f 1 4 6'].join('\n');
const BAD_FILES = [
  ['broken.obj', 'v 1 2\nf 1 2 3\n'],
  ['empty.stl', ''],
  ['truncated.ply', 'ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nend_header\n\u0001'],
  ['nonsense.gltf', '{"asset":{"version":"2.0"},"accessors":7}'],
] as const;

describe('a long demo session', () => {
  it(`survives ${FRAMES} frames of random changes, dropped files and two lost contexts, and gives back its GPU memory`, async () => {
    await s.open('/index.html?scene=sphere&method=none&camera=orbit&load=1');
    await idle();
    await waitFrames(3);
    expect(await glError()).toBe(0);
    const startBytes = await demo<number>('gpuBytes()');
    expect(startBytes).toBeGreaterThan(0);
    const start = await frames();
    const random = seededRandom(20261216);
    const pick = <T>(xs: readonly T[]): T => xs[Math.floor(random() * xs.length)];
    const methods = ['none', 'sort', 'octosort', 'mcfo', 'wboit', 'octosort', 'sort'];
    const scenes = ['sphere', 'teapot', 'bunny', 'suzanne', 'sponge-flat'];
    const log: string[] = [];
    let losses = 0, droppedGood = 0, droppedBad = 0;
    while ((await frames()) - start < FRAMES) {
      const done = (await frames()) - start;
      if ((losses === 0 && done > FRAMES / 3) || (losses === 1 && done > (2 * FRAMES) / 3)) {
        log.push('lose context');
        await loseAndRestore();
        losses++;
      }
      const r = random();
      if (r < 0.25) log.push(`method ${await change('method', pick(methods)) ? 'ok' : 'refused'}`);
      else if (r < 0.4) log.push(`scene ${await change('scene', pick(scenes))}`);
      else if (r < 0.48) log.push(`prepare ${await change('prepare', pick(['none', 'long', 'intersections', 'all']))}`);
      else if (r < 0.6) log.push(`camera ${await change('camera', pick(['orbit', 'orbit-auto', 'free', 'test']))}`);
      else if (r < 0.72) log.push(`load ${await change('load', pick([1, 2, 5]))}`);
      else if (r < 0.8) log.push(`compare ${await change('compare', random() < 0.5)}`);
      else if (r < 0.88) {
        await drop(`octahedron-${droppedGood++}.obj`, OCTAHEDRON);
        log.push('drop good');
      } else {
        const [name, text] = BAD_FILES[droppedBad++ % BAD_FILES.length];
        await drop(name, text);
        log.push(`drop bad ${name}`);
      }
      await waitFrames(5 + Math.floor(random() * 25));
      const e = await glError();
      expect(e, `GL error after: ${log.slice(-3).join(' | ')}`).toBe(0);
    }
    expect(losses).toBe(2);
    expect(droppedBad).toBeGreaterThan(2);
    // Back to the first scene and method, compare off: every other resource must be gone.
    await idle();
    await change('compare', false);
    await change('method', 'none');
    await change('prepare', 'none');
    await change('load', 1);
    await change('scene', 'sphere');
    await idle();
    await waitFrames(5);
    expect(await demo<number>('gpuBytes()')).toBe(startBytes);
    const before = await frames();
    await s.page.waitForTimeout(500);
    expect(await frames()).toBeGreaterThan(before);
    expect(await glError()).toBe(0);
    // Dropped bad files show their error (as a notice), never as a console error or exception.
    expect(s.errors).toEqual([]);
  });
});
