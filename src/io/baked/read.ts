// Reading the baked format into the project's Model. The loader (load.ts) flattens a glTF
// scene into one mesh; the file's orders are per primitive, in the primitive's own space, so
// they are the Model's orders exactly when the scene draws one triangle primitive once and
// the flattening (node transform, then normalisation) maps that space to model space by a
// translation and a positive uniform scale, which keeps every key order. Anything else (and
// anything that fails check.ts) leaves the Model without orders, so the methods build them as
// for any file, and a notice says why.
import { Accessor, Primitive, type Document, type Node as GltfNode } from '@gltf-transform/core';
import { EXTMeshoptCompression } from '@gltf-transform/extensions';
import type { Model } from '../../core/mesh';
import { fixedOrdersFromTriangleOrders, OCTANTS, OUTSIDE_ORDER_COUNT, outsideOrdersFromTriangleOrders } from '../../core/orders';
import { triangleCentroids } from '../../core/sort/triangle-keys';
import type { GltfReadHooks } from '../gltf';
import { checkOrders, keyTolerance, OCTANT_SIGNS, OUTSIDE_SIGNS, type StoredOrder } from './check';
import { BakedOrders, OctosortFixedOrders, OCTOSORT_FIXED_ORDERS } from './extension';
import { getMeshoptDecoder } from './meshopt';
import { mirroredOrderByKeys } from './mirror';

const TRIANGLE_MODES = new Set<number>([Primitive.Mode.TRIANGLES, Primitive.Mode.TRIANGLE_STRIP, Primitive.Mode.TRIANGLE_FAN]);

/** What a glTF read needs to also read the baked orders, and what to do with them after. */
export interface BakedReader {
  readonly hooks: GltfReadHooks;
  /** The model with the file's orders attached when they are usable; `notice` hears why not. */
  attach(model: Model, notice: (message: string) => void): Model;
}

/**
 * A reader for a glTF or GLB whose JSON names OCTOSORT_fixed_orders or EXT_meshopt_compression,
 * or null for any other file (which then loads exactly as before). Looks at the JSON text only.
 */
