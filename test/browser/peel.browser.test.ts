import { describe, expect, it } from 'vitest';
import { mat4, vec4 } from 'gl-matrix';
import type { InlineModel, RenderInfo, RenderRequest, RenderResult } from '../../app/render-api';
import { prepareModel } from '../../src/core/mesh';
import { renderReference } from '../../src/core/reference/render';
import { dualPeelMethod } from '../../src/methods/dualpeel';
import { peelMethod } from '../../src/methods/peel';
import { coveredPixels, decodePixels, pixelAt, useRenderPage } from '../support/browser';
import { ALL_CAPS } from '../support/caps';

const { session } = useRenderPage();

// ---------------------------------------------------------------- geometry and helpers

/** An axis-aligned square in the plane z, two triangles (indices relative to its 4 vertices). */
const quad = (x0: number, x1: number, z: number) => [x0, x0, z, x1, x0, z, x1, x1, z, x0, x1, z];
const quadIndices = (k: number) => [0, 1, 2, 0, 2, 3].map((i) => i + 4 * k);

function model(name: string, quads: number[][], modelMatrix?: mat4): InlineModel {
  return {
    name,
    positions: quads.flat(),
    indices: quads.flatMap((_, k) => quadIndices(k)),
    ...(modelMatrix ? { modelMatrix: Array.from(modelMatrix) } : {}),
  };
}

function inlineRequest(method: string, models: InlineModel[], alpha: number, methodOptions?: RenderRequest['methodOptions']): RenderRequest {
  return {
    method,
    ...(methodOptions ? { methodOptions } : {}),
    scene: 'inline',
    inline: { radius: 4, models },
    view: { kind: 'orbit', yaw: 0, pitch: 0, distance: 6 },
    width: 96,
    height: 96,
    alpha,
    background: 'dark',
    shading: 'position',
  };
}

/** Position shading: colour = clamp(p * 0.5 + 0.5) of the model-space position. */
const positionColour = (p: [number, number, number]) => p.map((v) => Math.min(1, Math.max(0, v * 0.5 + 0.5))) as [number, number, number];

/** Layers given nearest first, each (colour, alpha), composited front to back over black, in 0..255. */
function frontToBack(layers: Array<[number, number, number]>, alpha: number): [number, number, number] {
  const acc = [0, 0, 0];
  let t = 1;
  for (const c of layers) {
    for (let i = 0; i < 3; i++) acc[i] += t * alpha * c[i];
    t *= 1 - alpha;
  }
  return acc.map((v) => v * 255) as [number, number, number];
}

function project(info: RenderInfo, p: [number, number, number]): [number, number] {
  const clip = vec4.transformMat4(vec4.create(), [p[0], p[1], p[2], 1], new Float32Array(info.viewMatrix));
  vec4.transformMat4(clip, clip, new Float32Array(info.projectionMatrix));
  const [w, h] = info.size;
  return [Math.floor(((clip[0] / clip[3]) * 0.5 + 0.5) * w), Math.floor((1 - ((clip[1] / clip[3]) * 0.5 + 0.5)) * h)];
}

/** The pixel (RGBA) under the world point p. */
function at(r: RenderResult, p: [number, number, number]): [number, number, number, number] {
  const [x, y] = project(r.info, p);
  return pixelAt(decodePixels(r.pixels), r.info.size[0], x, y);
}

/** Asserts each channel is within `tol` (in 0..255 units) of the expected real value. */
function expectClose(actual: number[], expected: number[], tol = 1): void {
  const ok = expected.every((e, i) => Math.abs(actual[i] - e) <= tol);
  expect(ok, `pixel ${actual.slice(0, 3)} vs expected ${expected.map((e) => e.toFixed(2))}`).toBe(true);
}

/** Pixels whose largest channel difference exceeds `tol` (1 = more than 1/255 apart). */
function countDiff(a: RenderResult, b: RenderResult, tol = 1): number {
  const pa = decodePixels(a.pixels);
  const pb = decodePixels(b.pixels);
  expect(pa.length).toBe(pb.length);
  let n = 0;
  for (let i = 0; i < pa.length; i += 4) {
    const d = Math.max(Math.abs(pa[i] - pb[i]), Math.abs(pa[i + 1] - pb[i + 1]), Math.abs(pa[i + 2] - pb[i + 2]));
    if (d > tol) n++;
  }
  return n;
}

function expectNoErrors(): void {
  expect(session().errors).toEqual([]);
}

