// Issue 17, "prepare=all is never worse than none": the configurations where it was worse,
// reproduced on the CPU twin of a raster-neutral octosort frame (test/support/neutral-draw.ts:
// the GPU plan's orders, the piece test, 4 sub-pixel bits; it gave the GPU's figures, e.g.
// thin-shell Test path alpha 1: 0.0163% / 0.0750% against SwiftShader's 0.0163% / 0.0745%),
// each with the cause that was fixed.
import { describe, expect, it } from 'vitest';
import { cameraForView, type ViewSpec } from '../../src/core/view';
import { loadScene } from '../../src/io/scenes';
import { prepareMesh, type CloseLayerSettings, type PrepareMeshOptions } from '../../src/core/split/index';
import { defaultCloseMinEdge, splitCloseLayers } from '../../src/core/split/close-layers';
import { introducedMisorders } from '../../src/core/split/close-order-check';
import { neutralDrawData, neutralFrame } from '../support/neutral-draw';

async function frames(sceneName: string, options: PrepareMeshOptions | null, views: readonly ViewSpec[], size: number, alpha: number) {
  const scene = await loadScene(sceneName);
  const o = scene.objects[0];
  const data = neutralDrawData({ original: o.model.mesh, modelMatrix: o.modelMatrix, prepared: options ? prepareMesh(o.model.mesh, options) : null });
  let over2 = 0, notKeptOnce = 0, covered = 0, maxError = 0;
  const perView: number[] = [];
  for (const view of views) {
    const r = neutralFrame([data], cameraForView(view, scene.radius, 1), size, alpha);
    over2 += r.over2; notKeptOnce += r.notKeptOnce; covered += r.covered; maxError = Math.max(maxError, r.maxError);
    perView.push(r.over2);
  }
  return { over2, notKeptOnce, covered, maxError, pieces: data.pieceCount, perView };
}

/** The close-layer settings before issue 17's retuning: one round, the median minimum, no partners. */
const MEDIAN_ONLY: CloseLayerSettings = { factor: 4, rounds: 1, minEdgeOfMedian: 1, minFacing: 0.5 };

