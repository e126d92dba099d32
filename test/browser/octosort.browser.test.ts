// Method `octosort` on the GPU path (headless Chromium, SwiftShader): it submits what the
// Node plan says, rasterises about one plain draw of fragments, keeps every pixel in exactly
// one pass (no seam, no double blend, no hole), renders what the published method (`mcfo`)
// renders, and every option renders the same image.
import { beforeAll, describe, expect, it } from 'vitest';
import type { RenderRequest, RenderResult } from '../../app/render-api';
import { indexBytesFor, type Model } from '../../src/core/mesh';
import { buildFixedOrders, type FixedOrders } from '../../src/core/orders';
import { ALL_CULLING, PassPlan } from '../../src/core/plan';
import type { Scene } from '../../src/core/scene';
import { generateBuiltin } from '../../src/core/scenes/builtins';
import { defaultScene, singleModelScene } from '../../src/core/scenes/default-scene';
import { cameraForView, formatViewSpec, insideViews, testPathViews, type ViewSpec } from '../../src/core/view';
import { loadSuzanne } from '../../src/io/suzanne';
import { ObjectUniforms } from '../../src/methods/object-uniforms';
import { octosortOptions, outsideResidency, planObject } from '../../src/methods/octosort';
import type { Frame, MethodOptions, RenderObject, ShadingMode } from '../../src/methods/types';
import { coveredPixels, decodePixels, useRenderPage } from '../support/browser';

const { session } = useRenderPage();

// ---------------------------------------------------------------- the same scenes in Node

type SceneName = 'default' | 'sphere' | 'sponge' | 'teapot';
const scenes = {} as Record<SceneName, Scene>;
const orders = new Map<Model, FixedOrders>();

/** Whether the method (default options: outside 'auto') keeps outside orders for a model. */
function outsideFor(model: Model): boolean {
  const bytes = indexBytesFor(model.mesh.positions.length / 3);
  return outsideResidency(octosortOptions().outside, model.mesh.indices.length / 3, bytes) === 'all';
}

beforeAll(async () => {
  const m = { sphere: generateBuiltin('sphere'), sponge: generateBuiltin('sponge'), teapot: generateBuiltin('teapot'), suzanne: await loadSuzanne() };
  for (const model of Object.values(m)) orders.set(model, buildFixedOrders(model.mesh));
  scenes.default = defaultScene(m);
  scenes.sphere = singleModelScene(m.sphere);
  scenes.sponge = singleModelScene(m.sponge);
  scenes.teapot = singleModelScene(m.teapot);
});

interface Predicted {
  triangles: number;
  octantPasses: number;
  culledByBounds: number;
  culledByFrustum: number;
  culledByRange: number;
  /** Objects with at least one pass: the multi-draw calls. */
  drawnObjects: number;
  singlePassObjects: number;
  /** Objects drawn as one full outside order. */
  outsideObjects: number;
}

/** What the method must submit for this view, from the pure core, as octosort.ts plans it. */
function predict(scene: Scene, view: ViewSpec, width: number, height: number): Predicted {
  const cam = cameraForView(view, scene.radius, width / height);
  const frame: Frame = { view: cam.view, projection: cam.projection, eye: cam.eye, alpha: 0.5, shading: 'position', background: [0, 0, 0] };
  const u = new ObjectUniforms();
  const plan = new PassPlan();
  const p: Predicted = { triangles: 0, octantPasses: 0, culledByBounds: 0, culledByFrustum: 0, culledByRange: 0, drawnObjects: 0, singlePassObjects: 0, outsideObjects: 0 };
  for (const o of scene.objects) {
    u.updateFor(frame, { name: o.name, modelMatrix: o.modelMatrix } as RenderObject);
    planObject(u, o.model.mesh.bounds, orders.get(o.model)!, ALL_CULLING, plan, outsideFor(o.model));
    p.triangles += plan.trianglesSubmitted;
    p.octantPasses += plan.passes.length;
    p.culledByBounds += plan.culledByBounds;
    p.culledByFrustum += plan.culledByFrustum;
    p.culledByRange += plan.culledByRange;
    if (plan.passes.length) p.drawnObjects++;
    if (plan.passes.length === 1) p.singlePassObjects++;
    if (plan.outsideOrder >= 0) p.outsideObjects++;
  }
  return p;
}