// ---------------------------------------------------------------- scenes

/** none.browser.test.ts's case: near A at z = 0 (1, 1, 0.5), far B at z = -1 (1, 1, 0); A first in the buffer. */
const twoQuads = [model('quads', [quad(1.8, 3.5, 0), quad(1.0, 2.6, -1)])];

/**
 * Two flat-coloured quads crossing in an X, as two objects (so the exact answer needs both
 * peeled together). Each is the model-space square x, y in [1, 3] (red = green = 1) at z = 2
 * (A: white) or z = -2 (B: yellow), centred on the world origin and turned about y by +30
 * (A) or -30 degrees (B). They cross on the line x = z = 0: for x < 0 A is nearer (toward the
 * camera at +z), for x > 0 B is.
 */
function crossingPair(): InlineModel[] {
  const turned = (deg: number, z: number) => {
    const m = mat4.create();
    mat4.rotateY(m, m, (deg * Math.PI) / 180);
    mat4.translate(m, m, [-2, -2, -z]);
    return m;
  };
  return [model('A', [quad(1, 3, 2)], turned(30, 2)), model('B', [quad(1, 3, -2)], turned(-30, -2))];
}

/** n parallel squares x, y in [1, 3] at z = -step * i, nearest first in the index buffer. */
const stackZ = (i: number, step: number) => -step * i;
function stack(n: number, step: number): InlineModel[] {
  return [model(`stack${n}`, Array.from({ length: n }, (_, i) => quad(1, 3, stackZ(i, step))))];
}
const stackColour = (i: number, step: number) => positionColour([2, 2, stackZ(i, step)]);

const caps = ALL_CAPS;

// ---------------------------------------------------------------- tests

describe('availability', () => {
  it('names the missing extensions', () => {
    expect(peelMethod.unavailableReason(caps)).toBeNull();
    expect(peelMethod.unavailableReason({ ...caps, floatBlend: false })).toBeNull(); // falls back to an RGBA16F accumulation
    expect(peelMethod.unavailableReason({ ...caps, colorBufferFloat: false })).toMatch(/EXT_color_buffer_float/);
    expect(dualPeelMethod.unavailableReason(caps)).toBeNull();
    const noBlend = dualPeelMethod.unavailableReason({ ...caps, floatBlend: false }) ?? '';
    expect(noBlend).toMatch(/EXT_float_blend/);
    expect(noBlend).not.toMatch(/EXT_color_buffer_float/);
    expect(dualPeelMethod.unavailableReason({ ...caps, colorBufferFloat: false, floatBlend: false })).toMatch(/EXT_color_buffer_float and EXT_float_blend/);
  });

  it('is offered by the render page', async () => {
    const list = await session().evaluate((api) => api.methods());
    expect(list.find((m) => m.id === 'peel')?.reason).toBeNull();
    expect(list.find((m) => m.id === 'dualpeel')?.reason).toBeNull();
  });

  // Why the peel loop reads back a reduced image instead of an occlusion query (src/gl/query.ts):
  // WebGL 2 withholds query results until the issuing task ends. If this ever fails, the
  // platform changed and the probe could become a real query.
  it('cannot read an occlusion query in the task that issued it (platform assumption)', async () => {
    const r = await session().page.evaluate(async () => {
      const gl = document.createElement('canvas').getContext('webgl2')!;
      const shader = (type: number, src: string) => {
        const s = gl.createShader(type)!;
        gl.shaderSource(s, src);
        gl.compileShader(s);
        return s;
      };
      const p = gl.createProgram()!;
      gl.attachShader(p, shader(gl.VERTEX_SHADER, '#version 300 es\nvoid main() { gl_Position = vec4(vec2(gl_VertexID & 1, gl_VertexID >> 1) * 4.0 - 1.0, 0, 1); }'));
      gl.attachShader(p, shader(gl.FRAGMENT_SHADER, '#version 300 es\nprecision highp float; out vec4 o; void main() { o = vec4(1); }'));
      gl.linkProgram(p);
      gl.useProgram(p);
      const q = gl.createQuery()!;
      gl.beginQuery(gl.ANY_SAMPLES_PASSED_CONSERVATIVE, q);
      gl.drawArrays(gl.TRIANGLES, 0, 3);
      gl.endQuery(gl.ANY_SAMPLES_PASSED_CONSERVATIVE);
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array(4));
      gl.finish();
      const now = [gl.getQueryParameter(q, gl.QUERY_RESULT_AVAILABLE), gl.getQueryParameter(q, gl.QUERY_RESULT)];
      let later: unknown[] = [];
      for (let i = 0; i < 50 && !later[0]; i++) {
        await new Promise((res) => setTimeout(res, 20));
        later = [gl.getQueryParameter(q, gl.QUERY_RESULT_AVAILABLE), gl.getQueryParameter(q, gl.QUERY_RESULT)];
      }
      return { now, later };
    });
    expect(r.now).toEqual([false, 0]);
    expect(r.later).toEqual([true, 1]);
  });
});

