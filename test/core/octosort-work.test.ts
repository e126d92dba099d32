// Work of method `octosort` in Node, from the pure core: the per-frame plan (src/core/plan.ts)
// on the built-in models, with each object's model-space camera and model -> clip matrix
// computed exactly as the method computes them (ObjectUniforms + planObject). The browser test
// (test/browser/octosort.browser.test.ts) checks that the GPU path submits these numbers.
import { mat4, vec3, vec4 } from 'gl-matrix';
import { beforeAll, describe, expect, it } from 'vitest';
import { indexBytesFor, type Model } from '../../src/core/mesh';
import { buildFixedOrders, type FixedOrders } from '../../src/core/orders';
import { ALL_CULLING, NO_CULLING, PassPlan, type PlanOptions } from '../../src/core/plan';
import type { Scene } from '../../src/core/scene';
import { generateBuiltin } from '../../src/core/scenes/builtins';
import { defaultScene, singleModelScene } from '../../src/core/scenes/default-scene';
import type { Mat4 } from '../../src/core/vec';
import { cameraForView, insideViews, seededRandom, testPathViews, type ViewSpec } from '../../src/core/view';
import { loadSuzanne } from '../../src/io/suzanne';
import { ObjectUniforms } from '../../src/methods/object-uniforms';
import { DEFAULT_PIECE_CLIP_MARGIN_PX } from '../../src/core/octosort-options';
import { octosortMethod, octosortOptions, outsideResidency, planObject, windowToRayMatrix } from '../../src/methods/octosort';
import { PIECE_STREAM_BYTES_PER_PIECE } from '../../src/core/split/piece-stream';
import type { Frame, RenderObject } from '../../src/methods/types';

type ModelName = 'sphere' | 'sponge' | 'teapot' | 'suzanne' | 'bunny';
const MODEL_NAMES: ModelName[] = ['sphere', 'sponge', 'teapot', 'suzanne', 'bunny'];

let models: Record<ModelName, Model>;
const orders = new Map<Model, FixedOrders>();

/** Whether the method (default options: outside 'auto') keeps outside orders for a model. */
function outsideFor(model: Model): boolean {
  const bytes = indexBytesFor(model.mesh.positions.length / 3);
  return outsideResidency(octosortOptions().outside, model.mesh.indices.length / 3, bytes) === 'all';
}

beforeAll(async () => {
  models = {
    sphere: generateBuiltin('sphere'),
    sponge: generateBuiltin('sponge'),
    teapot: generateBuiltin('teapot'),
    suzanne: await loadSuzanne(),
    bunny: generateBuiltin('bunny'),
  };
  for (const m of Object.values(models)) orders.set(m, buildFixedOrders(m.mesh));
});

function frameFor(view: ViewSpec, scene: Scene, aspect: number): Frame {
  const cam = cameraForView(view, scene.radius, aspect);
  return { view: cam.view, projection: cam.projection, eye: cam.eye, alpha: 0.5, shading: 'position', background: [0, 0, 0] };
}

interface Work {
  /** Mean over views of (triangles submitted / scene triangles). */
  ratio: number;
  /** Mean octant passes per object and view. */
  passesPerObject: number;
  views: number;
}

function work(scene: Scene, views: ViewSpec[], aspect: number, options: PlanOptions = ALL_CULLING, outside = true): Work {
  const u = new ObjectUniforms();
  const plan = new PassPlan();
  let submitted = 0, passes = 0;
  const sceneTriangles = scene.objects.reduce((n, o) => n + o.model.mesh.indices.length / 3, 0);
  for (const v of views) {
    const frame = frameFor(v, scene, aspect);
    for (const o of scene.objects) {
      u.updateFor(frame, { name: o.name, modelMatrix: o.modelMatrix } as RenderObject);
      planObject(u, o.model.mesh.bounds, orders.get(o.model)!, options, plan, outside && outsideFor(o.model));
      submitted += plan.trianglesSubmitted;
      passes += plan.passes.length;
    }
  }
  return { ratio: submitted / sceneTriangles / views.length, passesPerObject: passes / views.length / scene.objects.length, views: views.length };
}

const fmt = (w: Work) => `${w.ratio.toFixed(3)}x the scene's triangles, ${w.passesPerObject.toFixed(2)} passes per object (${w.views} views)`;

// Aspects of the benchmark (640x360, 1280x720) and of the quality views (square).
const ASPECTS = [16 / 9, 1];

