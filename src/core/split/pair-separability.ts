// The risk test of one triangle pair (order-risk.ts, `separable`) in every cone of a family
// and in both directions, with `separable`'s answers bit for bit, most of them without it.
//
// Why. Order repair (core/order-repair.ts) asks, per candidate pair and order pair (s, -s),
// whether "t before u" is right for the whole cone and whether "u before t" is: one LP each,
// for every candidate (4 octant pairs; 9 outside pairs of 2 cones each). Measured on the
// teapot and stacked-layers: 75% of those calls end in `separable`'s quick "yes" (a simplex
// vertex or the centre of the normals' simplex has every corner difference below the margin),
// 21% in its quick "no" (a corner difference in the cone), 5% need the clipping. So:
//   1. Boxes (per triangle, exact float32 corners in float64). For an octant, `separable`'s
//      first quick "yes" is max_k s_i h_ik < -margin for an axis i, h_k the 9 corner
//      differences; rounded subtraction is monotone in both arguments, so
//      max_k h_ik = max(u_i) - min(t_i) exactly as computed, and the margin's scale (the
//      largest |h_ik|) is the boxes' too. Three subtractions per axis decide it for all 8
//      octants and both directions at once (the brief's "interval bounds of s·(x - y)").
//      When such an axis exists no corner difference and not their mean can be in the
//      orthant, so `separable` returns "yes" there too. Shared corners (h = 0, left out by
//      `separable`) put 0 in the box: the test then never fires, and the scale is unchanged.
//      For a general cone G^-1 (outside orders) the same test runs in interval arithmetic,
//      made conservative by a rounding allowance: it only answers "yes" where `separable`'s
//      own quick test provably does.
//   2. Statistics of the 9 differences (once per pair, all cones): `separable`'s other quick
//      answers, evaluated on the same float64 numbers.
//      - h_k = p_u[i] - p_t[j], k = 3i + j (u's corners outer, t's inner): exactly
//        `separable(far = t, near = u)`'s differences in its loop order ("forward").
//        `separable(far = u, near = t)` ("reverse") sees -h in the transposed order (t's
//        corners outer); IEEE rounding is symmetric (-a + -b = -(a + b)), so its running
//        sums are the negated sums of h in transposed order: both orders are kept.
//      - In cone M the differences are g = M h, with `separable`'s expression; for an octant
//        M = diag(s) and g = s ⊙ h exactly (0·x only adds signed zeros, which no test tells
//        apart), so the 4 octant cones share h's statistics (maxima, minima, the two sums,
//        the 4 sums (s_x h_x + s_y h_y) + s_z h_z, an orthant bit mask).
//      - Maxima commute with the monotone rounding of /3: max(x/3) = (max x)/3.
//   3. `separable` itself for what neither decides (the clipping).
// The identity test (test/core/order-repair-fast.test.ts) compares the repair built on this
// against the frozen LP-per-call path on several meshes.

import { SEPARABLE_MARGIN as MARGIN, separableInCone } from './order-risk';

/** Answer codes per (cone, direction). */
const NOT_YET = 0, NO = 1, YES = 2, CLIP = 3;

// Octant bit b(σ): x > 0 -> 1, y > 0 -> 2, z > 0 -> 4. Masks of the octants with σ_i = +1.
const POSITIVE_X = 0b10101010, POSITIVE_Y = 0b11001100, POSITIVE_Z = 0b11110000;

/**
 * Exact `separable` answers for pairs of one mesh in the cones of a family: after `load(t, u)`,
 * `forward(c)` is `separable(far = t, near = u, cone c)` and `reverse(c)` is
 * `separable(far = u, near = t, cone c)`. One instance serves every pair (nothing allocated per pair).
 */
