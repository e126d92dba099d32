// `octosort bench --backend three` in a tiny run: the three.js rows (single, DoubleSide,
// octosort) at two loads with ratios to three's single draw and image errors against peel.
// No timing assertions: the counters, ratios' presence and the image errors' order.
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { parseBenchFlags } from '../../cli/bench';
import { runThreeBenchInPage } from '../../cli/bench-three';
import { HeadlessSession } from '../../cli/headless';
import { threeBenchMarkdown } from '../../bench/three-report';
import type { BenchReport } from '../../bench/types';

let s: HeadlessSession;
beforeAll(async () => {
  s = await HeadlessSession.start();
});
afterAll(async () => {
  await s?.close();
});

describe('octosort bench --backend three (tiny run)', () => {
  it('gives the three rows at every load, ratios to three:single, errors against peel in the expected order', async () => {
    const { config, backend } = parseBenchFlags(['--backend', 'three', '--scene', 'teapot', '--load', '1,2', '--frames', '2', '--warmup', '0', '--rounds', '1', '--size', '128x128', '--out', '/tmp/unused']);
    expect(backend).toBe('three');
    expect(config.methods).toEqual(['three:single', 'three:unsorted', 'three:double', 'three:octosort']);
    const r: BenchReport = await runThreeBenchInPage(s, config, () => {}, { errorViews: 2 });
    expect(s.errors).toEqual([]);
    expect(r.env.backend).toBe('three');
    expect(r.env.threeRevision).toBe('187');
    expect(r.results).toHaveLength(8);
    const row = (m: string, load: number) => r.results.find((x) => x.method === m && x.load === load)!;
    const T = r.env.sceneTriangles;
    expect(T).toBeGreaterThan(1000);
    for (const load of [1, 2]) {
      const single = row('three:single', load), unsorted = row('three:unsorted', load), double = row('three:double', load), oct = row('three:octosort', load);
      for (const x of [single, unsorted, double, oct]) {
        expect(x.frames).toBe(2);
        expect(x.wallMs.median).toBeGreaterThan(0);
        expect(x.ratioToUnit).toBeGreaterThan(0);
        expect(x.unit).toBe('three:single');
        expect(x.imageError?.reference).toBe('peel');
        expect(x.imageError?.views).toBe(2);
      }
      expect(single.ratioToUnit).toBe(1);
      // three's own counters, per frame: one draw per mesh and load; DoubleSide two; octosort
      // one outside the box (the Test path stays outside), with the mesh's triangles.
      expect(single.counters.drawCalls).toBe(load);
      expect(unsorted.counters.drawCalls).toBe(load);
      expect(double.counters.drawCalls).toBe(2 * load);
      expect(oct.counters.drawCalls).toBe(load);
      expect(single.counters.triangles).toBe(T * load);
      expect(double.counters.triangles).toBe(2 * T * load);
      expect(oct.counters.triangles).toBe(T * load);
      expect(oct.methodBytes).toBeGreaterThan(0);
      expect(oct.prepare).toHaveLength(1);
    }
    const e = (m: string) => row(m, 1).imageError!;
    // octosort is exact to within rounding; three's DoubleSide and FrontSide are not.
    expect(e('three:octosort').pctOver1).toBeLessThan(0.1);
    expect(e('three:octosort').pctOver2).toBeLessThanOrEqual(e('three:octosort').pctOver1);
    expect(e('three:double').pctOver1).toBeGreaterThan(e('three:octosort').pctOver1 + 1);
    expect(e('three:unsorted').pctOver1).toBeGreaterThan(e('three:octosort').pctOver1 + 1);
    expect(e('three:single').pctOver1).toBeGreaterThan(e('three:double').pctOver1);
    expect(threeBenchMarkdown(r)).toMatch(/\| three:octosort \| 2 \|/);
  });
});
