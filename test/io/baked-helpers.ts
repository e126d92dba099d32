// Builders and byte surgery for the baked-format tests: every file under test is made here.
import { expect } from 'vitest';
import type { Mesh } from '../../src/core/mesh';
import type { FixedOrders, OutsideOrders } from '../../src/core/orders';

/** A small OBJ in code: a bumpy grid (sloped, so keys have few ties) and a second grid crossing it. */
export function crossingGridsObj(n = 12): Uint8Array {
  const lines: string[] = [];
  let v = 0;
  const grid = (at: (i: number, j: number) => [number, number, number]) => {
    const base = v;
    for (let j = 0; j <= n; j++) for (let i = 0; i <= n; i++) { lines.push(`v ${at(i, j).join(' ')}`); v++; }
    for (let j = 0; j < n; j++) {
      for (let i = 0; i < n; i++) {
        const a = base + j * (n + 1) + i + 1, b = a + 1, c = a + n + 1, d = c + 1;
        lines.push(`f ${a} ${b} ${d}`, `f ${a} ${d} ${c}`);
      }
    }
  };
  grid((i, j) => [i / n, j / n, 0.1 * Math.sin(i * 0.7) * Math.cos(j * 0.5)]);
  grid((i, j) => [i / n + 0.03, 0.5 + 0.02 * j / n, -0.5 + j / n]); // crosses the first
  return new TextEncoder().encode(lines.join('\n') + '\n');
}

/** The JSON and BIN chunks of a GLB (as our writer makes it: JSON chunk, then BIN). */
export function splitGlb(glb: Uint8Array): { json: GltfJson; bin: Uint8Array } {
  const view = new DataView(glb.buffer, glb.byteOffset, glb.byteLength);
  const jsonLength = view.getUint32(12, true);
  const json = JSON.parse(new TextDecoder().decode(glb.subarray(20, 20 + jsonLength))) as GltfJson;
  const binStart = 20 + jsonLength;
  const binLength = view.getUint32(binStart, true);
  return { json, bin: glb.slice(binStart + 8, binStart + 8 + binLength) };
}

export function joinGlb(json: GltfJson, bin: Uint8Array): Uint8Array {
  let text = JSON.stringify(json);
  while (text.length % 4) text += ' ';
  const jsonBytes = new TextEncoder().encode(text);
  const binPadded = new Uint8Array(Math.ceil(bin.length / 4) * 4);
  binPadded.set(bin);
  const total = 12 + 8 + jsonBytes.length + 8 + binPadded.length;
  const out = new Uint8Array(total);
  const view = new DataView(out.buffer);
  view.setUint32(0, 0x46546c67, true); view.setUint32(4, 2, true); view.setUint32(8, total, true);
  view.setUint32(12, jsonBytes.length, true); view.setUint32(16, 0x4e4f534a, true);
  out.set(jsonBytes, 20);
  const b = 20 + jsonBytes.length;
  view.setUint32(b, binPadded.length, true); view.setUint32(b + 4, 0x004e4942, true);
  out.set(binPadded, b + 8);
  return out;
}

export interface GltfJson {
  extensionsUsed?: string[];
  extensionsRequired?: string[];
  accessors: { bufferView?: number; byteOffset?: number; count: number; componentType: number; type: string }[];
  bufferViews: { buffer: number; byteOffset?: number; byteLength: number }[];
  meshes: { name?: string; primitives: { extensions?: Record<string, { octants: number[]; outside?: number[]; mirrored?: boolean }> }[] }[];
  [key: string]: unknown;
}

/** The accessor index of octant order o (or outside order k) of the first primitive. */
export function orderAccessor(json: GltfJson, which: 'octants' | 'outside', i: number): number {
  return json.meshes[0].primitives[0].extensions!.OCTOSORT_fixed_orders[which]![i];
}

/** A live view of an accessor's values inside `bin` (uint16 or uint32), to corrupt in place. */
export function accessorValues(json: GltfJson, bin: Uint8Array, accessor: number): Uint16Array | Uint32Array {
  const a = json.accessors[accessor];
  const view = json.bufferViews[a.bufferView!];
  const offset = (view.byteOffset ?? 0) + (a.byteOffset ?? 0);
  return a.componentType === 5123 ? new Uint16Array(bin.buffer, bin.byteOffset + offset, a.count) : new Uint32Array(bin.buffer, bin.byteOffset + offset, a.count);
}

/** Byte equality of typed arrays, with a useful failure message (first differing index). */
export function expectSameArray(actual: ArrayLike<number>, expected: ArrayLike<number>, what: string): void {
  expect(actual.length, `${what}: length`).toBe(expected.length);
  let first = -1;
  for (let i = 0; i < expected.length; i++) if (!Object.is(actual[i], expected[i])) { first = i; break; }
  expect(first, `${what}: first difference at ${first} (${actual[first]} vs ${expected[first]})`).toBe(-1);
}

