import { BufferAttribute, BufferGeometry, type InterleavedBufferAttribute } from 'three';
import { orderIndexData, type MeshOrders } from '../core/mesh-orders';
import type { MeshInput } from '../core/prepare-orders';

type AnyAttribute = BufferAttribute | InterleavedBufferAttribute;

/**
 * The geometry as octosort's core takes it: positions as float32 (any attribute type,
 * interleaved or normalised, read through three's accessors), 32-bit indices. A non-indexed
 * geometry gets the index 0..n-1 (triangle i is vertices 3i..3i+2; nothing is welded).
 */
export function readGeometry(g: BufferGeometry): MeshInput {
  const positions = toFloat32(g.getAttribute('position'));
  const normalAttr = g.getAttribute('normal');
  const normals = normalAttr && normalAttr.itemSize === 3 ? toFloat32(normalAttr) : undefined;
  const index = g.index;
  const count = index ? index.count : positions.length / 3;
  const indices = new Uint32Array(count);
  if (index) for (let i = 0; i < count; i++) indices[i] = index.getX(i);
  else for (let i = 0; i < count; i++) indices[i] = i;
  return normals ? { positions, indices, normals } : { positions, indices };
}

/** An attribute's values as float32, denormalised (three's getComponent). */
export function toFloat32(a: AnyAttribute): Float32Array {
  const n = a.itemSize, out = new Float32Array(a.count * n);
  for (let v = 0; v < a.count; v++) for (let c = 0; c < n; c++) out[v * n + c] = a.getComponent(v, c);
  return out;
}

/** The index attribute octosort draws from: every order back to back (orderIndexData's layout). */
export function orderIndex(m: MeshOrders): BufferAttribute {
  return new BufferAttribute(orderIndexData(m), 1);
}

/** Gathers itemSize values per vertex through a vertex map (duplicated vertices). */
export function gather(values: Float32Array, itemSize: number, vertexOf: Uint32Array): Float32Array {
  const out = new Float32Array(vertexOf.length * itemSize);
  for (let v = 0; v < vertexOf.length; v++) for (let c = 0; c < itemSize; c++) out[v * itemSize + c] = values[vertexOf[v] * itemSize + c];
  return out;
}
