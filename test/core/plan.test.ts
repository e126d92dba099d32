import { mat4 } from 'gl-matrix';
import { describe, expect, it } from 'vitest';
import { perspective } from '../../src/core/camera';
import { aabbOutsideFrustum, extractFrustumPlanes, Frustum, frustumCorners, pointInClipVolume } from '../../src/core/frustum';
import { computeBounds, type Bounds, type Mesh } from '../../src/core/mesh';
import { buildFixedOrders, octantOf, octantSign, reachCount } from '../../src/core/orders';
import { ALL_CULLING, NO_CULLING, octantSubBox, PassPlan, planPasses, type PlanOptions } from '../../src/core/plan';
import type { Mat4, Vec3 } from '../../src/core/vec';
import { rng } from '../support/meshes';

/** Random triangles in [-1, 1]^3, mostly small, some long. */
function randomMesh(T: number, r: () => number): Mesh {
  const pos = new Float32Array(T * 9);
  for (let t = 0; t < T; t++) {
    const c = [r() * 2 - 1, r() * 2 - 1, r() * 2 - 1];
    const size = r() < 0.1 ? 0.75 : 0.05;
    for (let k = 0; k < 9; k++) pos[t * 9 + k] = Math.max(-1, Math.min(1, c[k % 3] + (r() * 2 - 1) * size));
  }
  return { positions: pos, normals: new Float32Array(pos.length), indices: Uint32Array.from({ length: T * 3 }, (_, i) => i), bounds: computeBounds(pos) };
}

/** Model -> clip for a camera at `eye` looking along `dir` (model matrix = identity). */
function mvpFor(eye: Vec3, dir: Vec3, fovY = 60, near = 0.01, far = 20, aspect = 1): Mat4 {
  const view = mat4.lookAt(mat4.create(), eye, [eye[0] + dir[0], eye[1] + dir[1], eye[2] + dir[2]], Math.abs(dir[1]) > 0.99 * Math.hypot(...dir) ? [1, 0, 0] : [0, 1, 0]);
  return mat4.multiply(mat4.create(), perspective({ fovY, aspect, near, far }), view) as Mat4;
}

/**
 * Exact triangle vs closed box test by separating axes (box normals, triangle normal, the 9
 * box-axis x edge products), in float64: the reference for range limiting.
 */
function triangleTouchesBox(v: number[][], min: ArrayLike<number>, max: ArrayLike<number>): boolean {
  const axes: number[][] = [[1, 0, 0], [0, 1, 0], [0, 0, 1]];
  const e = [0, 1, 2].map((k) => v[(k + 1) % 3].map((x, i) => x - v[k][i]));
  const cross = (a: number[], b: number[]): number[] => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  axes.push(cross(e[0], e[1]));
  for (const u of [[1, 0, 0], [0, 1, 0], [0, 0, 1]]) for (const d of e) axes.push(cross(u, d));
  for (const a of axes) {
    if (a.every((x) => x === 0)) continue;
    const tri = v.map((p) => a[0] * p[0] + a[1] * p[1] + a[2] * p[2]);
    let bmin = 0, bmax = 0;
    for (let i = 0; i < 3; i++) {
      bmin += a[i] >= 0 ? a[i] * min[i] : a[i] * max[i];
      bmax += a[i] >= 0 ? a[i] * max[i] : a[i] * min[i];
    }
    if (Math.max(...tri) < bmin || Math.min(...tri) > bmax) return false;
  }
  return true;
}

const UNIT: Bounds = { min: [-1, -1, -1], max: [1, 1, 1] };
const only = (o: Partial<PlanOptions>): PlanOptions => ({ ...NO_CULLING, ...o });
const octants = (plan: PassPlan): number[] => plan.passes.map((p) => p.octant);

