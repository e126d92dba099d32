// Euclidean distance between two triangles in float64, for the close-layer split. For
// triangles that do not intersect, the closest pair of points has one of them at a vertex
// (vertex-triangle, 6 cases) or lies on two edges (edge-edge, 9 cases); the minimum over those
// 15 is the distance. Intersecting triangles can give a positive value; callers run this after
// the intersection split, where crossing pairs share their cut vertices and are skipped.

const d3 = new Float64Array(3);

/**
 * Closest points of the last call: on the triangle (pointTriangleDistanceSq), or on the first
 * and second segment (segmentDistanceSq). triangleDistance leaves its pair in `closest`.
 */
const onTri = new Float64Array(3);
const onSegP = new Float64Array(3);
const onSegQ = new Float64Array(3);
export const closest = { a: new Float64Array(3), b: new Float64Array(3) };

function setTri(x: number, y: number, z: number): void {
  onTri[0] = x; onTri[1] = y; onTri[2] = z;
}

/** Squared distance from point p to triangle abc (Voronoi-region walk over the triangle's features). */
export function pointTriangleDistanceSq(
  px: number, py: number, pz: number,
  ax: number, ay: number, az: number, bx: number, by: number, bz: number, cx: number, cy: number, cz: number,
): number {
  const abx = bx - ax, aby = by - ay, abz = bz - az;
  const acx = cx - ax, acy = cy - ay, acz = cz - az;
  const apx = px - ax, apy = py - ay, apz = pz - az;
  const d1 = abx * apx + aby * apy + abz * apz, d2 = acx * apx + acy * apy + acz * apz;
  if (d1 <= 0 && d2 <= 0) return setTri(ax, ay, az), apx * apx + apy * apy + apz * apz;
  const bpx = px - bx, bpy = py - by, bpz = pz - bz;
  const d3b = abx * bpx + aby * bpy + abz * bpz, d4 = acx * bpx + acy * bpy + acz * bpz;
  if (d3b >= 0 && d4 <= d3b) return setTri(bx, by, bz), bpx * bpx + bpy * bpy + bpz * bpz;
  const vc = d1 * d4 - d3b * d2;
  if (vc <= 0 && d1 >= 0 && d3b <= 0) {
    const v = d1 / (d1 - d3b);
    setTri(ax + v * abx, ay + v * aby, az + v * abz);
    return sq(apx - v * abx, apy - v * aby, apz - v * abz);
  }
  const cpx = px - cx, cpy = py - cy, cpz = pz - cz;
  const d5 = abx * cpx + aby * cpy + abz * cpz, d6 = acx * cpx + acy * cpy + acz * cpz;
  if (d6 >= 0 && d5 <= d6) return setTri(cx, cy, cz), cpx * cpx + cpy * cpy + cpz * cpz;
  const vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const w = d2 / (d2 - d6);
    setTri(ax + w * acx, ay + w * acy, az + w * acz);
    return sq(apx - w * acx, apy - w * acy, apz - w * acz);
  }
  const va = d3b * d6 - d5 * d4;
  if (va <= 0 && d4 - d3b >= 0 && d5 - d6 >= 0) {
    const w = (d4 - d3b) / (d4 - d3b + (d5 - d6));
    setTri(bx + w * (cx - bx), by + w * (cy - by), bz + w * (cz - bz));
    return sq(bpx - w * (cx - bx), bpy - w * (cy - by), bpz - w * (cz - bz));
  }
  const denom = va + vb + vc;
  if (!(denom > 0)) {
    // Degenerate triangle: its nearest corner.
    const da = apx * apx + apy * apy + apz * apz, db = bpx * bpx + bpy * bpy + bpz * bpz, dc = cpx * cpx + cpy * cpy + cpz * cpz;
    if (da <= db && da <= dc) return setTri(ax, ay, az), da;
    return db <= dc ? (setTri(bx, by, bz), db) : (setTri(cx, cy, cz), dc);
  }
  const v = vb / denom, w = vc / denom;
  setTri(ax + v * abx + w * acx, ay + v * aby + w * acy, az + v * abz + w * acz);
  return sq(apx - v * abx - w * acx, apy - v * aby - w * acy, apz - v * abz - w * acz);
}