describe('octosort work (issue 6 targets)', () => {
  it('submits at most 2.7x the default scene over the Test path (published mcfo: 8x)', () => {
    const scene = defaultScene(models);
    for (const aspect of ASPECTS) {
      const w = work(scene, testPathViews(240), aspect);
      const published = work(scene, testPathViews(240), aspect, NO_CULLING, false);
      const octants = work(scene, testPathViews(240), aspect, ALL_CULLING, false);
      console.log(`default scene, Test path, aspect ${aspect.toFixed(2)}: octosort ${fmt(w)}; without outside orders ${fmt(octants)}; published ${published.ratio.toFixed(3)}x`);
      expect(published.ratio).toBe(8);
      expect(w.ratio).toBeLessThanOrEqual(2.7);
      // Nearly every object needs 1-2 passes from outside; at least one pass is drawn.
      expect(w.passesPerObject).toBeGreaterThanOrEqual(1);
      expect(w.passesPerObject).toBeLessThan(2);
    }
  });

  for (const name of MODEL_NAMES) {
    it(`submits at most 2.0x the ${name} from 50 viewpoints inside its bounds`, () => {
      const scene = singleModelScene(models[name]);
      for (const aspect of ASPECTS) {
        const w = work(scene, insideViews(scene, 50), aspect);
        const bounds = work(scene, insideViews(scene, 50), aspect, { ...NO_CULLING, cullByBounds: true }, false);
        console.log(`${name}, 50 inside views, aspect ${aspect.toFixed(2)}: octosort ${fmt(w)}; bounds culling alone ${bounds.ratio.toFixed(3)}x`);
        expect(w.ratio).toBeLessThanOrEqual(2.0);
        // insideViews samples [-0.9, 0.9]^3, which is inside the box of the sphere and the
        // sponge (bounds culling then keeps all 8 octants; the frustum and range do the work)
        // but not of the flatter models, where some eyes are outside their box.
        if (name === 'sphere' || name === 'sponge') expect(bounds.ratio).toBe(8);
        expect(bounds.ratio).toBeGreaterThan(w.ratio * 2);
      }
    });
  }

  it('draws a single sphere seen face-on as one full outside order (was 4 octant passes)', () => {
    const scene = singleModelScene(models.sphere);
    const T = models.sphere.mesh.indices.length / 3;
    expect(outsideFor(models.sphere)).toBe(true);
    for (const aspect of ASPECTS) {
      const view: ViewSpec = { kind: 'orbit', yaw: 0, pitch: 0, distance: 3 };
      const u = new ObjectUniforms();
      const plan = new PassPlan();
      const o = scene.objects[0];
      u.updateFor(frameFor(view, scene, aspect), { name: o.name, modelMatrix: o.modelMatrix } as RenderObject);
      planObject(u, o.model.mesh.bounds, orders.get(o.model)!, ALL_CULLING, plan, true);
      expect(plan.outsideOrder).toBeGreaterThanOrEqual(0);
      expect(plan.passes.length).toBe(1);
      expect(plan.trianglesSubmitted).toBe(T);
      const before = planObject(u, o.model.mesh.bounds, orders.get(o.model)!, ALL_CULLING, new PassPlan(), false);
      console.log(`sphere face-on, aspect ${aspect.toFixed(2)}: ${before.passes.length} octant passes, ${(before.trianglesSubmitted / T).toFixed(3)}x T -> 1 outside pass, 1x T`);
      expect(before.passes.length).toBeGreaterThan(1);
      expect(before.outsideOrder).toBe(-1);
      expect(before.outsideWanted).toBe(-1);
      // Resident slots: where the lookup finds the order, its pass points at the slot; where
      // not, the octant plan stays and the plan says which order it wanted.
      const k = plan.outsideOrder;
      const asked: number[] = [];
      const inSlot = planObject(u, o.model.mesh.bounds, orders.get(o.model)!, ALL_CULLING, new PassPlan(), (d) => (asked.push(d), 9));
      expect(inSlot.passes).toEqual([{ octant: 9, first: 0, count: T }]);
      expect(inSlot).toMatchObject({ outsideOrder: k, outsideWanted: k });
      const missing = planObject(u, o.model.mesh.bounds, orders.get(o.model)!, ALL_CULLING, new PassPlan(), (d) => (asked.push(d), -1));
      expect(missing).toMatchObject({ outsideOrder: -1, outsideWanted: k, trianglesSubmitted: before.trianglesSubmitted });
      expect(missing.passes.length).toBe(before.passes.length);
      expect(asked).toEqual([k, k]);
    }
  });

  it('is deterministic: the same views give the same counts', () => {
    const scene = defaultScene(models);
    expect(work(scene, testPathViews(24), 1)).toEqual(work(scene, testPathViews(24), 1));
  });
});