describe('planPasses', () => {
  const mesh = randomMesh(3000, rng(1));
  const orders = buildFixedOrders(mesh);
  const T = orders.triangleCount;
  const someMvp = mvpFor([0, 0, 3], [0, 0, -1]);

  it('with all options off is the published plan: 8 full passes', () => {
    const plan = planPasses({ bounds: mesh.bounds, cameraModel: [5, 5, 5], mvp: someMvp, orders, options: NO_CULLING });
    expect(plan.passes.map((p) => [p.octant, p.first, p.count])).toEqual(Array.from({ length: 8 }, (_, o) => [o, 0, T]));
    expect(plan.trianglesSubmitted).toBe(8 * T);
    expect([plan.culledByBounds, plan.culledByFrustum, plan.culledByRange]).toEqual([0, 0, 0]);
  });

  it('culls by bounds: corner camera keeps 1 pass, face camera 4, edge camera 2, centre 8', () => {
    const plan = (c: Vec3): PassPlan => planPasses({ bounds: UNIT, cameraModel: c, mvp: someMvp, orders, options: only({ cullByBounds: true }) });
    // Camera beyond the (+,+,+) corner: the mesh is on the negative side on every axis.
    expect(octants(plan([2, 3, 4]))).toEqual([0]);
    expect(plan([2, 3, 4]).culledByBounds).toBe(7);
    expect(octants(plan([-2, 3, -4]))).toEqual([0b101]); // s = (+, -, +)
    expect(octants(plan([0.2, -0.1, 3]))).toEqual([0, 1, 2, 3]); // beyond +z face: s_z = -1
    expect(octants(plan([3, -3, 0]))).toEqual([0b010, 0b110]); // s_x = -1, s_y = +1
    const centre = plan([0, 0, 0]);
    expect(octants(centre)).toEqual([0, 1, 2, 3, 4, 5, 6, 7]);
    expect(centre.trianglesSubmitted).toBe(8 * T);
  });

  it('keeps the octants across a face plane the camera sits on within rounding, not beyond', () => {
    const plan = (c: Vec3): PassPlan => planPasses({ bounds: UNIT, cameraModel: c, mvp: someMvp, orders, options: only({ cullByBounds: true }) });
    // UNIT's top face is y = 1: a camera 1e-9 above it keeps the y > camera octants too (a
    // float32 ray from there to the face can have either sign), one 1e-3 above does not.
    expect(octants(plan([0.2, 1 + 1e-9, 3]))).toEqual([0, 1, 2, 3]);
    expect(octants(plan([0.2, 1 + 1e-3, 3]))).toEqual([0, 1]);
    expect(octants(plan([3, -1 - 1e-9, 0.5]))).toEqual([0b000, 0b010, 0b100, 0b110]);
    // The kept octant's part of the box is the face itself (flat), not an inverted box.
    const sub = { min: new Float64Array(3), max: new Float64Array(3) };
    octantSubBox(0b010, [0.2, 1 + 1e-9, 3], UNIT, sub.min, sub.max);
    expect(sub.min[1]).toBe(1);
    expect(sub.max[1]).toBe(1);
    // With frustum culling on as well, the flat slab is tested like any sub-box.
    const both = planPasses({ bounds: UNIT, cameraModel: [0.2, 1 + 1e-9, 3], mvp: mvpFor([0.2, 1 + 1e-9, 3], [0, 0, -1]), orders, options: only({ cullByBounds: true, cullByFrustum: true }) });
    expect(octants(both).length).toBeGreaterThan(0);
  });

  it('culls by frustum the octants behind a camera inside the mesh looking down -Z', () => {
    const mvp = mvpFor([0, 0, 0], [0, 0, -1], 60);
    const plan = planPasses({ bounds: UNIT, cameraModel: [0, 0, 0], mvp, orders, options: only({ cullByFrustum: true }) });
    expect(octants(plan)).toEqual([0, 1, 2, 3]); // s_z = -1: in front
    expect(plan.culledByFrustum).toBe(4);
    // Looking down +X from inside: only s_x = +1 octants survive.
    const px = planPasses({ bounds: UNIT, cameraModel: [0.1, 0.2, 0.3], mvp: mvpFor([0.1, 0.2, 0.3], [1, 0, 0]), orders, options: only({ cullByFrustum: true }) });
    expect(octants(px)).toEqual([1, 3, 5, 7]);
    // Looking along the (-,-,-) diagonal (up = +Y). The plane test culls only the opposite
    // octant 7: each other sub-box straddles two side planes next to a frustum corner. Truly
    // visible are octants 0, 1 and 4 (checked by unprojecting 200k NDC samples): crossing
    // y = 0 needs a tilt of 35.3deg towards up, the top plane is at 30deg, while the corners
    // (39deg) tilt sideways, into x > 0 and z > 0. The exact test finds exactly those.
    const diagonal = (frustumTest: 'planes' | 'exact'): PassPlan => planPasses({
      bounds: UNIT, cameraModel: [0, 0, 0], mvp: mvpFor([0, 0, 0], [-1, -1, -1], 60), orders,
      options: only({ cullByFrustum: true, frustumTest }),
    });
    expect(octants(diagonal('planes'))).toEqual([0, 1, 2, 3, 4, 5, 6]);
    expect(octants(diagonal('exact'))).toEqual([0, 1, 4]);
  });

  it('keeps at most 4 octants when the fov is at most 90 degrees in every direction (exact test)', () => {
    const r = rng(5);
    let total = 0;
    for (let trial = 0; trial < 300; trial++) {
      const c: Vec3 = [r() * 1.6 - 0.8, r() * 1.6 - 0.8, r() * 1.6 - 0.8]; // inside the bounds
      const dir: Vec3 = [r() * 2 - 1, r() * 2 - 1, r() * 2 - 1];
      // Aspect 1 and fovY 70: the diagonal half-angle is atan(sqrt(2) tan 35deg) = 44.7deg.
      const plan = planPasses({ bounds: UNIT, cameraModel: c, mvp: mvpFor(c, dir, 70), orders, options: only({ cullByBounds: true, cullByFrustum: true }) });
      expect(plan.passes.length).toBeLessThanOrEqual(4);
      expect(plan.passes.length).toBeGreaterThanOrEqual(1);
      total += plan.passes.length;
    }
    expect(total).toBeGreaterThan(300); // some views do need more than one octant
  });

  for (const frustumTest of ['planes', 'exact'] as const) it(`frustum culling ('${frustumTest}') is conservative: never culls an octant whose sub-box has a point in view`, () => {
    const r = rng(2);
    const sub = { min: new Float64Array(3), max: new Float64Array(3) };
    let culled = 0;
    const bad: string[] = [];
    for (let trial = 0; trial < 400; trial++) {
      const c: Vec3 = [r() * 4 - 2, r() * 4 - 2, r() * 4 - 2];
      const dir: Vec3 = [r() * 2 - 1, r() * 2 - 1, r() * 2 - 1];
      const fov = 20 + r() * 100;
      const mvp = mvpFor(c, dir, fov, 0.05, 3 + r() * 5, 0.5 + r() * 1.5);
      const plan = planPasses({ bounds: UNIT, cameraModel: c, mvp, orders, options: only({ cullByBounds: true, cullByFrustum: true, frustumTest }) });
      const inv = mat4.invert(mat4.create(), mvp)!;
      const kept = new Set(octants(plan));
      culled += plan.culledByFrustum;
      for (let o = 0; o < 8; o++) {
        if (kept.has(o)) continue;
        const s = octantSign(o);
        if (s.some((si, i) => (si > 0 ? UNIT.max[i] < c[i] : UNIT.min[i] > c[i]))) continue; // outside bounds
        octantSubBox(o, c, UNIT, sub.min, sub.max);
        // Corners plus random interior and face points of the sub-box.
        for (let k = 0; k < 200; k++) {
          const p = [0, 1, 2].map((i) => {
            const u = k < 8 ? (k >> i) & 1 : k < 40 && i === k % 3 ? Math.round(r()) : r();
            return sub.min[i] + u * (sub.max[i] - sub.min[i]);
          });
          if (pointInClipVolume(mvp, p)) {
            bad.push(`camera ${c} dir ${dir} octant ${o}: point ${p} in view but culled`);
            break;
          }
        }
        // And the other way round: points of the frustum (unprojected from NDC) in the box.
        for (let k = 0; k < 300; k++) {
          const q = [0, 1, 2].map((i) => (k < 100 && i === k % 3 ? (r() < 0.5 ? -1 : 1) : r() * 2 - 1)) as Vec3;
          const w = [0, 0, 0, 0];
          for (let row = 0; row < 4; row++) w[row] = inv[row] * q[0] + inv[4 + row] * q[1] + inv[8 + row] * q[2] + inv[12 + row];
          const p = [w[0] / w[3], w[1] / w[3], w[2] / w[3]];
          if (p.every((v, i) => v >= sub.min[i] && v <= sub.max[i])) {
            bad.push(`camera ${c} dir ${dir} octant ${o}: frustum point ${p} in the sub-box but culled`);
            break;
          }
        }
      }
    }
    expect(bad.slice(0, 5)).toEqual([]);
    expect(culled).toBeGreaterThan(400); // it does cull: more than one octant per frame on average
  });

  it('the exact box test never culls a box that shares a sampled point with the frustum', () => {
    const r = rng(6);
    const frustum = new Frustum();
    const bad: string[] = [];
    let culled = 0, kept = 0;
    for (let trial = 0; trial < 300; trial++) {
      const c: Vec3 = [r() * 4 - 2, r() * 4 - 2, r() * 4 - 2];
      const mvp = mvpFor(c, [r() * 2 - 1, r() * 2 - 1, r() * 2 - 1], 20 + r() * 120, 0.05 + r(), 3 + r() * 5, 0.5 + r() * 1.5);
      frustum.set(mvp);
      const inv = mat4.invert(mat4.create(), mvp)!;
      for (let b = 0; b < 20; b++) {
        // A box around a point near the frustum surface (an NDC face point, pushed out a bit).
        const q = [r() * 2.4 - 1.2, r() * 2.4 - 1.2, r() * 2.4 - 1.2];
        q[b % 3] = (r() < 0.5 ? -1 : 1) * (1 + (r() - 0.5) * 0.2);
        const w = [0, 1, 2, 3].map((row) => inv[row] * q[0] + inv[4 + row] * q[1] + inv[8 + row] * q[2] + inv[12 + row]);
        if (w[3] <= 0) continue;
        const centre = [w[0] / w[3], w[1] / w[3], w[2] / w[3]];
        const half = [0, 1, 2].map(() => r() * 0.5);
        const min = centre.map((v, i) => v - half[i]), max = centre.map((v, i) => v + half[i]);
        if (!frustum.excludes(min, max)) { kept++; continue; }
        culled++;
        for (let k = 0; k < 400; k++) {
          const p = [0, 1, 2].map((i) => min[i] + (k < 8 ? (k >> i) & 1 : r()) * (max[i] - min[i]));
          if (pointInClipVolume(mvp, p)) {
            bad.push(`box ${min}..${max}: point ${p} in view but excluded`);
            break;
          }
        }
      }
    }
    expect(bad.slice(0, 5)).toEqual([]);
    expect(culled).toBeGreaterThan(300);
    expect(kept).toBeGreaterThan(300);
  });

  it('covers every triangle fragment in view: its octant has a pass and its rank is in range', () => {
    const r = rng(3);
    const rank: Uint32Array[] = orders.triangleOrder.map((ord) => {
      const inv = new Uint32Array(T);
      ord.forEach((t, i) => { inv[t] = i; });
      return inv;
    });
    const plan = new PassPlan();
    const bad: string[] = [];
    let inView = 0;
    let submitted = 0;
    for (let trial = 0; trial < 60; trial++) {
      const c: Vec3 = [r() * 3 - 1.5, r() * 3 - 1.5, r() * 3 - 1.5];
      const dir: Vec3 = [r() * 2 - 1, r() * 2 - 1, r() * 2 - 1];
      const mvp = mvpFor(c, dir, 30 + r() * 60, 0.05, 2 + r() * 3);
      const got = planPasses({ bounds: mesh.bounds, cameraModel: c, mvp, orders, options: ALL_CULLING }, plan);
      expect(got).toBe(plan);
      submitted += plan.trianglesSubmitted;
      const byOctant = new Map(plan.passes.map((p) => [p.octant, p]));
      for (let t = 0; t < T; t += 3) {
        for (let k = 0; k < 8; k++) {
          // A random point of triangle t (barycentric), as a fragment would be.
          let u = r(), v = r();
          if (u + v > 1) { u = 1 - u; v = 1 - v; }
          const P = mesh.positions;
          const p = [0, 1, 2].map((i) => P[t * 9 + i] * (1 - u - v) + P[t * 9 + 3 + i] * u + P[t * 9 + 6 + i] * v);
          if (!pointInClipVolume(mvp, p)) continue;
          inView++;
          const o = octantOf(p, c);
          const pass = byOctant.get(o);
          const rk = rank[o][t];
          if (!pass || rk < pass.first || rk >= pass.first + pass.count) {
            bad.push(`camera ${c}: triangle ${t} fragment in octant ${o} not drawn (pass ${pass ? `${pass.first}+${pass.count}` : 'culled'}, rank ${rk})`);
          }
        }
      }
    }
    expect(bad.slice(0, 5)).toEqual([]);
    expect(inView).toBeGreaterThan(1000);
    expect(submitted).toBeLessThan(60 * 8 * T * 0.6); // and culling removed real work
  });

  it('range limiting drops only triangles that cannot reach the pass octant', () => {
    const r = rng(4);
    const bad: string[] = [];
    let dropped = 0;
    const sub = { min: new Float64Array(3), max: new Float64Array(3) };
    const P = mesh.positions;
    for (let trial = 0; trial < 40; trial++) {
      const c: Vec3 = [r() * 3 - 1.5, r() * 3 - 1.5, r() * 3 - 1.5]; // inside and outside
      const inside = c.every((v, i) => v >= mesh.bounds.min[i] && v <= mesh.bounds.max[i]);
      const plan = planPasses({ bounds: mesh.bounds, cameraModel: c, mvp: someMvp, orders, options: only({ cullByBounds: true, rangeLimit: true, rangeSlack: 0 }) });
      for (const pass of plan.passes) {
        const s = octantSign(pass.octant);
        octantSubBox(pass.octant, c, mesh.bounds, sub.min, sub.max);
        const ord = orders.triangleOrder[pass.octant];
        for (let rk = 0; rk < T; rk++) {
          if (rk >= pass.first && rk < pass.first + pass.count) continue;
          dropped++;
          const t = ord[rk];
          const v = [0, 1, 2].map((k) => [P[t * 9 + k * 3], P[t * 9 + k * 3 + 1], P[t * 9 + k * 3 + 2]]);
          // Exact: no point of the triangle lies in the octant (within the bounds).
          if (triangleTouchesBox(v, sub.min, sub.max)) bad.push(`camera ${c} octant ${pass.octant}: rank ${rk} dropped but touches the octant`);
          // With the camera inside the bounds the threshold is the plain s·c one.
          const m = Math.max(...v.map((p) => s[0] * (p[0] - c[0]) + s[1] * (p[1] - c[1]) + s[2] * (p[2] - c[2])));
          if (inside && !(m < 0)) bad.push(`camera ${c} octant ${pass.octant}: rank ${rk} dropped but max s·(v - c) = ${m}`);
        }
      }
    }
    expect(bad.slice(0, 5)).toEqual([]);
    expect(dropped).toBeGreaterThan(10 * T); // real cuts: a third of the mesh per frame on average
  });

  it('range limiting cuts work for a camera outside the bounds too (clamped threshold)', () => {
    // Beyond the +z face: 4 octants. The plain s·c threshold keeps almost every triangle in
    // all 4; clamping the camera into the bounds cuts the part beyond the plane s·p = s·c'.
    // That is a half-space, not the octant, so the cut is modest (a few to 20 % per pass).
    const c: Vec3 = [0.1, 0.2, 3];
    const plan = planPasses({ bounds: mesh.bounds, cameraModel: c, mvp: someMvp, orders, options: only({ cullByBounds: true, rangeLimit: true }) });
    expect(octants(plan)).toEqual([0, 1, 2, 3]);
    let plain = 0;
    for (const o of [0, 1, 2, 3]) plain += reachCount(orders, o, c);
    expect(plain).toBeGreaterThan(0.99 * 4 * T);
    expect(plan.trianglesSubmitted).toBeLessThan(0.97 * plain);
    expect(plan.trianglesSubmitted).toBeGreaterThanOrEqual(T); // every triangle is drawn at least once
  });

  it('reuses the plan and its pass objects across frames', () => {
    const plan = new PassPlan();
    planPasses({ bounds: UNIT, cameraModel: [0, 0, 0], mvp: someMvp, orders, options: NO_CULLING }, plan);
    const first = plan.passes[3];
    planPasses({ bounds: UNIT, cameraModel: [2, 2, 2], mvp: someMvp, orders, options: only({ cullByBounds: true }) }, plan);
    expect(plan.passes.length).toBe(1);
    planPasses({ bounds: UNIT, cameraModel: [0, 0, 0], mvp: someMvp, orders, options: NO_CULLING }, plan);
    expect(plan.passes[3]).toBe(first);
    expect(plan.culledByBounds).toBe(0);
  });
});