export async function bakedReaderFor(bytes: Uint8Array): Promise<BakedReader | null> {
  const json = jsonText(bytes);
  const baked = json.includes(OCTOSORT_FIXED_ORDERS);
  const meshopt = json.includes('EXT_meshopt_compression');
  if (!baked && !meshopt) return null;
  let document: Document | null = null;
  const hooks: GltfReadHooks = {
    extensions: [OctosortFixedOrders, EXTMeshoptCompression],
    dependencies: meshopt ? { 'meshopt.decoder': await getMeshoptDecoder() } : undefined,
    onDocument: (d) => { document = d; },
  };
  return {
    hooks,
    attach: (model, notice) => {
      if (!document || !baked) return model;
      try {
        return attachOrders(document, model, notice);
      } catch (error) {
        // A malformed extension must never stop the mesh from loading.
        notice(`${OCTOSORT_FIXED_ORDERS}: ${error instanceof Error ? error.message : String(error)}; building the orders instead`);
        return model;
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

function attachOrders(document: Document, model: Model, notice: (message: string) => void): Model {
  const fallback = (why: string) => { notice(`${OCTOSORT_FIXED_ORDERS} not used: ${why}; building the orders instead`); return model; };
  const instances = triangleInstances(document);
  const withOrders = instances.filter((i) => i.primitive.getExtension(OCTOSORT_FIXED_ORDERS));
  if (withOrders.length === 0) return model;
  if (instances.length !== 1) {
    return fallback(`the scene draws ${instances.length} triangle primitives, which the loader merges into one mesh (the stored orders are per primitive)`);
  }
  const { node, primitive, where } = instances[0];
  const orders = primitive.getExtension<BakedOrders>(OCTOSORT_FIXED_ORDERS) as BakedOrders;
  if (orders.problem) return fallback(orders.problem);
  if (primitive.getMode() !== Primitive.Mode.TRIANGLES || !primitive.getIndices()) return fallback(`${where} is not an indexed TRIANGLES primitive`);
  const T = model.mesh.indices.length / 3;
  const stored = (primitive.getIndices() as Accessor).getCount() / 3;
  if (stored !== T) return fallback(`${where} has ${stored} triangles but ${stored - T} of them are degenerate in the loaded mesh`);
  if (node && !keepsKeyOrder(node.getWorldMatrix())) return fallback(`node '${node.getName()}' rotates, mirrors or scales ${where} unevenly, so its orders are not the loaded mesh's`);

  const accessorName = (what: string) => (i: number, a: Accessor) => `accessor ${document.getRoot().listAccessors().indexOf(a)} (${what} ${i})`;
  const mirrored = orders.getMirrored();
  const half = (n: number) => (mirrored ? n / 2 : n);
  const octants = orders.listOctants();
  if (octants.length !== half(OCTANTS)) return fallback(`${where}: ${octants.length} octant orders, expected ${half(OCTANTS)}${mirrored ? ' (mirrored)' : ''}`);
  const tolerance = keyTolerance(model.mesh, sourceMagnitude(model));
  const centroids = triangleCentroids(model.mesh);
  const octantValues = readOrders(octants, accessorName('octant'));
  if (typeof octantValues === 'string') return fallback(octantValues);
  const octantKeys = keyArrays(mirrored, octants.length, T);
  const bad = checkOrders(model.mesh, octantValues, OCTANT_SIGNS.slice(0, octants.length), tolerance, centroids, octantKeys);
  if (bad) return fallback(bad);
  const fixedOrders = fixedOrdersFromTriangleOrders(model.mesh, complete(octantValues, OCTANT_SIGNS.length, octantKeys, T));

  const outside = orders.listOutside();
  if (outside.length === 0) return { ...model, fixedOrders };
  const keepOctants = (why: string) => { notice(`${OCTOSORT_FIXED_ORDERS} outside orders not used: ${why}; the octant orders are`); return { ...model, fixedOrders }; };
  if (outside.length !== half(OUTSIDE_ORDER_COUNT)) return keepOctants(`${where}: ${outside.length} outside orders, expected ${half(OUTSIDE_ORDER_COUNT)}${mirrored ? ' (mirrored)' : ''}`);
  const outsideValues = readOrders(outside, accessorName('outside'));
  if (typeof outsideValues === 'string') return keepOctants(outsideValues);
  const outsideKeys = keyArrays(mirrored, outside.length, T);
  const badOutside = checkOrders(model.mesh, outsideValues, OUTSIDE_SIGNS.slice(0, outside.length), tolerance, centroids, outsideKeys);
  if (badOutside) return keepOctants(badOutside);
  return { ...model, fixedOrders, outsideOrders: outsideOrdersFromTriangleOrders(model.mesh, complete(outsideValues, OUTSIDE_SIGNS.length, outsideKeys, T)) };
}

/** Where checkOrders leaves each stored order's keys by rank, when mirroring will need them. */
function keyArrays(mirrored: boolean, n: number, T: number): Float32Array[] | undefined {
  return mirrored ? Array.from({ length: n }, () => new Float32Array(T)) : undefined;
}

/**
 * All n orders back to back: the stored ones, and when mirrored (keys given) the second half,
 * order n - 1 - i being the mirror of order i (its sign vector is the negation). A mirror
 * needs no check of its own: reversing a sequence and negating its keys keeps "no rank climbs
 * above an earlier one by more than the tolerance", and a reversed permutation is one.
 */
function complete(stored: readonly StoredOrder[], n: number, keys: readonly Float32Array[] | undefined, T: number): Uint32Array {
  const all = new Uint32Array(n * T);
  stored.forEach((o, i) => all.set(o.values, i * T));
  if (keys) for (let i = 0; i < n / 2; i++) all.set(mirroredOrderByKeys(stored[i].values, keys[i]), (n - 1 - i) * T);
  return all;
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

interface Instance { node: GltfNode | null; primitive: Primitive; where: string }

/** Triangle primitives as the loader (gltf.ts) flattens them: default scene's nodes, or every mesh without scenes. */
function triangleInstances(document: Document): Instance[] {
  const root = document.getRoot();
  const scene = root.getDefaultScene() ?? root.listScenes()[0];
  const out: Instance[] = [];
  const add = (node: GltfNode | null, mesh: NonNullable<ReturnType<GltfNode['getMesh']>>) => {
    mesh.listPrimitives().forEach((primitive, p) => {
      if (TRIANGLE_MODES.has(primitive.getMode()) && primitive.getAttribute('POSITION')) {
        out.push({ node, primitive, where: `mesh '${mesh.getName() || root.listMeshes().indexOf(mesh)}' primitive ${p}` });
      }
    });
  };
  if (scene) scene.traverse((node) => { const mesh = node.getMesh(); if (mesh) add(node, mesh); });
  else for (const mesh of root.listMeshes()) add(null, mesh);
  return out;
}