export class PairSeparability {
  /** Per triangle: min x, y, z, max x, y, z of its corners. */
  private readonly box: Float64Array;
  /** Per triangle and σ = (±1, ±1, -1): min and max of σ·p over its corners. */
  private readonly proj: Float64Array;
  private readonly slack: number;
  private readonly fwd: Uint8Array;
  private readonly rev: Uint8Array;
  /** Sign vector's octant bit of each diagonal cone, -1 for a general cone. */
  private readonly octantBit: Int8Array;
  private t = 0;
  private u = 0;
  // Box differences of the loaded pair: max and min over corner pairs of h_i, and the scale.
  private readonly hiBox = new Float64Array(3);
  private readonly loBox = new Float64Array(3);
  private boxScale = 0;
  /** Octants whose forward / reverse answer the boxes prove "yes". */
  private boxForward = 0;
  private boxReverse = 0;
  // The 9 differences and their statistics, computed on first need per pair.
  private diffsLoaded = false;
  private octantsDone = false;
  private readonly h = new Float64Array(27);
  private readonly nonzero = new Uint8Array(9);
  private m = 0;
  private mask = 0; // bit b(σ): some nonzero h in σ's closed orthant
  private readonly sumF = new Float64Array(3);
  private readonly sumT = new Float64Array(3);
  private readonly hMax = new Float64Array(3);
  private readonly hMin = new Float64Array(3);
  private scale = 0;
  /** Max and min over h of (σx hx + σy hy) + σz hz, for σ = (±1, ±1, -1), index b(σ). */
  private readonly dotMax = new Float64Array(4);
  private readonly dotMin = new Float64Array(4);
  private readonly g = new Float64Array(27);
  private readonly gNonzero = new Uint8Array(9);
  private readonly up = new Float64Array(3);
  private readonly dn = new Float64Array(3);
  private readonly rowSlack = new Float64Array(3);

  /**
   * `cones[c]` is the row-major G^-1 of cone c (order-risk.ts), `signs[c]` its sign vector when
   * it is diag(s) (an octant), else null.
   */
  constructor(
    private readonly p: Float32Array, private readonly ix: Uint32Array,
    private readonly cones: readonly Float64Array[], signs: readonly (readonly [number, number, number] | null)[],
  ) {
    const T = ix.length / 3;
    this.box = new Float64Array(T * 6);
    for (let t = 0; t < T; t++) {
      for (let k = 0; k < 3; k++) {
        const a = p[ix[t * 3] * 3 + k], b = p[ix[t * 3 + 1] * 3 + k], c = p[ix[t * 3 + 2] * 3 + k];
        this.box[t * 6 + k] = Math.min(a, b, c);
        this.box[t * 6 + 3 + k] = Math.max(a, b, c);
      }
    }
    // σ·p over the corners for σ = (±1, ±1, -1) (index b(σ)), as min, max: the centre test's
    // intervals. Rounding is covered by `slack` (below), not replicated.
    this.proj = new Float64Array(T * 8);
    let L = 0;
    for (let t = 0; t < T; t++) {
      for (let q = 0; q < 4; q++) {
        const sx = q & 1 ? 1 : -1, sy = q & 2 ? 1 : -1;
        let lo = Infinity, hi = -Infinity;
        for (let k = 0; k < 3; k++) {
          const v = ix[t * 3 + k] * 3, d = (sx * p[v] + sy * p[v + 1]) - p[v + 2];
          if (d < lo) lo = d;
          if (d > hi) hi = d;
        }
        this.proj[t * 8 + q * 2] = lo; this.proj[t * 8 + q * 2 + 1] = hi;
      }
      for (let k = 0; k < 3; k++) {
        const v = ix[t * 3 + k] * 3;
        L = Math.max(L, Math.abs(p[v]) + Math.abs(p[v + 1]) + Math.abs(p[v + 2]));
      }
    }
    // Every rounding in `separable`'s centre sum and in the intervals is below 2^-50 of the
    // corners' L1 magnitude; 1e-13 of it is a safe allowance.
    this.slack = 1e-13 * L;
    this.fwd = new Uint8Array(cones.length);
    this.rev = new Uint8Array(cones.length);
    this.octantBit = Int8Array.from(signs, (s) => (s ? (s[0] > 0 ? 1 : 0) | (s[1] > 0 ? 2 : 0) | (s[2] > 0 ? 4 : 0) : -1));
  }