// ---------------------------------------------------------------- rendering and pixels

interface Req {
  scene: string;
  view: ViewSpec;
  width: number;
  height: number;
  method: string;
  methodOptions?: MethodOptions;
  shading?: ShadingMode;
  alpha?: number;
}

function render(r: Req): Promise<RenderResult> {
  const req: RenderRequest = {
    method: r.method,
    ...(r.methodOptions ? { methodOptions: r.methodOptions } : {}),
    scene: r.scene,
    view: r.view,
    width: r.width,
    height: r.height,
    alpha: r.alpha ?? 0.5,
    background: 'dark',
    shading: r.shading ?? 'position',
  };
  return session().render(req);
}

const red = (r: RenderResult) => {
  const p = decodePixels(r.pixels);
  const out = new Uint8Array(p.length / 4);
  for (let i = 0; i < out.length; i++) out[i] = p[i * 4];
  return out;
};

/** Fragments per frame from a count-mode render; fails if any pixel saturated. */
function fragments(r: RenderResult): number {
  let n = 0;
  for (const v of red(r)) {
    // The same assertion on every pixel, but expect() only where it fails: one expect() per
    // pixel cost more than the render (about 20k calls per frame).
    if (!(v < 255)) expect(v, 'a pixel counted 255 fragments (saturated): use a smaller scene or view').toBeLessThan(255);
    n += v;
  }
  return n;
}

/** Pixels whose largest RGB difference exceeds `tol` (in 1/255 units). */
function countDiff(a: RenderResult, b: RenderResult, tol = 1): number {
  const pa = decodePixels(a.pixels), pb = decodePixels(b.pixels);
  expect(pa.length).toBe(pb.length);
  let n = 0;
  for (let i = 0; i < pa.length; i += 4) {
    if (Math.max(Math.abs(pa[i] - pb[i]), Math.abs(pa[i + 1] - pb[i + 1]), Math.abs(pa[i + 2] - pb[i + 2])) > tol) n++;
  }
  return n;
}

/** Sum of absolute RGB differences: a scalar "how far from the truth". */
function absError(a: RenderResult, b: RenderResult): number {
  const pa = decodePixels(a.pixels), pb = decodePixels(b.pixels);
  let s = 0;
  for (let i = 0; i < pa.length; i += 4) for (let c = 0; c < 3; c++) s += Math.abs(pa[i + c] - pb[i + c]);
  return s;
}

function expectNoErrors(): void {
  expect(session().errors).toEqual([]);
}

const describeView = (v: ViewSpec) => formatViewSpec(v);

// Views where octant planes cross the image. Single models lie in [-1, 1]^3 with many
// vertices on the axis planes (the sphere's meridians and equator, the sponge's faces), so a
// camera on an axis plane puts vertices, edges and clip planes exactly on pixel centres of the
// middle column or row at odd sizes.
const AXIS_VIEWS: ViewSpec[] = [
  { kind: 'look', eye: [0, 0, 3], target: [0, 0, 0] },
  { kind: 'orbit', yaw: 0, pitch: 0, distance: 3 },
  { kind: 'orbit', yaw: 90, pitch: 0, distance: 3 },
  { kind: 'look', eye: [0, 3, 0.0001], target: [0, 0, 0] },
  { kind: 'look', eye: [0, 0, 0], target: [0, 0, -1] },
  { kind: 'look', eye: [0, 0, 0], target: [1, 1, 1] },
  { kind: 'look', eye: [0.3, 0, 0], target: [0.3, 1, 0.5] },
];
const ODD_SIZES: Array<[number, number]> = [[127, 93], [255, 255]];

// ---------------------------------------------------------------- tests

