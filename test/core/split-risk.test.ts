// Split only where the fixed orders can be wrong (src/core/split/order-risk.ts): the risk
// test against brute force, and its effect on the close-layer split, checked by drawing the
// fixed order with the CPU reference.
import { describe, expect, it } from 'vitest';
import { mat4 } from 'gl-matrix';
import { orbitCamera } from '../../src/core/camera';
import { compareImages } from '../../src/core/metrics';
import { computeBounds, computeVertexNormals, type Mesh } from '../../src/core/mesh';
import { buildFixedOrders, octantOf, octantSign } from '../../src/core/orders';
import { renderInOrder, renderReference } from '../../src/core/reference/render';
import { generateBuiltin } from '../../src/core/scenes/builtins';
import { seededRandom, stressModel } from '../../src/core/scenes/stress';
import { OrderRisk } from '../../src/core/split/order-risk';
import { prepareMesh } from '../../src/core/split/index';

function mesh(positions: number[]): Mesh {
  const p = Float32Array.from(positions);
  const i = Uint32Array.from(Array.from({ length: p.length / 3 }, (_, k) => k));
  return { positions: p, normals: computeVertexNormals(p, i), indices: i, bounds: computeBounds(p) };
}

/** Brute force: is there a sampled point pair with F drawn first by order s but in front of N along a ray of octant s? */
function sampledWrong(p: Float32Array, n: number): boolean {
  const pts = (t: number): number[][] => {
    const out: number[][] = [];
    for (let i = 0; i <= n; i++) for (let j = 0; i + j <= n; j++) {
      const a = i / n, b = j / n, c = 1 - a - b;
      out.push([0, 1, 2].map((k) => a * p[t * 9 + k] + b * p[t * 9 + 3 + k] + c * p[t * 9 + 6 + k]));
    }
    return out;
  };
  const P = [pts(0), pts(1)];
  const cen = [0, 1].map((t) => [0, 1, 2].map((k) => Math.fround((p[t * 9 + k] + p[t * 9 + 3 + k] + p[t * 9 + 6 + k]) / 3)));
  for (let o = 0; o < 8; o++) {
    const s = octantSign(o);
    const key = cen.map((c) => Math.fround(s[0] * c[0] + s[1] * c[1] + s[2] * c[2]));
    const firsts = key[0] > key[1] ? [0] : key[1] > key[0] ? [1] : [0, 1];
    for (const f of firsts) {
      for (const a of P[f]) for (const b of P[1 - f]) {
        // b - a strictly inside the orthant: a ray of octant s meets F (at a) before N (at b).
        if (s[0] * (b[0] - a[0]) > 0 && s[1] * (b[1] - a[1]) > 0 && s[2] * (b[2] - a[2]) > 0) return true;
      }
    }
  }
  return false;
}

describe('order risk of a triangle pair', () => {
  it('is never "safe" where sampling finds a wrong ray, and rarely "at risk" where none exists', () => {
    const rand = seededRandom(7);
    let risky = 0, confirmed = 0, safe = 0;
    for (let i = 0; i < 300; i++) {
      // Two random triangles in a box, the second moved off by a random offset: every kind of
      // overlap, near and far, layered and crossing.
      const pos: number[] = [];
      const off = [rand() * 2 - 1, rand() * 2 - 1, rand() * 2 - 1].map((x) => x * rand() * 1.5);
      for (let t = 0; t < 2; t++) for (let v = 0; v < 3; v++) for (let k = 0; k < 3; k++) pos.push(rand() - 0.5 + (t ? off[k] : 0));
      const p = Float32Array.from(pos);
      const atRisk = new OrderRisk(p, Uint32Array.from([0, 1, 2, 3, 4, 5])).pairAtRisk(0, 1);
      const wrong = sampledWrong(p, 12);
      if (wrong) expect(atRisk, `pair ${i}: sampling found a wrong ray`).toBe(true);
      if (atRisk) { risky++; if (wrong) confirmed++; } else safe++;
    }
    expect(safe).toBeGreaterThan(30);
    expect(risky).toBeGreaterThan(30);
    // Exact up to sampling: a wrong ray the grid misses is a thin set near a boundary.
    expect(confirmed / risky).toBeGreaterThan(0.9);
  });
});

// One big triangle over another, `gap` apart along y, the upper one moved by `shift` along x.
function layers(shift: number, gap: number): Mesh {
  const tri = (x: number, y: number): number[] => [-1 + x, y, -0.8, 1 + x, y, -0.8, x, y, 1];
  return mesh([...tri(0, 0), ...tri(shift, gap)]);
}

/**
 * Pixels over 2/255 between the exact reference and the fixed order, summed over cameras
 * from every corner region (each sees the whole mesh in one octant, so octosort draws that
 * one order), alpha 0.5. The truth is the same mesh: this is ordering error only.
 */