describe('method peel', () => {
  it('gets the two-quad case right where none gets it wrong', async () => {
    const peel = await session().render(inlineRequest('peel', twoQuads, 0.4));
    const none = await session().render(inlineRequest('none', twoQuads, 0.4));
    expect(at(peel, [3.2, 3.2, 0])).toEqual([102, 102, 51, 255]); // A only
    expect(at(peel, [1.2, 1.2, -1])).toEqual([102, 102, 0, 255]); // B only
    expect(at(peel, [2.0, 2.0, 0])).toEqual([163, 163, 51, 255]); // B then A: correct
    expect(at(none, [2.0, 2.0, 0])).toEqual([163, 163, 31, 255]); // A then B: none's wrong order
    // 2 layers + the empty pass; draws: 3 geometry + 3 probes + 2 under-blends + 1 composite.
    expect(peel.info.counters).toEqual({ passes: 3, drawCalls: 9, triangles: 12, extra: { layers: 2, capped: false } });
    expectNoErrors();
  });

  it('resolves two objects crossing in an X per pixel', async () => {
    const peel = await session().render(inlineRequest('peel', crossingPair(), 0.4));
    const none = await session().render(inlineRequest('none', crossingPair(), 0.4));
    const white: [number, number, number] = [1, 1, 1];
    const yellow: [number, number, number] = [1, 1, 0];
    const aFront = frontToBack([white, yellow], 0.4); // (163.2, 163.2, 102)
    const bFront = frontToBack([yellow, white], 0.4); // (163.2, 163.2, 61.2)
    const left: [number, number, number] = [-0.5, 0.3, 0];
    const right: [number, number, number] = [0.5, -0.3, 0];
    expect(at(peel, left)).toEqual([163, 163, 102, 255]);
    expect(at(peel, right)).toEqual([163, 163, 61, 255]);
    expectClose(at(peel, left), aFront, 0.5);
    expectClose(at(peel, right), bFront, 0.5);
    // none draws one object entirely over the other: one of the halves must be wrong.
    const noneWrong = [at(none, left)[2] !== 102, at(none, right)[2] !== 61];
    expect(noneWrong.filter(Boolean)).toHaveLength(1);
    expect(peel.info.counters.extra).toEqual({ layers: 2, capped: false });
    expectNoErrors();
  });

  it('peels a stack of 10 quads in exactly 11 geometry passes', async () => {
    const r = await session().render(inlineRequest('peel', stack(10, 0.1), 0.5));
    const layers = Array.from({ length: 10 }, (_, i) => stackColour(i, 0.1));
    expectClose(at(r, [2, 2, 0]), frontToBack(layers, 0.5));
    expect(r.info.counters).toMatchObject({ passes: 11, triangles: 20 * 11, drawCalls: 11 + 11 + 10 + 1, extra: { layers: 10, capped: false } });
    expectNoErrors();
  });

  it('stops at maxLayers and says so', async () => {
    const r = await session().render(inlineRequest('peel', stack(10, 0.1), 0.5, { maxLayers: 4 }));
    const layers = Array.from({ length: 4 }, (_, i) => stackColour(i, 0.1));
    expectClose(at(r, [2, 2, 0]), frontToBack(layers, 0.5));
    expect(r.info.counters).toMatchObject({ passes: 4, triangles: 20 * 4, extra: { layers: 4, capped: true } });
    expectNoErrors();
  });

  // The accumulation precision claim (src/methods/peel.ts): 100 layers at alpha 0.05, where
  // each layer adds little to a nearly full accumulation, stay within 1/255 of exact.
  for (const accumulation of ['rgba32f', 'rgba16f']) {
    it(`keeps 100 layers at alpha 0.05 within 1/255 (${accumulation} accumulation)`, async () => {
      const r = await session().render(inlineRequest('peel', stack(100, 0.01), 0.05, { accumulation }));
      const layers = Array.from({ length: 100 }, (_, i) => stackColour(i, 0.01));
      expectClose(at(r, [2, 2, 0]), frontToBack(layers, 0.05));
      expectClose(at(r, [1.5, 2.5, 0]), frontToBack(layers, 0.05));
      expect(r.info.counters).toMatchObject({ passes: 101, extra: { layers: 100, capped: false } });
      expectNoErrors();
    });
  }

  // The GPU ground truth against the CPU one (src/core/reference): same fragments, composited
  // in exact depth order per pixel. Only coverage at polygon edges may differ (rasteriser
  // snapping), so a few edge pixels are allowed. The two quads are moved aside (and off the
  // stack's planes: see the coplanar test below).
  it('matches the CPU reference renderer', async () => {
    const aside = mat4.fromTranslation(mat4.create(), [-4.5, -4.5, 0.25]);
    const models = [...crossingPair(), ...stack(10, 0.1), { ...twoQuads[0], modelMatrix: Array.from(aside) }];
    const r = await session().render(inlineRequest('peel', models, 0.5));
    const objects = models.map((m) => ({
      model: prepareModel(m.name, 'inline', { positions: m.positions, indices: m.indices }, { keepUnits: true }),
      modelMatrix: m.modelMatrix ?? Array.from(mat4.create()),
    }));
    const [width, height] = r.info.size;
    const ref = renderReference({ objects, view: r.info.viewMatrix, projection: r.info.projectionMatrix, width, height, alpha: 0.5, background: [0, 0, 0], subpixelBits: 8 });
    const refResult = { ...r, pixels: Buffer.from(ref.data).toString('base64') };
    const diff = countDiff(r, refResult);
    console.log(`peel vs CPU reference: ${diff}/${width * height} pixels over 1/255`);
    expect(coveredPixels(r)).toBeGreaterThan(1500);
    expect(diff).toBeLessThanOrEqual(Math.floor(width * height * 0.001));
  });

  // The independent check of the GPU ground truth on real scenes: the CPU reference renders
  // the same scene (loaded in Node) with the page's matrices. 4 subpixel bits is SwiftShader's
  // SUBPIXEL_BITS, so coverage on edges matches the GPU's.
  for (const [scene, frame] of [['teapot', 40], ['default', 75]] as const) {
    it(`matches the CPU reference renderer on ${scene} (position shading, 128x128)`, async () => {
      const loaded = await (await import('../../src/io/scenes')).loadScene(scene);
      const r = await session().render({ method: 'peel', scene, view: { kind: 'test', frame }, width: 128, height: 128, alpha: 0.5, background: 'dark', shading: 'position' });
      const ref = renderReference({ objects: loaded.objects, view: r.info.viewMatrix, projection: r.info.projectionMatrix, width: 128, height: 128, alpha: 0.5, background: [0, 0, 0], subpixelBits: 4 });
      const diff = countDiff(r, { ...r, pixels: Buffer.from(ref.data).toString('base64') });
      expect(coveredPixels(r)).toBeGreaterThan(scene === 'teapot' ? (128 * 128) / 20 : 1000);
      expect(diff).toBeLessThanOrEqual(Math.floor(128 * 128 * 0.001));
    });
  }

  // Fragments at exactly equal depth on a pixel. Here the two-quad case's near quad A lies
  // in the plane of the stack's first quad, with the same position colour: with ties kept
  // (the default) both are layers, as in the CPU reference; ties=merge (classic peeling, and
  // dualpeel) counts them once.
  it('keeps coplanar duplicates as separate layers; ties=merge counts them once', async () => {
    const models = [...stack(3, 0.1), ...twoQuads];
    const peel = await session().render(inlineRequest('peel', models, 0.5));
    const merged = await session().render(inlineRequest('peel', models, 0.5, { ties: 'merge' }));
    const dual = await session().render(inlineRequest('dualpeel', models, 0.5));
    // At (2.2, 2.2): z = 0 twice (stack 0 and A), z = -0.1, -0.2, then B at z = -1.
    const s = (i: number) => stackColour(i, 0.1);
    expectClose(at(peel, [2.2, 2.2, 0]), frontToBack([s(0), s(0), s(1), s(2), [1, 1, 0]], 0.5));
    expectClose(at(merged, [2.2, 2.2, 0]), frontToBack([s(0), s(1), s(2), [1, 1, 0]], 0.5));
    expect(countDiff(merged, dual)).toBe(0);
    expect(peel.info.counters.extra).toEqual({ layers: 5, capped: false });
    expect(merged.info.counters.extra).toEqual({ layers: 4, capped: false });
    expectNoErrors();
  });

  // Which of two tied fragments lies on top: the one submitted later, as when blending in
  // submission order and in the CPU reference's stable sort. The quads differ in model space
  // by a power-of-two scale, so their world positions (and depths) are bit-identical while
  // their position colours differ.
  it('puts the later-submitted of two equal-depth fragments on top, like the CPU reference', async () => {
    const scaled = mat4.fromScaling(mat4.create(), [2, 2, 2]);
    const models = [model('A', [quad(0.2, 0.8, 0)]), model('B', [quad(0.1, 0.4, 0)], scaled)];
    const alpha = 0.5;
    const peel = await session().render(inlineRequest('peel', models, alpha));
    const merged = await session().render(inlineRequest('peel', models, alpha, { ties: 'merge' }));
    const colourA = positionColour([0.5, 0.5, 0]);
    const colourB = positionColour([0.25, 0.25, 0]);
    // 3/255: the pixel's centre is up to half a pixel from (0.5, 0.5), where the colours were
    // taken; the CPU reference below checks every pixel exactly.
    expectClose(at(peel, [0.5, 0.5, 0]), frontToBack([colourB, colourA], alpha), 3);
    expectClose(at(merged, [0.5, 0.5, 0]), frontToBack([colourA], alpha), 3);
    // Wrong order would be about 8/255 off: the check above can tell.
    const swapped = frontToBack([colourA, colourB], alpha), right = frontToBack([colourB, colourA], alpha);
    expect(Math.abs(swapped[0] - right[0])).toBeGreaterThan(4);
    const objects = models.map((m) => ({
      model: prepareModel(m.name, 'inline', { positions: m.positions, indices: m.indices }, { keepUnits: true }),
      modelMatrix: m.modelMatrix ?? Array.from(mat4.create()),
    }));
    const [width, height] = peel.info.size;
    const ref = renderReference({ objects, view: peel.info.viewMatrix, projection: peel.info.projectionMatrix, width, height, alpha, background: [0, 0, 0], subpixelBits: 4 });
    expect(countDiff(peel, { ...peel, pixels: Buffer.from(ref.data).toString('base64') })).toBeLessThanOrEqual(4);
    expect(peel.info.counters.extra).toEqual({ layers: 2, capped: false });
    expectNoErrors();
  });

  it('renders the same image after the context is lost and restored', async () => {
    const req = inlineRequest('peel', [...crossingPair(), ...stack(10, 0.1)], 0.5);
    const before = await session().render(req);
    await session().evaluate((api) => api.loseAndRestoreContext());
    const after = await session().render(req);
    expect(coveredPixels(after)).toBeGreaterThan(500);
    expect(after.pixels).toEqual(before.pixels);
    expect(after.info.counters).toEqual(before.info.counters);
    expectNoErrors();
  });
});

