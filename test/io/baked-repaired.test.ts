// Repaired orders in the baked format (`repaired: true`, issue 17 / 13): the bake stores order
// repair's orders, the reader gives back exactly the in-memory repaired orders, checks them
// against the repair's bounds (core/repaired-key-bounds.ts) and refuses what breaks them,
// naming the accessor; key-order files load as before.
import { Document, WebIO } from '@gltf-transform/core';
import { beforeAll, describe, expect, it } from 'vitest';
import validator from 'gltf-validator';
import { mat4 } from 'gl-matrix';
import { orbitCamera } from '../../src/core/camera';
import { prepareModel, type Mesh, type Model } from '../../src/core/mesh';
import { buildMeshOrders, type MeshOrders } from '../../src/core/mesh-orders';
import { compareImages } from '../../src/core/metrics';
import { orderRanksWithKeys, outsideRanksWithKeys, repairOctantKeys, repairOutsideKeys } from '../../src/core/order-repair';
import {
  buildFixedOrders, expandFixedOrders, octantOf, octantSign, OUTSIDE_DIRECTIONS, type FixedOrders, type OutsideRanks,
} from '../../src/core/orders';
import { renderInOrder, renderReference } from '../../src/core/reference/render';
import { repairedKeyBounds } from '../../src/core/repaired-key-bounds';
import { triangleCentroids } from '../../src/core/sort/triangle-keys';
import { OUTSIDE_PAIR_KEYS } from '../../src/core/split/order-risk';
import { pieceMeshOrders } from '../../src/core/split/piece-stream';
import { checkOrders, keyTolerance, OCTANT_SIGNS } from '../../src/io/baked/check';
import { bakeModelFile } from '../../src/io/baked/write';
import { loadModelFile } from '../../src/io/load';
import { accessorValues, expectSameArray, joinGlb, layersObj, orderAccessor, splitGlb } from './baked-helpers';

const OBJ = layersObj(3, 0.15);

async function loadBaked(glb: Uint8Array): Promise<{ model: Model; notices: string[] }> {
  const notices: string[] = [];
  const model = await loadModelFile('layers.glb', glb, { onNotice: (m) => notices.push(m) });
  return { model, notices };
}

/** Rank -> triangle id of a loaded model's outside orders (from its index data). */
function outsideTriangleOrders(model: Model): Uint32Array {
  const ix = model.mesh.indices, T = ix.length / 3;
  const byTriple = new Map<string, number>();
  for (let t = 0; t < T; t++) byTriple.set(`${ix[t * 3]},${ix[t * 3 + 1]},${ix[t * 3 + 2]}`, t);
  const o = model.outsideOrders!.indices;
  return Uint32Array.from({ length: o.length / 3 }, (_, r) => byTriple.get(`${o[r * 3]},${o[r * 3 + 1]},${o[r * 3 + 2]}`)!);
}

/**
 * Wrong pixels (over 2/255 against the depth-sorted CPU reference) of each octant's order,
 * one camera in each corner region: the whole mesh then lies in one octant around the eye,
 * so that octant's order is the one octosort draws there (order-repair.test.ts does the same).
 */
function wrongPixelsPerOctant(mesh: Mesh, orders: FixedOrders): number[] {
  const T = mesh.indices.length / 3;
  const identity = mat4.create() as Float32Array;
  const out: number[] = [];
  for (let k = 0; k < 8; k++) {
    const cam = orbitCamera({ yaw: 45 + 90 * (k & 3), pitch: k & 4 ? 35 : -35, distance: 4.25 }, 1, 2);
    const octant = octantOf([0, 0, 0], cam.eye);
    const { min, max } = mesh.bounds;
    for (const x of [min[0], max[0]]) for (const y of [min[1], max[1]]) for (const z of [min[2], max[2]]) expect(octantOf([x, y, z], cam.eye)).toBe(octant);
    const input = {
      objects: [{ model: { mesh }, modelMatrix: identity }],
      view: cam.view, projection: cam.projection, width: 96, height: 96, alpha: 0.5,
      background: [0, 0, 0] as [number, number, number],
    };
    const drawn = renderInOrder({ ...input, order: { indices: [orders.indices.subarray(octant * 3 * T, (octant + 1) * 3 * T)] } });
    const e = compareImages(renderReference(input), drawn);
    out.push(Math.round((e.pctOver2 * e.pixels) / 100));
  }
  return out;
}

