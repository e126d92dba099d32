import { indexTypeFor, type Mesh } from '../mesh';
import { RadixSorter } from './radix';

/**
 * Per-triangle data for sorting, as flat typed arrays (no per-triangle objects: the original's
 * `{ indices, centroid, distance }` records cost an allocation and a pointer chase each).
 *
 * Layouts:
 *   centroids  Float32Array, 3 per triangle: [x0, y0, z0, x1, y1, z1, ...]
 *   keys       Float32Array, 1 per triangle
 *   order      Uint32Array permutation of triangle ids, rank -> triangle
 *   index out  Uint16Array or Uint32Array, 3 per triangle, in rank order
 */

/** Centroids (mean of the three vertex positions), 3 floats per triangle. */
export function triangleCentroids(mesh: Pick<Mesh, 'positions' | 'indices'>, out?: Float32Array): Float32Array {
  const { positions: p, indices: ix } = mesh;
  const t = ix.length / 3;
  const c = out ?? new Float32Array(t * 3);
  if (c.length < t * 3) throw new RangeError(`centroids: out has length ${c.length}, need ${t * 3}`);
  for (let i = 0; i < t; i++) {
    const a = ix[i * 3] * 3, b = ix[i * 3 + 1] * 3, d = ix[i * 3 + 2] * 3;
    c[i * 3] = (p[a] + p[b] + p[d]) / 3;
    c[i * 3 + 1] = (p[a + 1] + p[b + 1] + p[d + 1]) / 3;
    c[i * 3 + 2] = (p[a + 2] + p[b + 2] + p[d + 2]) / 3;
  }
  return c;
}

/**
 * Squared distance from each centroid to the model-space camera: the `sort` method's key.
 * Squared, because the root is monotonic and the sort needs only the order (as in the
 * original's Listing 2). Computed in float64 and rounded once to float32.
 */
export function distanceKeys(centroids: Float32Array, camera: ArrayLike<number>, out: Float32Array): Float32Array {
  const t = centroids.length / 3;
  if (out.length < t) throw new RangeError(`distance keys: out has length ${out.length}, need ${t}`);
  const cx = camera[0], cy = camera[1], cz = camera[2];
  for (let i = 0; i < t; i++) {
    const dx = centroids[i * 3] - cx, dy = centroids[i * 3 + 1] - cy, dz = centroids[i * 3 + 2] - cz;
    out[i] = dx * dx + dy * dy + dz * dz;
  }
  return out;
}

/**
 * Writes the vertex indices of triangles `order[0..count)` into `out[0..3*count)`, so the
 * index buffer draws them in rank order. `out` may be 16-bit when every index fits; the
 * caller picks the type (see `indexTypeFor`), this function does not check values.
 */
export function writeSortedIndices(
  meshIndices: Uint32Array,
  order: Uint32Array,
  out: Uint16Array | Uint32Array,
  count = order.length,
): Uint16Array | Uint32Array {
  if (out.length < count * 3) throw new RangeError(`sorted indices: out has length ${out.length}, need ${count * 3}`);
  for (let r = 0; r < count; r++) {
    const t = order[r] * 3;
    out[r * 3] = meshIndices[t];
    out[r * 3 + 1] = meshIndices[t + 1];
    out[r * 3 + 2] = meshIndices[t + 2];
  }
  return out;
}

/**
 * The per-frame sort of the `sort` method, holding every buffer it needs so that `sort`
 * allocates nothing per frame: centroids (12 B/tri, computed once), keys (4 B/tri), radix
 * scratch (16 B/tri), order (4 B/tri) and the output index buffer (6 or 12 B/tri).
 */
export class TriangleSorter {
  readonly triangleCount: number;
  readonly centroids: Float32Array;
  /** The last frame's keys (squared distances), by triangle id. */
  readonly keys: Float32Array;
  /** The last frame's permutation, rank -> triangle id, farthest first. */
  readonly order: Uint32Array;
  /** The last frame's index buffer; the same array every frame (upload it as is). */
  readonly indices: Uint16Array | Uint32Array;
  private readonly meshIndices: Uint32Array;
  private readonly sorter: RadixSorter;

  constructor(mesh: Mesh) {
    this.triangleCount = mesh.indices.length / 3;
    this.meshIndices = mesh.indices;
    this.centroids = triangleCentroids(mesh);
    this.keys = new Float32Array(this.triangleCount);
    this.order = new Uint32Array(this.triangleCount);
    const vertexCount = mesh.positions.length / 3;
    this.indices = indexTypeFor(vertexCount) === 'uint16'
      ? new Uint16Array(this.triangleCount * 3)
      : new Uint32Array(this.triangleCount * 3);
    this.sorter = new RadixSorter(this.triangleCount);
  }

  /**
   * Back-to-front index buffer for a model-space camera: triangles by squared centroid
   * distance, descending (farthest first); equal distances keep triangle-id order.
   */
  sort(camera: ArrayLike<number>): Uint16Array | Uint32Array {
    distanceKeys(this.centroids, camera, this.keys);
    this.sorter.sort(this.keys, 'descending', this.order);
    writeSortedIndices(this.meshIndices, this.order, this.indices);
    return this.indices;
  }
}
