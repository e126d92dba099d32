// One list of stored orders of one primitive (its 8 octant or 18 outside orders), checked and
// completed: the one path from a file's order accessors to orders a renderer may draw, for
// octosort's loader (read.ts, which then merges primitives into its one mesh) and for
// octosort/three's GLTFLoader plugin (which draws each primitive as its own mesh). It reads
// no glTF: the caller hands it the accessors' values and names. No gltf-transform here, so
// octosort/three can use it without the glTF reader.
import type { Mesh } from '../../core/mesh';
import { OCTANTS, OUTSIDE_ORDER_COUNT } from '../../core/orders';
import { checkOrders, OCTANT_SIGNS, OUTSIDE_SIGNS, type StoredOrder } from './check';
import { mirroredOrderByKeys } from './mirror';

export type OrderList = 'octants' | 'outside';

/**
 * All n orders of `list` back to back (n = 8 or 18, order i at [i*T, (i+1)*T)) for the
 * triangles of `mesh`, from the stored ones: every stored order checked (checkOrders: length,
 * range, permutation, key order within `tolerance`), and when `mirrored` the second half made
 * by mirroring the first. A message (naming `where` or the order) when anything fails.
 * `centroids` are the mesh's (triangleCentroids), computed once by callers with several lists.
 * `repairedBounds` (core repairedKeyBounds, for a file whose orders are repaired): the key
 * order is checked within those per-triangle bounds instead.
 */
export function completeStoredOrders(
  mesh: Mesh, list: OrderList, stored: readonly StoredOrder[], mirrored: boolean,
  tolerance: number, centroids: Float32Array, where: string, repairedBounds?: ArrayLike<number>,
): Uint32Array | string {
  const n = list === 'octants' ? OCTANTS : OUTSIDE_ORDER_COUNT;
  const signs = list === 'octants' ? OCTANT_SIGNS : OUTSIDE_SIGNS;
  const want = mirrored ? n / 2 : n;
  if (stored.length !== want) return `${where}: ${stored.length} ${list === 'octants' ? 'octant' : 'outside'} orders, expected ${want}${mirrored ? ' (mirrored)' : ''}`;
  const T = mesh.indices.length / 3;
  const keys = mirrored ? Array.from({ length: stored.length }, () => new Float32Array(T)) : undefined;
  const bad = checkOrders(mesh, stored, signs.slice(0, stored.length), tolerance, centroids, keys, repairedBounds);
  return bad ?? complete(stored, n, keys, T);
}

/**
 * All n orders back to back: the stored ones, and when mirrored (keys given) the second half,
 * order n - 1 - i being the mirror of order i (its sign vector is the negation). A mirror needs no check of its own: reversing a sequence and negating its keys keeps "no rank climbs
 * above an earlier one by more than the tolerance", and a reversed permutation is one. For
 * repaired orders likewise: keys within the bounds that sort order i, negated, sort its
 * reversal, and permuting a run of equal s·centroid keys keeps it feasible (every bound of the
 * run holds that key, and the ceiling after the run does not depend on the run's order). The
 * writer mirrors repaired orders only when the mirror is exactly its order (write.ts).
 */
function complete(stored: readonly StoredOrder[], n: number, keys: readonly Float32Array[] | undefined, T: number): Uint32Array {
  const all = new Uint32Array(n * T);
  stored.forEach((o, i) => all.set(o.values, i * T));
  if (keys) for (let i = 0; i < n / 2; i++) all.set(mirroredOrderByKeys(stored[i].values, keys[i]), (n - 1 - i) * T);
  return all;
}
