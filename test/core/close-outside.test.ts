// Issue 17, thin-shell's Test path: close pairs that only an outside order (a camera outside the
// box in a face or edge region) can draw wrong. The octant rule's factor leaves them whole; the
// outside tier (CloseLayerSettings.outsideFactor, src/core/split/close-layers.ts, its size ratio
// derived in order-risk.ts) splits them.
import { describe, expect, it } from 'vitest';
import { mat4 } from 'gl-matrix';
import { computeBounds, computeVertexNormals, type Mesh } from '../../src/core/mesh';
import { cameraForView } from '../../src/core/view';
import { outsideDirection } from '../../src/core/orders';
import { flagCloseLayers } from '../../src/core/split/close-layers';
import { OUTSIDE_CLOSE_SIZE_RATIO, OrderRisk } from '../../src/core/split/order-risk';
import { DEFAULT_CLOSE_LAYERS, prepareMesh, type CloseLayerSettings } from '../../src/core/split/index';
import type { Mat4, Vec3 } from '../../src/core/vec';
import { neutralDrawData, neutralFrame } from '../support/neutral-draw';

function mesh(positions: readonly number[], indices: readonly number[]): Mesh {
  const p = Float32Array.from(positions), ix = Uint32Array.from(indices);
  return { positions: p, normals: computeVertexNormals(p, ix), indices: ix, bounds: computeBounds(p) };
}

/**
 * Two horizontal squares (side 1, 2 triangles each) at z = 0 and z = gap, the upper one shifted
 * by `shift` in x and y so no corner lines up. Every octant ray has a fixed sign of d_z, so the
 * octants order the pair right for every camera (the plane z = const separates them, its normal
 * in every orthant's closure); a face or edge region of x or y has rays going up and down, so
 * its outside order cannot.
 */
function horizontalLayers(gap: number, shift: number): Mesh {
  const sq = (z: number, s: number): number[] => [s - 0.5, s - 0.5, z, s + 0.5, s - 0.5, z, s + 0.5, s + 0.5, z, s - 0.5, s + 0.5, z];
  // Two small triangles far above and below stretch the box in z, so that cameras above and
  // below the layers are still in an x or y face or edge region (outside the box in x or y
  // only), where the plan draws an outside order; they face no layer.
  const tip = (z: number): number[] => [0, 0, z, 0.05, 0, z, 0, 0.05, z];
  return mesh([...sq(0, 0), ...sq(gap, shift), ...tip(4), ...tip(-4)], [0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7, 8, 9, 10, 11, 12, 13]);
}

describe('CloseLayerSettings.outsideFactor: the outside orders\' own size/gap factor', () => {
  const factor = DEFAULT_CLOSE_LAYERS.factor, outsideFactor = factor / OUTSIDE_CLOSE_SIZE_RATIO;

  it('derives the ratio from the outside cones: sqrt 3, the edge regions\' (cosine 1/3) against the octants\' (1/sqrt 3)', () => {
    expect(OUTSIDE_CLOSE_SIZE_RATIO).toBeCloseTo(Math.sqrt(3), 12);
  });

  it('flags a pair at risk only in outside orders when it is closer than L / outsideFactor, not with the octant factor alone', () => {
    // Longest edge sqrt 2 (the diagonal), gap 0.45: L / gap = 3.1, between outsideFactor (2.31) and factor (4).
    const m = horizontalLayers(0.45, 0.13);
    const risk = new OrderRisk(m.positions, m.indices, { outside: true });
    const octantsOnly = new OrderRisk(m.positions, m.indices);
    // Lower triangle 0 against upper triangle 2 (they overlap in x, y).
    expect(octantsOnly.pairAtRisk(0, 2)).toBe(false);
    expect(risk.pairAtRiskOutside(0, 2)).toBe(true);
    const flag = (f?: number, riskOutside = false) => flagCloseLayers(m.positions, m.indices, factor, 0, 0.5, true, riskOutside, false, undefined, f).flagged;
    expect(flag()).toBe(0);
    expect(flag(undefined, true)).toBe(0);
    expect(flag(outsideFactor)).toBe(4);
    // Farther apart than L / outsideFactor: whole again.
    const far = horizontalLayers(0.7, 0.13);
    expect(flagCloseLayers(far.positions, far.indices, factor, 0, 0.5, true, false, false, undefined, outsideFactor).flagged).toBe(0);
    // Refused without the risk test (the tier is defined by it) or above the factor.
    expect(() => flagCloseLayers(m.positions, m.indices, factor, 0, 0.5, false, false, false, undefined, outsideFactor)).toThrow(/needs the risk test/);
    expect(() => flagCloseLayers(m.positions, m.indices, factor, 0, 0.5, true, false, false, undefined, 5)).toThrow(/outsideFactor 5/);
  });

  it('splits that pair and draws it right from outside cameras where toGap and riskOutside leave it whole', () => {
    // The pair of the test above (L / gap = 3.1). Cameras in x and y face and edge regions (the
    // tips keep them inside the z slab), above and below, steep enough that the layers (1 wide,
    // 0.45 apart) overlap on screen.
    const m = horizontalLayers(0.45, 0.13);
    const eyes: Vec3[] = [];
    for (const [x, y] of [[-5.5, 0.2], [0.1, 5.5], [5.5, 0.3], [-0.3, 5.5], [0.2, -5.5], [4, 4], [-4, 4]]) for (const z of [3.4, -3.3]) eyes.push([x, y, z]);
    const draw = (prepared: ReturnType<typeof prepareMesh> | null): number => {
      const d = neutralDrawData({ original: m, modelMatrix: mat4.create() as Mat4, prepared });
      let over2 = 0, notKeptOnce = 0;
      for (const eye of eyes) {
        expect(outsideDirection(m.bounds, eye)).toBeGreaterThanOrEqual(0);
        const r = neutralFrame([d], cameraForView({ kind: 'look', eye, target: [0.05, 0.05, 0.22] }, 1, 1), 256, 1);
        over2 += r.over2; notKeptOnce += r.notKeptOnce;
      }
      expect(notKeptOnce).toBe(0);
      return over2;
    };
    // (All four layer triangles are the median: a minimum below it lets the stage start.)
    const settings = { ...DEFAULT_CLOSE_LAYERS, minEdgeOfMedian: 0.5, rounds: 8, toGap: true };
    // The long-edge stage off (the tips make the squares "long"): the close stage alone decides.
    const prep = (closeLayers: CloseLayerSettings) => prepareMesh(m, { mode: 'all', longEdgeFactor: 1e9, closeLayers });
    const toGap = prep(settings), withOutside = prep({ ...settings, riskOutside: true }), tiered = prep({ ...settings, outsideFactor });
    expect(toGap.mesh.indices.length).toBe(m.indices.length);
    // riskOutside alone flags it only below L / factor: whole too. The tier splits it.
    expect(withOutside.mesh.indices.length).toBe(m.indices.length);
    expect(tiered.mesh.indices.length).toBeGreaterThan(m.indices.length);
    const none = draw(null), gap = draw(toGap), risk = draw(withOutside), out = draw(tiered);
    // Measured: none 138 wrong pixels over the 14 views, toGap and riskOutside the same (whole),
    // the outside tier 7 (10 triangles).
    expect(none).toBeGreaterThan(50);
    expect(gap).toBe(none);
    expect(risk).toBe(none);
    expect(out * 10).toBeLessThan(none);
  }, 60_000);
});
