import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { prepareModel, type Mesh } from '../../src/core/mesh';
import { repairOctantKeys, repairOutsideKeys, type RepairedOctantKeys } from '../../src/core/order-repair';
import { generateBuiltin } from '../../src/core/scenes/builtins';
import { stressModel, type StressKind } from '../../src/core/scenes/stress';
import { OCTANT_PAIR_CONES, OUTSIDE_PAIR_CONES, separableInCone } from '../../src/core/split/order-risk';
import { PairSeparability } from '../../src/core/split/pair-separability';
import { triangleCentroids } from '../../src/core/sort/triangle-keys';
import { referenceRepairOctantKeys, referenceRepairOutsideKeys } from '../support/order-repair-reference';

// The fast order repair (PairSeparability's batched risk tests, the self-joined neighbour rows,
// the narrowed sweeps) must give exactly the keys of the repair as it was (the frozen copy in
// test/support/order-repair-reference.ts): bit for bit, every order pair, and the same report
// except `constraints`, which counts the constraint edges pass 2 happened to test (fewer now:
// only neighbours in the part of a sweep that can matter are tested).

function expectSameRepair(fast: RepairedOctantKeys, slow: RepairedOctantKeys, label: string): void {
  const a = new Uint32Array(fast.keys.buffer, fast.keys.byteOffset, fast.keys.length);
  const b = new Uint32Array(slow.keys.buffer, slow.keys.byteOffset, slow.keys.length);
  let differing = 0, firstAt = -1;
  for (let i = 0; i < a.length; i++) if (a[i] !== b[i]) { differing++; if (firstAt < 0) firstAt = i; }
  expect(differing, `${label}: keys differing (first at ${firstAt})`).toBe(0);
  expect({ ...fast.report, constraints: 0, neighbourEntries: 0 }, label).toEqual({ ...slow.report, constraints: 0, neighbourEntries: 0 });
}

/** Random stacked jittered triangles, some sharing corners (ties, coplanar and corner-neighbour cases). */
function randomLayers(seed: number, layers: number, gap: number, share: boolean): Mesh {
  let s = seed;
  const rnd = () => ((s = (s * 16807) % 2147483647) / 2147483647);
  const positions: number[] = [], indices: number[] = [];
  for (let l = 0; l < layers; l++) {
    for (let k = 0; k < 12; k++) {
      const cx = rnd() * 2 - 1, cy = rnd() * 2 - 1, cz = l * gap + (rnd() - 0.5) * gap * 0.5;
      const b = positions.length / 3;
      for (let v = 0; v < 3; v++) positions.push(cx + (rnd() - 0.5), cy + (rnd() - 0.5), cz + (rnd() - 0.5) * gap * 0.3);
      // Some triangles reuse a corner of the previous one (corner and edge neighbours).
      if (share && b >= 3 && rnd() < 0.4) indices.push(b - 1, b + 1, b + 2);
      else indices.push(b, b + 1, b + 2);
    }
  }
  return prepareModel('r', 'test', { positions, indices }, { keepUnits: true }).mesh;
}

