// WebGPU abuffer: a hand-made case with hand-computed colours, its overflow and tiling paths,
// and agreement with WebGL2 peel (the other ground truth) on the default scene.
import { describe, expect, it } from 'vitest';
import type { InlineModel, RenderRequest, RenderResult } from '../../app/render-api';
import { insideViews } from '../../src/core/view';
import { decodePixels, pixelAt } from '../support/browser';
import { useWebGpuPages } from '../support/webgpu';
import { agreement } from './compare';

const { session, gpu } = useWebGpuPages();

/**
 * Three quads seen straight down -z from (0, 0, 10). Position shading colours a vertex by
 * its MODEL-space position clamped to [-1, 1]; every coordinate is beyond +-1, so each quad
 * has one flat colour: Q1 red, Q2 green, Q3 blue. The model matrices are translations that
 * put Q1 at world z = -1 over x, y in [-2, 1], Q2 at z = 0 over [-1, 2] and Q3 at z = 0 over
 * [0, 3]: Q2 and Q3 at bit-equal depth (their view z is exactly -10 in float32).
 * Object order (farthest centre first): Q3 (194), Q1 (106), Q2 (89), so Q2's triangles come
 * last and win the tie: front to back Q2, Q3, then Q1.
 */
function quad(name: string, x: [number, number], y: [number, number], z: number, t: [number, number, number]): InlineModel {
  return {
    name,
    positions: [x[0], y[0], z, x[1], y[0], z, x[1], y[1], z, x[0], y[1], z],
    indices: [0, 1, 2, 0, 2, 3],
    modelMatrix: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, t[0], t[1], t[2], 1],
  };
}

const quads: RenderRequest = {
  method: 'abuffer',
  scene: 'inline',
  inline: {
    radius: 6,
    models: [
      quad('q1-red', [2, 5], [-5, -2], -2, [-4, 3, 1]),
      quad('q2-green', [-5, -2], [2, 5], -2, [4, -3, 2]),
      quad('q3-blue', [-5, -2], [-5, -2], 2, [5, 5, -2]),
    ],
  },
  view: { kind: 'look', eye: [0, 0, 10], target: [0, 0, 0] },
  width: 128,
  height: 128,
  alpha: 0.6,
  background: 'dark',
  shading: 'position',
};

/** The pixel (x, row from top) a world point lands on. */
function project(r: RenderResult, p: [number, number, number]): [number, number] {
  const v = r.info.viewMatrix, pr = r.info.projectionMatrix;
  const mul = (m: number[], q: number[]) => [0, 1, 2, 3].map((i) => m[i] * q[0] + m[4 + i] * q[1] + m[8 + i] * q[2] + m[12 + i] * q[3]);
  const c = mul(pr, mul(v, [...p, 1]));
  const [w, h] = r.info.size;
  return [Math.floor((c[0] / c[3] * 0.5 + 0.5) * w), Math.floor((1 - (c[1] / c[3] * 0.5 + 0.5)) * h)];
}

// alpha 0.6: the front layer weighs 0.6, the second 0.4 * 0.6 = 0.24, the third 0.16 * 0.6 = 0.096.
const FRONT = 153, SECOND = 61, THIRD = 24; // 0.6, 0.24, 0.096 of 255, rounded
const expected: Array<{ at: [number, number, number]; rgb: [number, number, number]; what: string }> = [
  { at: [0.5, 0.5, 0], rgb: [THIRD, FRONT, SECOND], what: 'green over blue (tie) over red' },
  { at: [1.5, 1, 0], rgb: [0, FRONT, SECOND], what: 'green over blue (tie)' },
  { at: [-0.5, 0, 0], rgb: [SECOND, FRONT, 0], what: 'green over red' },
  { at: [2.5, 2.5, 0], rgb: [0, 0, FRONT], what: 'blue alone' },
  { at: [-1.5, -1.5, -1], rgb: [FRONT, 0, 0], what: 'red alone' },
  { at: [-2.5, 2.5, 0], rgb: [0, 0, 0], what: 'background' },
];

