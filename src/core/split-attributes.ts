/**
 * Vertex attributes (uv, colour, tangents...) for a split mesh (split/, prepareOrders). The
 * split makes new vertices and keeps only positions and normals; every other attribute of a
 * new vertex is interpolated, with barycentric coordinates, over the INPUT triangle that the
 * output triangle came from (`sourceTriangles`).
 *
 * One output vertex may be shared by output triangles of different input triangles: the
 * split welds by position, so a point on an edge where the input has a seam (two vertices at
 * one position with different uvs) is one vertex there. Its values then differ per source
 * triangle, and such a vertex is duplicated, once per distinct value set; `vertexOf` maps the
 * result's vertices back to the split's (for positions and normals), and `indices` are the
 * split's with the duplicates wired in. The result has the same triangles in the same order,
 * so the orders built for the split mesh stay valid for it only where no vertex was
 * duplicated (`duplicated === 0`); otherwise build the orders from the result.
 */
export interface AttributeValues {
  /** itemSize values per vertex. */
  readonly values: Float32Array;
  readonly itemSize: number;
}

export interface SplitGeometry {
  readonly positions: Float32Array;
  readonly indices: Uint32Array;
  /** For each triangle of `indices`, the input triangle it came from. */
  readonly sourceTriangles: Uint32Array;
}

export interface InterpolatedAttributes {
  readonly indices: Uint32Array;
  /** Result vertex -> split vertex (identity unless vertices were duplicated). */
  readonly vertexOf: Uint32Array;
  /** One array per input attribute, itemSize values per result vertex. */
  readonly values: Float32Array[];
  /** Vertices added because their value sets differed between source triangles. */
  readonly duplicated: number;
}

/** Two value sets are one when every component agrees to this relative tolerance. */
const SAME_VALUE = 1e-5;

export function interpolateSplitAttributes(
  input: { readonly positions: Float32Array; readonly indices: Uint32Array },
  split: SplitGeometry,
  attributes: readonly AttributeValues[],
): InterpolatedAttributes {
  const T = split.indices.length / 3;
  if (split.sourceTriangles.length !== T) throw new RangeError(`octosort: sourceTriangles holds ${split.sourceTriangles.length} entries for ${T} triangles`);
  const V = split.positions.length / 3;
  const width = attributes.reduce((n, a) => n + a.itemSize, 0);
  // Values per (vertex, distinct set): vertex v's first set lives at v, later ones appended.
  let store = new Float64Array(Math.max(1, V * width));
  let vertexOf = new Uint32Array(V);
  for (let v = 0; v < V; v++) vertexOf[v] = v;
  const assigned = new Uint8Array(V);
  const extra = new Map<number, number[]>(); // split vertex -> its duplicates
  let count = V;
  const indices = new Uint32Array(split.indices.length);
  const corner = new Float64Array(width);
  const p = input.positions, ix = input.indices, q = split.positions;
  for (let t = 0; t < T; t++) {
    const s = split.sourceTriangles[t];
    const a = ix[3 * s], b = ix[3 * s + 1], c = ix[3 * s + 2];
    for (let k = 0; k < 3; k++) {
      const v = split.indices[3 * t + k];
      barycentric(q, v, p, a, b, c, bary);
      let o = 0;
      for (const attr of attributes) {
        const n = attr.itemSize, x = attr.values;
        for (let i = 0; i < n; i++) corner[o++] = bary[0] * x[a * n + i] + bary[1] * x[b * n + i] + bary[2] * x[c * n + i];
      }
      let target = -1;
      if (!assigned[v]) {
        assigned[v] = 1;
        store.set(corner, v * width);
        target = v;
      } else if (same(store, v * width, corner, width)) {
        target = v;
      } else {
        const list = extra.get(v) ?? [];
        for (const d of list) if (same(store, d * width, corner, width)) { target = d; break; }
        if (target < 0) {
          target = count++;
          if (target * width + width > store.length) {
            const grown = new Float64Array(Math.max(store.length * 2, (target + 1) * width));
            grown.set(store);
            store = grown;
            const map = new Uint32Array(Math.max(vertexOf.length * 2, target + 1));
            map.set(vertexOf);
            vertexOf = map;
          }
          store.set(corner, target * width);
          vertexOf[target] = v;
          list.push(target);
          extra.set(v, list);
        }
      }
      indices[3 * t + k] = target;
    }
  }
  const values: Float32Array[] = [];
  let o = 0;
  for (const attr of attributes) {
    const n = attr.itemSize, out = new Float32Array(count * n);
    for (let v = 0; v < count; v++) for (let i = 0; i < n; i++) out[v * n + i] = store[v * width + o + i];
    values.push(out);
    o += n;
  }
  return { indices, vertexOf: vertexOf.slice(0, count), values, duplicated: count - V };
}

const bary = new Float64Array(3);

/**
 * Barycentric coordinates of point q[v] in triangle (a, b, c) of p, after projecting it on
 * the triangle's plane (a split vertex lies on it up to rounding). A degenerate source
 * triangle (a split only copies those) gives the nearest of its corners full weight.
 */
function barycentric(q: Float32Array, v: number, p: Float32Array, a: number, b: number, c: number, out: Float64Array): void {
  const ax = p[3 * a], ay = p[3 * a + 1], az = p[3 * a + 2];
  const e0x = p[3 * b] - ax, e0y = p[3 * b + 1] - ay, e0z = p[3 * b + 2] - az;
  const e1x = p[3 * c] - ax, e1y = p[3 * c + 1] - ay, e1z = p[3 * c + 2] - az;
  const dx = q[3 * v] - ax, dy = q[3 * v + 1] - ay, dz = q[3 * v + 2] - az;
  const d00 = e0x * e0x + e0y * e0y + e0z * e0z, d01 = e0x * e1x + e0y * e1y + e0z * e1z, d11 = e1x * e1x + e1y * e1y + e1z * e1z;
  const d20 = dx * e0x + dy * e0y + dz * e0z, d21 = dx * e1x + dy * e1y + dz * e1z;
  const den = d00 * d11 - d01 * d01;
  if (!(Math.abs(den) > 1e-30 * Math.max(1, d00 * d11))) {
    const da = dx * dx + dy * dy + dz * dz;
    const db = (dx - e0x) ** 2 + (dy - e0y) ** 2 + (dz - e0z) ** 2;
    const dc = (dx - e1x) ** 2 + (dy - e1y) ** 2 + (dz - e1z) ** 2;
    out[0] = da <= db && da <= dc ? 1 : 0;
    out[1] = out[0] === 0 && db <= dc ? 1 : 0;
    out[2] = out[0] === 0 && out[1] === 0 ? 1 : 0;
    return;
  }
  const w1 = (d11 * d20 - d01 * d21) / den, w2 = (d00 * d21 - d01 * d20) / den;
  out[0] = 1 - w1 - w2;
  out[1] = w1;
  out[2] = w2;
}

function same(store: Float64Array, at: number, x: Float64Array, n: number): boolean {
  for (let i = 0; i < n; i++) {
    const a = store[at + i], b = x[i];
    if (Math.abs(a - b) > SAME_VALUE * Math.max(1, Math.abs(a), Math.abs(b))) return false;
  }
  return true;
}
