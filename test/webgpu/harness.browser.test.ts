// `octosort quality --backend webgpu` and `octosort bench --backend webgpu` on SwiftShader's
// WebGPU, tiny runs (64x64, 2 views or frames): every WebGPU method gets rows with errors
// against WebGL2 peel and ratios to WebGPU none. (A browser without WebGPU: demo.browser.test.ts,
// which checks the commands' message in the same session as the demo's.)
import { mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { benchMarkdown } from '../../bench/report';
import { parseBenchFlags, runBenchInPage } from '../../cli/bench';
import { HeadlessSession } from '../../cli/headless';
import { parseQualityFlags, qualityMarkdown, runQuality } from '../../cli/quality';


const out = () => mkdtempSync(join(tmpdir(), 'octosort-webgpu-harness-'));
const WEBGPU_METHODS = ['none', 'octosort', 'gpusort', 'abuffer'];

let s: HeadlessSession;
beforeAll(async () => {
  s = await HeadlessSession.start();
  await s.openRenderPage();
});
afterAll(async () => {
  await s?.close();
});

describe('octosort quality --backend webgpu', () => {
  it('scores every WebGPU method against WebGL2 peel; abuffer equals peel within 1/255', async () => {
    const o = parseQualityFlags(['--backend', 'webgpu', '--views', '2', '--size', '64x64', '--strips', '0', '--out', out()]);
    expect(o.methods.map((m) => m.label)).toEqual(WEBGPU_METHODS);
    const r = await runQuality(o, s);
    expect(r.truth).toBe('webgl:peel');
    expect(r.backend).toBe('webgpu');
    expect(r.methodRenderer).toMatch(/^WebGPU .*swiftshader/i);
    expect(r.renderer).not.toMatch(/^WebGPU/);
    expect(r.results).toHaveLength(8);
    for (const row of r.results) {
      expect(row.pixels).toBeGreaterThan(100);
      expect(row.pctOver1).toBeGreaterThanOrEqual(0);
      expect(row.counters!.triangles).toBeGreaterThan(0);
    }
    const by = (m: string) => r.summary.find((x) => x.method === m)!;
    expect(by('abuffer').pctOver1).toBeLessThanOrEqual(0.1);
    // Unsorted and sorted-by-centroid images are really compared: they are off where peel is not.
    expect(by('none').pctOver2).toBeGreaterThan(by('abuffer').pctOver2);
    expect(qualityMarkdown(r)).toMatch(/\| abuffer \| 100\.000 \|/);
  });

  it('--truth octosort: WebGPU octosort equals WebGL2 octosort in pixels and work', async () => {
    const o = parseQualityFlags(['--backend', 'webgpu', '--methods', 'octosort', '--truth', 'octosort', '--views', '2', '--size', '64x64', '--strips', '0', '--out', out()]);
    const r = await runQuality(o, s);
    expect(r.truth).toBe('webgl:octosort');
    const row = r.summary[0];
    expect(row.pctOver1).toBeLessThanOrEqual(0.1);
    expect(row.sameWorkViews).toBe(2);
  });

  it('--truth webgpu:abuffer puts the truth on WebGPU (which then scores itself zero)', async () => {
    const o = parseQualityFlags(['--backend', 'webgpu', '--methods', 'abuffer', '--truth', 'webgpu:abuffer', '--views', '1', '--size', '64x64', '--strips', '0', '--out', out()]);
    const r = await runQuality(o, s);
    expect(r.truth).toBe('webgpu:abuffer');
    expect(r.methodRenderer).toBeUndefined();
    expect(r.summary[0].mae).toBe(0);
    await expect(runQuality({ ...o, methods: [{ label: 'dualpeel', id: 'dualpeel', options: {} }] }, s)).rejects.toThrow(/unknown WebGPU method 'dualpeel'/);
  });
});

describe('octosort bench --backend webgpu', () => {
  it('measures every WebGPU method and load, ratios to WebGPU none, the adapter named', async () => {
    const { config } = parseBenchFlags([
      '--backend', 'webgpu', '--methods', 'octosort,gpusort,gpusort:batch=on,abuffer,gpusort:timing=on', '--scene', 'sphere',
      '--load', '1,2', '--frames', '2', '--warmup', '0', '--rounds', '1', '--size', '64x64', '--out', out(),
    ]);
    expect(config.backend).toBe('webgpu');
    await s.open('/bench.html');
    const r = await runBenchInPage(s, config, () => {});
    expect(r.env.backend).toBe('webgpu');
    expect(r.env.renderer).toMatch(/^WebGPU .*swiftshader/i);
    expect(r.env.sync).toBe('onSubmittedWorkDone');
    expect(r.results.map((x) => `${x.method}@${x.load}`).sort()).toEqual(
      ['none', 'octosort', 'gpusort', 'gpusort:batch=on', 'abuffer', 'gpusort:timing=on'].flatMap((m) => [`${m}@1`, `${m}@2`]).sort(),
    );
    for (const x of r.results) {
      expect(x.frames).toBe(2);
      expect(x.wallMs.median).toBeGreaterThan(0);
      expect(x.ratioToNone).toBeGreaterThan(0);
      expect(x.counters.triangles).toBeGreaterThan(0);
      expect(x.memoryBytes).toBeGreaterThan(0);
    }
    const at = (m: string, load: number) => r.results.find((x) => x.method === m && x.load === load)!;
    expect(at('none', 1).ratioToNone).toBe(1);
    expect(at('none', 2).counters.drawCalls).toBe(2 * at('none', 1).counters.drawCalls);
    // Every method draws each triangle once on a single convex sphere; gpusort's sort is timed.
    expect(at('gpusort', 1).counters.triangles).toBe(at('none', 1).counters.triangles);
    expect(at('gpusort:timing=on', 1).extra?.sortMs).toBeGreaterThan(0);
    expect(at('abuffer', 1).extra?.layers).toBeGreaterThanOrEqual(2);
    expect(benchMarkdown(r)).toMatch(/queue\.onSubmittedWorkDone/);
    // The page's own form: choosing WebGPU lists the WebGPU methods (the same run() measures them).
    await s.page.selectOption('#backend', 'webgpu');
    const boxes = await s.page.locator('#methods input').evaluateAll((xs) => xs.map((x) => [(x as HTMLInputElement).value, (x as HTMLInputElement).checked]));
    expect(boxes).toEqual([['none', true], ['octosort', true], ['gpusort', true], ['gpusort:batch=on', true], ['abuffer', true], ['gpusort:timing=on', false]]);
    expect(s.errors).toEqual([]);
  });
});