describe('method dualpeel', () => {
  /** Renders with peel and converged dualpeel; returns both and the pixels over 1/255 apart. */
  async function compare(req: Omit<RenderRequest, 'method'>) {
    // dualpeel is a classic peeler: fragments at equal depth count once, so its layer
    // count equals peel's with ties merged (the images agree with either).
    const peel = await session().render({ ...req, method: 'peel', methodOptions: { ties: 'merge' } });
    const dual = await session().render({ ...req, method: 'dualpeel' });
    return { peel, dual, diff: countDiff(peel, dual), pixels: req.width * req.height };
  }

  it('takes N/2 + 1 geometry passes and equals peel on the 10-stack', async () => {
    const { peel, dual, diff } = await compare(inlineRequest('dualpeel', stack(10, 0.1), 0.5));
    expect(coveredPixels(peel)).toBeGreaterThan(500);
    expect(diff).toBe(0);
    expect(dual.info.counters).toMatchObject({ passes: 6, triangles: 20 * 6, extra: { layers: 10, passes: 5, converged: true } });
    // init + 5 peel passes, 5 back blends, 6 probes, 1 composite.
    expect(dual.info.counters.drawCalls).toBe(6 + 5 + 6 + 1);
    expectNoErrors();
  });

  it('peels an odd middle layer once (11-stack, depth both near and far)', async () => {
    const { peel, dual, diff } = await compare(inlineRequest('dualpeel', stack(11, 0.1), 0.5));
    const layers = Array.from({ length: 11 }, (_, i) => stackColour(i, 0.1));
    expectClose(at(dual, [2, 2, 0]), frontToBack(layers, 0.5));
    expect(diff).toBe(0);
    expect(peel.info.counters.extra).toEqual({ layers: 11, capped: false });
    expect(dual.info.counters).toMatchObject({ passes: 7, extra: { layers: 11, passes: 6, converged: true } });
    expectNoErrors();
  });

  it('equals peel on the two-quad case, the X and 100 layers', async () => {
    for (const req of [inlineRequest('x', twoQuads, 0.4), inlineRequest('x', crossingPair(), 0.4), inlineRequest('x', stack(100, 0.01), 0.05)]) {
      const { peel, dual, diff } = await compare(req);
      expect(coveredPixels(peel)).toBeGreaterThan(500);
      expect(diff).toBe(0);
      expect(dual.info.counters.extra?.layers).toBe(peel.info.counters.extra?.layers);
    }
    const x = await session().render(inlineRequest('dualpeel', crossingPair(), 0.4));
    expect(at(x, [-0.5, 0.3, 0])).toEqual([163, 163, 102, 255]);
    expect(at(x, [0.5, -0.3, 0])).toEqual([163, 163, 61, 255]);
    expectNoErrors();
  });

  it('with a fixed passes: 2 cannot peel all 10 layers, and differs from peel', async () => {
    const peel = await session().render(inlineRequest('peel', stack(10, 0.1), 0.5));
    const dual = await session().render(inlineRequest('dualpeel', stack(10, 0.1), 0.5, { passes: 2 }));
    // Two passes peel the two nearest and the two farthest layers: 0, 1 in front of 8, 9.
    const peeled = [0, 1, 8, 9].map((i) => stackColour(i, 0.1));
    expectClose(at(dual, [2, 2, 0]), frontToBack(peeled, 0.5));
    // About 670 of the ~890 covered pixels: the rest see at most 4 layers (perspective).
    expect(countDiff(peel, dual)).toBeGreaterThan(500);
    expect(dual.info.counters).toMatchObject({ passes: 3, extra: { layers: 4, passes: 2, converged: false } });
    // A fixed count large enough converges (and checks so once, at the end).
    const five = await session().render(inlineRequest('dualpeel', stack(10, 0.1), 0.5, { passes: 5 }));
    expect(countDiff(peel, five)).toBe(0);
    expect(five.info.counters.extra).toMatchObject({ passes: 5, converged: true });
    expectNoErrors();
  });

  it('renders the same image after the context is lost and restored', async () => {
    const req = inlineRequest('dualpeel', [...crossingPair(), ...stack(10, 0.1)], 0.5);
    const before = await session().render(req);
    await session().evaluate((api) => api.loseAndRestoreContext());
    const after = await session().render(req);
    expect(after.pixels).toEqual(before.pixels);
    expectNoErrors();
  });

  /** Whether the page can load a built-in scene (another engineer is adding them). */
  function sceneRequest(scene: string, view: RenderRequest['view']): Omit<RenderRequest, 'method'> {
    return { scene, view, width: 128, height: 128, alpha: 0.5, background: 'dark', shading: 'position' };
  }

  for (const scene of ['teapot', 'default']) {
    it(`equals peel on ${scene} at 128x128 within 1/255 on >= 99.9% of pixels`, async () => {
      for (const frame of [0, 40]) {
        const { peel, dual, diff, pixels } = await compare(sceneRequest(scene, { kind: 'test', frame }));
        console.log(`${scene} test:${frame}: ${diff}/${pixels} pixels over 1/255; peel ${JSON.stringify(peel.info.counters)}; dualpeel ${JSON.stringify(dual.info.counters)}`);
        expect(coveredPixels(peel)).toBeGreaterThan(pixels / 20);
        expect(diff).toBeLessThanOrEqual(Math.floor(pixels * 0.001));
        expect(dual.info.counters.extra).toMatchObject({ layers: peel.info.counters.extra?.layers, converged: true });
      }
      // Lit shading adds specular on top of premultiplied colour (rgb may exceed alpha): the
      // MAX pass-through of the front and the back blend must still agree.
      const lit = await compare({ ...sceneRequest(scene, { kind: 'test', frame: 20 }), shading: 'lit' });
      console.log(`${scene} test:20 lit: ${lit.diff}/${lit.pixels} pixels over 1/255`);
      expect(lit.diff).toBeLessThanOrEqual(Math.floor(lit.pixels * 0.001));
      expectNoErrors();
    });
  }
});