function checkQuads(r: RenderResult): void {
  const px = decodePixels(r.pixels);
  for (const e of expected) {
    const [x, y] = project(r, e.at);
    expect(pixelAt(px, r.info.size[0], x, y).slice(0, 3), `${e.what} at ${x},${y}`).toEqual(e.rgb);
  }
}

describe('WebGPU abuffer', () => {
  it('composites three quads, two at equal depth, to the hand-computed colours (and as peel does)', async () => {
    const r = await gpu().render(quads);
    checkQuads(r);
    expect(r.info.counters.extra?.layers).toBe(3);
    expect(r.info.counters.extra?.retries).toBe(0);
    expect(r.info.counters.extra?.tiles).toBe(1);
    expect(r.info.counters.extra?.capped).toBe(0);
    const peel = await session().render({ ...quads, method: 'peel' });
    checkQuads(peel);
    expect(r.pixels).toBe(peel.pixels);
  });

  it('an overflowing node buffer grows and renders again: the same image', async () => {
    const full = await gpu().render(quads);
    const r = await gpu().render({ ...quads, methodOptions: { initialNodes: 16 } });
    expect(r.info.counters.extra?.retries).toBeGreaterThan(0);
    expect(r.info.counters.extra?.tiles).toBe(1);
    expect(r.info.counters.extra?.fragments).toBe(full.info.counters.extra?.fragments);
    expect(r.pixels).toBe(full.pixels);
  });

  it('a budget too small for the frame tiles it: the same image', async () => {
    const full = await gpu().render(quads);
    const fragments = Number(full.info.counters.extra?.fragments);
    // A budget of a tenth of the frame's fragments forces at least 10 tiles.
    const r = await gpu().render({ ...quads, methodOptions: { budgetBytes: Math.ceil(fragments / 10) * 20 } });
    expect(r.info.counters.extra?.tiles).toBeGreaterThanOrEqual(10);
    expect(r.info.counters.extra?.fragments).toBe(fragments);
    expect(Number(r.info.counters.extra?.nodeBytes)).toBeLessThanOrEqual(Math.ceil(fragments / 10) * 20);
    expect(r.pixels).toBe(full.pixels);
    await expect(gpu().render({ ...quads, methodOptions: { budgetBytes: 200 } })).rejects.toThrow(/one row of 128 pixels holds \d+ fragments, more than the node budget of 10/);
  });

  it('equals WebGL2 peel within 1/255 on >= 99.9% of covered pixels on the default scene', async () => {
    const d = await session().describeScene({ scene: 'default' });
    const inside = insideViews({ objects: d.objects.map((o) => ({ modelMatrix: new Float32Array(o.modelMatrix) })) }, 1, 5);
    for (const view of [{ kind: 'test' as const, frame: 90 }, ...inside]) {
      const req: RenderRequest = { method: 'abuffer', scene: 'default', view, width: 256, height: 256, alpha: 0.5, background: 'dark', shading: 'position' };
      const ab = await gpu().render(req);
      const peel = await session().render({ ...req, method: 'peel' });
      const a = agreement(peel, ab);
      expect(a.covered).toBeGreaterThan(2000);
      expect(a.coveredWithin / a.covered, `${JSON.stringify(view)} ${JSON.stringify(a)}`).toBeGreaterThanOrEqual(0.999);
      expect(ab.info.counters.extra?.capped).toBe(0);
      expect(ab.info.counters.extra?.layers).toBe(peel.info.counters.extra?.layers);
      expect(Number(ab.info.counters.extra?.nodeBytes)).toBeGreaterThanOrEqual(Number(ab.info.counters.extra?.fragments) * 20);
    }
    expect((await gpu().status()).errors).toEqual([]);
  });
});