// ---------------------------------------------------------------- the fragment-stage ray

function project(mvp: Mat4, p: ArrayLike<number>, width: number, height: number): [number, number, number] {
  const q = vec4.transformMat4(vec4.create(), [p[0], p[1], p[2], 1], mvp as mat4);
  return [((q[0] / q[3]) * 0.5 + 0.5) * width, ((q[1] / q[3]) * 0.5 + 0.5) * height, q[3]];
}

/** A random look-at camera and a rotated, translated, uniformly scaled model. */
function randomSetup(rand: () => number) {
  const r = () => rand() * 2 - 1;
  const width = 64 + Math.floor(rand() * 600), height = 64 + Math.floor(rand() * 400);
  const eye: vec3 = [r() * 4, r() * 4, r() * 4];
  const view = mat4.lookAt(mat4.create(), eye, [eye[0] + r(), eye[1] + r(), eye[2] + r()], [0, 1, 0]);
  const q = [r(), r(), r(), r()];
  const ql = Math.hypot(...q);
  const model = mat4.fromRotationTranslationScale(mat4.create(), q.map((v) => v / ql) as [number, number, number, number], [r(), r(), r()], [0.5 + rand(), 0.5 + rand(), 0.5 + rand()].fill(0.5 + rand()) as vec3);
  const mv = mat4.multiply(mat4.create(), view, model);
  const proj = mat4.perspective(mat4.create(), (30 + rand() * 60) * (Math.PI / 180), width / height, 0.01, 50);
  const mvp = mat4.multiply(mat4.create(), proj, mv) as Mat4;
  const inv = mat4.invert(mat4.create(), mv)!;
  const cam: vec3 = [inv[12], inv[13], inv[14]];
  return { width, height, mv, proj, mvp, cam };
}

describe('windowToRayMatrix (octosort.frag)', () => {
  it('maps a window position to the model-space ray through its pixel', () => {
    const rand = seededRandom(7);
    const m = new Float32Array(9);
    for (let k = 0; k < 200; k++) {
      const { width, height, mv, proj, mvp, cam } = randomSetup(rand);
      windowToRayMatrix(mv, proj, width, height, 0.25, m);
      const x = rand() * width, y = rand() * height;
      const ray = [0, 1, 2].map((i) => m[i] * x + m[3 + i] * y + m[6 + i]);
      // A point along the ray projects back onto (x, y), in front of the camera.
      const [px, py, w] = project(mvp, [cam[0] + ray[0], cam[1] + ray[1], cam[2] + ray[2]], width, height);
      expect(Math.abs(px - x)).toBeLessThan(1e-3);
      expect(Math.abs(py - y)).toBeLessThan(1e-3);
      expect(w).toBeGreaterThan(0);
    }
  });

  it('widens each clip plane by at least marginPx pixels on screen, and not by much more', () => {
    // The boundary of the widened plane i is { p : s_i (p_i - c_i) + k w(p) = 0 }. Take a
    // visible point q on the octant plane p_i = c_i, slide it along axis i onto the boundary
    // (q'), and measure on screen the distance from q' to the projected octant plane (a line
    // through the projections of q and of a second point of the plane).
    const rand = seededRandom(11);
    const m = new Float32Array(9);
    let lo = Infinity, hi = 0, n = 0;
    for (let k = 0; k < 400; k++) {
      const { width, height, mv, proj, mvp, cam } = randomSetup(rand);
      const perW = windowToRayMatrix(mv, proj, width, height, 0.25, m);
      // A visible pixel and the model-space point 1..5 units along its ray.
      const x = (0.1 + 0.8 * rand()) * width, y = (0.1 + 0.8 * rand()) * height;
      const ray = [0, 1, 2].map((i) => m[i] * x + m[3 + i] * y + m[6 + i]);
      const axis = Math.floor(rand() * 3);
      const s = rand() < 0.5 ? 1 : -1;
      // Two points of the octant plane p_axis = c_axis: rays with that component dropped.
      const onPlane = (r: number[], t: number) => [0, 1, 2].map((i) => (i === axis ? cam[i] : cam[i] + r[i] * t));
      const x2 = rand() * width, y2 = rand() * height;
      const ray2 = [0, 1, 2].map((i) => m[i] * x2 + m[3 + i] * y2 + m[6 + i]);
      const q = onPlane(ray, 1 + rand() * 4);
      const q2 = onPlane(ray2, 1 + rand() * 4);
      const [qx, qy, qw] = project(mvp, q, width, height);
      const [rx, ry, rw] = project(mvp, q2, width, height);
      if (qw <= 0.05 || rw <= 0.05 || qx < 0 || qy < 0 || qx > width || qy > height) continue;
      // w is linear in p: w(q + u e_axis) = w(q) + u dw; solve s u + perW (w(q) + u dw) = 0.
      const dw = mvp[axis * 4 + 3];
      const u = -(perW * qw) / (s + perW * dw);
      const moved = q.slice();
      moved[axis] += u;
      const [mx, my] = project(mvp, moved, width, height);
      const lx = rx - qx, ly = ry - qy;
      const len = Math.hypot(lx, ly);
      if (len < 1) continue;
      const distance = Math.abs((mx - qx) * ly - (my - qy) * lx) / len;
      lo = Math.min(lo, distance);
      hi = Math.max(hi, distance);
      n++;
    }
    console.log(`clip margin on screen for marginPx 0.25: ${lo.toFixed(3)}..${hi.toFixed(3)} px over ${n} planes`);
    expect(n).toBeGreaterThan(100);
    expect(lo).toBeGreaterThanOrEqual(0.25 * 0.999);
    expect(hi).toBeLessThan(0.25 * 4);
  });
});