  /** Loads the pair (t, u): box differences now, everything else when asked. */
  load(t: number, u: number): void {
    this.t = t; this.u = u;
    // A loop, not fill(): for 4-18 cones the builtin's call costs more than the stores.
    const fwd = this.fwd, rev = this.rev;
    for (let c = 0; c < fwd.length; c++) { fwd[c] = NOT_YET; rev[c] = NOT_YET; }
    this.diffsLoaded = false;
    this.octantsDone = false;
    const box = this.box, bt = t * 6, bu = u * 6, hi = this.hiBox, lo = this.loBox;
    let scale = 0;
    for (let i = 0; i < 3; i++) {
      const h1 = box[bu + 3 + i] - box[bt + i], h0 = box[bu + i] - box[bt + 3 + i];
      hi[i] = h1; lo[i] = h0;
      const a = Math.abs(h1), b = Math.abs(h0);
      if (a > scale) scale = a;
      if (b > scale) scale = b;
    }
    this.boxScale = scale;
    const margin = MARGIN * scale;
    // u entirely below t on axis i (by the margin): forward "yes" where s_i = +1, reverse where s_i = -1.
    const bx = hi[0] < -margin, by = hi[1] < -margin, bz = hi[2] < -margin;
    const ax = lo[0] > margin, ay = lo[1] > margin, az = lo[2] > margin;
    this.boxForward = (bx ? POSITIVE_X : 0) | (ax ? ~POSITIVE_X : 0) | (by ? POSITIVE_Y : 0) | (ay ? ~POSITIVE_Y : 0)
      | (bz ? POSITIVE_Z : 0) | (az ? ~POSITIVE_Z : 0);
    this.boxReverse = (ax ? POSITIVE_X : 0) | (bx ? ~POSITIVE_X : 0) | (ay ? POSITIVE_Y : 0) | (by ? ~POSITIVE_Y : 0)
      | (az ? POSITIVE_Z : 0) | (bz ? ~POSITIVE_Z : 0);
  }

  /** separable(far = t, near = u) in cone c, exactly. */
  forward(c: number): boolean {
    let a = this.fwd[c];
    if (a === NOT_YET) {
      if (this.boxSays(c, true)) a = YES;
      else { this.statistics(c, true); a = this.fwd[c]; }
    }
    if (a === CLIP) a = separableInCone(this.p, this.ix, this.t, this.u, this.cones[c]) ? YES : NO;
    this.fwd[c] = a;
    return a === YES;
  }

  /** separable(far = u, near = t) in cone c, exactly. */
  reverse(c: number): boolean {
    let a = this.rev[c];
    if (a === NOT_YET) {
      if (this.boxSays(c, false)) a = YES;
      else { this.statistics(c, false); a = this.rev[c]; }
    }
    if (a === CLIP) a = separableInCone(this.p, this.ix, this.u, this.t, this.cones[c]) ? YES : NO;
    this.rev[c] = a;
    return a === YES;
  }

  /** Whether the box test proves "yes" for cone c in one direction (see the header, 1). */
  private boxSays(c: number, forward: boolean): boolean {
    const b = this.octantBit[c];
    if (b >= 0) {
      if ((((forward ? this.boxForward : this.boxReverse) >> b) & 1) === 1) return true;
      if (b & 4) return false; // intervals are kept for σ_z = -1 only (the octant pairs' keys)
      // `separable`'s centre test: max_k s·h_k = max_u s·p - min_t s·p, up to rounding that
      // `slack` covers (reverse: min_k s·h_k > 3 margin); the margin's scale is the boxes'.
      const P = this.proj, pt = this.t * 8 + (b & 3) * 2, pu = this.u * 8 + (b & 3) * 2;
      const margin3 = 3 * MARGIN * this.boxScale * (1 + 1e-9);
      return forward ? P[pu + 1] - P[pt] + this.slack < -margin3 : P[pu] - P[pt + 1] - this.slack > margin3;
    }
    // General cone: g_r = Σ_j M_rj h_j over the box of h. `separable`'s scale is at most the
    // largest |bound| (S below) and its computed g_r lies within `slack` of the exact value.
    const M = this.cones[c], hi = this.hiBox, lo = this.loBox;
    let S = 0;
    const up = this.up, dn = this.dn, slack = this.rowSlack;
    for (let r = 0; r < 3; r++) {
      let U = 0, L = 0, w = 0;
      for (let j = 0; j < 3; j++) {
        const m = M[r * 3 + j], x = m * hi[j], y = m * lo[j];
        U += x > y ? x : y; L += x > y ? y : x;
        w += Math.abs(m);
      }
      up[r] = U; dn[r] = L; slack[r] = 1e-13 * w * this.boxScale;
      S = Math.max(S, Math.abs(U), Math.abs(L));
    }
    const margin = MARGIN * S * (1 + 1e-9);
    for (let r = 0; r < 3; r++) {
      if (forward ? up[r] + slack[r] < -margin : dn[r] - slack[r] > margin) return true;
    }
    return false;
  }