describe('method octosort: work', () => {
  it('submits exactly the Node plan (triangles, passes, culling, draw calls)', async () => {
    const cases: Array<[SceneName, ViewSpec, number, number]> = [
      ...testPathViews(5).map((v): [SceneName, ViewSpec, number, number] => ['default', v, 64, 36]),
      ...insideViews(scenes.default, 4).map((v): [SceneName, ViewSpec, number, number] => ['default', v, 64, 36]),
      ...insideViews(scenes.teapot, 3).map((v): [SceneName, ViewSpec, number, number] => ['teapot', v, 48, 48]),
      ['sphere', AXIS_VIEWS[0], 33, 17],
      ['sphere', AXIS_VIEWS[1], 40, 30],
      ['sphere', { kind: 'look', eye: [2.5, 0, 2.5], target: [0, 0, 0] }, 40, 30],
    ];
    for (const [scene, view, width, height] of cases) {
      const r = await render({ scene, view, width, height, method: 'octosort' });
      const p = predict(scenes[scene], view, width, height);
      const c = r.info.counters;
      expect(c.triangles, `${scene} ${describeView(view)}`).toBe(p.triangles);
      expect(c.drawCalls).toBe(p.drawnObjects);
      expect(c.extra).toMatchObject({
        octantPasses: p.octantPasses,
        culledByBounds: p.culledByBounds,
        culledByFrustum: p.culledByFrustum,
        culledByRange: p.culledByRange,
        singlePassObjects: p.singlePassObjects,
        outsideObjects: p.outsideObjects,
        clip: 'distance',
        multiDraw: true,
      });
    }
    expectNoErrors();
  });

  it('draws a single sphere seen face-on as exactly T triangles in 1 draw, as close to sort and peel as before', async () => {
    const view: ViewSpec = { kind: 'orbit', yaw: 0, pitch: 0, distance: 3 };
    for (const [w, h] of ODD_SIZES) {
      const base = { scene: 'sphere', view, width: w, height: h };
      const oct = await render({ ...base, method: 'octosort' });
      const before = await render({ ...base, method: 'octosort', methodOptions: { outside: 'off' } });
      const sort = await render({ ...base, method: 'sort' });
      const peel = await render({ ...base, method: 'peel' });
      const T = oct.info.objects[0].triangles;
      expect(oct.info.counters.triangles).toBe(T);
      expect(oct.info.counters.drawCalls).toBe(1);
      expect(oct.info.counters.extra).toMatchObject({ octantPasses: 1, outsideObjects: 1, singlePassObjects: 1 });
      expect(before.info.counters.triangles).toBeGreaterThan(2 * T);
      expect(before.info.counters.extra?.outsideObjects).toBe(0);
      const px = w * h;
      const r = { vsSort: countDiff(oct, sort), vsPeel: countDiff(oct, peel), beforeVsSort: countDiff(before, sort), beforeVsPeel: countDiff(before, peel) };
      console.log(`sphere face-on ${w}x${h}: outside order vs sort ${r.vsSort}, vs peel ${r.vsPeel}; octant passes vs sort ${r.beforeVsSort}, vs peel ${r.beforeVsPeel} px over 1/255 of ${px}`);
      expect(coveredPixels(oct)).toBeGreaterThan(px / 10);
      expect(r.vsSort).toBeLessThanOrEqual(Math.max(r.beforeVsSort, Math.ceil(px * 0.001)));
      expect(r.vsPeel).toBeLessThanOrEqual(Math.max(r.beforeVsPeel, Math.ceil(px * 0.001)));
    }
    expectNoErrors();
  });

  it('rasterises within 1.05x the fragments of one plain draw with clip distances (discard: about passes x)', async () => {
    const sets: Array<[string, SceneName, ViewSpec[]]> = [
      ['default, Test path', 'default', testPathViews(4)],
      ['default, inside', 'default', insideViews(scenes.default, 4)],
      ['teapot, Test path', 'teapot', testPathViews(2)],
      ['teapot, inside', 'teapot', insideViews(scenes.teapot, 2)],
    ];
    for (const [label, scene, views] of sets) {
      // The outside orders make most views from outside one plain draw; the clipped octant
      // passes (and the discard control) are measured with them off as well.
      let none = 0, clipped = 0, clippedOff = 0, discard = 0, passes = 0, passesOff = 0, objects = 0;
      for (const view of views) {
        const base = { scene, view, width: 144, height: 144, shading: 'count' as const };
        none += fragments(await render({ ...base, method: 'none' }));
        const o = await render({ ...base, method: 'octosort' });
        clipped += fragments(o);
        const off = await render({ ...base, method: 'octosort', methodOptions: { outside: 'off' } });
        clippedOff += fragments(off);
        discard += fragments(await render({ ...base, method: 'octosort', methodOptions: { clip: 'discard', outside: 'off' } }));
        passes += Number(o.info.counters.extra?.octantPasses);
        passesOff += Number(off.info.counters.extra?.octantPasses);
        objects += o.info.objects.length;
      }
      const passesPerObject = passes / objects;
      const passesPerObjectOff = passesOff / objects;
      console.log(
        `${label}: fragments over none's ${none}: clip distances ${(clipped / none).toFixed(4)}x, ${passesPerObject.toFixed(2)} passes per object; ` +
          `outside orders off: clip distances ${(clippedOff / none).toFixed(4)}x, discard ${(discard / none).toFixed(3)}x, ${passesPerObjectOff.toFixed(2)} passes per object`,
      );
      expect(none).toBeGreaterThan(views.length * 1000);
      expect(clipped / none).toBeLessThanOrEqual(1.05);
      expect(clippedOff / none).toBeLessThanOrEqual(1.05);
      // Never fewer: every fragment of none is rasterised by at least one pass.
      expect(clipped).toBeGreaterThanOrEqual(none);
      expect(clippedOff).toBeGreaterThanOrEqual(none);
      // Without clip distances every pass rasterises its whole range: the test can fail.
      if (passesPerObjectOff > 1.5) expect(discard / none).toBeGreaterThan(1.3);
    }
    expectNoErrors();
  });
});

