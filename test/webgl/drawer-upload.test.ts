// OctosortDrawer's upload from rank tables (MeshOrders' default form), in Node on a mock WebGL2
// context that keeps what it is given: the index buffer holds exactly the bytes the drawer
// uploaded in 0.2.0 (every order's index data gathered up front and
// narrowed to 16 bits where the vertices allow), the upload is written in bounded chunks, a
// context loss restores the same bytes, and what the drawer keeps on the CPU afterwards is
// what its accounting (cpuByteLength, meshOrdersBytes) says, counted by walking its typed arrays.
import { describe, expect, it } from 'vitest';
import {
  buildMeshOrders,
  forEachOrderIndexChunk,
  meshOrdersByteLength,
  meshOrdersBytes,
  ORDER_CHUNK_TRIANGLES,
  orderIndexData,
  type BuildMeshOrdersOptions,
  type MeshOrders,
} from '../../src/core/mesh-orders';
import { buildFixedOrders, buildOutsideOrder, buildOutsideOrders, OCTANTS, OUTSIDE_ORDER_COUNT } from '../../src/core/orders';
import { sphereGeometry } from '../../src/core/scenes/sphere';
import { RadixSorter } from '../../src/core/sort/radix';
import { triangleCentroids } from '../../src/core/sort/triangle-keys';
import { computeBounds, type Mesh } from '../../src/core/mesh';
import { OctosortDrawer } from '../../src/webgl/drawer';
import { MockGl } from '../support/mock-gl';
import { retainedBytes } from '../support/retained';

function sphereMesh(segments: number, rings: number): Mesh {
  const g = sphereGeometry(segments, rings);
  const positions = Float32Array.from(g.positions);
  return { positions, indices: Uint32Array.from(g.indices!), normals: new Float32Array(0), bounds: computeBounds(positions) };
}

// 16-bit (5,000 triangles) and 32-bit index data: the same sphere with 60,000 more (unused)
// vertices at its centre, so its vertex ids need 32 bits while the sorts stay cheap.
const small = sphereMesh(50, 50);
const wide: Mesh = (() => {
  const positions = new Float32Array(small.positions.length + 3 * 60000);
  positions.set(small.positions);
  return { ...small, positions };
})();

/** The buffer the drawer uploaded in 0.2.0: the expanded orders (built by the sorts alone), narrowed like the old drawer did. */
function legacyBuffer(mesh: Mesh, outside: boolean, slots = 0): Uint8Array {
  const T = mesh.indices.length / 3, V = mesh.positions.length / 3;
  const parts = [buildFixedOrders(mesh).indices, ...(outside ? [buildOutsideOrders(mesh).indices] : [])];
  const orders = OCTANTS + (outside ? OUTSIDE_ORDER_COUNT : slots);
  const all = V > 65536 ? new Uint32Array(orders * 3 * T) : new Uint16Array(orders * 3 * T);
  let at = 0;
  for (const p of parts) {
    all.set(p, at);
    at += p.length;
  }
  return new Uint8Array(all.buffer);
}

function uploaded(gl: MockGl): Uint8Array {
  const live = gl.buffers.filter((b) => !b.deleted);
  expect(live.length).toBe(1);
  return live[0].data!;
}

const same = (a: Uint8Array, b: Uint8Array) => a.length === b.length && Buffer.from(a.buffer, a.byteOffset, a.length).equals(Buffer.from(b.buffer, b.byteOffset, b.length));

