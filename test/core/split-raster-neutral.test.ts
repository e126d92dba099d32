// Raster-neutral drawing of a split mesh (src/core/split/piece-clip.ts), emulated with the
// reference rasteriser at SwiftShader's 4 sub-pixel bits: each piece drawn as its source
// triangle with the piece's fragment test covers every pixel exactly as often as the unsplit
// mesh does, while the re-tessellated mesh drawn as is does not (its new edge vertices snap
// on their own and bend the contours).
import { describe, expect, it } from 'vitest';
import { orbitCamera } from '../../src/core/camera';
import type { Mesh } from '../../src/core/mesh';
import { Rasterizer, type FragmentSink } from '../../src/core/reference/rasterize';
import { mul4, transformPositions } from '../../src/core/reference/render';
import { generateBuiltin } from '../../src/core/scenes/builtins';
import { stressModel } from '../../src/core/scenes/stress';
import { prepareMesh } from '../../src/core/split/index';
import { pieceKeeps, rasterNeutralGeometry } from '../../src/core/split/piece-clip';

let SIZE = 128;
const VIEWS = [[20, 25], [110, -30], [200, 50], [290, 10]] as const;

function clipOf(m: Mesh, yaw: number, pitch: number): Float64Array {
  const cam = orbitCamera({ yaw, pitch, distance: 3.2 }, 1, 2);
  return transformPositions(mul4(cam.projection, cam.view), m.positions);
}

/** Fragments per pixel of the mesh drawn as it is (count shading). */
function counts(m: Mesh, yaw: number, pitch: number): Uint32Array {
  const c = new Uint32Array(SIZE * SIZE);
  const sink: FragmentSink = { push: (px) => { c[px]++; } };
  const colour = new Float32Array((m.positions.length / 3) * 4).fill(1);
  new Rasterizer(SIZE, SIZE, sink, 4).drawTriangles(clipOf(m, yaw, pitch), colour, m.indices);
  return c;
}

/**
 * Fragments per pixel of the raster-neutral drawing: every source triangle is rasterised with
 * its reference coordinates as colour (1,0,0), (0,1,0), (0,0,1) at A, B, C (perspective-correct,
 * as GL varyings are), and each of its pieces keeps what its test keeps. Also counts, per
 * rasterised source fragment, how many pieces keep it (must be exactly one).
 */
function rasterNeutral(original: Mesh, split: Mesh, source: Uint32Array, yaw: number, pitch: number, reference?: Float64Array) {
  // The stream a GPU path would upload: piece t = vertices 3t..3t+2, its source's corners.
  const g = rasterNeutralGeometry(original, split, source, reference);
  const clipAll = clipOf({ ...original, positions: g.positions }, yaw, pitch);
  const pieces: number[][] = Array.from({ length: original.indices.length / 3 }, () => []);
  for (let t = 0; t < source.length; t++) pieces[source[t]].push(t);
  const c = new Uint32Array(SIZE * SIZE);
  let rasterised = 0, notExactlyOne = 0, sourceFragments = 0, keptByNone = 0, keptByTwo = 0;
  let current: number[] = [];
  const sink: FragmentSink = {
    push: (px, _depth, _r, gu, bv) => {
      sourceFragments++;
      let keep = 0;
      for (const t of current) if (pieceKeeps(g.planes, t, gu, bv)) keep++;
      rasterised += current.length;
      if (keep !== 1) notExactlyOne++;
      if (keep === 0) keptByNone++;
      if (keep > 1) keptByTwo++;
      c[px] += keep;
    },
  };
  const ras = new Rasterizer(SIZE, SIZE, sink, 4);
  const basis = new Float32Array(source.length * 12);
  for (let t = 0; t < source.length; t++) basis.set([1, 0, 0, 1, 0, 1, 0, 1, 0, 0, 1, 1], t * 12);
  // One rasterisation per source (its pieces' vertices are the same corners, so every piece's
  // draw makes these very fragments); each piece then applies its own test.
  for (let s = 0; s < pieces.length; s++) {
    current = pieces[s];
    if (current.length === 0) continue;
    const t = current[0];
    ras.triangle(clipAll, basis, t * 3, t * 3 + 1, t * 3 + 2);
  }
  return { counts: c, rasterised, notExactlyOne, sourceFragments, keptByNone, keptByTwo };
}

function differing(a: Uint32Array, b: Uint32Array): number {
  let n = 0;
  for (let i = 0; i < a.length; i++) if (a[i] !== b[i]) n++;
  return n;
}

