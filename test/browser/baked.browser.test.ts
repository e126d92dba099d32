// Baked files (OCTOSORT_fixed_orders) on the GPU path, headless Chromium (SwiftShader): the
// benchmark and the render page draw them with the file's orders (no order building), with
// the same work and the same image as the unbaked file; a split bake (prepare=all) draws the
// image of the in-memory split, raster-neutrally (from the file's piece table).
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import type { RenderRequest, RenderResult } from '../../app/render-api';
import { benchMarkdown } from '../../bench/report';
import type { BenchReport } from '../../bench/types';
import { parseBenchFlags, runBenchInPage } from '../../cli/bench';
import { HeadlessSession } from '../../cli/headless';
import type { SplitMode } from '../../src/core/prepared-model';
import { bakeModelFile } from '../../src/io/baked/write';
import { crossingGridsObj, layersObj } from '../io/baked-helpers';
import type { ViewSpec } from '../../src/core/view';
import { coveredPixels, decodePixels } from '../support/browser';

// Views where the cut between the grids and the split's new edges lie on contours.
const COUNT_VIEWS: ViewSpec[] = [
  { kind: 'orbit', yaw: 35, pitch: 25, distance: 3.2 },
  { kind: 'orbit', yaw: 95, pitch: 5, distance: 2.2 },
  { kind: 'orbit', yaw: 200, pitch: -40, distance: 2.6 },
];

const dir = mkdtempSync(join(tmpdir(), 'octosort-baked-'));
const OBJ = crossingGridsObj();
const objPath = join(dir, 'grids.obj');
const bakedPath = join(dir, 'grids.glb');
const splitPath = join(dir, 'grids-all.glb');
// Offset layer pairs that the key misorders and order repair fixes (test/io/baked-repaired.test.ts).
const LAYERS = layersObj(3, 0.15);
const layersPath = join(dir, 'layers.obj');
const repairedPath = join(dir, 'layers-repaired.glb');

let s: HeadlessSession;
beforeAll(async () => {
  writeFileSync(objPath, OBJ);
  writeFileSync(bakedPath, (await bakeModelFile('grids.obj', OBJ, { outside: true })).glb);
  writeFileSync(splitPath, (await bakeModelFile('grids.obj', OBJ, { prepare: 'all', outside: true })).glb);
  writeFileSync(layersPath, LAYERS);
  writeFileSync(repairedPath, (await bakeModelFile('layers.obj', LAYERS, { orders: 'repaired' })).glb);
  s = await HeadlessSession.start();
});
afterAll(async () => {
  await s?.close();
  rmSync(dir, { recursive: true, force: true });
});

/** The CLI's own flag parsing (which reads the file), then the page's benchmark. */
async function bench(scene: string): Promise<BenchReport> {
  const { config } = parseBenchFlags(['--scene', scene, '--methods', 'none,mcfo,octosort', '--frames', '2', '--warmup', '0', '--rounds', '1', '--load', '1,3', '--size', '64x64', '--out', dir]);
  return runBenchInPage(s, config, () => {});
}

describe('octosort bench --scene FILE.glb', () => {
  it('draws the baked file with its stored orders: none built, the same counters as the unbaked file', async () => {
    await s.open('/bench.html');
    const baked = await bench(bakedPath);
    const plain = await bench(objPath);
    expect(baked.env.scene).toBe('grids.glb');
    expect(baked.env.sceneTriangles).toBe(plain.env.sceneTriangles);
    expect(baked.results.map((r) => r.orders)).toEqual(baked.results.map(() => 'baked'));
    expect(plain.results.map((r) => r.orders)).toEqual(plain.results.map(() => 'built'));
    expect(baked.results).toHaveLength(6);
    for (const r of baked.results) {
      const twin = plain.results.find((p) => p.method === r.method && p.load === r.load)!;
      expect(r.counters, `${r.method} load ${r.load}`).toEqual(twin.counters);
      expect(r.split).toBeNull();
      expect(r.frames).toBe(2);
    }
    // The octant passes (counters.passes) differ between views, so equal counters are not trivial.
    expect(baked.results.find((r) => r.method === 'octosort' && r.load === 3)!.counters.triangles).toBeGreaterThan(0);
    expect(benchMarkdown(baked)).toContain('Fixed orders read from the baked file (none built; prepare ms is their upload): none, mcfo, octosort.');
    expect(benchMarkdown(plain)).not.toContain('baked file');
    expect(s.warnings.filter((w) => w.includes('OCTOSORT'))).toEqual([]);
    expect(s.errors).toEqual([]);
  });
});

