// The WebGL drawers put the app's CLIP_DISTANCE enables back as found without asking the
// context every frame (src/webgl/clip-distance-state.ts): in Chrome isEnabled on these
// extension capabilities is a synchronous wait for the GPU, which made the demo's CPU time per
// frame equal its GPU time. Counted with a context whose isEnabled is wrapped (the in-page half:
// test/support/clip-query-probe.ts): after the first frame, frames of SceneDrawer (pieceClip,
// plain and clipped cells), of OctosortDrawer's clipped passes and of octosort/three's
// OctosortMesh (pieceClip around clipped passes) ask nothing, the enables are still put back as
// found (also an app's CLIP_DISTANCE4 or 1, on and told through clipDistanceStateChanged), the
// documented failure mode of an app that does not tell is what the TSDoc says, and after a
// context loss and restore the cache is not carried over.
import { describe, expect, it } from 'vitest';
import type { DrawerProbeReport, SceneProbeReport, ThreeProbeReport } from '../support/clip-query-probe';
import { useRenderPage } from '../support/browser';

const OFF = [false, false, false, false, false, false];
const ON4 = [false, false, false, false, true, false];

describe('octosort/webgl: CLIP_DISTANCE enables put back without a per-frame query', () => {
  const page = useRenderPage();
  const probe = <T>(fn: string): Promise<T> => page.session().page.evaluate(`import('/test/support/clip-query-probe.ts').then((m) => m.${fn}())`) as Promise<T>;

  it('SceneDrawer (pieceClip, plain and clipped cells): no query after the first frame, state as found, the app told, failure mode, context restore', async () => {
    const r = await probe<SceneProbeReport>('probeSceneDrawer');
    expect(r.extension).toBe(true);
    expect(r.pieceClip).toBe(true);
    expect(r.firstPlainCells).toBeGreaterThan(0);
    expect(r.firstClippedCells).toBeGreaterThan(0);
    // The one query per enable and context: CLIP_DISTANCE3..5, then 0..2 in the clipped cell.
    expect(r.firstQueries).toBeGreaterThan(0);
    expect(r.firstQueries).toBeLessThanOrEqual(6);
    expect(r.steadyQueries).toBe(0);
    expect(r.steadyAfter).toEqual(OFF);
    expect(r.steadyPieceClipOn).toBe(true);
    // The app switched CLIP_DISTANCE4 on and said so: asked again once, then kept without asking.
    expect(r.toldOnQueries).toBeGreaterThan(0);
    expect(r.toldOnAfter).toEqual(ON4);
    expect(r.toldOnSteadyQueries).toBe(0);
    expect(r.toldOnSteadyAfter).toEqual(ON4);
    // Not told (the TSDoc of clipDistanceStateChanged): octosort's draws still clip each piece,
    // an enable the app turned off stays on, one it turned on is off again.
    expect(r.untoldOffQueries).toBe(0);
    expect(r.untoldOffPieceClipOn).toBe(true);
    expect(r.untoldOffAfter).toEqual(ON4);
    expect(r.toldOffAfter).toEqual(OFF);
    expect(r.untoldOnQueries).toBe(0);
    expect(r.untoldOnAfter).toEqual(OFF);
    // Lost and restored with CLIP_DISTANCE4 cached as on: the restored context's enables are
    // off, and so they are after octosort's draws there (a stale cache would leave 4 on).
    expect(r.restoredQueries).toBeGreaterThan(0);
    expect(r.restoredPieceClipOn).toBe(true);
    expect(r.restoredAfter).toEqual(OFF);
    expect(r.restoredCovered).toBeGreaterThan(0);
    expect(r.glError).toBe(0);
    expect(page.session().errors).toEqual([]);
  });

  it("OctosortDrawer's clipped passes: no query after the first frame, CLIP_DISTANCE0..2 as found", async () => {
    const r = await probe<DrawerProbeReport>('probeDrawer');
    expect(r.clipped).toBe(true);
    expect(r.firstQueries).toBeGreaterThan(0);
    expect(r.firstQueries).toBeLessThanOrEqual(3);
    expect(r.steadyQueries).toBe(0);
    expect(r.steadyAfter).toEqual(OFF);
    expect(r.toldQueries).toBeGreaterThan(0);
    expect(r.toldAfter).toEqual([false, true, false, false, false, false]);
    expect(r.toldSteadyQueries).toBe(0);
    expect(r.toldSteadyAfter).toEqual([false, true, false, false, false, false]);
    // Seen from inside, the box covers the whole view.
    expect(r.covered).toBe(32 * 32);
    expect(r.glError).toBe(0);
  });

  it("octosort/three's OctosortMesh (pieceClip around clipped passes): no query after the first frame, CLIP_DISTANCE0..5 as found", async () => {
    const r = await probe<ThreeProbeReport>('probeThree');
    expect(r.mode).toBe('clipped');
    expect(r.pieceClip).toBe(true);
    expect(r.firstQueries).toBeGreaterThan(0);
    expect(r.firstQueries).toBeLessThanOrEqual(6);
    expect(r.steadyModes).toEqual(['clipped', 'clipped', 'clipped']);
    expect(r.steadyQueries).toBe(0);
    expect(r.steadyAfter).toEqual(OFF);
    expect(r.toldQueries).toBeGreaterThan(0);
    expect(r.toldAfter).toEqual(ON4);
    expect(r.toldSteadyQueries).toBe(0);
    expect(r.toldSteadyAfter).toEqual(ON4);
    expect(r.glError).toBe(0);
    expect(page.session().errors).toEqual([]);
  });
});
