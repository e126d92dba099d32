// Issue 17, the error left where layers are close: the diagnosis's classes of a misordered pair
// (test/support/misorder-class.ts) and the close-layer split refined to the gap on both layers
// (CloseLayerSettings.toGap, src/core/split/close-layers.ts).
import { describe, expect, it } from 'vitest';
import { mat4 } from 'gl-matrix';
import { computeBounds, computeVertexNormals, type Mesh } from '../../src/core/mesh';
import { cameraForView } from '../../src/core/view';
import { weldByPosition } from '../../src/core/split/bvh';
import { defaultCloseMinEdge, flagCloseLayers, splitCloseLayers } from '../../src/core/split/close-layers';
import { stressModel } from '../../src/core/scenes/stress';
import { edgeUseHistogram, describeHistogram } from '../support/edge-use';
import { DEFAULT_CLOSE_LAYERS, prepareMesh } from '../../src/core/split/index';
import { loadBuiltinModel } from '../../src/io/scenes';
import type { Mat4, Vec3 } from '../../src/core/vec';
import { misorderClass } from '../support/misorder-class';
import { neutralDrawData, neutralFrame } from '../support/neutral-draw';

function mesh(positions: readonly number[], indices: readonly number[]): Mesh {
  const p = Float32Array.from(positions), ix = Uint32Array.from(indices);
  return { positions: p, normals: computeVertexNormals(p, ix), indices: ix, bounds: computeBounds(p) };
}

/** Octant order o of neutral-draw.ts: sign bits x, y, z. Order 7 is s = (1, 1, 1). */
const PLUS = 7;

describe('the class of a misordered pair (the diagnosis)', () => {
  // Two triangles in the planes z = 0 (A, triangle 0) and z = 0.05 (B, triangle 1). In order
  // (1,1,1) every ray runs towards +z: it meets A first, so A is "near" and B "far" for every
  // camera of the order.
  const A = [0, 0, 0, 1, 0, 0, 0, 1, 0];
  it('definite: parallel layers whose key puts the nearer one first for every camera', () => {
    // B moved by -0.5 in x: its key x + y + z is below A's, so the order (larger key first)
    // draws A, the near one, first, although far-first is right for every camera.
    const m = mesh([...A, -0.5, 0, 0.05, 0.5, 0, 0.05, -0.5, 1, 0.05], [0, 1, 2, 3, 4, 5]);
    const canon = weldByPosition(m.positions);
    expect(misorderClass(m.positions, m.indices, canon, 0, 1, PLUS)).toEqual({ cls: 'definite', adjacent: false });
    // The same pair with the roles swapped: near-first right for every camera, so a pixel
    // that showed it the other way had a camera outside the order's cones.
    expect(misorderClass(m.positions, m.indices, canon, 1, 0, PLUS).cls).toBe('other');
  });

  it('ambiguous: close layers tilted so that cameras of one octant see them either way round', () => {
    // Both layers have normal (1, -1, 0)/sqrt 2: a ray (a, b, c) of octant (+,+,+) crosses them
    // towards +n when a > b and towards -n when a < b, so their order differs between cameras.
    const n = [Math.SQRT1_2, -Math.SQRT1_2, 0], g = 0.05;
    const tri = [0, 0, 0, 1, 1, 0, 0, 0, 1];
    const m = mesh([...tri, ...tri.map((x, i) => x + g * n[i % 3])], [0, 1, 2, 3, 4, 5]);
    const canon = weldByPosition(m.positions);
    expect(misorderClass(m.positions, m.indices, canon, 0, 1, PLUS).cls).toBe('ambiguous');
    expect(misorderClass(m.positions, m.indices, canon, 1, 0, PLUS).cls).toBe('ambiguous');
  });

  it('touching: crossing triangles; a pair sharing a corner is judged by its order and flagged adjacent', () => {
    const crossing = mesh([...A, 0.2, 0.2, -0.5, 0.2, 0.2, 0.5, 0.6, 0.3, 0], [0, 1, 2, 3, 4, 5]);
    expect(misorderClass(crossing.positions, crossing.indices, weldByPosition(crossing.positions), 0, 1, PLUS).cls).toBe('touching');
    // A folded pair along the edge (0,0,0)-(1,0,0): the second face rises to z = 1 at y = -1.
    const fold = mesh([...A, 0, 0, 0, 1, 0, 0, 0, -1, 1], [0, 1, 2, 3, 4, 5]);
    const r = misorderClass(fold.positions, fold.indices, weldByPosition(fold.positions), 0, 1, PLUS);
    expect(r.adjacent).toBe(true);
    expect(r.cls).not.toBe('touching');
  });

  it('refuses an order that does not exist', () => {
    const m = mesh([...A, ...A.map((x, i) => i % 3 === 2 ? x + 0.05 : x)], [0, 1, 2, 3, 4, 5]);
    expect(() => misorderClass(m.positions, m.indices, weldByPosition(m.positions), 0, 1, 26)).toThrow(/order 26: expected 0..25/);
  });
});