describe('the render page with a baked file', () => {
  const base: Omit<RenderRequest, 'scene' | 'method'> = {
    view: { kind: 'orbit', yaw: 35, pitch: 25, distance: 3.2 },
    width: 128,
    height: 128,
    alpha: 0.5,
    background: 'dark',
    shading: 'lit',
  };
  const render = (path: string, method: string, prepare?: SplitMode, view = base.view, methodOptions?: RenderRequest['methodOptions']): Promise<RenderResult> => {
    const { scene, file } = parseBenchFlags(['--scene', path, '--out', dir]).config;
    return s.render({ ...base, view, method, scene, ...(file ? { file } : {}), ...(prepare ? { prepare } : {}), ...(methodOptions ? { methodOptions } : {}) });
  };

  it('prepare=none: the stored orders are used and the image equals the one of the unbaked file', async () => {
    await s.openRenderPage();
    for (const view of [base.view, { kind: 'orbit' as const, yaw: 200, pitch: -40, distance: 2.6 }]) {
      const b = await render(bakedPath, 'octosort', undefined, view);
      const p = await render(objPath, 'octosort', undefined, view);
      expect(b.info.objects.map((o) => o.orders)).toEqual(['baked']);
      expect(p.info.objects.map((o) => o.orders)).toEqual(['built']);
      expect(coveredPixels(b)).toBeGreaterThan(1000);
      expect(b.info.counters).toEqual(p.info.counters);
      expect(Buffer.from(decodePixels(b.pixels)).equals(Buffer.from(decodePixels(p.pixels)))).toBe(true);
    }
    expect(s.errors).toEqual([]);
  });

  // A bake with --orders repaired: plain `octosort` draws the file's repaired orders, i.e. the
  // image `octosort:orders=repaired` draws from the OBJ (which repairs at load), not the key
  // orders' image (which differs on these layers, so the test can fail).
  it('a repaired bake (--orders repaired) draws the image of octosort:orders=repaired on the unbaked file', async () => {
    await s.openRenderPage();
    let keyDiffers = 0;
    for (const view of [{ kind: 'orbit' as const, yaw: 45, pitch: 35, distance: 2 }, { kind: 'orbit' as const, yaw: 225, pitch: -35, distance: 2 }, { kind: 'test' as const, frame: 30 }]) {
      const b = await render(repairedPath, 'octosort', undefined, view);
      const r = await render(layersPath, 'octosort', undefined, view, { orders: 'repaired' });
      const k = await render(layersPath, 'octosort', undefined, view);
      expect(b.info.objects.map((o) => o.orders)).toEqual(['baked']);
      expect(coveredPixels(b)).toBeGreaterThan(500);
      expect(Buffer.from(decodePixels(b.pixels)).equals(Buffer.from(decodePixels(r.pixels))), JSON.stringify(view)).toBe(true);
      const bp = decodePixels(b.pixels), kp = decodePixels(k.pixels);
      for (let i = 0; i < bp.length; i += 4) if (bp[i] !== kp[i] || bp[i + 1] !== kp[i + 1] || bp[i + 2] !== kp[i + 2]) keyDiffers++;
    }
    console.log(`baked --orders repaired: the key orders' image differs on ${keyDiffers} pixels over 3 views (the repaired bake: 0 from octosort:orders=repaired)`);
    expect(keyDiffers).toBeGreaterThan(0);
    expect(s.warnings.filter((w) => w.includes('OCTOSORT'))).toEqual([]);
    expect(s.errors).toEqual([]);
  });

  // A split bake carries its piece table (each drawn triangle's source triangle and fragment
  // test), so octosort draws it raster-neutrally (each piece as its source triangle), as it
  // draws the in-memory split by default: the same image, and the unsplit mesh's coverage.
  it('a split bake (prepare=all) draws the image of the in-memory split, raster-neutrally', async () => {
    for (const view of [base.view, { kind: 'orbit' as const, yaw: 120, pitch: 10, distance: 2.4 }]) {
      const b = await render(splitPath, 'octosort', undefined, view);
      const m = await render(objPath, 'octosort', 'all', view);
      expect(b.info.objects.map((o) => [o.orders, o.pieces])).toEqual([['baked', true]]);
      expect(m.info.objects.map((o) => o.pieces)).toEqual([true]);
      expect(m.info.objects[0].split!.trianglesOut).toBeGreaterThan(m.info.objects[0].split!.trianglesIn); // the grids were cut
      // The bake leaves out the split's zero-area pieces (they cover no pixel): a few fewer.
      expect(b.info.objects[0].triangles).toBeLessThanOrEqual(m.info.objects[0].triangles);
      expect(b.info.objects[0].triangles).toBeGreaterThan(m.info.objects[0].triangles - 10);
      expect(coveredPixels(b)).toBeGreaterThan(1000);
      const bp = decodePixels(b.pixels), mp = decodePixels(m.pixels);
      let differ = 0, maxDiff = 0;
      for (let i = 0; i < bp.length; i++) {
        const d = Math.abs(bp[i] - mp[i]);
        if (d) differ++;
        maxDiff = Math.max(maxDiff, d);
      }
      expect({ differ, maxDiff }).toEqual({ differ: 0, maxDiff: 0 });
    }
    expect(s.errors).toEqual([]);
  });

  // Count shading (each fragment adds 1/255 to red, the octant ray test kept): the baked file
  // drawn from its pieces covers every pixel exactly as often as the unsplit mesh; drawn
  // re-tessellated (raster=retess) it does not everywhere, so the test can fail.
  it('a split bake covers every pixel as often as the unsplit mesh (count shading)', async () => {
    const count = async (path: string, method: string, view: ViewSpec, methodOptions: RenderRequest['methodOptions'] = {}) => {
      const { scene, file } = parseBenchFlags(['--scene', path, '--out', dir]).config;
      const r = await s.render({ ...base, alpha: 1, shading: 'count', width: 256, height: 256, view, method, scene, ...(file ? { file } : {}), methodOptions });
      const p = decodePixels(r.pixels);
      return Uint8Array.from({ length: p.length / 4 }, (_, i) => p[i * 4]);
    };
    let retessDiffers = 0, covered = 0;
    for (const view of COUNT_VIEWS) {
      const plain = await count(objPath, 'none', view);
      const neutral = await count(splitPath, 'octosort', view, { countKeepsRayTest: true });
      const retess = await count(splitPath, 'octosort', view, { countKeepsRayTest: true, raster: 'retess' });
      let differ = 0;
      for (let i = 0; i < plain.length; i++) {
        if (plain[i]) covered++;
        if (plain[i] !== neutral[i]) differ++;
        if (plain[i] !== retess[i]) retessDiffers++;
      }
      expect(differ, JSON.stringify(view)).toBe(0);
    }
    console.log(`baked prepare=all, count shading: re-tessellated differs from the unsplit mesh on ${retessDiffers} pixels over ${COUNT_VIEWS.length} views (raster-neutral: 0)`);
    expect(covered).toBeGreaterThan(5000);
    expect(retessDiffers).toBeGreaterThan(0);
    expect(s.errors).toEqual([]);
  });
});
