// WebGPU octosort:scope=scene against WebGL2 octosort:scope=scene, rendering the same requests
// in one browser (render.html and webgpu.html side by side, SwiftShader on both, 256x256): the
// same tree, plan, piece stream and per-object colours, so the same pixels and the same work;
// and WebGPU's per-object order (scope=object) is measurably wrong on the assembly where the
// scene path is right, so the scene path is the one drawn.
//
// Each method instance builds its tree on the first frame of a scene (seconds per scene on
// SwiftShader's machine), so the requests go scene by scene.
import { beforeAll, describe, expect, it } from 'vitest';
import type { RenderRequest, RenderResult } from '../../app/render-api';
import type { Scene } from '../../src/core/scene';
import { assemblyScene } from '../../src/core/scenes/assembly-scene';
import { generateBuiltin } from '../../src/core/scenes/builtins';
import { sphereModel } from '../../src/core/scenes/sphere';
import { formatViewSpec, insideViews, testPathViews, type ViewSpec } from '../../src/core/view';
import { decodePixels } from '../support/browser';
import { useWebGpuPages } from '../support/webgpu';
import { agreement } from './compare';

const { session, gpu } = useWebGpuPages();
let assembly: Scene;

beforeAll(() => {
  assembly = assemblyScene({ sponge: generateBuiltin('sponge'), sphere: generateBuiltin('sphere'), teapot: generateBuiltin('teapot'), bunny: generateBuiltin('bunny') });
});

// The kd cells from everywhere (wholeOutside=off): this file compares the cell walk, the clipped
// passes and the pieces; the default's one-cell tree from outside is compared below explicitly.
const SCENE = { scope: 'scene', wholeOutside: 'off' } as const;
function request(scene: string, view: ViewSpec, methodOptions?: RenderRequest['methodOptions']): RenderRequest {
  return { scene, view, method: 'octosort', ...(methodOptions ? { methodOptions } : {}), width: 256, height: 256, alpha: 0.5, background: 'dark', shading: 'position' };
}

/** The per-frame figures both backends take from core (sceneFrameExtra): equal when the plan is. */
const PLAN_FIELDS = ['scope', 'cells', 'cellsDrawn', 'culledCells', 'clippedCells', 'cellPasses', 'sceneTriangles', 'wholeCell', 'sceneTrees'];

/** WebGPU's frame against WebGL2's: every covered pixel within 1/255, the same plan and triangles. */
async function sameAsWebGl(req: RenderRequest): Promise<{ gl: RenderResult; wg: RenderResult }> {
  const label = `${req.scene} ${formatViewSpec(req.view)} ${JSON.stringify(req.methodOptions)}`;
  const gl = await session().render(req);
  const wg = await gpu().render(req);
  const a = agreement(gl, wg);
  expect(a.covered, label).toBeGreaterThan(1000);
  expect(a.coveredWithin, `${label} ${JSON.stringify(a)}`).toBe(a.covered);
  expect(wg.info.counters.triangles, label).toBe(gl.info.counters.triangles);
  for (const k of PLAN_FIELDS) expect(wg.info.counters.extra?.[k], `${label} ${k}`).toBe(gl.info.counters.extra?.[k]);
  // No multi-draw on WebGPU: one drawIndexed per planned range.
  expect(wg.info.counters.drawCalls, label).toBe(wg.info.counters.extra?.cellPasses);
  expect(wg.info.counters.extra).toMatchObject({ multiDraw: false, clip: 'distance' });
  // pieceClip (the default) wherever the scene is drawn raster-neutrally: WebGL2's image with WebGPU's own clip distances.
  expect(wg.info.counters.extra?.pieceClip, label).toBe(req.methodOptions?.raster !== 'retess');
  return { gl, wg };
}

function differing(a: Uint8Array, b: Uint8Array): number {
  let n = 0;
  for (let i = 0; i < a.length; i++) if (a[i] !== b[i]) n++;
  return n;
}