describe('OctosortDrawer upload from rank tables', () => {
  for (const [name, mesh] of [['16-bit', small], ['32-bit', wide]] as const) {
    for (const outside of ['all', 'off'] as const) {
      it(`uploads the same bytes as before, in chunks, and again after a context loss (${name}, outside=${outside})`, () => {
        const want = legacyBuffer(mesh, outside === 'all');
        for (const indexData of ['ranks', 'expanded'] as const) {
          const m = buildMeshOrders(mesh, { outside, indexData });
          const gl = new MockGl();
          const drawer = new OctosortDrawer(gl.asWebGl, m);
          expect(same(uploaded(gl), want), indexData).toBe(true);
          // Never one write of the whole buffer: at most one chunk of triangles per write.
          expect(Math.max(...gl.writes)).toBeLessThanOrEqual(3 * ORDER_CHUNK_TRIANGLES * drawer.indexBytes);
          expect(gl.writes.reduce((a, b) => a + b, 0)).toBe(want.length);
          gl.loseContext();
          drawer.restore(); // lost: nothing to do yet
          gl.restoreContext();
          drawer.restore();
          expect(same(uploaded(gl), want), `${indexData} restored`).toBe(true);
          drawer.dispose();
        }
      });
    }
  }

  it('orderIndexData and forEachOrderIndexChunk give the same layout from either form, for any chunk size', () => {
    const mesh = small;
    const T = mesh.indices.length / 3;
    const want = legacyBuffer(mesh, true);
    const ranks = buildMeshOrders(mesh, { outside: 'all' });
    const expanded = buildMeshOrders(mesh, { outside: 'all', indexData: 'expanded' });
    for (const m of [ranks, expanded]) {
      const all = orderIndexData(m);
      expect(same(new Uint8Array(all.buffer), want)).toBe(true);
      for (const chunk of [7, T - 1, T, 10 * T]) {
        const out = new Uint16Array(all.length);
        let calls = 0;
        forEachOrderIndexChunk(m, (at, data) => {
          out.set(data, at);
          calls++;
        }, chunk);
        expect(same(new Uint8Array(out.buffer), new Uint8Array(all.buffer)), `chunk ${chunk}`).toBe(true);
        expect(calls).toBe((OCTANTS + OUTSIDE_ORDER_COUNT) * Math.ceil(T / Math.min(chunk, T)));
      }
    }
    // Free slots are zeros after the octant orders.
    const slotted = orderIndexData(buildMeshOrders(mesh, { outside: 'off' }), 2);
    expect(slotted.length).toBe((OCTANTS + 2) * 3 * T);
    expect(slotted.subarray(OCTANTS * 3 * T).every((v) => v === 0)).toBe(true);
  });

  it('holds on the CPU exactly what its accounting says, and the rank tables hold less than the expanded form', () => {
    // Besides what it accounts for, a drawer keeps only its fixed per-frame scratch (the plan's
    // and the draws' small arrays): the same few hundred bytes whatever the mesh and the form.
    const scratch = new Set<number>();
    for (const mesh of [small, wide]) {
      const T = mesh.indices.length / 3, V = mesh.positions.length / 3;
      for (const options of [{ outside: 'all' }, { outside: 'off' }, { outside: 'all', indexData: 'expanded' }, { outside: 'off', indexData: 'expanded' }] as BuildMeshOrdersOptions[]) {
        const m = buildMeshOrders(mesh, options);
        // The result's own arrays, walked (the mesh's indices are the caller's, shared, not counted).
        expect(retainedBytes(m, [mesh.indices]), JSON.stringify(options)).toBe(meshOrdersBytes(T, V, options));
        expect(meshOrdersByteLength(m)).toBe(meshOrdersBytes(T, V, options));
        const gl = new MockGl({ keepContents: false });
        const drawer = new OctosortDrawer(gl.asWebGl, m);
        scratch.add(retainedBytes(drawer, [gl, mesh.indices]) - drawer.cpuByteLength);
        expect(drawer.cpuByteLength).toBe(meshOrdersBytes(T, V, options));
        drawer.dispose();
      }
      // Per triangle: 64 B (rank tables and range data) + 72 B with all outside orders, against 160 B + 216 B expanded.
      expect(meshOrdersBytes(T, V, { outside: 'off' })).toBe(64 * T);
      expect(meshOrdersBytes(T, V, { outside: 'all' })).toBe((64 + 72) * T);
      expect(meshOrdersBytes(T, V, { outside: 'off', indexData: 'expanded' })).toBe(160 * T);
      expect(meshOrdersBytes(T, V, { outside: 'all', indexData: 'expanded' })).toBe((160 + 216) * T);
    }
    expect(scratch.size).toBe(1);
    expect([...scratch][0]).toBeLessThan(1024);
  });

  it('fills resident outside slots as before and counts what it keeps of them', async () => {
    const mesh = small;
    const T = mesh.indices.length / 3;
    const centroids = triangleCentroids(mesh);
    const sorter = new RadixSorter(T);
    const m: MeshOrders = buildMeshOrders(mesh, { outside: 'off' });
    const gl = new MockGl();
    const drawer = new OctosortDrawer(gl.asWebGl, m, {
      outsideSlots: { count: 2, build: async (k) => buildOutsideOrder(mesh.indices, centroids, k, sorter, new Uint32Array(3 * T)) },
    });
    expect(same(uploaded(gl), legacyBuffer(mesh, false, 2))).toBe(true);
    const retained = () => retainedBytes(drawer, [gl, ...gl.buffers, mesh.indices]);
    const before = drawer.cpuByteLength;
    const scratch = retained() - before;
    expect(scratch).toBeLessThan(1024);
    drawer.outsideCache!.lookup(4);
    await new Promise((r) => setTimeout(r, 0));
    await new Promise((r) => setTimeout(r, 0));
    expect(drawer.outsideCache!.lookup(4)).toBe(0);
    // Slot 0 now holds outside order 4, as the expanded outside orders would.
    const want = buildOutsideOrders(mesh).indices.subarray(4 * 3 * T, 5 * 3 * T);
    const got = new Uint16Array(uploaded(gl).buffer, OCTANTS * 3 * T * 2, 3 * T);
    expect(same(new Uint8Array(got.buffer, got.byteOffset, got.byteLength), new Uint8Array(Uint16Array.from(want).buffer))).toBe(true);
    expect(drawer.cpuByteLength).toBe(before + 3 * T * 2);
    expect(retained() - drawer.cpuByteLength).toBe(scratch);
    drawer.dispose();
  });

  it('refuses orders in rank-table form without the triangles they list', () => {
    const m = buildMeshOrders(small, { outside: 'off' });
    const { triangles: _t, ...without } = m;
    expect(() => new OctosortDrawer(new MockGl().asWebGl, without)).toThrow(/rank-table form need the mesh's triangles/);
    expect(() => orderIndexData(without)).toThrow(/MeshOrders.triangles/);
  });
});
