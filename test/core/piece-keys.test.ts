// Issue 17 (a8v): each split piece's key chosen per order between its own and its source's
// (core/split/piece-keys.ts, PrepareMeshOptions.pieceKeys 'chosen'), measured on the CPU twin of
// a raster-neutral octosort frame (test/support/neutral-draw.ts: the product's orders through
// pieceMeshOrders, the piece test, 4 sub-pixel bits).
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { computeBounds, type Mesh } from '../../src/core/mesh';
import { buildMeshOrders, type MeshOrders } from '../../src/core/mesh-orders';
import { prepareOrders } from '../../src/core/prepare-orders';
import { pieceMeshOrders } from '../../src/core/split/piece-stream';
import { OUTSIDE_DIRECTIONS, OUTSIDE_ORDER_COUNT, type OutsideRanks } from '../../src/core/orders';
import { triangleCentroids } from '../../src/core/sort/triangle-keys';
import { prepareMesh, type PrepareMeshOptions } from '../../src/core/split/index';
import { pieceClipPlanes } from '../../src/core/split/piece-clip';
import { choosePieceKeys } from '../../src/core/split/piece-keys';
import { cameraForView, type ViewSpec } from '../../src/core/view';
import type { Mat4 } from '../../src/core/vec';
import { loadScene } from '../../src/io/scenes';
import { neutralDrawData, neutralFrame } from '../support/neutral-draw';

