// The cross-part split's incremental rounds (src/core/split/parts-at-risk.ts, issue 15, zps):
// rounds after the first test only the pairs with a triangle that the previous bisection
// changed. The flags of every round, and so the whole output, must be those of a full re-test
// of every pair (the claim: a pair of two unchanged triangles flagged nothing in the round
// before, or one of them would have been bisected, so it flags nothing now).
import { describe, expect, it } from 'vitest';
import { sphereModel } from '../../src/core/scenes/sphere';
import { bisectTriangles } from '../../src/core/split/long-edges';
import { changedTriangles, flagPartsAtRisk, splitPartsAtRisk } from '../../src/core/split/parts-at-risk';

/** Two spheres of different resolution and size that interpenetrate (part 0 and 1), plus a reference coordinate per corner. */
function twoSpheres(): { positions: Float32Array; normals: Float32Array; indices: Uint32Array; part: Uint32Array; ref: Float64Array } {
  const a = sphereModel(24, 12).mesh, b = sphereModel(40, 20).mesh;
  const va = a.positions.length / 3;
  const positions = new Float32Array(a.positions.length + b.positions.length);
  positions.set(a.positions);
  // The second one smaller and off-centre: its surface crosses the first one's on a circle,
  // and lies close to it (at about the triangles' size) on a band around that circle.
  for (let i = 0; i < b.positions.length; i++) positions[a.positions.length + i] = b.positions[i] * 0.8 + (i % 3 === 0 ? 0.45 : i % 3 === 1 ? 0.1 : 0);
  const normals = new Float32Array(positions.length);
  normals.set(a.normals); normals.set(b.normals, a.normals.length);
  const indices = new Uint32Array(a.indices.length + b.indices.length);
  indices.set(a.indices);
  for (let i = 0; i < b.indices.length; i++) indices[a.indices.length + i] = b.indices[i] + va;
  const part = new Uint32Array(indices.length / 3);
  part.fill(1, a.indices.length / 3);
  const ref = new Float64Array(part.length * 6);
  for (let t = 0; t < part.length; t++) ref.set([0, 0, 1, 0, 0, 1], t * 6);
  return { positions, normals, indices, part, ref };
}

describe('cross-part split: incremental rounds', () => {
  const s = twoSpheres();
  const minEdge = 0.02;

  it('flags, round by round, exactly what a full re-test of every pair flags, some of them unchanged triangles beside changed ones', () => {
    let pos: Float32Array = s.positions, nrm: Float32Array = s.normals, idx: Uint32Array = s.indices, parts: Uint32Array = s.part;
    let origin: Uint32Array = Uint32Array.from(s.part, (_, t) => t);
    const splitFlag = new Uint8Array(s.part.length);
    let changed: Uint8Array | undefined;
    let rounds = 0, unchangedFlagged = 0, unchanged = 0;
    for (; rounds < 6; rounds++) {
      const full = flagPartsAtRisk(pos, idx, parts, minEdge);
      if (full.flagged === 0) break;
      if (changed) {
        const inc = flagPartsAtRisk(pos, idx, parts, minEdge, undefined, false, 0, changed);
        // The same flags, bit for bit (not only the same count).
        expect(inc.flagged).toBe(full.flagged);
        expect(Buffer.from(inc.flags).equals(Buffer.from(full.flags))).toBe(true);
        // Pairs of two unchanged triangles never flag (the claim), so the pairs that did are as many.
        expect(inc.pairs).toBeLessThanOrEqual(full.pairs);
        // Something left out to test: unchanged triangles.
        unchanged += changed.length - changed.reduce((n, c) => n + c, 0);
        // Unchanged triangles flagged through a changed partner: the pairs the incremental
        // path must keep (if it dropped them, these flags would be missing above).
        for (let t = 0; t < changed.length; t++) if (full.flags[t] && !changed[t]) unchangedFlagged++;
      }
      const r = bisectTriangles(pos, nrm, idx, origin, full.flags, splitFlag);
      changed = changedTriangles(idx, pos.length / 3, r.indices);
      // Every flagged triangle changed (it is bisected): the premise of the claim.
      let kept = 0;
      for (let j = 0; j < changed.length; j++) kept += 1 - changed[j];
      let flaggedBefore = 0;
      for (let t = 0; t < full.flags.length; t++) flaggedBefore += full.flags[t];
      expect(kept).toBeLessThanOrEqual(idx.length / 3 - flaggedBefore);
      pos = r.positions; nrm = r.normals; idx = r.indices; origin = r.origin;
      parts = origin.map((t) => s.part[t]);
    }
    expect(rounds).toBeGreaterThanOrEqual(3);
    expect(unchangedFlagged).toBeGreaterThan(0);
    expect(unchanged).toBeGreaterThan(0);
  });

  it('splitPartsAtRisk gives the same triangles, origins, references and counts as with retestAll', () => {
    for (const options of [{ maxRounds: 4, minEdge }, { maxRounds: 3, minEdge: 0.05, refineBoth: 1.5, minRatio: 1.2 }, { maxRounds: 3, minEdge, skipTouching: true }]) {
      const inc = splitPartsAtRisk(s.positions, s.normals, s.indices, s.part, options, s.ref);
      const full = splitPartsAtRisk(s.positions, s.normals, s.indices, s.part, { ...options, retestAll: true }, s.ref);
      expect(inc.rounds).toBeGreaterThan(1);
      expect({ split: inc.split, rounds: inc.rounds, pairsAtRisk: inc.pairsAtRisk, remaining: inc.remaining }).toEqual({ split: full.split, rounds: full.rounds, pairsAtRisk: full.pairsAtRisk, remaining: full.remaining });
      for (const k of ['positions', 'normals', 'indices', 'origin', 'ref'] as const) {
        const x = inc[k]!, y = full[k]!;
        expect(Buffer.from(x.buffer, x.byteOffset, x.byteLength).equals(Buffer.from(y.buffer, y.byteOffset, y.byteLength)), k).toBe(true);
      }
    }
  });

  it('changedTriangles: a midpoint or a rotation counts as changed, the same corners in order do not', () => {
    const before = Uint32Array.from([0, 1, 2, 2, 3, 0, 4, 5, 6]);
    // Triangle 0 kept, triangle 1 re-emitted rotated, triangle 2 bisected at a new vertex 7.
    const after = Uint32Array.from([0, 1, 2, 3, 0, 2, 4, 7, 6, 7, 5, 6]);
    expect(Array.from(changedTriangles(before, 7, after))).toEqual([0, 1, 1, 1]);
    expect(() => changedTriangles(before, 7, Uint32Array.from([0, 1, 3]))).toThrow(/matches no input/);
  });
});