describe('a repaired bake', () => {
  let glb: Uint8Array;
  let mirroredReport: number;
  let reference: Model;
  let inMemory: MeshOrders;
  let T: number;
  beforeAll(async () => {
    const baked = await bakeModelFile('layers.obj', OBJ, { orders: 'repaired' });
    glb = baked.glb;
    mirroredReport = baked.report.mirrored;
    reference = await loadModelFile('layers.obj', OBJ);
    inMemory = buildMeshOrders(reference.mesh, { orders: 'repaired', outside: 'all' });
    T = reference.mesh.indices.length / 3;
  }, 30_000);

  it('loads to exactly the in-memory repaired orders (8 octant, 18 outside), says so, with no notice', async () => {
    const { model, notices } = await loadBaked(glb);
    expect(notices).toEqual([]);
    expect(model.fixedOrders?.repaired).toBe(true);
    expect(model.outsideOrders?.repaired).toBe(true);
    for (let o = 0; o < 8; o++) expectSameArray(model.fixedOrders!.triangleOrder[o], inMemory.orders.triangleOrder[o], `octant ${o}`);
    expectSameArray(outsideTriangleOrders(model), (inMemory.outside as OutsideRanks).triangleOrder, 'outside orders');
    // The repair did change the orders (else this would test nothing): every octant differs from the key order.
    const key = buildFixedOrders(reference.mesh);
    for (let o = 0; o < 8; o++) {
      let moved = 0;
      for (let r = 0; r < T; r++) if (key.triangleOrder[o][r] !== inMemory.orders.triangleOrder[o][r]) moved++;
      expect(moved, `octant ${o}: ranks the repair changed`).toBeGreaterThan(0);
    }
    expect(inMemory.repair!.repaired).toBeGreaterThan(0);
  });

  it('stores the flag and all 26 orders (the mirror of a repaired order is not exact on this mesh)', () => {
    const { json } = splitGlb(glb);
    const ext = json.meshes[0].primitives[0].extensions!.OCTOSORT_fixed_orders as { octants: number[]; outside: number[]; repaired?: boolean; mirrored?: boolean };
    expect(ext.repaired).toBe(true);
    expect(ext.mirrored).toBeUndefined();
    expect(ext.octants.length).toBe(8);
    expect(ext.outside.length).toBe(18);
    expect(mirroredReport).toBe(0);
  });

  it('draws the layers right in every octant where the key orders do not (CPU reference), as the in-memory repair does', async () => {
    const { model } = await loadBaked(glb);
    const baked = wrongPixelsPerOctant(model.mesh, model.fixedOrders!);
    const key = wrongPixelsPerOctant(reference.mesh, buildFixedOrders(reference.mesh));
    const repaired = wrongPixelsPerOctant(reference.mesh, expandFixedOrders(reference.mesh.indices, inMemory.orders));
    expect(baked).toEqual(repaired);
    for (let o = 0; o < 8; o++) expect(key[o], `octant ${o}: key order`).toBeGreaterThan(0);
    expect(baked).toEqual([0, 0, 0, 0, 0, 0, 0, 0]);
  });

  it("orders: 'repaired' draws the file's orders as they are (no second repair); a key bake is repaired at load", async () => {
    const { model } = await loadBaked(glb);
    expect(orderRanksWithKeys(model, 'repaired')).toBe(model.fixedOrders);
    expect(outsideRanksWithKeys(model, 'repaired')).toBe(model.outsideOrders);
    const keyFile = await loadBaked((await bakeModelFile('layers.obj', OBJ, { outside: false })).glb);
    expect(keyFile.model.fixedOrders).toBeDefined();
    expect(keyFile.model.fixedOrders!.repaired).toBeUndefined();
    const rebuilt = orderRanksWithKeys(keyFile.model, 'repaired');
    expect(rebuilt).not.toBe(keyFile.model.fixedOrders);
    for (let o = 0; o < 8; o++) expectSameArray(rebuilt.triangleOrder[o], inMemory.orders.triangleOrder[o], `rebuilt octant ${o}`);
  });

  it('passes the Khronos validator with no errors', async () => {
    const report = await validator.validateBytes(glb, { maxIssues: 100 });
    expect(report.issues.messages.filter((m) => m.severity === 0)).toEqual([]);
  });

  /** Loads a corrupted copy: one notice matching `message`; the octant orders are then left to the build. */
  async function expectRejected(corrupt: (c: ReturnType<typeof splitGlb>) => void, message: RegExp, keepsOctants = false): Promise<Model> {
    const copy = splitGlb(glb);
    corrupt(copy);
    const { model, notices } = await loadBaked(joinGlb(copy.json, copy.bin));
    expect(notices.length, notices.join('\n')).toBe(1);
    expect(notices[0]).toMatch(message);
    if (keepsOctants) expect(model.fixedOrders?.repaired).toBe(true);
    else expect(model.fixedOrders).toBeUndefined();
    expect(model.outsideOrders).toBeUndefined();
    return model;
  }

  it('a repaired order with two far ranks swapped (still a permutation) is refused, naming the accessor', async () => {
    await expectRejected(({ json, bin }) => {
      const v = accessorValues(json, bin, orderAccessor(json, 'octants', 2));
      const first = v[0];
      v[0] = v[T - 1];
      v[T - 1] = first;
    }, /^layers\.glb: OCTOSORT_fixed_orders not used: accessor \d+ \(octant 2\) is not a repaired order: rank \d+ \(triangle \d+\) has key .* building the orders instead$/);
  });

  it('a repaired order that is not a permutation is refused', async () => {
    await expectRejected(({ json, bin }) => {
      const v = accessorValues(json, bin, orderAccessor(json, 'octants', 5));
      v[10] = v[11];
    }, /accessor \d+ \(octant 5\) is not a permutation: triangle \d+ appears twice/);
  });

  it('a corrupted repaired outside order costs the outside orders only', async () => {
    await expectRejected(({ json, bin }) => {
      accessorValues(json, bin, orderAccessor(json, 'outside', 4)).reverse();
    }, /outside orders not used: accessor \d+ \(outside 4\) is not a repaired order/, true);
  });

  it('the flag removed: the repaired orders fail the key check (what a reader without repair support does), and are built', async () => {
    await expectRejected(({ json }) => {
      delete (json.meshes[0].primitives[0].extensions!.OCTOSORT_fixed_orders as { repaired?: boolean }).repaired;
    }, /accessor \d+ \(octant \d\) is not sorted farthest first/);
  });

  it('a flag that is not a boolean is refused by the shape check', async () => {
    await expectRejected(({ json }) => {
      (json.meshes[0].primitives[0].extensions!.OCTOSORT_fixed_orders as { repaired?: unknown }).repaired = 'yes';
    }, /OCTOSORT_fixed_orders\.repaired is the string .yes.; expected true or false; the orders are built instead$/);
  });
});

