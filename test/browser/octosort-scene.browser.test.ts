// octosort:scope=scene on the GPU path (headless Chromium, SwiftShader, 256x256): the whole
// static scene in one kd-tree partition matches peel (the exact GPU truth) on the assembly and
// the default scene, from outside and inside, at alpha 0.5 and 1; scope=object (objects by
// centre) is measurably wrong on the assembly.
import { beforeAll, describe, expect, it } from 'vitest';
import type { RenderRequest, RenderResult } from '../../app/render-api';
import type { Scene } from '../../src/core/scene';
import { generateBuiltin } from '../../src/core/scenes/builtins';
import { assemblyScene } from '../../src/core/scenes/assembly-scene';
import { formatViewSpec, insideViews, testPathViews, type ViewSpec } from '../../src/core/view';
import type { MethodOptions } from '../../src/methods/types';
import { coveredPixels, decodePixels, useRenderPage } from '../support/browser';

const { session } = useRenderPage();
const SIZE = 256;
let assembly: Scene;

beforeAll(() => {
  assembly = assemblyScene({ sponge: generateBuiltin('sponge'), sphere: generateBuiltin('sphere'), teapot: generateBuiltin('teapot'), bunny: generateBuiltin('bunny') });
});

function render(scene: string, view: ViewSpec, method: string, alpha: number, methodOptions?: MethodOptions): Promise<RenderResult> {
  const req: RenderRequest = {
    method, ...(methodOptions ? { methodOptions } : {}), scene, view, width: SIZE, height: SIZE, alpha, background: 'dark', shading: 'position',
  };
  return session().render(req);
}

/** Covered pixels (lit in either image) and those whose largest RGB difference exceeds 1/255. */
function diff(a: RenderResult, b: RenderResult): { covered: number; off: number } {
  const pa = decodePixels(a.pixels), pb = decodePixels(b.pixels);
  let covered = 0, off = 0;
  for (let i = 0; i < pa.length; i += 4) {
    if (!(pa[i] || pa[i + 1] || pa[i + 2] || pb[i] || pb[i + 1] || pb[i + 2])) continue;
    covered++;
    if (Math.max(Math.abs(pa[i] - pb[i]), Math.abs(pa[i + 1] - pb[i + 1]), Math.abs(pa[i + 2] - pb[i + 2])) > 1) off++;
  }
  return { covered, off };
}

describe('octosort:scope=scene', () => {
  it('matches peel within 1/255 on >= 99.9% of covered pixels (assembly and default, outside and inside, alpha 0.5 and 1)', async () => {
    const cases: Array<[string, ViewSpec]> = [
      ['assembly', testPathViews(24)[5]],
      ['assembly', insideViews(assembly, 2, 3)[0]],
      ['assembly', insideViews(assembly, 2, 3)[1]],
      ['default', testPathViews(24)[9]],
    ];
    const rows: string[] = [];
    for (const [scene, view] of cases) {
      for (const alpha of [0.5, 1]) {
        const truth = await render(scene, view, 'peel', alpha);
        const sceneScope = await render(scene, view, 'octosort', alpha, { scope: 'scene' });
        expect(coveredPixels(truth), `${scene} ${formatViewSpec(view)}: nothing drawn`).toBeGreaterThan(1000);
        const d = diff(truth, sceneScope);
        rows.push(`${scene} ${formatViewSpec(view)} alpha ${alpha}: ${d.off}/${d.covered} off`);
        expect(d.off / d.covered, rows[rows.length - 1]).toBeLessThanOrEqual(0.001);
        expect(sceneScope.info.counters.extra).toMatchObject({ scope: 'scene', multiDraw: true, clip: 'distance' });
      }
    }
    expect(session().errors).toEqual([]);
  });

  it('scope=object is measurably wrong on the assembly where scope=scene is right', async () => {
    const view = testPathViews(24)[5];
    const truth = await render('assembly', view, 'peel', 0.5);
    const sceneScope = diff(truth, await render('assembly', view, 'octosort', 0.5, { scope: 'scene' }));
    const objectScope = diff(truth, await render('assembly', view, 'octosort', 0.5));
    expect(objectScope.off / objectScope.covered).toBeGreaterThan(0.05);
    expect(objectScope.off).toBeGreaterThan(20 * Math.max(1, sceneScope.off));
  });

  it('draws an outside view as one multi-draw and an inside view with only the camera\'s cell clipped', async () => {
    const outside = await render('assembly', testPathViews(24)[5], 'octosort', 0.5, { scope: 'scene' });
    expect(outside.info.counters.drawCalls).toBe(1);
    expect(outside.info.counters.extra).toMatchObject({ clippedCells: 0 });
    const inside = await render('assembly', insideViews(assembly, 2, 3)[0], 'octosort', 0.5, { scope: 'scene' });
    const extra = inside.info.counters.extra as Record<string, number>;
    expect(extra.clippedCells).toBeGreaterThanOrEqual(1);
    expect(extra.culledCells).toBeGreaterThan(0);
  });

  it('rejects a bad option with a clear message', async () => {
    await expect(render('assembly', testPathViews(24)[5], 'octosort', 0.5, { scope: 'world' })).rejects.toThrow(/scope=world/);
  });
});