describe('method octosort: exactly one pass per pixel', () => {
  /** Count mode with the ray test kept: every pixel's count must equal none's. */
  async function seamCheck(scene: string, view: ViewSpec, width: number, height: number, methodOptions: MethodOptions = {}) {
    const base = { scene, view, width, height, shading: 'count' as const };
    const none = red(await render({ ...base, method: 'none' }));
    const oct = red(await render({ ...base, method: 'octosort', methodOptions: { countKeepsRayTest: true, ...methodOptions } }));
    let double = 0, hole = 0, nonzero = 0;
    for (let i = 0; i < none.length; i++) {
      if (!(none[i] < 255)) expect(none[i]).toBeLessThan(255); // expect() on a failing pixel only (see fragments)
      if (none[i]) nonzero++;
      if (oct[i] > none[i]) double++;
      if (oct[i] < none[i]) hole++;
    }
    return { double, hole, nonzero };
  }

  it('gives every pixel exactly none\'s fragment count where octant planes cross pixel centres', async () => {
    let views = 0;
    for (const scene of ['sphere', 'teapot', 'sponge'] as const) {
      let nonzero = 0, pixels = 0;
      for (const view of [...AXIS_VIEWS, ...insideViews(scenes[scene], 2, 5)]) {
        // Both sizes on the sphere (vertices on every axis plane); the others at the smaller
        // size only, to keep the file fast.
        for (const [w, h] of scene === 'sphere' ? ODD_SIZES : ODD_SIZES.slice(0, 1)) {
          const r = await seamCheck(scene, view, w, h);
          expect(r, `${scene} ${describeView(view)} ${w}x${h}`).toEqual({ double: 0, hole: 0, nonzero: r.nonzero });
          nonzero += r.nonzero;
          pixels += w * h;
          views++;
        }
        // Face views of the sphere are outside orders now (one plain draw); keep the clipped
        // octant passes there checked too.
        if (scene === 'sphere') {
          const [w, h] = ODD_SIZES[0];
          const r = await seamCheck(scene, view, w, h, { outside: 'off' });
          expect(r, `${scene} ${describeView(view)} ${w}x${h} outside off`).toEqual({ double: 0, hole: 0, nonzero: r.nonzero });
          views++;
        }
      }
      // Some views may look out of the model into empty space; the set must not.
      expect(nonzero).toBeGreaterThan(pixels / 5);
    }
    // The default scene's objects are rotated: planes cross them at no special angle. Its
    // objects are mostly single-pass from outside, so the ray test is forced on for all.
    for (const view of [...testPathViews(3), ...insideViews(scenes.default, 3), { kind: 'look', eye: [0, 0, 12], target: [0, 0, 0] } as ViewSpec]) {
      const r = await seamCheck('default', view, 127, 93, { plainSinglePass: false });
      expect(r, `default ${describeView(view)}`).toEqual({ double: 0, hole: 0, nonzero: r.nonzero });
      views++;
    }
    console.log(`seam check: ${views} renders, every pixel's count equal to none's`);
    expectNoErrors();
  });

  // A camera on (or within rounding of) a face plane of the box, looking across that face:
  // the rays to the face's fragments have a y component near zero, whose float32 sign the
  // fragment stage may get either way, so the plan keeps the octants on both sides of the
  // plane (plan.ts, boundsSlack). Octant passes only (outside off), ray test always on.
  // (SwiftShader passes this with the slack at zero too; it guards the seam logic there.)
  it('keeps every pixel when the camera sits on a face plane of the box', async () => {
    const b = scenes.sponge.objects[0].model.mesh.bounds;
    let nonzero = 0;
    for (const dy of [0, 1e-7, -1e-7, 1e-6, 3e-6]) {
      const top = b.max[1];
      const view: ViewSpec = { kind: 'look', eye: [0.31, top + dy, 2.4], target: [-0.2, top - 0.35, 0.1] };
      const [w, h] = ODD_SIZES[0];
      const r = await seamCheck('sponge', view, w, h, { outside: 'off', plainSinglePass: false });
      expect(r, `sponge ${describeView(view)} ${w}x${h}`).toEqual({ double: 0, hole: 0, nonzero: r.nonzero });
      nonzero += r.nonzero;
    }
    expect(nonzero).toBeGreaterThan(1000);
    expectNoErrors();
  });

  it('is exact in every clip and draw mode, and the check catches a clip plane without margin', async () => {
    const view = AXIS_VIEWS[0];
    // The sphere view is a face view: outside orders would draw it plainly, so they are off
    // here to check the clipped octant passes (and the controls below need them).
    for (const methodOptions of ([{ clip: 'discard' }, { multiDraw: 'off' }, { clip: 'discard', multiDraw: 'off' }, { cullByFrustum: false, rangeLimit: false }] as MethodOptions[]).map((m): MethodOptions => ({ ...m, outside: 'off' }))) {
      const r = await seamCheck('sphere', view, 127, 93, methodOptions);
      expect(r, JSON.stringify(methodOptions)).toEqual({ double: 0, hole: 0, nonzero: r.nonzero });
      const inside = await seamCheck('teapot', AXIS_VIEWS[4], 127, 93, methodOptions);
      expect(inside, JSON.stringify(methodOptions)).toEqual({ double: 0, hole: 0, nonzero: inside.nonzero });
    }
    // With no margin (or a margin below the rasteriser's snapping) clipped pieces lose pixel
    // centres that lie on an octant line: holes. Without the ray test, pixels on the line are
    // counted twice. Both must show, or the check above proves nothing.
    let holes = 0;
    for (const [w, h] of ODD_SIZES) holes += (await seamCheck('sphere', view, w, h, { clipMarginPx: 0, outside: 'off' })).hole;
    const base = { scene: 'sphere', view, width: 127, height: 93, shading: 'count' as const };
    const none = red(await render({ ...base, method: 'none' }));
    const noTest = red(await render({ ...base, method: 'octosort', methodOptions: { outside: 'off' } }));
    const doubled = none.reduce((n, v, i) => n + (noTest[i] > v ? 1 : 0), 0);
    console.log(`controls: margin 0 leaves ${holes} holes; without the ray test ${doubled} pixels are counted twice`);
    expect(holes).toBeGreaterThan(50);
    expect(doubled).toBeGreaterThan(50);
    expectNoErrors();
  });
});