describe('a repaired split bake (prepare=all, drawn raster-neutrally)', () => {
  it("draws its pieces in the file's repaired orders: the same as a repair over the piece stream, with no repair at load", async () => {
    const obj = layersObj(3, 0.15, 0, true);
    const { glb } = await bakeModelFile('layers.obj', obj, { orders: 'repaired', prepare: 'all' });
    const { model, notices } = await loadBaked(glb);
    expect(notices).toEqual([]);
    const prepared = model as Model & { pieces?: unknown };
    expect(prepared.pieces).toBeDefined();
    expect(model.fixedOrders?.repaired).toBe(true);
    const T = model.mesh.indices.length / 3;
    const fromFile = pieceMeshOrders(model.mesh, true, 'ranks', 'key', model).orders;
    const rebuilt = pieceMeshOrders(model.mesh, true, 'ranks', 'repaired').orders;
    expect(fromFile.repair).toBeUndefined(); // not built
    expect(rebuilt.repair!.repaired).toBeGreaterThan(0);
    for (let o = 0; o < 8; o++) expectSameArray(fromFile.orders.triangleOrder[o], rebuilt.orders.triangleOrder[o], `octant ${o}`);
    expectSameArray((fromFile.outside as OutsideRanks).triangleOrder, (rebuilt.outside as OutsideRanks).triangleOrder, 'outside orders');
    expectSameArray(fromFile.orders.reach, rebuilt.orders.reach, 'reach data');
    // WebGPU's form: index data over the piece stream (3t + k), from the same orders.
    const expanded = pieceMeshOrders(model.mesh, true, 'expanded', 'repaired', model).orders;
    expect(expanded.repair).toBeUndefined();
    expectSameArray(expanded.orders.indices!, expandFixedOrders(Uint32Array.from({ length: 3 * T }, (_, i) => i), rebuilt.orders).indices, 'expanded octant orders');
    // Key orders asked for, the file's repaired ones are what it says to draw; a key-order split bake is rebuilt for 'repaired'.
    const keyBake = await loadBaked((await bakeModelFile('layers.obj', obj, { prepare: 'all' })).glb);
    expect(pieceMeshOrders(keyBake.model.mesh, false, 'ranks', 'key', keyBake.model).orders.orders.triangleOrder).toBe(keyBake.model.fixedOrders!.triangleOrder);
    expect(pieceMeshOrders(keyBake.model.mesh, false, 'ranks', 'repaired', keyBake.model).orders.repair).toBeDefined();
  }, 30_000);
});