  /** The 9 corner differences of the loaded pair (shared corners: zero, left out). */
  private loadDiffs(): void {
    this.diffsLoaded = true;
    const { p, ix, t, u, h, nonzero } = this;
    let m = 0, mask = 0, fx = 0, fy = 0, fz = 0;
    for (let i = 0; i < 3; i++) {
      const n = ix[u * 3 + i] * 3;
      for (let j = 0; j < 3; j++) {
        const f = ix[t * 3 + j] * 3, k = i * 3 + j;
        const hx = p[n] - p[f], hy = p[n + 1] - p[f + 1], hz = p[n + 2] - p[f + 2];
        h[k * 3] = hx; h[k * 3 + 1] = hy; h[k * 3 + 2] = hz;
        if (hx === 0 && hy === 0 && hz === 0) { nonzero[k] = 0; continue; }
        nonzero[k] = 1;
        m++;
        // Orthants σ with σ_i h_i >= 0 on every axis (0 allows both signs).
        const bx = hx > 0 ? POSITIVE_X : hx < 0 ? ~POSITIVE_X & 0xff : 0xff;
        const by = hy > 0 ? POSITIVE_Y : hy < 0 ? ~POSITIVE_Y & 0xff : 0xff;
        const bz = hz > 0 ? POSITIVE_Z : hz < 0 ? ~POSITIVE_Z & 0xff : 0xff;
        mask |= bx & by & bz;
        fx += hx; fy += hy; fz += hz;
      }
    }
    // Transposed order (t's corners outer): k = 3i + j visited j outer, i inner.
    let tx = 0, ty = 0, tz = 0;
    for (let j = 0; j < 3; j++) {
      for (let i = 0; i < 3; i++) {
        const k = i * 3 + j;
        if (!nonzero[k]) continue;
        tx += h[k * 3]; ty += h[k * 3 + 1]; tz += h[k * 3 + 2];
      }
    }
    this.m = m; this.mask = mask;
    this.sumF[0] = fx; this.sumF[1] = fy; this.sumF[2] = fz;
    this.sumT[0] = tx; this.sumT[1] = ty; this.sumT[2] = tz;
  }

  /** `separable`'s quick answers for cone c, both directions: NO, YES or CLIP (header, 2). */
  private statistics(c: number, forward: boolean): void {
    if (!this.diffsLoaded) this.loadDiffs();
    if (this.m === 0) { this.settle(c, YES, YES); return; } // all corners equal: no plane to clip by
    const b = this.octantBit[c];
    if (b >= 0) {
      // `separable`'s "no" tests first (a corner difference or the mean in the orthant):
      // most pairs the boxes did not decide end here, before the maxima.
      const sx = b & 1 ? 1 : -1, sy = b & 2 ? 1 : -1, sz = b & 4 ? 1 : -1, sumF = this.sumF, sumT = this.sumT;
      const noF = (this.mask & (1 << b)) !== 0 || (sx * sumF[0] >= 0 && sy * sumF[1] >= 0 && sz * sumF[2] >= 0);
      const noR = (this.mask & (1 << (7 - b))) !== 0 || (sx * sumT[0] <= 0 && sy * sumT[1] <= 0 && sz * sumT[2] <= 0);
      if (noF) this.settle(c, NO, NOT_YET);
      if (noR) this.settle(c, NOT_YET, NO);
      if (noF && noR) return;
      if (forward ? noF : noR) return; // the direction asked is decided; the other may never be asked
      if (!this.octantsDone) this.octantStatistics();
      this.decideOctant(c, b);
    } else {
      this.decideGeneral(c);
    }
  }