describe('prepare=all never worse than none: the fixed causes (CPU twin of the GPU frame)', () => {
  it('crossing-planes: a cut point that rounds onto another one loses no fragment (alpha 0.5, Test path)', async () => {
    // Three Test-path frames where the cut left a source strip to no piece: an interior cut
    // point 1e-7 inside a side and the edge point beside it are one float32 point, so the
    // piece between them was dropped, but in reference coordinates the other pieces still
    // stopped at the interior point. Fragments exactly on the side there were drawn by no piece
    // (before the fix: 6 fragments over these views, 6 pixels up to 102/255 off; none: 0).
    const views: ViewSpec[] = [360, 540, 630].map((frame) => ({ kind: 'test', frame }));
    const none = await frames('stress:crossing-planes', null, views, 512, 0.5);
    const all = await frames('stress:crossing-planes', { mode: 'all' }, views, 512, 0.5);
    expect(all.pieces).toBeGreaterThan(none.pieces);
    expect(all.notKeptOnce).toBe(0);
    expect(none.over2).toBe(0);
    expect(all.over2).toBe(0);
  }, 60_000);

  it('folded-sheet: both layers of a close pair are refined, not only the coarser one (alpha 1, Test path)', async () => {
    // The rolled sheet's outer turns have longer edges than the median, the inner ones not, so
    // the median minimum bisected only the outer layer of each close pair. Its two halves'
    // centroids moved along the sheet by a quarter of a triangle, past the unsplit inner
    // partner's key: in the outside order of these views (key -y) the nearer half came out
    // first (most frequent pair: source 5745 split, drawn before source 5625 behind it; 0.47%
    // -> 0.82% of the pixels over 2/255 at frame 90, 0.24% -> 0.36% at 450). Splitting the
    // partner too by its own size/gap rule keeps the layers' pieces aligned.
    const views: ViewSpec[] = [90, 450].map((frame) => ({ kind: 'test', frame }));
    const none = await frames('stress:folded-sheet', null, views, 512, 1);
    const medianOnly = await frames('stress:folded-sheet', { mode: 'all', closeLayers: MEDIAN_ONLY }, views, 512, 1);
    const partners = await frames('stress:folded-sheet', { mode: 'all', closeLayers: { ...MEDIAN_ONLY, partners: true } }, views, 512, 1);
    expect(none.perView.every((n) => n > 0)).toBe(true);
    // The cause reproduced: the one-sided split is worse than no split at both views ...
    for (let i = 0; i < views.length; i++) expect(medianOnly.perView[i]).toBeGreaterThan(none.perView[i]);
    // ... and with the partners split it is better than no split at both.
    for (let i = 0; i < views.length; i++) expect(partners.perView[i]).toBeLessThan(none.perView[i]);
    expect(partners.notKeptOnce).toBe(0);
    // The default since the eighth session (DEFAULT_CLOSE_LAYERS: toGap, 2 rounds) refines both
    // layers to the gap: better than no split at both views.
    const byDefault = await frames('stress:folded-sheet', { mode: 'all' }, views, 512, 1);
    for (let i = 0; i < views.length; i++) expect(byDefault.perView[i]).toBeLessThan(none.perView[i]);
    expect(byDefault.pieces).toBeGreaterThan(partners.pieces);
    expect(byDefault.notKeptOnce).toBe(0);
    // orderCheck leaves whole every triangle whose bisection would misorder a facing layer
    // that the key ordered right unsplit: never worse than none at either view (here it
    // rejects every close-layer split of the sheet, so it is none's image).
    const checked = await frames('stress:folded-sheet', { mode: 'all', closeLayers: { ...MEDIAN_ONLY, orderCheck: 'reject' as const } }, views, 512, 1);
    for (let i = 0; i < views.length; i++) expect(checked.perView[i]).toBeLessThanOrEqual(none.perView[i]);
    expect(checked.notKeptOnce).toBe(0);
    // orderCheck 'split' bisects the unsplit layer such a split faces instead: better than none.
    const split = await frames('stress:folded-sheet', { mode: 'all', closeLayers: { ...MEDIAN_ONLY, orderCheck: 'split' as const } }, views, 512, 1);
    for (let i = 0; i < views.length; i++) expect(split.perView[i]).toBeLessThan(none.perView[i]);
    expect(split.pieces).toBeGreaterThan(medianOnly.pieces);
    expect(split.notKeptOnce).toBe(0);
  }, 120_000);

  it('orderCheck: a kept close-layer bisection introduces no definite misorder against an unsplit layer', async () => {
    // The invariant the option promises, on a stress mesh where the one-sided split was worse
    // than none (folded-sheet; thin-shell behaves alike but takes longer): without the check the round's bisection does introduce such pairs
    // (so this can fail), with it the bisection that remains introduces none.
    for (const name of ['stress:folded-sheet']) {
      const mesh = (await loadScene(name)).objects[0].model.mesh;
      const { positions: p, normals: n, indices: ix } = mesh;
      const base = { factor: 4, minEdge: defaultCloseMinEdge(p, ix), maxRounds: 1, minFacing: 0.5, onlyAtRisk: true };
      const plain = splitCloseLayers(p, n, ix, base);
      expect(plain.split).toBeGreaterThan(0);
      expect(introducedMisorders(p, ix, plain.positions, plain.indices, plain.origin, 0.5).length).toBeGreaterThan(0);
      const checked = splitCloseLayers(p, n, ix, { ...base, orderCheck: 'reject' as const });
      expect(checked.rejected).toBeGreaterThan(0);
      expect(introducedMisorders(p, ix, checked.positions, checked.indices, checked.origin, 0.5)).toEqual([]);
    }
  }, 120_000);
});