describe('a repaired glTF scene of two primitives (moved and evenly scaled nodes)', () => {
  it("merges the primitives' repaired orders: each part keeps its stored order, the result is marked repaired", async () => {
    const layers = (await loadModelFile('layers.obj', OBJ)).mesh;
    const doc = new Document();
    const buffer = doc.createBuffer();
    const prim = () => doc.createPrimitive()
      .setAttribute('POSITION', doc.createAccessor().setType('VEC3').setArray(Float32Array.from(layers.positions)).setBuffer(buffer))
      .setIndices(doc.createAccessor().setType('SCALAR').setArray(Uint16Array.from(layers.indices)).setBuffer(buffer));
    const scene = doc.createScene();
    scene.addChild(doc.createNode('left').setMesh(doc.createMesh('a').addPrimitive(prim())));
    scene.addChild(doc.createNode('right').setMesh(doc.createMesh('b').addPrimitive(prim())).setTranslation([0.3, 2.5, 0.1]).setScale([0.5, 0.5, 0.5]));
    const { glb } = await bakeModelFile('two.glb', await new WebIO().writeBinary(doc), { orders: 'repaired', outside: false });
    const notices: string[] = [];
    const model = await loadModelFile('two.glb', glb, { onNotice: (m) => notices.push(m) });
    expect(notices).toEqual([]);
    expect(model.fixedOrders?.repaired).toBe(true);
    const { json, bin } = splitGlb(glb);
    const n = layers.indices.length / 3;
    expect(model.mesh.indices.length / 3).toBe(2 * n);
    json.meshes.forEach((mesh, k) => {
      const ext = mesh.primitives[0].extensions!.OCTOSORT_fixed_orders as { octants: number[]; repaired?: boolean };
      expect(ext.repaired).toBe(true);
      for (let o = 0; o < 8; o++) {
        const stored = accessorValues(json, bin, ext.octants[o]);
        // The merged order restricted to part k (ids k*n .. k*n + n - 1) is part k's stored order.
        const part = Array.from(model.fixedOrders!.triangleOrder[o]).filter((t) => t >= k * n && t < (k + 1) * n).map((t) => t - k * n);
        expectSameArray(part, stored, `mesh ${k} octant ${o}`);
      }
    });
  }, 30_000);
});