/** Squared distance between segments p0p1 and q0q1 (clamped closest points of the two lines). */
export function segmentDistanceSq(
  p0x: number, p0y: number, p0z: number, p1x: number, p1y: number, p1z: number,
  q0x: number, q0y: number, q0z: number, q1x: number, q1y: number, q1z: number,
): number {
  const ux = p1x - p0x, uy = p1y - p0y, uz = p1z - p0z;
  const vx = q1x - q0x, vy = q1y - q0y, vz = q1z - q0z;
  const wx = p0x - q0x, wy = p0y - q0y, wz = p0z - q0z;
  const a = ux * ux + uy * uy + uz * uz, e = vx * vx + vy * vy + vz * vz, f = vx * wx + vy * wy + vz * wz;
  let s: number, t: number;
  if (a <= 0 && e <= 0) {
    s = 0;
    t = 0;
  } else if (a <= 0) {
    s = 0;
    t = clamp01(f / e);
  } else {
    const c = ux * wx + uy * wy + uz * wz;
    if (e <= 0) {
      t = 0;
      s = clamp01(-c / a);
    } else {
      const b = ux * vx + uy * vy + uz * vz;
      const denom = a * e - b * b;
      s = denom > 0 ? clamp01((b * f - c * e) / denom) : 0;
      t = (b * s + f) / e;
      if (t < 0) { t = 0; s = clamp01(-c / a); } else if (t > 1) { t = 1; s = clamp01((b - c) / a); }
    }
  }
  onSegP[0] = p0x + s * ux; onSegP[1] = p0y + s * uy; onSegP[2] = p0z + s * uz;
  onSegQ[0] = q0x + t * vx; onSegQ[1] = q0y + t * vy; onSegQ[2] = q0z + t * vz;
  d3[0] = wx + s * ux - t * vx;
  d3[1] = wy + s * uy - t * vy;
  d3[2] = wz + s * uz - t * vz;
  return d3[0] * d3[0] + d3[1] * d3[1] + d3[2] * d3[2];
}

/**
 * Distance between triangles t and u of a mesh (see the file comment for when it is exact);
 * the closest points are left in `closest.a` (on t) and `closest.b` (on u).
 */
export function triangleDistance(p: Float32Array, ix: Uint32Array, t: number, u: number): number {
  const A0 = ix[t * 3] * 3, A1 = ix[t * 3 + 1] * 3, A2 = ix[t * 3 + 2] * 3;
  const Q0 = ix[u * 3] * 3, Q1 = ix[u * 3 + 1] * 3, Q2 = ix[u * 3 + 2] * 3;
  const ca = closest.a, cb = closest.b;
  let best = Infinity;
  // Corners of u against t (closest point on t in onTri), then corners of t against u.
  for (let i = 0; i < 3; i++) {
    const v = i === 0 ? Q0 : i === 1 ? Q1 : Q2;
    let d = pointTriangleDistanceSq(p[v], p[v + 1], p[v + 2], p[A0], p[A0 + 1], p[A0 + 2], p[A1], p[A1 + 1], p[A1 + 2], p[A2], p[A2 + 1], p[A2 + 2]);
    if (d < best) {
      best = d;
      ca[0] = onTri[0]; ca[1] = onTri[1]; ca[2] = onTri[2];
      cb[0] = p[v]; cb[1] = p[v + 1]; cb[2] = p[v + 2];
    }
    const w = i === 0 ? A0 : i === 1 ? A1 : A2;
    d = pointTriangleDistanceSq(p[w], p[w + 1], p[w + 2], p[Q0], p[Q0 + 1], p[Q0 + 2], p[Q1], p[Q1 + 1], p[Q1 + 2], p[Q2], p[Q2 + 1], p[Q2 + 2]);
    if (d < best) {
      best = d;
      ca[0] = p[w]; ca[1] = p[w + 1]; ca[2] = p[w + 2];
      cb[0] = onTri[0]; cb[1] = onTri[1]; cb[2] = onTri[2];
    }
  }
  for (let i = 0; i < 3; i++) {
    const e0 = i === 0 ? A0 : i === 1 ? A1 : A2, e1 = i === 0 ? A1 : i === 1 ? A2 : A0;
    for (let j = 0; j < 3; j++) {
      const f0 = j === 0 ? Q0 : j === 1 ? Q1 : Q2, f1 = j === 0 ? Q1 : j === 1 ? Q2 : Q0;
      const d = segmentDistanceSq(p[e0], p[e0 + 1], p[e0 + 2], p[e1], p[e1 + 1], p[e1 + 2], p[f0], p[f0 + 1], p[f0 + 2], p[f1], p[f1 + 1], p[f1 + 2]);
      if (d < best) {
        best = d;
        ca[0] = onSegP[0]; ca[1] = onSegP[1]; ca[2] = onSegP[2];
        cb[0] = onSegQ[0]; cb[1] = onSegQ[1]; cb[2] = onSegQ[2];
      }
    }
  }
  return Math.sqrt(best);
}

function sq(x: number, y: number, z: number): number {
  return x * x + y * y + z * z;
}

function clamp01(x: number): number {
  return x < 0 ? 0 : x > 1 ? 1 : x;
}