function fixedOrderError(m: Mesh): number {
  const orders = buildFixedOrders(m);
  const T = m.indices.length / 3, b = m.bounds;
  let sum = 0, cameras = 0;
  for (let yaw = 15; yaw < 360; yaw += 30) {
    for (const pitch of [-50, -35, -20, 20, 35, 50]) {
      const cam = orbitCamera({ yaw, pitch, distance: 3.5 }, 1, 2);
      const o = octantOf([0, 0, 0], cam.eye);
      let one = true;
      for (let i = 0; i < 8; i++) one &&= octantOf([i & 1 ? b.max[0] : b.min[0], i & 2 ? b.max[1] : b.min[1], i & 4 ? b.max[2] : b.min[2]], cam.eye) === o;
      if (!one) continue;
      cameras++;
      const input = { objects: [{ model: { mesh: m }, modelMatrix: mat4.create() as Float32Array }], view: cam.view, projection: cam.projection, width: 96, height: 96, alpha: 0.5, background: [0, 0, 0] as [number, number, number] };
      const e = compareImages(renderReference(input), renderInOrder({ ...input, order: { indices: [orders.indices.subarray(o * 3 * T, (o + 1) * 3 * T)] } }));
      sum += Math.round((e.pctOver2 * e.pixels) / 100);
    }
  }
  expect(cameras).toBeGreaterThan(20);
  return sum;
}

const CLOSE = { factor: 4, rounds: 8, minEdgeOfMedian: 0, minFacing: 0.5 };

describe('the close-layer split only where the key can be wrong', () => {
  it('leaves whole a pair of layers that the key orders right for every camera (the old rule split it and made it worse)', () => {
    const m = layers(0, 0.1);
    expect(new OrderRisk(m.positions, m.indices).pairAtRisk(0, 1)).toBe(false);
    expect(fixedOrderError(m)).toBe(0);
    const kept = prepareMesh(m, { mode: 'all', closeLayers: CLOSE });
    expect(kept.mesh).toBe(m);
    expect(kept.report.closeSafePairs).toBeGreaterThan(0);
    // The unconditional rule bisects it (size 2 over gap 0.1), and after the library's one
    // round (DEFAULT_CLOSE_LAYERS) the pieces are misordered.
    const old = prepareMesh(m, { mode: 'all', closeLayers: { ...CLOSE, rounds: 1 }, splitOnlyAtRisk: false });
    expect(old.report.trianglesOut).toBeGreaterThan(2);
    expect(fixedOrderError(old.mesh)).toBeGreaterThan(0);
  });

  it('splits a pair it orders wrong, and the split pair is then drawn right', () => {
    const m = layers(0.5, 0.1);
    expect(new OrderRisk(m.positions, m.indices).pairAtRisk(0, 1)).toBe(true);
    const before = fixedOrderError(m);
    expect(before).toBeGreaterThan(500);
    const { mesh: split, report } = prepareMesh(m, { mode: 'all', closeLayers: CLOSE });
    expect(report.closeSplit).toBe(2);
    expect(report.trianglesOut).toBeGreaterThan(2);
    expect(fixedOrderError(split)).toBe(0);
  });
});

describe('the long-edge split only where a partner is at risk', () => {
  /** A 10x10-cell grid on z = 0 over [0, 1]^2 (the median edge is 0.1) plus one long triangle. */
  function gridWith(long: number[]): Mesh {
    const pos: number[] = [];
    for (let j = 0; j < 10; j++) for (let i = 0; i < 10; i++) {
      const x = i / 10, y = j / 10, h = 0.1;
      pos.push(x, y, 0, x + h, y, 0, x + h, y + h, 0, x, y, 0, x + h, y + h, 0, x, y + h, 0);
    }
    return mesh([...pos, ...long]);
  }

  it('leaves a long triangle with nothing near it whole', () => {
    const m = gridWith([5, 0, 0, 8, 0.05, 0, 5, 0.1, 0.3]);
    const r = prepareMesh(m, { mode: 'long' });
    expect(r.report.longKeptWhole).toBe(1);
    expect(r.mesh).toBe(m);
    expect(prepareMesh(m, { mode: 'long', splitOnlyAtRisk: false }).report.longSplit).toBe(1);
  });

  it('splits a long triangle lying just over the grid (pairs at risk), down to the limit', () => {
    const m = gridWith([-0.5, 0.45, 0.05, 1.5, 0.5, 0.08, -0.5, 0.55, 0.05]);
    const r = prepareMesh(m, { mode: 'long' });
    expect(r.report.longKeptWhole).toBe(0);
    expect(r.report.longSplit).toBeGreaterThanOrEqual(1);
    expect(r.report.longRemaining).toBe(0);
  });
});

describe('growth where nothing needs a split', () => {
  it('the risk rule never adds more triangles than the unconditional rules (stress meshes)', () => {
    // The small kinds (the others are measured in docs/notes/issue-17.md): layers, cuts, strips.
    for (const kind of ['stacked-layers', 'boxes', 'folded-sheet', 'cad-strips', 'non-manifold'] as const) {
      const m = stressModel(kind, 1).mesh;
      const risk = prepareMesh(m, { mode: 'all' }).report;
      const old = prepareMesh(m, { mode: 'all', splitOnlyAtRisk: false }).report;
      console.log(`[split-risk] ${kind}: ${risk.trianglesIn} -> ${risk.trianglesOut} (unconditional ${old.trianglesOut}), ` +
        `${risk.longKeptWhole} long kept whole, ${risk.closeSafePairs} close pairs safe`);
      expect(risk.trianglesOut, kind).toBeLessThanOrEqual(old.trianglesOut);
    }
  });

  it('sphere and bunny: prepare=all adds under 1%', () => {
    for (const name of ['sphere', 'bunny']) {
      const r = prepareMesh(generateBuiltin(name).mesh, { mode: 'all' }).report;
      expect(r.trianglesOut / r.trianglesIn, name).toBeLessThan(1.01);
    }
  });
});
