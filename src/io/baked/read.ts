// Reading the baked format into the project's Model. The loader (load.ts) flattens a glTF
// scene into one mesh; the file's orders are per primitive, in the primitive's own space.
// When the flattening (node transform, then normalisation) maps each primitive's space to
// model space by a translation and a positive uniform scale, which keeps every key order, a
// primitive's orders are orders of its part of the mesh, and several parts' orders merge
// into the mesh's (mergeOrders: no sort). A rotated or mirrored node, or anything that fails
// check.ts, leaves the Model without orders, so the methods build them as for any file, and
// a notice says why.
//
// What this reads has been through the glTF reader's checks (gltf-shape.ts: the extension's
// shape, its accessors' types, counts and byte ranges, meshopt views); it gets the renumbered
// document those checks built, and the subset that says which file accessor each one was and
// which mesh each instance draws with which world matrix, in the order gltf.ts flattens them.
import { Accessor, Primitive, type Document } from '@gltf-transform/core';
import type { Model } from '../../core/mesh';
import type { PreparedModel } from '../../core/prepared-model';
import { PIECE_CLIP_FLOATS } from '../../core/split/piece-clip';
import { fixedOrdersFromTriangleOrders, outsideOrdersFromTriangleOrders } from '../../core/orders';
import { triangleCentroids } from '../../core/sort/triangle-keys';
import { repairedKeyBounds } from '../../core/repaired-key-bounds';
import { determinant3, type GltfReadHooks } from '../gltf';
import type { GltfSubset } from '../gltf-shape';
import { keyTolerance, OCTANT_SIGNS, OUTSIDE_SIGNS, type StoredOrder } from './check';
import { BakedOrders, OctosortFixedOrders, OCTOSORT_FIXED_ORDERS } from './extension';
import { completeStoredOrders, type OrderList } from './stored';
import { checkStoredPieces, wholePieces, type CheckedPieces, type StoredValues } from './pieces';
import type { Vec3 } from '../../core/vec';

/** What a glTF read needs to also read the baked orders, and what to do with them after. */
export interface BakedReader {
  readonly hooks: GltfReadHooks;
  /** The model with the file's orders attached when they are usable; `notice` hears why not. */
  attach(model: Model, notice: (message: string) => void): Model;
}

/**
 * A reader for a glTF or GLB whose JSON names OCTOSORT_fixed_orders, or null for any other
 * file (which then loads exactly as before). Looks at the JSON text only.
 */
export function bakedReaderFor(bytes: Uint8Array): BakedReader | null {
  if (!jsonText(bytes).includes(OCTOSORT_FIXED_ORDERS)) return null;
  let read: { document: Document; subset: GltfSubset } | null = null;
  const hooks: GltfReadHooks = {
    extensions: [OctosortFixedOrders],
    onDocument: (document, subset) => { read = { document, subset }; },
  };
  return {
    hooks,
    attach: (model, notice) => {
      const done = read as { document: Document; subset: GltfSubset } | null;
      if (!done || !done.subset.usesFixedOrders) return model;
      let out = model;
      try {
        out = attachOrders(done.document, done.subset, model, notice);
      } catch (error) {
        // A malformed extension must never stop the mesh from loading.
        notice(`${OCTOSORT_FIXED_ORDERS}: ${error instanceof Error ? error.message : String(error)}; building the orders instead`);
      }
      try {
        return attachPieces(done.document, done.subset, out, notice);
      } catch (error) {
        notice(`${OCTOSORT_FIXED_ORDERS} piece table: ${error instanceof Error ? error.message : String(error)}; the split mesh is drawn re-tessellated`);
        return out;
      }
    },
  };
}

/** The JSON chunk of a GLB (bounded by its header), or the whole text of a .gltf. */
function jsonText(bytes: Uint8Array): string {
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  if (bytes.length >= 20 && view.getUint32(0, true) === 0x46546c67) {
    const length = Math.min(view.getUint32(12, true), bytes.length - 20);
    return new TextDecoder().decode(bytes.subarray(20, 20 + length));
  }
  return new TextDecoder().decode(bytes);
}