describe('method octosort: image', () => {
  /** octosort vs mcfo, and both vs peel: equal within 1/255 on 99.9%, or closer to peel. */
  async function against(scene: string, view: ViewSpec, width: number, height: number) {
    const base = { scene, view, width, height };
    const oct = await render({ ...base, method: 'octosort' });
    const mcfo = await render({ ...base, method: 'mcfo' });
    const peel = await render({ ...base, method: 'peel' });
    const sort = await render({ ...base, method: 'sort' });
    return {
      oct,
      pixels: width * height,
      covered: coveredPixels(peel),
      vsMcfo: countDiff(oct, mcfo),
      octVsPeel: absError(oct, peel),
      mcfoVsPeel: absError(mcfo, peel),
      octPeelPx: countDiff(oct, peel),
      sortPeelPx: countDiff(sort, peel),
      octSortPx: countDiff(oct, sort),
    };
  }

  function expectAgreement(label: string, r: Awaited<ReturnType<typeof against>>) {
    const ok = r.vsMcfo <= r.pixels * 0.001 || r.octVsPeel <= r.mcfoVsPeel;
    expect(ok, `${label}: ${r.vsMcfo}/${r.pixels} px differ from mcfo and octosort is not closer to peel (${r.octVsPeel} vs ${r.mcfoVsPeel})`).toBe(true);
  }

  it('equals mcfo within 1/255 on >= 99.9% of pixels (or is closer to peel) on the quality views', async () => {
    const sets: Array<[SceneName, ViewSpec[]]> = [
      ['default', [...testPathViews(4), ...insideViews(scenes.default, 4)]],
      ['teapot', [...testPathViews(3), ...insideViews(scenes.teapot, 3)]],
    ];
    for (const [scene, views] of sets) {
      let px = 0, diff = 0, octPeel = 0, sortPeel = 0, cover = 0;
      for (const view of views) {
        const r = await against(scene, view, 128, 128);
        cover += r.covered;
        expectAgreement(`${scene} ${describeView(view)}`, r);
        px += r.pixels;
        diff += r.vsMcfo;
        octPeel += r.octPeelPx;
        sortPeel += r.sortPeelPx;
      }
      // Some inside views look out of an object's box into empty space; the set must not.
      expect(cover).toBeGreaterThan(px / 10);
      console.log(`${scene} 128x128, ${views.length} views: octosort vs mcfo ${diff}/${px} px over 1/255; vs peel: octosort ${octPeel}, sort ${sortPeel} px over 1/255`);
    }
    expectNoErrors();
  });

  it('shows no seam where octant planes cross the image (against mcfo, sort and peel)', async () => {
    for (const scene of ['sphere', 'teapot'] as const) {
      for (const view of AXIS_VIEWS) {
        for (const [w, h] of ODD_SIZES) {
          const r = await against(scene, view, w, h);
          console.log(
            `${scene} ${describeView(view)} ${w}x${h}: octosort vs mcfo ${r.vsMcfo}, vs sort ${r.octSortPx}; vs peel octosort ${r.octPeelPx}, sort ${r.sortPeelPx} px over 1/255`,
          );
          expectAgreement(`${scene} ${describeView(view)} ${w}x${h}`, r);
          // A seam (a line of doubled or missing fragments) would differ from both references
          // along a whole line of pixels; the fixed orders and sort agree elsewhere here.
          expect(r.octSortPx, 'octosort vs sort').toBeLessThanOrEqual(Math.ceil(r.pixels * 0.001));
          expect(r.octPeelPx, 'octosort vs peel').toBeLessThanOrEqual(Math.ceil(r.pixels * 0.001));
        }
      }
    }
    expectNoErrors();
  });
});