describe('raster-neutral drawing of the split (count shading, 4 sub-pixel bits)', () => {
  for (const [kind, mode] of [['boxes', 'all'], ['thin-shell', 'all'], ['blobs', 'intersections'], ['teapot', 'all']] as const) {
    it(`${kind} (${mode}): the coverage of the unsplit mesh, pixel for pixel`, () => {
      const original = kind === 'teapot' ? generateBuiltin('teapot').mesh : stressModel(kind, 1).mesh;
      const prepared = prepareMesh(original, { mode });
      expect(prepared.report.trianglesOut).toBeGreaterThan(prepared.report.trianglesIn);
      let plainDiff = 0, rasterised = 0, kept = 0;
      for (const [yaw, pitch] of VIEWS) {
        const truth = counts(original, yaw, pitch);
        const rn = rasterNeutral(original, prepared.mesh, prepared.source, yaw, pitch, prepared.reference);
        expect(rn.notExactlyOne, `${kind} ${yaw}/${pitch}: source fragments not kept by exactly one piece`).toBe(0);
        expect(differing(rn.counts, truth), `${kind} ${yaw}/${pitch}`).toBe(0);
        plainDiff += differing(counts(prepared.mesh, yaw, pitch), truth);
        rasterised += rn.rasterised; kept += rn.sourceFragments;
      }
      console.log(`[raster-neutral] ${kind} ${mode}: ${prepared.report.trianglesIn} -> ${prepared.report.trianglesOut} triangles; ` +
        `re-tessellated drawing differs in ${plainDiff} pixel counts over ${VIEWS.length} views, raster-neutral in 0; ` +
        `fragment cost ${(rasterised / kept).toFixed(2)}x the unsplit mesh's`);
      if (kind === 'thin-shell') expect(plainDiff).toBeGreaterThan(0);
    });
  }
});

describe('toGap on the cut boxes: collapsed bisection pieces left out, the coverage still exact', () => {
  for (const rounds of [1, 2, 3]) {
    it(`stress:boxes, toGap at ${rounds} round(s): every source fragment kept by exactly one piece`, () => {
      SIZE = 256;
      try {
        const original = stressModel('boxes', 1).mesh;
        const p = prepareMesh(original, { mode: 'all', closeLayers: { factor: 4, rounds, minEdgeOfMedian: 1, minFacing: 0.5, toGap: true } });
        let none = 0, two = 0, fragments = 0;
        for (const [yaw, pitch] of VIEWS) {
          const a = rasterNeutral(original, p.mesh, p.source, yaw, pitch, p.reference);
          none += a.keptByNone; two += a.keptByTwo; fragments += a.sourceFragments;
        }
        console.log(`[toGap boxes] ${rounds} rounds: ${p.source.length} pieces, ${fragments} source fragments, kept by none ${none}, by two ${two}`);
        expect({ none, two }).toEqual({ none: 0, two: 0 });
      } finally {
        SIZE = 128;
      }
    });
  }
});

/** Pieces whose exported reference triangle is clockwise or flat (folded by rounding). */
function foldedPieces(reference: Float64Array): number {
  let n = 0;
  for (let t = 0; t < reference.length / 6; t++) {
    const r = reference.subarray(t * 6, t * 6 + 6);
    if (!((r[2] - r[0]) * (r[5] - r[1]) - (r[4] - r[0]) * (r[3] - r[1]) > 0)) n++;
  }
  return n;
}

describe('corner reference coordinates exported by the split (not re-projected float32 corners)', () => {
  for (const [kind, mode] of [['crossing-planes', 'all'], ['non-manifold', 'all'], ['teapot', 'all']] as const) {
    it(`${kind} (${mode}): every source fragment kept by exactly one piece`, () => {
      SIZE = 384;
      try {
        const original = kind === 'teapot' ? generateBuiltin('teapot').mesh : stressModel(kind, 1).mesh;
        const p = prepareMesh(original, { mode });
        // The exported coordinates put each corner where its float32 position is, to float32 precision.
        const op = original.positions, oi = original.indices, sp = p.mesh.positions, si = p.mesh.indices;
        let worst = 0;
        for (let t = 0; t < p.source.length; t++) {
          const s = p.source[t];
          for (let k = 0; k < 3; k++) {
            const u = p.reference[t * 6 + k * 2], v = p.reference[t * 6 + k * 2 + 1];
            for (let a = 0; a < 3; a++) {
              const A = op[oi[s * 3] * 3 + a], B = op[oi[s * 3 + 1] * 3 + a], C = op[oi[s * 3 + 2] * 3 + a];
              worst = Math.max(worst, Math.abs(A + u * (B - A) + v * (C - A) - sp[si[t * 3 + k] * 3 + a]));
            }
          }
        }
        expect(worst).toBeLessThan(1e-5);
        let exported = { none: 0, two: 0 }, projected = { none: 0, two: 0 }, fragments = 0;
        for (const [yaw, pitch] of VIEWS) {
          const a = rasterNeutral(original, p.mesh, p.source, yaw, pitch, p.reference);
          const b = rasterNeutral(original, p.mesh, p.source, yaw, pitch);
          exported = { none: exported.none + a.keptByNone, two: exported.two + a.keptByTwo };
          projected = { none: projected.none + b.keptByNone, two: projected.two + b.keptByTwo };
          fragments += a.sourceFragments;
        }
        console.log(`[corner reference] ${kind}: ${p.source.length} pieces, ${foldedPieces(p.reference)} folded; ` +
          `per source fragment (${fragments}) kept by none / by two: exported ${exported.none} / ${exported.two}, re-projected ${projected.none} / ${projected.two}`);
        // Measured (384x384, 4 views): 0 / 0 with the exported coordinates on all three;
        // re-projected, crossing-planes 0 / 174 (thin pieces folded by float32 rounding, and
        // piece edges near a source side that topology alone took for the side).
        expect(exported).toEqual({ none: 0, two: 0 });
        if (kind === 'crossing-planes') expect(projected.two).toBeGreaterThan(0);
      } finally {
        SIZE = 128;
      }
    });
  }
});
