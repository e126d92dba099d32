// Preprocessing on the GPU path (headless Chromium, SwiftShader): the teapot's spout cuts
// through the body wall, so no triangle order is right on both sides of the cut. Seen from
// inside the body, looking into the spout where it enters, the fixed orders of `octosort`
// draw whole spout triangles across the wall; after `prepare: 'all'` (the intersection split)
// every piece lies on one side of the wall and the image matches peel.
//
// Two shadings, because they show different things:
// - 'position' (colour = model position, linear): the exactness claim. Errors before are small
//   in value (the misordered fragments are close in space, 3-5/255) but on a deterministic set
//   of pixels; after the split none are left against peel of the original mesh.
// - 'lit' (per-vertex lighting, Listing 1): the visible artefact (spout and wall normals
//   differ, errors up to ~130/255). Per-vertex lighting is not linear, so a re-tessellated mesh
//   is lit a little differently; "after" is therefore compared with peel of the same split
//   mesh, which isolates the ordering. Some error stays there: pieces that share a cut edge
//   meet at a crease, and near the crease line the centroid keys of two such pieces need not
//   be in ray order (see docs/results/split/README.md). It must drop by 10x or more.
// Last, the CPU cross-check of `octosort quality --cpu-check`, which the results rely on to
// tell the truth's own errors from a method's: classic peeling (ties=merge) merges
// equal-depth fragments into one layer; peel with ties kept (the default) does not.
import { mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import type { RenderRequest } from '../../app/render-api';
import { CpuReferenceImages } from '../../cli/cpu-reference';
import { MethodRenders } from '../../cli/method-renders';
import { runQuality } from '../../cli/quality';
import { parseMethodSpec } from '../../src/methods/method-spec';
import type { RgbaImage } from '../../src/core/image';
import { compareImages, coverageMask } from '../../src/core/metrics';
import type { SplitMode } from '../../src/core/prepared-model';
import { decodePixels, useRenderPage } from '../support/browser';

const { session } = useRenderPage();

/** Eye inside the body, looking at where the spout enters the wall (spout towards +X). */
const SPOUT_VIEW = { kind: 'look' as const, eye: [0.35, -0.2, -0.05] as [number, number, number], target: [0.53, -0.16, 0] as [number, number, number] };

const base: Omit<RenderRequest, 'method'> = {
  scene: 'teapot',
  view: SPOUT_VIEW,
  width: 256,
  height: 256,
  alpha: 1,
  background: 'dark',
  shading: 'position',
};

async function image(method: string, shading: RenderRequest['shading'], prepare?: SplitMode): Promise<RgbaImage> {
  const r = await session().render({ ...base, method, shading, prepare });
  return { width: base.width, height: base.height, data: decodePixels(r.pixels) };
}

/** Pixels (not percentages) over 2/255 and 8/255, over the pixels either image covers. */
function errorPixels(truth: RgbaImage, test: RgbaImage): { over2: number; over8: number } {
  const e = compareImages(truth, test, coverageMask([truth, test], [0, 0, 0]));
  return { over2: Math.round((e.pctOver2 * e.pixels) / 100), over8: Math.round((e.pctOver8 * e.pixels) / 100) };
}

describe('intersection split: the teapot seen through the spout, alpha 1', () => {
  it('the split actually happens: more triangles, spout/body pairs cut, nothing dropped', async () => {
    const plain = await session().render({ ...base, method: 'octosort' });
    const split = await session().render({ ...base, method: 'octosort', prepare: 'all' });
    const s = split.info.objects[0].split;
    expect(plain.info.objects[0].split).toBeUndefined();
    expect(s?.mode).toBe('all');
    expect(s?.intersectingPairs).toBeGreaterThan(100); // spout and handle through the body
    expect(s?.coplanarPairs).toBe(0);
    expect(split.info.objects[0].triangles).toBe(s?.trianglesOut);
    expect(s!.trianglesOut).toBeGreaterThan(plain.info.objects[0].triangles);
    // Measured 2.31x (1.42x until the close-layer split refined both layers to the gap, eighth
    // session): 1.19x from the intersection cuts, the rest the close-layer split (the lid in the
    // rim, the spout and handle ends inside the wall). A bound against runaway splitting.
    expect(s!.trianglesOut).toBeLessThan(2.5 * plain.info.objects[0].triangles);
  });

  it('position shading: octosort is off peel on the spout before the split and exact after', async () => {
    const truth = await image('peel', 'position');
    const before = errorPixels(truth, await image('octosort', 'position'));
    const after = errorPixels(truth, await image('octosort', 'position', 'all'));
    // Measured (SwiftShader): 59 pixels before, 0 after.
    expect(before.over2).toBeGreaterThanOrEqual(30);
    expect(after.over2).toBeLessThanOrEqual(2);
    // The per-frame sort gets this view right either way (its Euclidean key is second order
    // in the offset between the crossing triangles); the split must not break it.
    expect(errorPixels(truth, await image('sort', 'position', 'all')).over2).toBeLessThanOrEqual(2);
    expect(session().errors).toEqual([]);
  });

  it('lit shading: the misordered spout triangles show plainly before; the split removes 10x of it', async () => {
    const truth = await image('peel', 'lit');
    const truthSplit = await image('peel', 'lit', 'all');
    const before = errorPixels(truth, await image('octosort', 'lit'));
    const after = errorPixels(truthSplit, await image('octosort', 'lit', 'all'));
    // Measured (SwiftShader): 1543 pixels over 8/255 before, 107 after.
    expect(before.over8).toBeGreaterThanOrEqual(800);
    expect(after.over8 * 10).toBeLessThanOrEqual(before.over8);
    expect(session().errors).toEqual([]);
  });
});

describe('octosort quality --cpu-check: errors of the truth told apart from the method\'s', () => {
  // Both runs share the scene, views and methods; only the truth differs, so the CPU reference
  // images and the methods' images are rendered by the first run and reused by the second.
  const cpuReferences = new CpuReferenceImages();
  const methodRenders = new MethodRenders();
  const qualityRun = (truth: string) => runQuality({
    methods: [parseMethodSpec('sort'), parseMethodSpec('none')], truth: parseMethodSpec(truth),
    scene: { scene: 'default' }, views: '12', width: 256, height: 256, alpha: 0.5, background: 'dark',
    shading: 'position', strips: 0, out: mkdtempSync(join(tmpdir(), 'octosort-split-')), prepare: 'none', cpuCheck: true, cpuReferences, methodRenders,
  }, session());

  it('default scene, alpha 0.5: classic peeling (ties merged) is off the CPU reference where a surface folds; peel keeping ties is not', async () => {
    const merged = await qualityRun('peel:ties=merge');
    const [sortM, noneM] = merged.summary;
    // Measured: classic peel is off the CPU reference on 0.098% (fragments of silhouette folds
    // at equal float32 depth, merged into one layer); sort is off peel there too, off the
    // reference on 0.003% (8-bit blending), and off both on none.
    expect(sortM.cpu!.truthOver2).toBeGreaterThan(0.03);
    expect(sortM.pctOver2).toBeGreaterThan(0.03);
    expect(sortM.cpu!.methodOver2).toBeLessThan(0.01);
    expect(sortM.cpu!.confirmedOver2).toBeLessThanOrEqual(0.001);
    expect(noneM.cpu!.confirmedOver2).toBeGreaterThan(30);
    expect(merged.results.every((r) => r.cpu && r.cpu.confirmedOver2 <= r.pctOver2)).toBe(true);
    // peel with ties kept (the default; measured 0.003%): sort agrees with it as with the CPU reference.
    const kept = await qualityRun('peel');
    const [sortK] = kept.summary;
    expect(sortK.cpu!.truthOver2).toBeLessThan(sortM.cpu!.truthOver2 / 5);
    expect(sortK.pctOver2).toBeLessThan(0.01);
    // The second run reused the first's 12 CPU references (same matrices) instead of rendering them again.
    expect(cpuReferences.rendered).toBe(12);
    expect(methodRenders.rendered).toBe(24); // sort and none, 12 views, once
    expect(kept.views).toEqual(merged.views);
  });
});