describe('method octosort: options', () => {
  it('renders the same image in every clip and draw mode and with culling off, and reports the mode', async () => {
    const views: Array<[SceneName, ViewSpec]> = [
      ['teapot', { kind: 'test', frame: 0 }],
      ['teapot', insideViews(scenes.teapot, 1, 3)[0]],
      ['default', { kind: 'test', frame: 100 }],
    ];
    for (const [scene, view] of views) {
      const base = { scene, view, width: 96, height: 96 };
      const ref = await render({ ...base, method: 'octosort' });
      const refExtra = ref.info.counters.extra!;
      const predicted = predict(scenes[scene], view, 96, 96);
      expect(refExtra.octantPasses).toBe(predicted.octantPasses);
      for (const clip of ['distance', 'discard'] as const) {
        for (const multiDraw of ['on', 'off'] as const) {
          const r = await render({ ...base, method: 'octosort', methodOptions: { clip, multiDraw } });
          const c = r.info.counters;
          expect(countDiff(r, ref, 1), `${scene} ${clip} ${multiDraw}`).toBe(0);
          expect(c.extra).toMatchObject({ clip, multiDraw: multiDraw === 'on', octantPasses: refExtra.octantPasses });
          expect(c.triangles).toBe(ref.info.counters.triangles);
          // One multi-draw per object that has a pass; without multi-draw one draw per pass.
          expect(c.drawCalls).toBe(multiDraw === 'on' ? predicted.drawnObjects : predicted.octantPasses);
        }
      }
      for (const off of [{ cullByBounds: false }, { cullByFrustum: false }, { rangeLimit: false }, { plainSinglePass: false }, { cullByBounds: false, cullByFrustum: false, rangeLimit: false }, { outside: 'on' }] as MethodOptions[]) {
        const r = await render({ ...base, method: 'octosort', methodOptions: off });
        expect(countDiff(r, ref, 1), `${scene} ${JSON.stringify(off)}`).toBe(0);
        expect(r.info.counters.triangles).toBeGreaterThanOrEqual(ref.info.counters.triangles);
      }
      // Every culling step and the outside orders off is the published plan: 8 full passes per object.
      const all = await render({ ...base, method: 'octosort', methodOptions: { cullByBounds: false, cullByFrustum: false, rangeLimit: false, outside: 'off' } });
      const T = all.info.objects.reduce((n, o) => n + o.triangles, 0);
      expect(all.info.counters.triangles).toBe(8 * T);
      expect(all.info.counters.extra?.octantPasses).toBe(8 * all.info.objects.length);
      expect(all.info.counters.drawCalls).toBe(all.info.objects.length);
    }
    expectNoErrors();
  });

  it('renders the same image after the context is lost and restored', async () => {
    const req = { scene: 'teapot', view: { kind: 'test', frame: 0 } as ViewSpec, width: 64, height: 64, method: 'octosort' };
    const before = await render(req);
    await session().evaluate((api) => api.loseAndRestoreContext());
    const after = await render(req);
    expect(after.pixels).toEqual(before.pixels);
    expectNoErrors();
  });
});