/**
 * Two parallel squares, `gap` apart along a generic normal: A coarse (2 triangles), B a k x k
 * grid (2k^2 triangles, shifted a little so no corner lines up). B sets the median longest edge,
 * so the default rule (coarser than the median) flags only A: the one-sided split.
 */
function closeLayers(gap: number, k: number): { mesh: Mesh; coarse: number } {
  const n = [0.3, -0.8, 0.52], l = Math.hypot(...n), N = n.map((x) => x / l);
  const u0 = [1, 0, 0].map((x, c) => x - N[0] * N[c]), ul = Math.hypot(...u0), U = u0.map((x) => x / ul);
  const V = [N[1] * U[2] - N[2] * U[1], N[2] * U[0] - N[0] * U[2], N[0] * U[1] - N[1] * U[0]];
  const pos: number[] = [], idx: number[] = [];
  const grid = (cells: number, off: number, shift: number): void => {
    const base = pos.length / 3;
    for (let j = 0; j <= cells; j++) for (let i = 0; i <= cells; i++) {
      const a = i / cells - 0.5 + shift, b = j / cells - 0.5 + shift;
      for (let c = 0; c < 3; c++) pos.push(a * U[c] + b * V[c] + off * N[c]);
    }
    for (let j = 0; j < cells; j++) for (let i = 0; i < cells; i++) {
      const q = base + j * (cells + 1) + i;
      idx.push(q, q + 1, q + cells + 2, q, q + cells + 2, q + cells + 1);
    }
  };
  grid(1, 0, 0);
  grid(k, gap, 0.03);
  return { mesh: mesh(pos, idx), coarse: 2 };
}