describe('chosen piece keys', () => {
  it('folded-sheet, Test-path frames 90 and 450, alpha 1: with chosen keys not worse than none at both views, without them worse', async () => {
    // The configuration where prepare=all was worse than none (issue 17's table: 0.0799% ->
    // 0.1035%): bisected sheet halves whose own keys pass an unsplit partner's key in the outside
    // order (0,-1,0). The sampled estimate gives those sources their own key back there.
    const scene = await loadScene('stress:folded-sheet');
    const o = scene.objects[0];
    const views: ViewSpec[] = [90, 450].map((frame) => ({ kind: 'test', frame }));
    const run = (options: PrepareMeshOptions | null) => {
      const prepared = options ? prepareMesh(o.model.mesh, options) : null;
      const data = neutralDrawData({ original: o.model.mesh, modelMatrix: o.modelMatrix, prepared });
      return { prepared, perView: views.map((v) => neutralFrame([data], cameraForView(v, scene.radius, 1), 512, 1)) };
    };
    // The one-sided close-layer rule (the default until the eighth session) makes this case; the
    // default now refines both layers to the gap and is better than none here by itself.
    const closeLayers = { factor: 4, rounds: 1, minEdgeOfMedian: 1, minFacing: 0.5 };
    const none = run(null), own = run({ mode: 'all', closeLayers }), chosen = run({ mode: 'all', closeLayers, pieceKeys: 'chosen' });
    expect(chosen.prepared!.mesh.indices.length).toBe(own.prepared!.mesh.indices.length); // no triangle added
    expect(chosen.prepared!.report.pieceKeys!.inherited).toBeGreaterThan(0);
    for (let i = 0; i < views.length; i++) {
      expect(none.perView[i].over2).toBeGreaterThan(0);
      expect(own.perView[i].over2).toBeGreaterThan(none.perView[i].over2);
      expect(chosen.perView[i].over2).toBeLessThanOrEqual(none.perView[i].over2);
      expect(chosen.perView[i].notKeptOnce).toBe(0);
    }
  }, 120_000);

  it('the sampler is deterministic: the same keys twice, other keys with another seed', async () => {
    const mesh = (await loadScene('stress:folded-sheet')).objects[0].model.mesh;
    const r = prepareMesh(mesh, { mode: 'all' });
    const input = { original: mesh, split: r.mesh, source: r.source, planes: pieceClipPlanes(mesh, r.mesh, r.source, r.reference) };
    const a = choosePieceKeys(input, { samples: 8 }), b = choosePieceKeys(input, { samples: 8 }), c = choosePieceKeys(input, { samples: 8, seed: 2 });
    expect(a.report.lines).toBeGreaterThan(0);
    expect(Buffer.from(b.octant.buffer).equals(Buffer.from(a.octant.buffer))).toBe(true);
    expect(Buffer.from(b.outside.buffer).equals(Buffer.from(a.outside.buffer))).toBe(true);
    expect(b.report).toEqual(a.report);
    expect(Buffer.from(c.outside.buffer).equals(Buffer.from(a.outside.buffer)) && Buffer.from(c.octant.buffer).equals(Buffer.from(a.octant.buffer))).toBe(false);
  }, 60_000);

  it('one path: prepareOrders (octosort/worker, octosort/three) builds the orders pieceMeshOrders draws in memory, with the chosen keys', async () => {
    const mesh = (await loadScene('stress:folded-sheet')).objects[0].model.mesh;
    const input = { positions: mesh.positions, indices: mesh.indices, normals: mesh.normals };
    const chosen = prepareOrders(input, { prepare: 'all', pieceKeys: 'chosen', outside: 'all' });
    const own = prepareOrders(input, { prepare: 'all', outside: 'all' });
    expect(chosen.pieces!.keys).toBeDefined();
    expect(own.pieces!.keys).toBeUndefined();
    const split: Mesh = { positions: chosen.positions, normals: chosen.normals!, indices: chosen.indices, bounds: computeBounds(chosen.positions) };
    const memory = pieceMeshOrders(split, true, 'ranks', 'key', { pieces: { keys: chosen.pieces!.keys! } }).orders;
    const ranks = (m: MeshOrders) => [...m.orders.triangleOrder.flatMap((x) => [...x]), ...(m.outside as OutsideRanks).triangleOrder];
    expect(ranks(chosen.orders)).toEqual(ranks(memory));
    expect(ranks(chosen.orders)).not.toEqual(ranks(own.orders));
  }, 60_000);

  it('buildMeshOrders: given keys equal to s·centroid give the key orders; wrong lengths and orders "repaired" are refused', () => {
    const positions = Float32Array.from({ length: 60 * 9 }, (_, i) => Math.sin(i * 12.9898) * 43758.5453 % 1);
    const indices = Uint32Array.from({ length: 60 * 3 }, (_, i) => i);
    const T = 60, c = triangleCentroids({ positions, indices });
    const octantKeys = new Float32Array(4 * T), outsideKeys = new Float32Array(OUTSIDE_ORDER_COUNT * T);
    for (let o = 0; o < 4; o++) for (let t = 0; t < T; t++) octantKeys[o * T + t] = (o & 1 ? 1 : -1) * c[t * 3] + (o & 2 ? 1 : -1) * c[t * 3 + 1] - c[t * 3 + 2];
    OUTSIDE_DIRECTIONS.forEach(([x, y, z], k) => { for (let t = 0; t < T; t++) outsideKeys[k * T + t] = x * c[t * 3] + y * c[t * 3 + 1] + z * c[t * 3 + 2]; });
    const plain = buildMeshOrders({ positions, indices }, { outside: 'all' });
    const given = buildMeshOrders({ positions, indices }, { outside: 'all', octantKeys, outsideKeys });
    expect(given.orders.triangleOrder.map((x) => [...x])).toEqual(plain.orders.triangleOrder.map((x) => [...x]));
    expect([...(given.outside as OutsideRanks).triangleOrder]).toEqual([...(plain.outside as OutsideRanks).triangleOrder]);
    // Negated outside keys reverse every outside order (so the keys really are used).
    const negated = buildMeshOrders({ positions, indices }, { outside: 'all', outsideKeys: outsideKeys.map((x) => -x) });
    expect([...(negated.outside as OutsideRanks).triangleOrder.subarray(0, T)]).toEqual([...(plain.outside as OutsideRanks).triangleOrder.subarray(0, T)].reverse());
    expect(() => buildMeshOrders({ positions, indices }, { outside: 'all', outsideKeys: new Float32Array(9 * T) })).toThrow(/outside keys/);
    expect(() => buildMeshOrders({ positions, indices }, { orders: 'repaired', octantKeys })).toThrow(/repaired/);
  });

  it('property: if every (source, order) inherits its source key, the CPU twin draws exactly none\'s image (small random layered meshes)', () => {
    // Stacked, tilted quads that cross or nearly touch: the intersection and close-layer splits
    // cut them. With every piece at its source's key in every order, each source is drawn at
    // its unsplit place (raster-neutral coverage), so the frame must be none's bit for bit.
    const layer = fc.record({
      z: fc.double({ min: -0.5, max: 0.5, noNaN: true }),
      tx: fc.double({ min: -0.6, max: 0.6, noNaN: true }),
      ty: fc.double({ min: -0.6, max: 0.6, noNaN: true }),
      size: fc.double({ min: 0.4, max: 1, noNaN: true }),
      shift: fc.double({ min: -0.3, max: 0.3, noNaN: true }),
    });
    const views: ViewSpec[] = [0, 200, 410].map((frame) => ({ kind: 'test', frame }));
    let split = 0;
    fc.assert(fc.property(fc.array(layer, { minLength: 2, maxLength: 4 }), (layers) => {
      const pos: number[] = [], idx: number[] = [];
      for (const l of layers) {
        const base = pos.length / 3;
        for (const [u, v] of [[-1, -1], [1, -1], [1, 1], [-1, 1]]) {
          const x = l.shift + u * l.size, y = v * l.size;
          pos.push(x, y, l.z + l.tx * x + l.ty * y);
        }
        idx.push(base, base + 1, base + 2, base, base + 2, base + 3);
      }
      const positions = Float32Array.from(pos);
      const mesh: Mesh = { positions, normals: new Float32Array(positions.length).fill(0).map((_, i) => (i % 3 === 2 ? 1 : 0)), indices: Uint32Array.from(idx), bounds: computeBounds(positions) };
      const prepared = prepareMesh(mesh, { mode: 'all', pieceKeys: 'chosen', pieceKeyOptions: { decide: 'inherit' } });
      if (prepared.mesh === mesh) return;
      split++;
      const model: Mat4[] = [Float32Array.from([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1])];
      const none = neutralDrawData({ original: mesh, modelMatrix: model[0], prepared: null });
      const inherit = neutralDrawData({ original: mesh, modelMatrix: model[0], prepared });
      expect(inherit.pieceCount).toBeGreaterThan(none.pieceCount);
      for (const v of views) {
        const cam = cameraForView(v, 1.5, 1);
        for (const alpha of [1, 0.5]) {
          const a = neutralFrame([none], cam, 64, alpha, { keepImage: true }), b = neutralFrame([inherit], cam, 64, alpha, { keepImage: true });
          expect(b.notKeptOnce).toBe(0);
          expect(Buffer.from(b.image!).equals(Buffer.from(a.image!))).toBe(true);
        }
      }
    }), { numRuns: 20, seed: 17 });
    expect(split).toBeGreaterThan(5);
  }, 120_000);
});