describe('fast order repair', () => {
  it('answers exactly as separable for every cone and both directions (octant and outside cones)', () => {
    const mesh = stressModel('stacked-layers').mesh;
    const { positions: p, indices: ix } = mesh;
    const T = ix.length / 3;
    for (const [cones, signs] of [
      [OCTANT_PAIR_CONES.flatMap((c) => c.cones), OCTANT_PAIR_CONES.map((c) => c.sign)],
      [OUTSIDE_PAIR_CONES.flat(), OUTSIDE_PAIR_CONES.flat().map(() => null)],
    ] as const) {
      const ev = new PairSeparability(p, ix, cones, signs);
      let s = 11, yes = 0, no = 0;
      const rnd = () => ((s = (s * 16807) % 2147483647) / 2147483647);
      for (let n = 0; n < 1000; n++) {
        // Index neighbours: many share corners or lie close; some far apart.
        const t = Math.floor(rnd() * T), u = (t + 1 + Math.floor(rnd() * (n % 2 ? 20 : T - 1))) % T;
        ev.load(t, u);
        for (let c = 0; c < cones.length; c++) {
          // Ask in both orders of the two directions: the cached answers must not depend on it.
          const first = n % 3 === 0 ? ev.reverse(c) : ev.forward(c);
          const second = n % 3 === 0 ? ev.forward(c) : ev.reverse(c);
          const f = n % 3 === 0 ? second : first, r = n % 3 === 0 ? first : second;
          expect(f).toBe(separableInCone(p, ix, t, u, cones[c]));
          expect(r).toBe(separableInCone(p, ix, u, t, cones[c]));
          if (f) yes++; else no++;
        }
      }
      // Both answers really occur (so the comparison can fail both ways).
      expect(yes).toBeGreaterThan(100);
      expect(no).toBeGreaterThan(100);
    }
  });

  it('repairs the octant orders exactly as the reference path on stress meshes and the bunny', () => {
    const meshes: [string, Mesh][] = (['cad-strips', 'boxes', 'non-manifold'] as StressKind[]).map((k) => [k, stressModel(k).mesh]);
    meshes.push(['bunny', generateBuiltin('bunny').mesh]);
    for (const [name, mesh] of meshes) {
      const fast = repairOctantKeys(mesh.positions, mesh.indices);
      expect(fast.report.wrongUnderKey, name).toBeGreaterThan(0);
      expectSameRepair(fast, referenceRepairOctantKeys(mesh.positions, mesh.indices), `${name} (octant)`);
    }
  });

  it('gives the same keys when the neighbour rows come from a second walk of the self-join (no staging, or staging cut off)', () => {
    const mesh = stressModel('cad-strips').mesh;
    const slow = referenceRepairOctantKeys(mesh.positions, mesh.indices);
    const staged = repairOctantKeys(mesh.positions, mesh.indices);
    for (const rowStagingPairs of [0, 100]) {
      const fast = repairOctantKeys(mesh.positions, mesh.indices, { rowStagingPairs });
      expectSameRepair(fast, slow, `cad-strips, rowStagingPairs ${rowStagingPairs}`);
      expect(fast.report.neighbourEntries).toBe(staged.report.neighbourEntries);
    }
    expect(() => repairOctantKeys(mesh.positions, mesh.indices, { rowStagingPairs: -1 })).toThrow(/rowStagingPairs/);
  });

  it('repairs the outside orders exactly as the reference path', () => {
    for (const kind of ['cad-strips', 'boxes'] as StressKind[]) {
      const mesh = stressModel(kind).mesh;
      const fast = repairOutsideKeys(mesh.positions, mesh.indices);
      expect(fast.report.wrongUnderKey, kind).toBeGreaterThan(0);
      expectSameRepair(fast, referenceRepairOutsideKeys(mesh.positions, mesh.indices), `${kind} (outside)`);
    }
  });

  it('matches the reference on random layered meshes with shared corners (fast-check), with conflicts counted', () => {
    fc.assert(fc.property(
      fc.integer({ min: 1, max: 1e6 }), fc.integer({ min: 2, max: 3 }), fc.double({ min: 0.005, max: 0.2, noNaN: true }), fc.boolean(),
      (seed, layers, gap, share) => {
        const mesh = randomLayers(seed, layers, gap, share);
        const opts = { countConflicts: true };
        expectSameRepair(repairOctantKeys(mesh.positions, mesh.indices, opts), referenceRepairOctantKeys(mesh.positions, mesh.indices, opts), `seed ${seed} octant`);
        expectSameRepair(repairOutsideKeys(mesh.positions, mesh.indices, opts), referenceRepairOutsideKeys(mesh.positions, mesh.indices, opts), `seed ${seed} outside`);
      },
    ), { numRuns: 30 });
  });

  it('holds only the neighbour entries pass 2 can read: within bound (a) for some order pair, far fewer than the bound-(b) pairs', () => {
    // Brute force over all pairs of a stress mesh, with the module's bounds: B counts the
    // directed bound-(b) pairs (3 radii, L1: what pass 2 held before, in a doubling pair list),
    // A those of them that also pass bound (a) for some octant pair (a superset of what the
    // rows may hold: the rows also leave out coplanar pairs and triangles in no wrong edge).
    const mesh = stressModel('stacked-layers').mesh;
    const { positions: p, indices: ix } = mesh, T = ix.length / 3;
    const c = triangleCentroids(mesh), radius = new Float64Array(T);
    let scale = 0;
    for (let t = 0; t < T; t++) {
      for (let k = 0; k < 3; k++) {
        const v = ix[t * 3 + k] * 3;
        radius[t] = Math.max(radius[t], Math.abs(p[v] - c[t * 3]) + Math.abs(p[v + 1] - c[t * 3 + 1]) + Math.abs(p[v + 2] - c[t * 3 + 2]));
      }
      scale = Math.max(scale, Math.abs(c[t * 3]) + Math.abs(c[t * 3 + 1]) + Math.abs(c[t * 3 + 2]) + radius[t]);
    }
    const eta = scale * 2 ** -16;
    const key = (o: number, t: number): number => Math.fround((o & 1 ? 1 : -1) * c[t * 3] + (o & 2 ? 1 : -1) * c[t * 3 + 1] - c[t * 3 + 2]);
    let B = 0, A = 0;
    for (let t = 0; t < T; t++) {
      if (radius[t] === 0) continue;
      for (let u = t + 1; u < T; u++) {
        if (radius[u] === 0) continue;
        const l1 = Math.abs(c[t * 3] - c[u * 3]) + Math.abs(c[t * 3 + 1] - c[u * 3 + 1]) + Math.abs(c[t * 3 + 2] - c[u * 3 + 2]);
        if (l1 > 3 * (radius[t] + radius[u]) + 2 * eta) continue;
        B += 2;
        for (let o = 0; o < 4; o++) if (Math.abs(key(o, t) - key(o, u)) <= radius[t] + radius[u] + eta) { A += 2; break; }
      }
    }
    const { report } = repairOctantKeys(p, ix);
    expect(report.wrongUnderKey).toBeGreaterThan(0);
    expect(report.neighbourEntries).toBeGreaterThan(0);
    expect(report.neighbourEntries).toBeLessThanOrEqual(A);
    // The filter is worth it here (measured: A is 0.68 of B, the rows hold 0.64 of B).
    expect(A).toBeLessThan(0.8 * B);
  });
});