function attachOrders(document: Document, subset: GltfSubset, model: Model, notice: (message: string) => void): Model {
  const fallback = (why: string) => { notice(`${OCTOSORT_FIXED_ORDERS} not used: ${why}; building the orders instead`); return model; };
  const instances = triangleInstances(document, subset);
  if (!instances.some((i) => i.primitive.getExtension(OCTOSORT_FIXED_ORDERS))) return model;

  // The loaded mesh is the instances' triangles back to back, in this order (gltf.ts).
  const T = model.mesh.indices.length / 3;
  const offsets: number[] = [];
  let total = 0;
  for (const { matrix, node, primitive, where } of instances) {
    const orders = primitive.getExtension<BakedOrders>(OCTOSORT_FIXED_ORDERS);
    if (!orders) return fallback(`${where} has no stored orders`);
    if (orders.problem) return fallback(orders.problem);
    if (primitive.getMode() !== Primitive.Mode.TRIANGLES || !primitive.getIndices()) return fallback(`${where} is not an indexed TRIANGLES primitive`);
    if (!keepsKeyOrder(matrix)) return fallback(`${node} rotates, mirrors or scales ${where} unevenly, so its orders are not the loaded mesh's`);
    offsets.push(total);
    total += Math.floor((primitive.getIndices() as Accessor).getCount() / 3);
  }
  if (total !== T) return fallback(`the file has ${total} triangles but ${total - T} of them are degenerate in the loaded mesh`);

  const tolerance = keyTolerance(model.mesh, sourceMagnitude(model));
  const centroids = triangleCentroids(model.mesh);
  // Repaired orders are checked within each triangle's bound (one pass, computed once for all
  // lists) and, merged, are repaired per primitive: a pair of triangles of two primitives is
  // in the merge's s·centroid order, as the bake repaired each primitive on its own.
  const extensionOf = (i: Instance) => i.primitive.getExtension<BakedOrders>(OCTOSORT_FIXED_ORDERS) as BakedOrders;
  const repaired = instances.every((i) => extensionOf(i).getRepaired());
  const bounds = instances.some((i) => extensionOf(i).getRepaired()) ? repairedKeyBounds(model.mesh, centroids, tolerance) : undefined;
  // Messages name the file's accessor numbers, not the renumbered document's.
  const fileAccessor = new Map(document.getRoot().listAccessors().map((a, i) => [a, subset.accessorCounts[i]?.file ?? i]));
  const accessorName = (what: string) => (i: number, a: Accessor) => `accessor ${fileAccessor.get(a) ?? '?'} (${what} ${i})`;
  /** Instance k's n orders in its own triangle ids, or a message. */
  const ordersOf = (k: number, list: OrderList): Uint32Array | string => {
    const { primitive, where } = instances[k];
    const orders = primitive.getExtension<BakedOrders>(OCTOSORT_FIXED_ORDERS) as BakedOrders;
    const accessors = list === 'octants' ? orders.listOctants() : orders.listOutside();
    const values = readOrders(accessors, accessorName(list === 'octants' ? 'octant' : 'outside'));
    if (typeof values === 'string') return values;
    // The instance's triangles within the loaded mesh, and their centroids.
    const Tk = (k + 1 < offsets.length ? offsets[k + 1] : T) - offsets[k];
    const part = { ...model.mesh, indices: model.mesh.indices.subarray(offsets[k] * 3, (offsets[k] + Tk) * 3) };
    const c = centroids.subarray(offsets[k] * 3, (offsets[k] + Tk) * 3);
    const b = orders.getRepaired() && bounds ? bounds.subarray(offsets[k], offsets[k] + Tk) : undefined;
    return completeStoredOrders(part, list, values, orders.getMirrored(), tolerance, c, where, b);
  };
  const merged = (list: 'octants' | 'outside'): Uint32Array | string => {
    const parts: Uint32Array[] = [];
    for (let k = 0; k < instances.length; k++) {
      const r = ordersOf(k, list);
      if (typeof r === 'string') return r;
      parts.push(r);
    }
    return parts.length === 1 ? parts[0] : mergeOrders(parts, offsets, centroids, list === 'octants' ? OCTANT_SIGNS : OUTSIDE_SIGNS, T);
  };

  const octants = merged('octants');
  if (typeof octants === 'string') return fallback(octants);
  const fixedOrders = repaired ? { ...fixedOrdersFromTriangleOrders(model.mesh, octants), repaired } : fixedOrdersFromTriangleOrders(model.mesh, octants);
  const withOutside = instances.filter((i) => (i.primitive.getExtension<BakedOrders>(OCTOSORT_FIXED_ORDERS) as BakedOrders).listOutside().length > 0).length;
  if (withOutside === 0) return { ...model, fixedOrders };
  const keepOctants = (why: string) => { notice(`${OCTOSORT_FIXED_ORDERS} outside orders not used: ${why}; the octant orders are`); return { ...model, fixedOrders }; };
  if (withOutside !== instances.length) return keepOctants(`${instances.length - withOutside} of ${instances.length} primitives have none`);
  const outside = merged('outside');
  if (typeof outside === 'string') return keepOctants(outside);
  const outsideOrders = outsideOrdersFromTriangleOrders(model.mesh, outside);
  return { ...model, fixedOrders, outsideOrders: repaired ? { ...outsideOrders, repaired } : outsideOrders };
}