describe('method octosort: index buffers', () => {
  /** The method's index memory, from a method made in the page for one built-in model. */
  async function indexBytes(model: string, options: MethodOptions = {}): Promise<{ byteLength: number; triangles: number; vertices: number }> {
    // A string, so the test runner does not rewrite the page-side dynamic imports.
    return session().page.evaluate(`(async () => {
      const { GlContext } = await import('/src/gl/context.ts');
      const { GpuMesh } = await import('/src/gl/gpu-mesh.ts');
      const { loadBuiltinModel } = await import('/src/io/scenes.ts');
      const { octosortMethod } = await import('/src/methods/octosort.ts');
      const ctx = new GlContext(document.createElement('canvas'));
      const mesh = new GpuMesh(ctx, await loadBuiltinModel(${JSON.stringify(model)}));
      const method = octosortMethod.create(ctx, ${JSON.stringify(options)});
      method.prepare(mesh);
      const result = { byteLength: method.byteLength, triangles: mesh.triangleCount, vertices: mesh.vertexCount };
      method.dispose();
      mesh.dispose();
      ctx.gl.getExtension('WEBGL_lose_context')?.loseContext();
      return result;
    })()`);
  }

  /** 8 octant orders, plus 18 outside orders where 'auto' keeps them (3.25x the index memory). */
  const expectedBytes = (triangles: number, bytes: number) => ((outsideResidency('auto', triangles, bytes) === 'all') ? 8 + 18 : 8) * 3 * triangles * bytes;

  it('uses 16-bit indices for a small mesh: (8 + 18) x 3T x 2 bytes', async () => {
    const b = await indexBytes('teapot');
    expect(b.vertices).toBeLessThanOrEqual(65536);
    expect((outsideResidency('auto', b.triangles, 2) === 'all')).toBe(true);
    expect(b.byteLength).toBe(expectedBytes(b.triangles, 2));
    expect(b.byteLength).toBe(26 * 3 * b.triangles * 2);
    expectNoErrors();
  });

  it('keeps outsideSlots outside orders in slots mode: (8 + S) x 3T x 2 bytes', async () => {
    for (const slots of [1, 2, 5]) {
      const b = await indexBytes('teapot', { outside: 'slots', outsideSlots: slots });
      expect(b.byteLength).toBe((8 + slots) * 3 * b.triangles * 2);
    }
    expect((await indexBytes('teapot', { outside: 'off' })).byteLength).toBe(8 * 3 * (await indexBytes('teapot')).triangles * 2);
    expectNoErrors();
  });

  // Slots mode builds an outside order in a worker when the camera first needs it; the frames
  // before draw the octant passes. Three face regions of the sphere with 2 slots: the third
  // replaces the least recently used order, and that region then waits for a rebuild.
  it('builds outside orders on demand in slots mode: octant passes until built, then one plain pass, LRU replaced', async () => {
    const slots = { outside: 'slots', outsideSlots: 2 };
    const face = (yaw: number): ViewSpec => ({ kind: 'orbit', yaw, pitch: 0, distance: 3 });
    const base = (yaw: number) => ({ scene: 'sphere', view: face(yaw), width: 48, height: 40 });
    const extra = (r: RenderResult) => r.info.counters.extra as { outsideObjects: number; outsideMissing: number };
    /** Renders until the outside order is drawn (the worker's reply arrives between renders). */
    async function untilBuilt(yaw: number): Promise<{ first: RenderResult; built: RenderResult; tries: number }> {
      const first = await render({ ...base(yaw), method: 'octosort', methodOptions: slots });
      let built = first, tries = 0;
      while (extra(built).outsideObjects === 0 && tries++ < 100) {
        await new Promise((r) => setTimeout(r, 30));
        built = await render({ ...base(yaw), method: 'octosort', methodOptions: slots });
      }
      return { first, built, tries };
    }
    for (const yaw of [0, 90, 180]) {
      const { first, built } = await untilBuilt(yaw);
      const T = first.info.objects[0].triangles;
      expect(extra(first), `yaw ${yaw} first frame`).toMatchObject({ outsideObjects: 0, outsideMissing: 1 });
      expect(first.info.counters.triangles).toBeGreaterThan(T);
      expect(extra(built), `yaw ${yaw} built`).toMatchObject({ outsideObjects: 1, outsideMissing: 0 });
      expect(built.info.counters.triangles).toBe(T);
      // The same order as the one built up front, drawn the same way: the same pixels.
      const allResident = await render({ ...base(yaw), method: 'octosort', methodOptions: { outside: 'on' } });
      expect(extra(allResident).outsideObjects).toBe(1);
      expect(built.pixels).toEqual(allResident.pixels);
      // Before it was built, the octant passes: the same image up to the order's ties.
      expect(countDiff(first, built)).toBeLessThanOrEqual(48 * 40 * 0.001);
    }
    // Resident now: 90 and 180 (0 was the least recently used when 180 arrived).
    expect(extra(await render({ ...base(90), method: 'octosort', methodOptions: slots }))).toMatchObject({ outsideObjects: 1 });
    expect(extra(await render({ ...base(0), method: 'octosort', methodOptions: slots }))).toMatchObject({ outsideObjects: 0, outsideMissing: 1 });
    // Built in the worker: no fallback to the page's thread was reported.
    expect(session().warnings.filter((w) => /outside order/.test(w))).toEqual([]);
    expectNoErrors();
  });

  it('uses 32-bit indices above 65,536 vertices (sponge@100k), and renders it right', async () => {
    const b = await indexBytes('sponge@100k');
    expect(b.vertices).toBeGreaterThan(65536);
    expect(b.byteLength).toBe(expectedBytes(b.triangles, 4));
    for (const view of [{ kind: 'test', frame: 30 } as ViewSpec, { kind: 'look', eye: [0.2, 0.1, 0.3], target: [1, 0.5, -0.2] } as ViewSpec]) {
      const base = { scene: 'sponge@100k', view, width: 64, height: 64 };
      const oct = await render({ ...base, method: 'octosort' });
      expect(oct.info.objects[0].indexType).toBe('uint32');
      const mcfo = await render({ ...base, method: 'mcfo' });
      const sort = await render({ ...base, method: 'sort' });
      const peel = await render({ ...base, method: 'peel' });
      const px = 64 * 64;
      console.log(`sponge@100k ${describeView(view)}: octosort vs mcfo ${countDiff(oct, mcfo)}, vs sort ${countDiff(oct, sort)}, vs peel ${countDiff(oct, peel)} (sort vs peel ${countDiff(sort, peel)}) px over 1/255 of ${px}`);
      expect(coveredPixels(oct)).toBeGreaterThan(px / 10);
      expect(countDiff(oct, mcfo)).toBeLessThanOrEqual(px * 0.001);
      // The fixed orders' residual error is that of a centroid sort: no worse than sort's.
      expect(countDiff(oct, peel)).toBeLessThanOrEqual(Math.max(px * 0.01, countDiff(sort, peel) * 1.5));
    }
    expectNoErrors();
  });
});
