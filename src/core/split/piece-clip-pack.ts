// The piece fragment tests (piece-clip.ts, 12 floats per piece) in 9: what the baked format
// stores (src/io/baked, OCTOSORT_fixed_orders `pieces`). Each edge test is (a, b, c, inclusive),
// and `inclusive` follows from (a, b) alone, so only (a, b, c) is stored:
// - an internal edge's line is made canonically from its lexicographically smaller endpoint
//   (x0, y0) to the larger (x1, y1): a = -(y1 - y0), b = x1 - x0, so b > 0, or b = 0 and a < 0
//   (x1 = x0 means y1 > y0). The piece on the canonical line's positive side stores it as it
//   is and keeps the tie; the other stores it negated (b < 0, or b = 0 and a > 0) and does not.
// - a source-boundary edge is (0, 0, 1) and a collapsed one (0, 0, 0), both inclusive.
// So: inclusive exactly when b > 0, or b = 0 and a <= 0 (-0 compares equal to 0).
// One case breaks the rule: a canonical difference so small that float32 rounds b to 0 while
// a comes out positive (points closer than ~1e-38 in reference coordinates). `packPieceClipPlanes`
// checks every piece and returns null then, and the writer stores the 12 floats instead.
import { PIECE_CLIP_FLOATS } from './piece-clip';

/** Floats per piece in the packed form: (a, b, c) for each of the 3 edges. */
export const PACKED_PIECE_CLIP_FLOATS = 9;

/** Whether an edge test (a, b) keeps its tie, by the canonical-line rule above. */
function inclusiveOf(a: number, b: number): number {
  return b > 0 || (b === 0 && a <= 0) ? 1 : 0;
}

/** The 12-float tests back from the 9-float form (bit for bit what packPieceClipPlanes took). */
export function unpackPieceClipPlanes(packed: ArrayLike<number>): Float32Array {
  const n = packed.length / PACKED_PIECE_CLIP_FLOATS;
  if (!Number.isInteger(n)) throw new RangeError(`packed piece clip planes: ${packed.length} floats is not ${PACKED_PIECE_CLIP_FLOATS} per piece`);
  const out = new Float32Array(n * PIECE_CLIP_FLOATS);
  for (let e = 0; e < n * 3; e++) {
    const a = packed[e * 3], b = packed[e * 3 + 1];
    out[e * 4] = a; out[e * 4 + 1] = b; out[e * 4 + 2] = packed[e * 3 + 2];
    out[e * 4 + 3] = inclusiveOf(a, b);
  }
  return out;
}

/**
 * The tests in 9 floats per piece, or null when some edge's tie flag does not follow the rule
 * (then the 12-float form must be stored).
 */
export function packPieceClipPlanes(planes: Float32Array): Float32Array | null {
  const n = planes.length / PIECE_CLIP_FLOATS;
  const out = new Float32Array(n * PACKED_PIECE_CLIP_FLOATS);
  for (let e = 0; e < n * 3; e++) {
    const a = planes[e * 4], b = planes[e * 4 + 1];
    if (inclusiveOf(a, b) !== planes[e * 4 + 3]) return null;
    out[e * 3] = a; out[e * 3 + 1] = b; out[e * 3 + 2] = planes[e * 4 + 2];
  }
  return out;
}