/**
 * Triangle orders byte for byte; index buffers too unless `rotated` (a codec may rotate a
 * triangle's corners: same triangle, same winding); reach byte for byte, or within
 * `reachTolerance` when the positions it is computed from differ by float32 rounding.
 */
export function expectSameOrders(actual: FixedOrders, expected: FixedOrders, options: { reachTolerance?: number; rotated?: boolean } = {}): void {
  expect(actual.triangleCount).toBe(expected.triangleCount);
  for (let o = 0; o < 8; o++) expectSameArray(actual.triangleOrder[o], expected.triangleOrder[o], `triangle order ${o}`);
  if (options.rotated) expectSameTriangles(actual.indices, expected.indices, 'fixed order indices');
  else expectSameArray(actual.indices, expected.indices, 'fixed order indices');
  if (!options.reachTolerance) expectSameArray(actual.reach, expected.reach, 'reach');
  else {
    let worst = 0;
    for (let i = 0; i < expected.reach.length; i++) worst = Math.max(worst, Math.abs(actual.reach[i] - expected.reach[i]));
    expect(worst, 'reach').toBeLessThanOrEqual(options.reachTolerance);
  }
}

/** The same triangles in the same order, each possibly rotated (a, b, c) -> (b, c, a): winding kept. */
export function expectSameTriangles(actual: ArrayLike<number>, expected: ArrayLike<number>, what: string): void {
  expect(actual.length, `${what}: length`).toBe(expected.length);
  let first = -1;
  for (let t = 0; t < expected.length && first < 0; t += 3) {
    const [a, b, c] = [expected[t], expected[t + 1], expected[t + 2]];
    const [x, y, z] = [actual[t], actual[t + 1], actual[t + 2]];
    const same = (x === a && y === b && z === c) || (x === b && y === c && z === a) || (x === c && y === a && z === b);
    if (!same) first = t / 3;
  }
  expect(first, `${what}: first triangle that differs beyond a rotation`).toBe(-1);
}

export function expectSameOutside(actual: OutsideOrders | undefined, expected: OutsideOrders, rotated = false): void {
  expect(actual, 'outside orders attached').toBeDefined();
  if (rotated) expectSameTriangles(actual!.indices, expected.indices, 'outside order indices');
  else expectSameArray(actual!.indices, expected.indices, 'outside order indices');
}

export function expectCloseMesh(actual: Mesh, expected: Mesh, tolerance: number): void {
  expectSameArray(actual.indices, expected.indices, 'mesh indices');
  expect(actual.positions.length).toBe(expected.positions.length);
  let worst = 0;
  for (let i = 0; i < expected.positions.length; i++) worst = Math.max(worst, Math.abs(actual.positions[i] - expected.positions[i]));
  expect(worst).toBeLessThanOrEqual(tolerance);
}

/**
 * Two pairs of n x n grids as an OBJ, one grid at z = 0 and one at z = gap shifted by (dx, dy)
 * per pair (order-repair.test.ts's layers): the key order is wrong somewhere in every octant,
 * the repair fixes them. `jitter` moves every coordinate a little (no key ties); `crossing`
 * adds a quad that cuts through the first pair (something for the split to do).
 */
export function layersObj(n: number, gap: number, jitter = 0, crossing = false): Uint8Array {
  const v: string[] = [], f: string[] = [];
  let base = 1, seed = 7;
  const rnd = () => { seed = (seed * 16807) % 2147483647; return (seed / 2147483647 - 0.5) * jitter; };
  for (const [x0, y0, dx, dy] of [[-1.2, 0, 0.3, -0.1], [1.2, 0, 0.3, 0.1]]) {
    for (const [z, ex, ey] of [[0, 0, 0], [gap, dx, dy]]) {
      for (let j = 0; j <= n; j++) for (let i = 0; i <= n; i++) v.push(`v ${x0 - 1 + (2 * i) / n + ex + rnd()} ${y0 - 1 + (2 * j) / n + ey + rnd()} ${z + rnd() * 0.1}`);
      for (let j = 0; j < n; j++) {
        for (let i = 0; i < n; i++) {
          const a = base + j * (n + 1) + i;
          f.push(`f ${a} ${a + 1} ${a + n + 2}`, `f ${a} ${a + n + 2} ${a + n + 1}`);
        }
      }
      base += (n + 1) * (n + 1);
    }
  }
  if (crossing) {
    // A vertical quad through both layers of the first pair: the split (prepare=all) cuts them.
    v.push('v -2 0.1 -0.1', 'v -0.4 0.1 -0.1', 'v -0.4 0.1 0.25', 'v -2 0.1 0.25');
    f.push(`f ${base} ${base + 1} ${base + 2}`, `f ${base} ${base + 2} ${base + 3}`);
  }
  return new TextEncoder().encode(`${v.join('\n')}\n${f.join('\n')}\n`);
}