  /** Sets the answers not known yet (a known one is the same: every test here is exact). */
  private settle(c: number, f: number, r: number): void {
    if (this.fwd[c] === NOT_YET) this.fwd[c] = f;
    if (this.rev[c] === NOT_YET) this.rev[c] = r;
  }

  private octantStatistics(): void {
    this.octantsDone = true;
    const h = this.h, nz = this.nonzero;
    let scale = 0;
    let xM = -Infinity, yM = -Infinity, zM = -Infinity, xm = Infinity, ym = Infinity, zm = Infinity;
    let d0M = -Infinity, d1M = -Infinity, d2M = -Infinity, d3M = -Infinity;
    let d0m = Infinity, d1m = Infinity, d2m = Infinity, d3m = Infinity;
    for (let k = 0; k < 9; k++) {
      if (!nz[k]) continue;
      const hx = h[k * 3], hy = h[k * 3 + 1], hz = h[k * 3 + 2];
      if (hx > xM) xM = hx;
      if (hx < xm) xm = hx;
      if (hy > yM) yM = hy;
      if (hy < ym) ym = hy;
      if (hz > zM) zM = hz;
      if (hz < zm) zm = hz;
      const ax = Math.abs(hx), ay = Math.abs(hy), az = Math.abs(hz);
      if (ax > scale) scale = ax;
      if (ay > scale) scale = ay;
      if (az > scale) scale = az;
      // σ = (-1,-1,-1), (1,-1,-1), (-1,1,-1), (1,1,-1): `separable`'s gx + gy + gz with g = σ ⊙ h.
      const d0 = (-hx + -hy) + -hz, d1 = (hx + -hy) + -hz, d2 = (-hx + hy) + -hz, d3 = (hx + hy) + -hz;
      if (d0 > d0M) d0M = d0;
      if (d0 < d0m) d0m = d0;
      if (d1 > d1M) d1M = d1;
      if (d1 < d1m) d1m = d1;
      if (d2 > d2M) d2M = d2;
      if (d2 < d2m) d2m = d2;
      if (d3 > d3M) d3M = d3;
      if (d3 < d3m) d3m = d3;
    }
    this.scale = scale;
    this.hMax[0] = xM; this.hMax[1] = yM; this.hMax[2] = zM;
    this.hMin[0] = xm; this.hMin[1] = ym; this.hMin[2] = zm;
    this.dotMax[0] = d0M; this.dotMax[1] = d1M; this.dotMax[2] = d2M; this.dotMax[3] = d3M;
    this.dotMin[0] = d0m; this.dotMin[1] = d1m; this.dotMin[2] = d2m; this.dotMin[3] = d3m;
  }