describe('a repaired bake whose repair moved no key', () => {
  it('is stored mirrored (the mirror is then exact: half the orders) and loads to the in-memory repaired orders', async () => {
    // One flat grid: coplanar pairs never occlude, so nothing is wrong under the key and no key moves.
    const n = 4, v: string[] = [], f: string[] = [];
    for (let j = 0; j <= n; j++) for (let i = 0; i <= n; i++) v.push(`v ${i} ${j} 0`);
    for (let j = 0; j < n; j++) for (let i = 0; i < n; i++) { const a = 1 + j * (n + 1) + i; f.push(`f ${a} ${a + 1} ${a + n + 2}`, `f ${a} ${a + n + 2} ${a + n + 1}`); }
    const obj = new TextEncoder().encode(`${v.join('\n')}\n${f.join('\n')}\n`);
    const { glb, report } = await bakeModelFile('sheet.obj', obj, { orders: 'repaired' });
    expect(report.mirrored).toBe(1);
    const ext = splitGlb(glb).json.meshes[0].primitives[0].extensions!.OCTOSORT_fixed_orders as { octants: number[]; outside: number[]; repaired?: boolean; mirrored?: boolean };
    expect([ext.repaired, ext.mirrored, ext.octants.length, ext.outside.length]).toEqual([true, true, 4, 9]);
    const { model, notices } = await loadBaked(glb);
    expect(notices).toEqual([]);
    const built = buildMeshOrders((await loadModelFile('sheet.obj', obj)).mesh, { orders: 'repaired', outside: 'all' });
    expect(built.repair!.movedKeys).toBe(0);
    expect(model.fixedOrders?.repaired).toBe(true);
    for (let o = 0; o < 8; o++) expectSameArray(model.fixedOrders!.triangleOrder[o], built.orders.triangleOrder[o], `octant ${o}`);
    expectSameArray(outsideTriangleOrders(model), (built.outside as OutsideRanks).triangleOrder, 'outside orders');
  });
});

describe('older (key-order) files', () => {
  it('load as before: no flag, key orders, mirrored; marked repaired they still pass (key orders lie within the bounds)', async () => {
    const glb = (await bakeModelFile('layers.obj', OBJ, { outside: false })).glb;
    const { json, bin } = splitGlb(glb);
    const ext = json.meshes[0].primitives[0].extensions!.OCTOSORT_fixed_orders as { repaired?: boolean; mirrored?: boolean };
    expect(ext.repaired).toBeUndefined();
    expect(ext.mirrored).toBe(true);
    const reference = await loadModelFile('layers.obj', OBJ);
    const plain = await loadBaked(glb);
    expect(plain.notices).toEqual([]);
    const key = buildFixedOrders(reference.mesh);
    for (let o = 0; o < 8; o++) expectSameArray(plain.model.fixedOrders!.triangleOrder[o], key.triangleOrder[o], `octant ${o}`);
    ext.repaired = true;
    const marked = await loadBaked(joinGlb(json, bin));
    expect(marked.notices).toEqual([]);
    expect(marked.model.fixedOrders!.repaired).toBe(true);
    for (let o = 0; o < 8; o++) expectSameArray(marked.model.fixedOrders!.triangleOrder[o], key.triangleOrder[o], `marked octant ${o}`);
  });
});

