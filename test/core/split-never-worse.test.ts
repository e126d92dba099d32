// Issue 17, "prepare=all is never worse than none": the configurations where it was worse,
// reproduced on the CPU twin of a raster-neutral octosort frame (test/support/neutral-draw.ts:
// the GPU plan's orders, the piece test, 4 sub-pixel bits; it gave the GPU's figures, e.g.
// thin-shell Test path alpha 1: 0.0163% / 0.0750% against SwiftShader's 0.0163% / 0.0745%),
// each with the cause that was fixed.
import { describe, expect, it } from 'vitest';
import { cameraForView, type ViewSpec } from '../../src/core/view';
import { loadScene } from '../../src/io/scenes';
import { prepareMesh, type PrepareMeshOptions } from '../../src/core/split/index';
import { neutralDrawData, neutralFrame } from '../support/neutral-draw';

async function frames(sceneName: string, options: PrepareMeshOptions | null, views: readonly ViewSpec[], size: number, alpha: number) {
  const scene = await loadScene(sceneName);
  const o = scene.objects[0];
  const data = neutralDrawData({ original: o.model.mesh, modelMatrix: o.modelMatrix, prepared: options ? prepareMesh(o.model.mesh, options) : null });
  let over2 = 0, notKeptOnce = 0, covered = 0, maxError = 0;
  for (const view of views) {
    const r = neutralFrame([data], cameraForView(view, scene.radius, 1), size, alpha);
    over2 += r.over2; notKeptOnce += r.notKeptOnce; covered += r.covered; maxError = Math.max(maxError, r.maxError);
  }
  return { over2, notKeptOnce, covered, maxError, pieces: data.pieceCount };
}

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
});