describe('CloseLayerSettings.toGap: both layers of a close pair refined to the gap', () => {
  it('splits both layers until no close pair at risk is left, and draws them right where the one-sided split did not', () => {
    const { mesh: m, coarse } = closeLayers(0.02, 8);
    const eyes: Vec3[] = [[0.9, 1.7, 1.3], [-1.2, 1.5, 0.8], [1.5, 1.1, -0.6], [0.4, 2, 0.2], [-0.5, -1.6, -1.1], [1.6, -0.9, 0.9]];
    const draw = (prepared: ReturnType<typeof prepareMesh> | null): number => {
      const d = neutralDrawData({ original: m, modelMatrix: mat4.create() as Mat4, prepared });
      let over2 = 0, notKeptOnce = 0;
      for (const eye of eyes) {
        const r = neutralFrame([d], cameraForView({ kind: 'look', eye, target: [0, 0, 0] }, 1, 1), 128, 1);
        over2 += r.over2; notKeptOnce += r.notKeptOnce;
      }
      expect(notKeptOnce).toBe(0);
      return over2;
    };
    // The one-sided rule (the default before toGap): one round, coarse triangles only.
    const fallback = prepareMesh(m, { mode: 'all', closeLayers: { ...DEFAULT_CLOSE_LAYERS, rounds: 1, toGap: false } });
    const toGap = prepareMesh(m, { mode: 'all', closeLayers: { ...DEFAULT_CLOSE_LAYERS, rounds: 12, toGap: true, maxGrowth: undefined } });
    // Pieces per layer: the default bisects only the coarse layer; toGap both.
    const pieces = (p: ReturnType<typeof prepareMesh>, coarseLayer: boolean): number => {
      let c = 0;
      for (const s of p.source) if ((s < coarse) === coarseLayer) c++;
      return c;
    };
    const fineIn = m.indices.length / 3 - coarse;
    expect(pieces(fallback, true)).toBeGreaterThan(coarse);
    expect(pieces(fallback, false)).toBe(fineIn);
    expect(pieces(toGap, true)).toBeGreaterThan(pieces(fallback, true));
    expect(pieces(toGap, false)).toBeGreaterThan(fineIn);
    // To the gap: no pair left that the rule (factor 4, any size, at risk) would still flag.
    const out = toGap.mesh;
    expect(flagCloseLayers(out.positions, out.indices, DEFAULT_CLOSE_LAYERS.factor, 0, DEFAULT_CLOSE_LAYERS.minFacing, true).flagged).toBe(0);
    expect(flagCloseLayers(fallback.mesh.positions, fallback.mesh.indices, DEFAULT_CLOSE_LAYERS.factor, 0, DEFAULT_CLOSE_LAYERS.minFacing, true).flagged).toBeGreaterThan(0);
    // Drawn (CPU twin of raster-neutral octosort, 6 views): none and the one-sided split leave
    // many pixels wrong, the split to the gap a small fraction of them.
    const none = draw(null), one = draw(fallback), gap = draw(toGap);
    expect(one).toBeGreaterThan(0);
    expect(none).toBeGreaterThan(one);
    expect(gap * 10).toBeLessThan(one);
  }, 60_000);

  it('keeps a closed mesh closed (thin shell, two rounds: every edge used exactly twice, by position)', () => {
    const m = stressModel('thin-shell', 1).mesh;
    const r = splitCloseLayers(m.positions, m.normals, m.indices, {
      factor: DEFAULT_CLOSE_LAYERS.factor, minEdge: defaultCloseMinEdge(m.positions, m.indices), maxRounds: 2,
      minFacing: DEFAULT_CLOSE_LAYERS.minFacing, onlyAtRisk: true, toGap: true,
    });
    // The second round reached below the median (the region), so more than one round's worth was split.
    const once = splitCloseLayers(m.positions, m.normals, m.indices, {
      factor: DEFAULT_CLOSE_LAYERS.factor, minEdge: defaultCloseMinEdge(m.positions, m.indices), maxRounds: 2,
      minFacing: DEFAULT_CLOSE_LAYERS.minFacing, onlyAtRisk: true,
    });
    expect(r.rounds).toBe(2);
    expect(r.indices.length).toBeGreaterThan(once.indices.length);
    const h = edgeUseHistogram({ ...m, positions: r.positions, normals: r.normals, indices: r.indices });
    expect([...h.keys()], describeHistogram(h)).toEqual([2]);
  }, 60_000);

  it('leaves meshes that need no split (nearly) whole: growth below 1.01x on the sphere and the bunny', async () => {
    for (const name of ['sphere', 'bunny']) {
      const m = (await loadBuiltinModel(name)).mesh;
      const r = prepareMesh(m, { mode: 'all', closeLayers: { ...DEFAULT_CLOSE_LAYERS, rounds: 3, toGap: true, maxGrowth: undefined } });
      expect(r.mesh.indices.length / m.indices.length).toBeLessThan(1.01);
    }
  }, 60_000);

  it('maxGrowth: past the budget the close stage is the one-sided rule, exactly; within it toGap', () => {
    // stress:boxes (two interpenetrating boxes): pieces along the cut line touch, so toGap
    // refines them every round (37.6x); the default budget (4x) sends it back to one round of
    // the one-sided rule.
    const m = stressModel('boxes', 1).mesh;
    const oneSided = prepareMesh(m, { mode: 'all', closeLayers: { factor: 4, rounds: 1, minEdgeOfMedian: 1, minFacing: 0.5 } });
    const byDefault = prepareMesh(m, { mode: 'all' });
    expect(byDefault.report.closeOverBudget).toBe(true);
    expect(oneSided.report.closeOverBudget).toBe(false);
    expect(Array.from(byDefault.mesh.indices)).toEqual(Array.from(oneSided.mesh.indices));
    expect(Array.from(byDefault.mesh.positions)).toEqual(Array.from(oneSided.mesh.positions));
    expect(Array.from(byDefault.source)).toEqual(Array.from(oneSided.source));
    const unbounded = prepareMesh(m, { mode: 'all', closeLayers: { ...DEFAULT_CLOSE_LAYERS, maxGrowth: undefined } });
    expect(unbounded.report.closeOverBudget).toBe(false);
    expect(unbounded.report.trianglesOut).toBeGreaterThan(4 * unbounded.report.trianglesIn);
    const roomy = prepareMesh(m, { mode: 'all', closeLayers: { ...DEFAULT_CLOSE_LAYERS, maxGrowth: 100 } });
    expect(roomy.report.closeOverBudget).toBe(false);
    expect(roomy.report.trianglesOut).toBe(unbounded.report.trianglesOut);
    // Within the budget the default is toGap's result: the thin shell.
    const shell = stressModel('thin-shell', 1).mesh;
    const shellDefault = prepareMesh(shell, { mode: 'all' });
    expect(shellDefault.report.closeOverBudget).toBe(false);
    expect(shellDefault.report.trianglesOut).toBeLessThanOrEqual(4 * shellDefault.report.trianglesIn);
    expect(shellDefault.report.trianglesOut).toBe(prepareMesh(shell, { mode: 'all', closeLayers: { ...DEFAULT_CLOSE_LAYERS, maxGrowth: undefined } }).report.trianglesOut);
    expect(() => prepareMesh(m, { mode: 'all', closeLayers: { ...DEFAULT_CLOSE_LAYERS, maxGrowth: 0.5 } })).toThrow(/maxGrowth must be a number >= 1/);
  }, 60_000);
});