  /** `separable`'s tests in order, for g = s ⊙ h (forward) and -g (reverse), s = octant b. */
  private decideOctant(c: number, b: number): void {
    const margin = MARGIN * this.scale;
    const { sumF, sumT, hMax, hMin } = this;
    const sx = b & 1 ? 1 : -1, sy = b & 2 ? 1 : -1, sz = b & 4 ? 1 : -1;
    // max g_i = max h_i (s_i = 1) or -min h_i (s_i = -1); min g_i likewise.
    const gxM = sx > 0 ? hMax[0] : -hMin[0], gyM = sy > 0 ? hMax[1] : -hMin[1], gzM = sz > 0 ? hMax[2] : -hMin[2];
    const gxm = sx > 0 ? hMin[0] : -hMax[0], gym = sy > 0 ? hMin[1] : -hMax[1], gzm = sz > 0 ? hMin[2] : -hMax[2];
    // gx + gy + gz over σ = s: s_z = -1 indexes dotMax directly; s_z = +1 is the negation of -s's.
    const sumMax = sz < 0 ? this.dotMax[b & 3] : -this.dotMin[(~b) & 3];
    const sumMin = sz < 0 ? this.dotMin[b & 3] : -this.dotMax[(~b) & 3];
    let f: number, r: number;
    if (this.mask & (1 << b)) f = NO;
    else if (sx * sumF[0] >= 0 && sy * sumF[1] >= 0 && sz * sumF[2] >= 0) f = NO;
    else if (gxM < -margin || gyM < -margin || gzM < -margin || sumMax / 3 < -margin) f = YES;
    else f = CLIP;
    if (this.mask & (1 << (7 - b))) r = NO;
    else if (sx * sumT[0] <= 0 && sy * sumT[1] <= 0 && sz * sumT[2] <= 0) r = NO;
    else if (gxm > margin || gym > margin || gzm > margin || sumMin / 3 > margin) r = YES;
    else r = CLIP;
    this.settle(c, f, r);
  }

  /** The same for a general cone M: g = M h with `separable`'s expression (reverse: -g). */
  private decideGeneral(c: number): void {
    const M = this.cones[c], h = this.h, g = this.g, gnz = this.gNonzero;
    let m = 0, anyPos = false, anyNeg = false, scale = 0;
    let fx = 0, fy = 0, fz = 0;
    let xM = -Infinity, yM = -Infinity, zM = -Infinity, xm = Infinity, ym = Infinity, zm = Infinity, sM = -Infinity, sm = Infinity;
    for (let k = 0; k < 9; k++) {
      const hx = h[k * 3], hy = h[k * 3 + 1], hz = h[k * 3 + 2];
      const gx = M[0] * hx + M[1] * hy + M[2] * hz, gy = M[3] * hx + M[4] * hy + M[5] * hz, gz = M[6] * hx + M[7] * hy + M[8] * hz;
      if (gx === 0 && gy === 0 && gz === 0) { gnz[k] = 0; continue; }
      gnz[k] = 1;
      g[k * 3] = gx; g[k * 3 + 1] = gy; g[k * 3 + 2] = gz;
      m++;
      if (gx >= 0 && gy >= 0 && gz >= 0) anyPos = true;
      if (gx <= 0 && gy <= 0 && gz <= 0) anyNeg = true;
      fx += gx; fy += gy; fz += gz;
      if (gx > xM) xM = gx;
      if (gx < xm) xm = gx;
      if (gy > yM) yM = gy;
      if (gy < ym) ym = gy;
      if (gz > zM) zM = gz;
      if (gz < zm) zm = gz;
      const sum = gx + gy + gz;
      if (sum > sM) sM = sum;
      if (sum < sm) sm = sum;
      const ax = Math.abs(gx), ay = Math.abs(gy), az = Math.abs(gz);
      if (ax > scale) scale = ax;
      if (ay > scale) scale = ay;
      if (az > scale) scale = az;
    }
    if (m === 0) { this.settle(c, YES, YES); return; }
    let tx = 0, ty = 0, tz = 0;
    for (let j = 0; j < 3; j++) {
      for (let i = 0; i < 3; i++) {
        const k = i * 3 + j;
        if (!gnz[k]) continue;
        tx += g[k * 3]; ty += g[k * 3 + 1]; tz += g[k * 3 + 2];
      }
    }
    const margin = MARGIN * scale;
    let f: number, r: number;
    if (anyPos) f = NO;
    else if (fx >= 0 && fy >= 0 && fz >= 0) f = NO;
    else if (xM < -margin || yM < -margin || zM < -margin || sM / 3 < -margin) f = YES;
    else f = CLIP;
    if (anyNeg) r = NO;
    else if (tx <= 0 && ty <= 0 && tz <= 0) r = NO;
    else if (xm > margin || ym > margin || zm > margin || sm / 3 > margin) r = YES;
    else r = CLIP;
    this.settle(c, f, r);
  }
}