/** Covered pixels (lit in either image) whose largest RGB difference exceeds 1/255, as a fraction. */
function offFraction(a: RenderResult, b: RenderResult): number {
  const pa = decodePixels(a.pixels), pb = decodePixels(b.pixels);
  let covered = 0, off = 0;
  for (let i = 0; i < pa.length; i += 4) {
    if (!(pa[i] || pa[i + 1] || pa[i + 2] || pb[i] || pb[i + 1] || pb[i + 2])) continue;
    covered++;
    if (Math.max(Math.abs(pa[i] - pb[i]), Math.abs(pa[i + 1] - pb[i + 1]), Math.abs(pa[i + 2] - pb[i + 2])) > 1) off++;
  }
  return off / covered;
}

describe('WebGPU octosort:scope=scene equals WebGL2 octosort:scope=scene', () => {
  it('assembly: outside and inside views, raster=neutral; scope=object visibly wrong where scope=scene is not', async () => {
    const outside = testPathViews(24)[5];
    const inside = insideViews(assembly, 4, 3)[3];
    const { gl: glOut, wg: out } = await sameAsWebGl(request('assembly', outside, SCENE));
    expect(out.info.counters.extra?.clippedCells).toBe(0);
    const { wg: ins } = await sameAsWebGl(request('assembly', inside, SCENE));
    // From inside: the camera's cell as clipped octant passes (one draw each), cells behind culled.
    expect(ins.info.counters.extra?.clippedCells).toBeGreaterThanOrEqual(1);
    expect(Number(ins.info.counters.extra?.cellPasses)).toBeGreaterThan(Number(ins.info.counters.extra?.cellsDrawn));
    expect(ins.info.counters.extra?.culledCells).toBeGreaterThan(0);
    // Against the exact truth (WebGL2 peel): the scene path within the WebGL2 level, per-object
    // order on WebGPU at least one point worse (measured: docs/notes/issue-15.md).
    const truth = await session().render({ ...request('assembly', outside), method: 'peel' });
    const scene = offFraction(truth, out);
    const object = offFraction(truth, await gpu().render(request('assembly', outside)));
    expect(scene, `scope=scene ${scene}`).toBeLessThanOrEqual(0.002);
    expect(scene).toBe(offFraction(truth, glOut));
    expect(object - scene, `scope=object ${object}, scope=scene ${scene}`).toBeGreaterThanOrEqual(0.01);
    expect(out.info.counters.extra?.wholeCell).toBe(false);
    // wholeOutside=one (core/scene-tree/whole.ts): from outside both draw the ONE-cell tree, the same pixels and triangles.
    const { wg: whole } = await sameAsWebGl(request('assembly', outside, { ...SCENE, wholeOutside: 'one' }));
    // Only the one-cell tree built so far (each tree on the first frame that needs it).
    expect(whole.info.counters.extra).toMatchObject({ wholeCell: true, cells: 1, cellsDrawn: 1, clippedCells: 0, sceneTrees: 'whole' });
    expect(whole.info.counters.triangles).toBeLessThan(out.info.counters.triangles);
    expect((await gpu().status()).errors).toEqual([]);
  });

  it('default scene: outside and inside views, raster=neutral', async () => {
    await sameAsWebGl(request('default', testPathViews(24)[9], SCENE));
    const { wg } = await sameAsWebGl(request('default', { kind: 'look', eye: [-2.0, 0.1, 2.3], target: [-1.2, -0.2, 1.5] }, SCENE));
    expect(wg.info.counters.extra?.clippedCells).toBeGreaterThanOrEqual(1);
    expect((await gpu().status()).errors).toEqual([]);
  });

  it('raster=retess (the cut scene drawn as it is): two interpenetrating spheres, outside and inside, lit, without clip-distances; a lost device recovers', async () => {
    // A small hand-made scene (an inline scene is uploaded for every request; its tree is built
    // again unless the page's tree cache still has the one of the same geometry, app/inline-scene.ts
    // lastInlineScene), cut into several cells and along its intersection.
    const sphere = sphereModel(32, 24).mesh;
    // The right one turned a quarter about z: its normals (lit shading) need its own model-view.
    const model = (name: string, m: number[]) => ({ name, positions: Array.from(sphere.positions), indices: Array.from(sphere.indices), modelMatrix: m });
    const inline = { radius: 1.5, models: [model('left', [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -0.3, 0, 0, 1]), model('right', [0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 1, 0, 0.3, 0, 0, 1])] };
    const options = { ...SCENE, raster: 'retess', leafTriangles: 512 };
    const outside = await sameAsWebGl({ ...request('inline', testPathViews(24)[5], options), inline });
    expect(Number(outside.wg.info.counters.extra?.sceneTriangles)).toBeGreaterThan(sphere.indices.length / 3 * 2);
    expect(Number(outside.wg.info.counters.extra?.cells)).toBeGreaterThan(2);
    const inside = await sameAsWebGl({ ...request('inline', { kind: 'look', eye: [0.05, 0.1, 0.2], target: [1, -0.2, 0.4] }, options), inline });
    expect(inside.wg.info.counters.extra?.clippedCells).toBeGreaterThanOrEqual(1);
    // A lost device is reported; the next render makes the method again on the restored device
    // (its tree built or taken from the page's cache, then uploaded) and draws the same image.
    const lost = await gpu().destroyDevice();
    expect(lost.losses.at(-1)?.reason).toBe('destroyed');
    const again = await gpu().render({ ...request('inline', { kind: 'look', eye: [0.05, 0.1, 0.2], target: [1, -0.2, 0.4] }, options), inline });
    expect(again.pixels).toBe(inside.wg.pixels);
    // Lit shading: each vertex's object's model-view in shade.wgsl's lighting, as shade.glsl's.
    const lookInside: ViewSpec = { kind: 'look', eye: [0.05, 0.1, 0.2], target: [1, -0.2, 0.4] };
    const lit = { ...request('inline', lookInside, options), inline, shading: 'lit' as const };
    const litAgreement = agreement(await session().render(lit), await gpu().render(lit));
    expect(litAgreement.covered).toBeGreaterThan(1000);
    expect(litAgreement.coveredWithin, JSON.stringify(litAgreement)).toBe(litAgreement.covered);
    // Without clip-distances the clipped cell's passes discard by the ray test: WebGL2 clip=discard's image.
    expect((await gpu().restart(['clip-distances'])).caps?.clipDistances).toBe(false);
    const req = { ...request('inline', lookInside, options), inline };
    const discard = await gpu().render(req);
    expect(discard.info.counters.extra?.clip).toBe('discard');
    const d = agreement(await session().render({ ...req, methodOptions: { ...options, clip: 'discard' } }), discard);
    expect(d.coveredWithin, JSON.stringify(d)).toBe(d.covered);
    // raster=neutral without clip-distances: no piece clip (the piece test alone), WebGL2 clip=discard's image.
    const neutralReq = { ...req, methodOptions: { ...SCENE, leafTriangles: 512 } };
    const neutral = await gpu().render(neutralReq);
    expect(neutral.info.counters.extra).toMatchObject({ clip: 'discard', pieceClip: false });
    const n = agreement(await session().render({ ...neutralReq, methodOptions: { ...SCENE, leafTriangles: 512, clip: 'discard' } }), neutral);
    expect(n.covered).toBeGreaterThan(1000);
    expect(n.coveredWithin, JSON.stringify(n)).toBe(n.covered);
    await gpu().restart([]);
    expect((await gpu().status()).errors).toEqual([]);
  });

  // pieceClip (the default): each source clipped to its piece plus a 1/16-px band by three
  // more clip distances, in plain and clipped cells. Count shading (ray test kept) equals
  // none's pixel for pixel; with the piece test skipped (countKeepsPieceTest=false) every
  // rasterised fragment is counted: at most 1.02x none's with the clip, far more without it.
  // Small scenes (a tree build per method instance and, inline, per request): stress:boxes
  // (interpenetrating boxes: the intersection cut makes many pieces of few sources) and two
  // interpenetrating spheres cut into cells (leaf 512), outside (split edges as contours) and
  // inside (the camera's cell as clipped octant passes).
  it('pieceClip: none\'s fragments pixel for pixel, at most 1.02x none\'s rasterised (over 1.1x without); stress:boxes and two spheres, outside and inside', async () => {
    const sphere = sphereModel(32, 24).mesh;
    const model = (name: string, m: number[]) => ({ name, positions: Array.from(sphere.positions), indices: Array.from(sphere.indices), modelMatrix: m });
    const spheres = { radius: 1.5, models: [model('left', [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -0.3, 0, 0, 1]), model('right', [0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 1, 0, 0.3, 0, 0, 1])] };
    const cases = [
      { scene: 'stress:boxes', inline: undefined, options: SCENE, views: [testPathViews(24)[5], { kind: 'look', eye: [0.1, 0.05, 0.12], target: [1, 0.4, 0.3] }] as ViewSpec[] },
      { scene: 'inline', inline: spheres, options: { ...SCENE, leafTriangles: 512 }, views: [testPathViews(24)[5], { kind: 'look', eye: [0.05, 0.1, 0.2], target: [1, -0.2, 0.4] }] as ViewSpec[] },
    ];
    const sum = (a: Uint8Array): number => a.reduce((n, x) => n + x, 0);
    for (const { scene, inline, options, views } of cases) {
      let none = 0, whole = 0, clipped = 0, below = 0, clippedCells = 0;
      for (const view of views) {
        const label = `${scene} ${formatViewSpec(view)}`;
        const count = async (method: string, methodOptions: RenderRequest['methodOptions']) => {
          const r = await gpu().render({ ...request(scene, view, methodOptions), method, shading: 'count', alpha: 1, ...(inline ? { inline } : {}) });
          const p = decodePixels(r.pixels);
          return { red: Uint8Array.from({ length: p.length / 4 }, (_, i) => p[i * 4]), extra: r.info.counters.extra ?? {} };
        };
        const opts = { ...options, countKeepsRayTest: true };
        const plain = (await count('none', {})).red;
        const kept = await count('octosort', opts);
        expect(kept.extra.pieceClip, label).toBe(true);
        clippedCells += Number(kept.extra.clippedCells);
        expect(differing(plain, kept.red), label).toBe(0);
        const all = (await count('octosort', { ...opts, countKeepsPieceTest: false, pieceClip: false })).red;
        const clip = (await count('octosort', { ...opts, countKeepsPieceTest: false })).red;
        expect(all.reduce((m, c) => Math.max(m, c), 0), label).toBeLessThan(255);
        for (let i = 0; i < plain.length; i++) if (clip[i] < plain[i]) below++;
        none += sum(plain);
        whole += sum(all);
        clipped += sum(clip);
      }
      const cost = `${scene}: without pieceClip ${(whole / none).toFixed(4)}x none, with ${(clipped / none).toFixed(4)}x`;
      expect(none, cost).toBeGreaterThan(1000);
      expect(clippedCells, `${scene}: the inside view has a clipped cell`).toBeGreaterThanOrEqual(1);
      expect(whole, cost).toBeGreaterThan(1.1 * none);
      expect(clipped, cost).toBeLessThanOrEqual(1.02 * none);
      expect(below, cost).toBe(0);
    }
    // Memory as WebGL2 counts it: pieceClip's edge scales (12 B per piece-stream vertex) are the
    // whole difference in the method's bytes, on both backends alike (stress:boxes, outside).
    const bytes = async (page: { render(r: RenderRequest): Promise<RenderResult> }, methodOptions: RenderRequest['methodOptions']) => (await page.render(request('stress:boxes', cases[0].views[0], methodOptions))).info.methodBytes;
    const glExtra = (await bytes(session(), SCENE)) - (await bytes(session(), { ...SCENE, pieceClip: false }));
    const wgExtra = (await bytes(gpu(), SCENE)) - (await bytes(gpu(), { ...SCENE, pieceClip: false }));
    expect(glExtra).toBeGreaterThan(0);
    expect(glExtra % 12).toBe(0);
    expect(wgExtra).toBe(glExtra);
    expect((await gpu().status()).errors).toEqual([]);
  });

  it('refuses what it cannot draw with the existing clear errors', async () => {
    const tri = { positions: [0, 0, 0, 1, 0, 0, 0, 1, 0], indices: [0, 1, 2] };
    const inline = { radius: 2, models: Array.from({ length: 49 }, (_, k) => ({ name: `t${k}`, ...tri, modelMatrix: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0.01 * k, 1] })) };
    await expect(gpu().render({ ...request('inline', testPathViews(24)[0], SCENE), inline })).rejects.toThrow(/49 objects, at most 48/);
    await expect(gpu().render(request('default', testPathViews(24)[0], { scope: 'world' }))).rejects.toThrow(/scope=world/);
    await expect(gpu().render(request('default', testPathViews(24)[0], { ...SCENE, sceneBuild: 'worker' }))).rejects.toThrow(/sceneBuild=worker needs a scene builder/);
  });
});