describe('frustum', () => {
  it('extracts normalised planes; a box in front is inside, behind / beside are outside', () => {
    const mvp = mvpFor([0, 0, 0], [0, 0, -1], 60, 0.1, 10);
    const planes = extractFrustumPlanes(mvp);
    for (let k = 0; k < 6; k++) expect(Math.hypot(planes[k * 4], planes[k * 4 + 1], planes[k * 4 + 2])).toBeCloseTo(1, 6);
    // Near plane: z <= -0.1 inside, normal (0, 0, -1), d = -0.1.
    expect(planes[16 + 2]).toBeCloseTo(-1, 6);
    expect(planes[16 + 3]).toBeCloseTo(-0.1, 6);
    expect(aabbOutsideFrustum(planes, [-0.1, -0.1, -2], [0.1, 0.1, -1])).toBe(false);
    expect(aabbOutsideFrustum(planes, [-1, -1, 0], [1, 1, 1])).toBe(true); // behind
    expect(aabbOutsideFrustum(planes, [-1, -1, -20], [1, 1, -11])).toBe(true); // beyond far
    expect(aabbOutsideFrustum(planes, [5, -0.1, -2], [6, 0.1, -1])).toBe(true); // right of it
    // A huge box enclosing the whole frustum is not outside.
    expect(aabbOutsideFrustum(planes, [-100, -100, -100], [100, 100, 100])).toBe(false);
  });

  it('finds the 8 corners: corner k maps to NDC (+-1, +-1, +-1) by its bits', () => {
    const mvp = mvpFor([0.3, -0.2, 2], [0.2, 0.1, -1], 50, 0.2, 7, 1.5);
    const corners = new Float64Array(24);
    expect(frustumCorners(extractFrustumPlanes(mvp), corners)).toBe(true);
    for (let k = 0; k < 8; k++) {
      const p = [corners[k * 3], corners[k * 3 + 1], corners[k * 3 + 2]];
      const clip = [0, 1, 2, 3].map((row) => mvp[row] * p[0] + mvp[4 + row] * p[1] + mvp[8 + row] * p[2] + mvp[12 + row]);
      expect(clip[0] / clip[3]).toBeCloseTo(k & 1 ? 1 : -1, 4);
      expect(clip[1] / clip[3]).toBeCloseTo(k & 2 ? 1 : -1, 4);
      expect(clip[2] / clip[3]).toBeCloseTo(k & 4 ? 1 : -1, 4);
    }
    // An infinite far plane has no far corners; the exact test then falls back to planes.
    const inf = mat4.perspective(mat4.create(), Math.PI / 3, 1, 0.1, Infinity);
    expect(frustumCorners(extractFrustumPlanes(inf), corners)).toBe(false);
    const f = new Frustum().set(inf);
    expect(f.excludes([-1, -1, 0], [1, 1, 1])).toBe(true); // behind, by the near plane
    expect(f.excludes([-1, -1, -1e6], [1, 1, -1e6 + 1])).toBe(false);
  });

  it('handles WebGPU depth [0, w] and an infinite far plane', () => {
    const proj = mat4.perspectiveZO(mat4.create(), Math.PI / 3, 1, 0.1, 10);
    const planes = extractFrustumPlanes(proj, undefined, 'zeroToOne');
    expect(aabbOutsideFrustum(planes, [-0.01, -0.01, -0.09], [0.01, 0.01, -0.08])).toBe(true); // before near
    expect(aabbOutsideFrustum(planes, [-0.01, -0.01, -0.2], [0.01, 0.01, -0.15])).toBe(false);
    const inf = mat4.perspective(mat4.create(), Math.PI / 3, 1, 0.1, Infinity);
    const pi = extractFrustumPlanes(inf);
    expect(aabbOutsideFrustum(pi, [-1, -1, -1e6], [1, 1, -1e6 + 1])).toBe(false);
    expect(pi.every(Number.isFinite)).toBe(true);
  });
});