describe('octosort meshBytes (the GPU budget estimate)', () => {
  it('counts pieceClip\'s edge scales, 36 bytes per piece, beside the 216-byte piece stream', () => {
    const split = { triangles: 1000, vertices: 900, pieces: 1000 };
    const bytes = (options: Record<string, string | boolean>) => octosortMethod.meshBytes!(split, { outside: 'off', ...options });
    // The orders index the piece stream (3 vertices per piece): 8 x 3T indices of 2 bytes here.
    const orders = 8 * 3 * 1000 * 2;
    expect(bytes({ pieceClip: false })).toBe(orders + 1000 * PIECE_STREAM_BYTES_PER_PIECE);
    expect(bytes({})).toBe(orders + 1000 * (PIECE_STREAM_BYTES_PER_PIECE + 36));
    // Unsplit, or drawn re-tessellated: no piece stream, so nothing for the clip either.
    expect(octosortMethod.meshBytes!({ triangles: 1000, vertices: 900 }, { outside: 'off' })).toBe(8 * 3 * 1000 * 2);
    expect(bytes({ raster: 'retess' })).toBe(8 * 3 * 1000 * 2);
  });
});

describe('octosortOptions', () => {
  it('defaults to the fast path with every culling step on', () => {
    expect(octosortOptions()).toEqual({
      clip: 'auto',
      multiDraw: 'auto',
      cullByBounds: true,
      cullByFrustum: true,
      rangeLimit: true,
      clipMarginPx: 0.25,
      plainSinglePass: true,
      countKeepsRayTest: false,
      countKeepsPieceTest: true,
      outside: 'auto',
      outsideSlots: 2,
      raster: 'neutral',
      pieceClip: true,
      pieceClipMarginPx: DEFAULT_PIECE_CLIP_MARGIN_PX,
      scope: 'object',
      leafTriangles: undefined,
      scenePrepare: 'intersections',
      cutSides: 'both',
      wholeOutside: 'one',
      sceneBuild: 'thread',
      sceneBudgetMB: 4096,
      orders: 'key',
    });
    expect(() => octosortOptions({ sceneBudgetMB: 0 })).toThrow(/sceneBudgetMB=0 is not a number > 0/);
    expect(octosortOptions({ sceneBuild: 'worker' }).sceneBuild).toBe('worker');
    expect(() => octosortOptions({ sceneBuild: 'gpu' })).toThrow(/sceneBuild=gpu is not one of thread, worker/);
    expect(octosortOptions({ scope: 'scene', leafTriangles: '2048' })).toMatchObject({ scope: 'scene', leafTriangles: 2048 });
    expect(() => octosortOptions({ scope: 'world' })).toThrow(/scope=world is not one of object, scene/);
    expect(() => octosortOptions({ leafTriangles: 0 })).toThrow(/leafTriangles/);
    expect(octosortOptions({ scope: 'scene', cutSides: 'one' }).cutSides).toBe('one');
    expect(() => octosortOptions({ cutSides: 'three' })).toThrow(/cutSides=three is not one of both, one/);
    expect(() => octosortOptions({ cutSides: 'one', raster: 'retess' })).toThrow(/cutSides=one needs raster=neutral/);
    expect(octosortOptions({ scope: 'scene', wholeOutside: 'off' }).wholeOutside).toBe('off');
    // The default follows the raster: the one-sided cut only where the drawing is raster-neutral.
    expect(octosortOptions({ scope: 'scene', raster: 'retess' }).wholeOutside).toBe('both');
    expect(() => octosortOptions({ wholeOutside: 'on' })).toThrow(/wholeOutside=on is not one of off, both, one/);
    expect(() => octosortOptions({ wholeOutside: 'one', raster: 'retess' })).toThrow(/wholeOutside=one needs raster=neutral/);
  });

  it('parses the values front ends pass and names bad ones', () => {
    const o = octosortOptions({ clip: 'discard', multiDraw: false, cullByBounds: 'off', rangeLimit: false, clipMarginPx: '0.5', countKeepsRayTest: true });
    expect(o).toMatchObject({ clip: 'discard', multiDraw: 'off', cullByBounds: false, cullByFrustum: true, rangeLimit: false, clipMarginPx: 0.5, countKeepsRayTest: true });
    expect(octosortOptions({ raster: 'retess' }).raster).toBe('retess');
    expect(() => octosortOptions({ raster: 'exact' })).toThrow(/raster=exact is not one of neutral, retess/);
    expect(() => octosortOptions({ clip: 'maybe' })).toThrow(/clip=maybe is not one of auto, distance, discard/);
    expect(() => octosortOptions({ rangeLimit: 'sometimes' })).toThrow(/rangeLimit=sometimes is not true or false/);
    expect(() => octosortOptions({ clipMarginPx: -1 })).toThrow(/clipMarginPx/);
    expect(octosortOptions({ pieceClip: 'false', pieceClipMarginPx: '0.125' })).toMatchObject({ pieceClip: false, pieceClipMarginPx: 0.125 });
    expect(() => octosortOptions({ pieceClipMarginPx: -0.1 })).toThrow(/pieceClipMarginPx=-0.1 is not a number >= 0/);
    expect(() => octosortOptions({ pieceClipMarginPx: 'wide' })).toThrow(/pieceClipMarginPx=wide/);
    expect(octosortOptions({ outside: 'off' }).outside).toBe('off');
    expect(octosortOptions({ outside: true }).outside).toBe('on');
    expect(() => octosortOptions({ outside: 'sometimes' })).toThrow(/outside=sometimes is not one of auto, on, slots, off/);
    expect(octosortOptions({ outside: 'slots', outsideSlots: '5' })).toMatchObject({ outside: 'slots', outsideSlots: 5 });
    expect(() => octosortOptions({ outsideSlots: 0 })).toThrow(/outsideSlots=0/);
    expect(() => octosortOptions({ outsideSlots: 19 })).toThrow(/outsideSlots=19/);
  });

  it('keeps all outside orders under auto while their 18 x 3T x indexBytes fit in 64 MiB, else slots', () => {
    expect(outsideResidency('auto', 621378, 2)).toBe('all');
    expect(outsideResidency('auto', 621379, 2)).toBe('slots');
    expect(outsideResidency('slots', 10, 2)).toBe('slots');
    expect(outsideResidency('off', 1e7, 4)).toBe('none');
    expect((outsideResidency('auto', 621378, 2) === 'all')).toBe(true);
    expect((outsideResidency('auto', 621379, 2) === 'all')).toBe(false);
    expect((outsideResidency('auto', 310689, 4) === 'all')).toBe(true);
    expect((outsideResidency('auto', 310690, 4) === 'all')).toBe(false);
    expect((outsideResidency('on', 1e7, 4) === 'all')).toBe(true);
    expect((outsideResidency('off', 10, 2) === 'all')).toBe(false);
  });
});