/**
 * The file's piece tables (a split bake's) on the model as PreparedModel.pieces, so the split
 * mesh is drawn raster-neutrally (each piece as its source triangle, core piece-clip.ts), as
 * the in-memory split is. The unsplit mesh is the loaded mesh's vertices with the tables'
 * source triangles; an unsplit primitive beside split ones is its own source. Pieces do not
 * depend on the orders (a file whose orders are refused still has its pieces), and any
 * transform that keeps orientation keeps them (reference coordinates are affine invariants);
 * a mirroring node flips the loaded triangles' corners, so it costs the pieces, with a notice.
 */
function attachPieces(document: Document, subset: GltfSubset, model: Model, notice: (message: string) => void): PreparedModel {
  const instances = triangleInstances(document, subset);
  const extensionOf = (i: Instance) => i.primitive.getExtension<BakedOrders>(OCTOSORT_FIXED_ORDERS);
  const tables = instances.map((i) => extensionOf(i)?.getPieces() ?? null);
  const problems = instances.map((i) => extensionOf(i)?.pieceProblem).filter((p): p is string => !!p);
  const skip = (why: string) => { notice(`${OCTOSORT_FIXED_ORDERS} piece table not used: ${why}; the split mesh is drawn re-tessellated`); return model; };
  if (problems.length) return skip(problems[0]);
  if (!tables.some((t) => t)) return model;
  const mesh = model.mesh, T = mesh.indices.length / 3;
  const fileAccessor = new Map(document.getRoot().listAccessors().map((a, i) => [a, subset.accessorCounts[i]?.file ?? i]));
  const stored = (a: Accessor, what: string): StoredValues => ({ name: `accessor ${fileAccessor.get(a) ?? '?'} (pieces.${what})`, values: a.getArray() ?? [], components: a.getElementSize() });
  const parts: CheckedPieces[] = [], vertexBases: number[] = [];
  let triangles = 0, vertices = 0;
  for (let k = 0; k < instances.length; k++) {
    const { primitive, matrix, where } = instances[k];
    const Tk = primitive.getIndices() ? Math.floor((primitive.getIndices() as Accessor).getCount() / 3) : -1;
    const Vk = primitive.getAttribute('POSITION')?.getCount() ?? 0;
    if (primitive.getMode() !== Primitive.Mode.TRIANGLES || Tk < 0) return skip(`${where} is not an indexed TRIANGLES primitive`);
    if (triangles + Tk > T) return skip(`the file has more triangles than the loaded mesh (degenerate ones were dropped)`);
    const indices = mesh.indices.subarray(triangles * 3, (triangles + Tk) * 3);
    const table = tables[k];
    if (table && determinant3(matrix) < 0) return skip(`a node mirrors ${where}`);
    const part = table
      ? checkStoredPieces(mesh.positions, indices, { source: stored(table.source, 'source'), sourceIndices: stored(table.sourceIndices, 'sourceIndices'), edges: stored(table.edges, 'edges') }, vertices, Vk)
      : wholePieces(indices, vertices);
    if (typeof part === 'string') return skip(`${where}: ${part}`);
    parts.push(part);
    vertexBases.push(vertices);
    triangles += Tk;
    vertices += Vk;
  }
  if (triangles !== T || vertices * 3 !== mesh.positions.length) return skip(`the file has ${triangles} triangles and ${vertices} vertices, the loaded mesh ${T} and ${mesh.positions.length / 3}`);
  if (parts.length === 1 && vertexBases[0] === 0) {
    const [p] = parts;
    return { ...model, pieces: { original: { ...mesh, indices: p.sourceIndices }, source: p.source, planes: p.planes } };
  }
  // One mesh: source triangles back to back (their vertex ids shifted to the instance's), piece sources shifted likewise.
  const S = parts.reduce((n, p) => n + p.sourceIndices.length / 3, 0);
  const sourceIndices = new Uint32Array(S * 3), source = new Uint32Array(T), planes = new Float32Array(T * PIECE_CLIP_FLOATS);
  let s0 = 0, t0 = 0;
  parts.forEach((p, k) => {
    for (let i = 0; i < p.sourceIndices.length; i++) sourceIndices[s0 * 3 + i] = p.sourceIndices[i] + vertexBases[k];
    for (let t = 0; t < p.source.length; t++) source[t0 + t] = p.source[t] + s0;
    planes.set(p.planes, t0 * PIECE_CLIP_FLOATS);
    s0 += p.sourceIndices.length / 3;
    t0 += p.source.length;
  });
  return { ...model, pieces: { original: { ...mesh, indices: sourceIndices }, source, planes } };
}

