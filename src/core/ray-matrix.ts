/**
 * The model-space ray direction of a window position as a 3x3 matrix (column-major, to
 * `out`): ray = M (x, y, 1) for gl_FragCoord (x, y) in a `width` x `height` viewport whose
 * lower-left corner is at window position (`x0`, `y0`). In view space the ray through NDC
 * (nx, ny) at depth z = -1 is
 *   ((nx + P[2][0]) / P[0][0], (ny + P[2][1]) / P[1][1], -1)
 * for a perspective projection P of the usual form (no skew; gl-matrix `perspective` or
 * `frustum`, three's PerspectiveCamera), and nx = 2 (x - x0) / width - 1, so the view ray is
 * affine in (x, y); the linear part of inverse(model-view) turns it into model space. Built
 * in float64, rounded once.
 *
 * The fragment ray test (octosort's fragment chunk) takes the sign of each component: that is
 * the octant of every fragment on the pixel's ray, identical in every pass of the object.
 *
 * Returns the clip margin per unit of clip w, in model units, for `marginPx` pixels (see the
 * vertex chunk): the view-space size of one pixel at depth 1 (the larger of its two sides),
 * divided by the smallest scale of the model-view (model units per view unit).
 */
export function windowToRayMatrix(
  modelView: ArrayLike<number>,
  projection: ArrayLike<number>,
  width: number,
  height: number,
  marginPx: number,
  out: Float32Array,
  x0 = 0,
  y0 = 0,
): number {
  const p00 = projection[0], p11 = projection[5], p20 = projection[8], p21 = projection[9];
  // A: window (x, y, 1) -> view ray; columns. The viewport origin moves the constant column.
  const a00 = 2 / (width * p00), a11 = 2 / (height * p11);
  const a20 = (p20 - 1) / p00 - a00 * x0, a21 = (p21 - 1) / p11 - a11 * y0, a22 = -1;
  // L^-1 for the linear part L of the model-view (L[c][r] = modelView[c * 4 + r]).
  const m = modelView;
  const l00 = m[0], l01 = m[1], l02 = m[2], l10 = m[4], l11 = m[5], l12 = m[6], l20 = m[8], l21 = m[9], l22 = m[10];
  // Cofactors, so inv[c][r] = cof[r][c] / det (column c, row r of the inverse).
  const c00 = l11 * l22 - l21 * l12, c01 = l21 * l02 - l01 * l22, c02 = l01 * l12 - l11 * l02;
  const c10 = l20 * l12 - l10 * l22, c11 = l00 * l22 - l20 * l02, c12 = l10 * l02 - l00 * l12;
  const c20 = l10 * l21 - l20 * l11, c21 = l20 * l01 - l00 * l21, c22 = l00 * l11 - l10 * l01;
  const det = l00 * c00 + l10 * c01 + l20 * c02;
  // Inverse columns (column j = image of view axis j), the adjugate transposed over det.
  const i00 = c00 / det, i01 = c01 / det, i02 = c02 / det;
  const i10 = c10 / det, i11 = c11 / det, i12 = c12 / det;
  const i20 = c20 / det, i21 = c21 / det, i22 = c22 / det;
  // M = L^-1 A: column 0 = a00 * inv[0], column 1 = a11 * inv[1], column 2 = inv * (a20, a21, a22).
  out[0] = a00 * i00; out[1] = a00 * i01; out[2] = a00 * i02;
  out[3] = a11 * i10; out[4] = a11 * i11; out[5] = a11 * i12;
  out[6] = a20 * i00 + a21 * i10 + a22 * i20;
  out[7] = a20 * i01 + a21 * i11 + a22 * i21;
  out[8] = a20 * i02 + a21 * i12 + a22 * i22;
  const scale = Math.min(Math.hypot(l00, l01, l02), Math.hypot(l10, l11, l12), Math.hypot(l20, l21, l22));
  return (marginPx * Math.max(Math.abs(a00), Math.abs(a11))) / scale;
}