describe('the bound check (checkOrders with repairedKeyBounds)', () => {
  /** Three small triangles with centroids at x = 2, 1, 0 (key x for octant 1, s = (+1, -1, -1)). */
  const three: Mesh = prepareModel('three', 'test', {
    positions: [2, 0, 0, 2.01, 0, 0, 2, 0.01, 0, 1, 0, 0, 1.01, 0, 0, 1, 0.01, 0, 0, 0, 0, 0.01, 0, 0, 0, 0.01, 0],
    indices: [0, 1, 2, 3, 4, 5, 6, 7, 8],
  }, { keepUnits: true }).mesh;
  const c = triangleCentroids(three);
  const check = (order: number[], bounds: number[]) => checkOrders(three, [{ name: 'order', values: order }], [octantSign(1)], 0, c, undefined, bounds);

  it('accepts an order iff keys within the bounds sort it: the swap of keys 1 and 0 needs bounds summing to 1', () => {
    expect(check([0, 1, 2], [0, 0, 0])).toBeNull();
    // Triangle 2 (key 0) before triangle 1 (key 1): keys k' with k'(2) >= k'(1) exist iff b1 + b2 >= 1.
    expect(check([0, 2, 1], [0, 0.5, 0.51])).toBeNull();
    expect(check([0, 2, 1], [0, 0.5, 0.49])).toMatch(/^order is not a repaired order: rank 2 \(triangle 1\)/);
    // The ceiling is the running minimum, not the previous rank's: triangle 2 first (key 0,
    // bound 0.6) caps every later rank at 0.6, although triangle 0 (key 2, bound 1.5) after it
    // would allow up to 3.5.
    expect(check([2, 0, 1], [1.5, 0.45, 0.6])).toBeNull();
    expect(check([2, 0, 1], [1.5, 0.1, 0.6])).toMatch(/rank 2 \(triangle 1\)/);
    expect(check([2, 0, 1], [1.3, 0.45, 0.6])).toMatch(/rank 1 \(triangle 0\)/);
  });

  it("the repair's keys of both families lie within the bounds (the contract the reader relies on), and its orders pass", async () => {
    for (const bytes of [OBJ, layersObj(4, 0.05, 0.02)]) {
      const mesh = (await loadModelFile('layers.obj', bytes)).mesh;
      const n = mesh.indices.length / 3;
      const centroids = triangleCentroids(mesh);
      const bounds = repairedKeyBounds(mesh, centroids, 0);
      let moved = 0;
      for (const [family, keys] of [['octant', repairOctantKeys(mesh.positions, mesh.indices).keys], ['outside', repairOutsideKeys(mesh.positions, mesh.indices).keys]] as const) {
        const signs = family === 'octant' ? [0, 1, 2, 3].map((o) => OCTANT_SIGNS[o]) : OUTSIDE_PAIR_KEYS;
        signs.forEach((s, o) => {
          for (let t = 0; t < n; t++) {
            const k = Math.fround(s[0] * centroids[t * 3] + s[1] * centroids[t * 3 + 1] + s[2] * centroids[t * 3 + 2]);
            if (keys[o * n + t] !== k) moved++;
            expect(Math.abs(keys[o * n + t] - k), `${family} pair ${o} triangle ${t}`).toBeLessThanOrEqual(bounds[t]);
          }
        });
      }
      expect(moved).toBeGreaterThan(0);
      const built = buildMeshOrders(mesh, { orders: 'repaired', outside: 'all' });
      const tolerance = keyTolerance(mesh);
      const withTolerance = repairedKeyBounds(mesh, centroids, tolerance);
      const octants = built.orders.triangleOrder.map((values, o) => ({ name: `octant ${o}`, values }));
      expect(checkOrders(mesh, octants, OCTANT_SIGNS, tolerance, centroids, undefined, withTolerance)).toBeNull();
      expect(checkOrders(mesh, octants, OCTANT_SIGNS, tolerance, centroids)).toMatch(/is not sorted farthest first/);
      const outside = (built.outside as OutsideRanks).triangleOrder;
      const outsideOrders = OUTSIDE_DIRECTIONS.map((_, k) => ({ name: `outside ${k}`, values: outside.subarray(k * n, (k + 1) * n) }));
      expect(checkOrders(mesh, outsideOrders, OUTSIDE_DIRECTIONS, tolerance, centroids, undefined, withTolerance)).toBeNull();
    }
  }, 30_000);
});