/**
 * Several primitives' orders as orders of the loaded mesh: for each sign vector, a k-way merge
 * of the instances' orders (their ids shifted by each instance's offset) by the key
 * s·centroid in the loaded mesh, largest first, ties to the lower id. Each instance's order
 * is sorted by that key to within the tolerance (its node moves and scales it evenly), and a
 * merge of such lists is too: an element taken later is at most the tolerance above the head
 * its list had when any earlier element was taken, and that head was not above it. O(T log k).
 */
function mergeOrders(parts: readonly Uint32Array[], offsets: readonly number[], centroids: Float32Array, signs: readonly Vec3[], T: number): Uint32Array {
  const n = signs.length, k = parts.length;
  const out = new Uint32Array(n * T);
  const sizes = parts.map((p) => p.length / n);
  const heap = new Int32Array(k); // instance indices, ordered by their head (key desc, id asc)
  const pos = new Int32Array(k);
  const headKey = new Float64Array(k), headId = new Float64Array(k);
  for (let o = 0; o < n; o++) {
    const [sx, sy, sz] = signs[o];
    const load = (j: number) => {
      const t = offsets[j] + parts[j][o * sizes[j] + pos[j]];
      headId[j] = t;
      headKey[j] = Math.fround(sx * centroids[t * 3] + sy * centroids[t * 3 + 1] + sz * centroids[t * 3 + 2]);
    };
    const before = (a: number, b: number) => headKey[a] > headKey[b] || (headKey[a] === headKey[b] && headId[a] < headId[b]);
    let size = 0;
    const down = (i: number) => {
      for (;;) {
        const l = 2 * i + 1, r = l + 1;
        let m = i;
        if (l < size && before(heap[l], heap[m])) m = l;
        if (r < size && before(heap[r], heap[m])) m = r;
        if (m === i) return;
        const x = heap[i]; heap[i] = heap[m]; heap[m] = x;
        i = m;
      }
    };
    for (let j = 0; j < k; j++) {
      pos[j] = 0;
      if (sizes[j] > 0) { load(j); heap[size++] = j; }
    }
    for (let i = (size >> 1) - 1; i >= 0; i--) down(i);
    for (let r = o * T; size > 0; r++) {
      const j = heap[0];
      out[r] = headId[j];
      if (++pos[j] < sizes[j]) load(j);
      else heap[0] = heap[--size];
      down(0);
    }
  }
  return out;
}

/** The accessors' values, or a message when one is not a SCALAR of unsigned integers. */
function readOrders(accessors: Accessor[], name: (i: number, a: Accessor) => string): StoredOrder[] | string {
  const out: StoredOrder[] = [];
  for (let i = 0; i < accessors.length; i++) {
    const a = accessors[i];
    const type = a.getComponentType();
    const values = a.getArray();
    if (a.getType() !== 'SCALAR' || (type !== Accessor.ComponentType.UNSIGNED_SHORT && type !== Accessor.ComponentType.UNSIGNED_INT) || a.getNormalized() || !values) {
      return `${name(i, a)} is not a SCALAR accessor of UNSIGNED_SHORT or UNSIGNED_INT`;
    }
    if (a.getSparse()) return `${name(i, a)} is sparse (orders must be stored whole)`;
    out.push({ name: name(i, a), values });
  }
  return out;
}

/**
 * How large the file's coordinates were relative to the model's half-extent: a model far
 * from its origin was stored with coarser float32 steps, and the key check must allow for
 * them (see keyTolerance). 1 + |offset| * scale in the terms of Normalisation.
 */
function sourceMagnitude(model: Model): number {
  const { offset, scale } = model.normalisation;
  return 1 + Math.max(...offset.map(Math.abs)) * scale;
}

/** True when the 3x3 part of a column-major matrix is a positive multiple of the identity (to 1e-6). */
function keepsKeyOrder(m: ArrayLike<number>): boolean {
  const s = m[0];
  if (!(s > 0)) return false;
  for (let col = 0; col < 3; col++) {
    for (let row = 0; row < 3; row++) {
      const expected = row === col ? s : 0;
      if (Math.abs(m[col * 4 + row] - expected) > 1e-6 * s) return false;
    }
  }
  return true;
}

interface Instance { matrix: ArrayLike<number>; node: string; primitive: Primitive; where: string }

/**
 * Triangle primitives as gltf.ts flattens them: the subset's instances in order, each mesh's
 * carried primitives (only triangle primitives with a POSITION are carried) in order.
 */
function triangleInstances(document: Document, subset: GltfSubset): Instance[] {
  const meshes = document.getRoot().listMeshes();
  const out: Instance[] = [];
  for (const { mesh, matrix, node } of subset.instances) {
    meshes[mesh].listPrimitives().forEach((primitive, p) => {
      out.push({ matrix, node, primitive, where: subset.meshes[mesh][p].label });
    });
  }
  return out;
}
