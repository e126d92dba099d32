// octosort/worker's protocol, end to end in Node: the page's client (OctosortWorker) and the
// worker's server (serveOrderRequests, what the worker entry runs on `self`) joined by two
// fake endpoints that structured-clone each message with its transfer list, asynchronously,
// as postMessage does.
import { describe, expect, it } from 'vitest';
import { buildMeshOrders, MeshOrdersBudgetError, meshOrdersBuildBytes, orderIndexData } from '../../src/core/mesh-orders';
import { computeBounds, computeVertexNormals, type Model } from '../../src/core/mesh';
import { prepareForOrdering } from '../../src/core/prepared-model';
import { OctosortWorker, OctosortWorkerError, type WorkerLike } from '../../src/worker/client';
import { serveOrderRequests, type WorkerScopeLike } from '../../src/worker/serve';

type Listener = (e: { data: unknown; message?: string; preventDefault?: () => void }) => void;

class Endpoint {
  peer!: Endpoint;
  readonly listeners: Record<string, Listener[]> = { message: [], error: [] };
  posted = 0;
  terminated = false;
  postMessage(message: unknown, transfer: Transferable[] = []): void {
    this.posted++;
    const copy = structuredClone(message, { transfer: transfer as ArrayBuffer[] });
    setTimeout(() => this.peer.listeners.message.forEach((l) => l({ data: copy })), 0);
  }
  addEventListener(type: string, l: Listener): void {
    this.listeners[type].push(l);
  }
  terminate(): void {
    this.terminated = true;
  }
}

function connected(): { client: OctosortWorker; page: Endpoint; worker: Endpoint } {
  const page = new Endpoint(), worker = new Endpoint();
  page.peer = worker;
  worker.peer = page;
  serveOrderRequests(worker as unknown as WorkerScopeLike);
  return { client: new OctosortWorker(page as unknown as WorkerLike), page, worker };
}

// A 4x4 grid of quads at z = 0 and a second grid crossing it at x = 0.55 (intersecting).
function crossingGrids(): { positions: Float32Array; indices: Uint32Array } {
  const p: number[] = [], ix: number[] = [];
  const grid = (vertex: (u: number, v: number) => number[]) => {
    const base = p.length / 3;
    for (let j = 0; j <= 4; j++) for (let i = 0; i <= 4; i++) p.push(...vertex(i / 4, j / 4));
    for (let j = 0; j < 4; j++) for (let i = 0; i < 4; i++) {
      const a = base + j * 5 + i;
      ix.push(a, a + 1, a + 6, a, a + 6, a + 5);
    }
  };
  grid((u, v) => [u, v, 0]);
  grid((u, v) => [0.55, v * 0.9 + 0.03, u - 0.45]);
  return { positions: new Float32Array(p), indices: new Uint32Array(ix) };
}

describe('octosort/worker', () => {
  it('builds the same orders as buildMeshOrders, with progress, and transfers the result', async () => {
    const { client } = connected();
    const mesh = crossingGrids();
    const stages: string[] = [];
    const r = await client.build(mesh, { onProgress: (stage, f) => stages.push(`${stage}:${f}`) });
    const direct = buildMeshOrders(mesh);
    expect(r.orders.triangleCount).toBe(64);
    // Rank tables by default: no index data crosses, the page makes it from the mesh's triangles.
    expect(r.orders.orders.indices).toBeUndefined();
    expect(r.orders.triangles).toBe(r.indices);
    expect(Buffer.from(r.orders.orders.triangleOrder[0].buffer).equals(Buffer.from(direct.orders.triangleOrder[0].buffer))).toBe(true);
    expect(Buffer.from(r.orders.orders.reach.buffer).equals(Buffer.from(direct.orders.reach.buffer))).toBe(true);
    expect(orderIndexData(r.orders)).toEqual(orderIndexData(direct));
    expect(orderIndexData(r.orders)).toEqual(orderIndexData(buildMeshOrders(mesh, { indexData: 'expanded' })));
    expect(r.orders.orders.triangleOrder[3]).toEqual(direct.orders.triangleOrder[3]);
    expect(stages).toEqual(['orders:0', 'orders:1']);
    // Copied by default: the caller's arrays are still usable.
    expect(mesh.positions.byteLength).toBe(50 * 3 * 4);
    expect(r.sourceTriangles).toBeNull();
    expect(r.split).toBeNull();
  });

  it('splits when asked (prepare=intersections), maps triangles to their sources, and can take the input arrays', async () => {
    const { client } = connected();
    const mesh = crossingGrids();
    const input = crossingGrids();
    const stages: string[] = [];
    const r = await client.build(mesh, { prepare: 'intersections', outside: 'off', transferInput: true, onProgress: (s, f) => stages.push(`${s}:${f}`) });
    expect(mesh.positions.byteLength).toBe(0); // transferred
    expect(r.split?.intersectingPairs).toBeGreaterThan(0);
    expect(r.indices.length / 3).toBeGreaterThan(64);
    expect(r.orders.triangleCount).toBe(r.indices.length / 3);
    expect(r.sourceTriangles?.length).toBe(r.indices.length / 3);
    expect(Math.max(...r.sourceTriangles!)).toBeLessThan(64);
    expect(r.orders.outside).toBeUndefined();
    expect(r.normals?.length).toBe(r.positions.length);
    expect(stages).toEqual(['prepare:0', 'prepare:1', 'orders:0', 'orders:1']);
    // The pieces of a raster-neutral draw come back too: the unsplit mesh (the transferred
    // input, with the normals the split used) and 6 reference coordinates per drawn triangle.
    expect(r.pieces?.original.positions).toEqual(input.positions);
    expect(r.pieces?.original.indices).toEqual(input.indices);
    expect(r.pieces?.original.normals.length).toBe(input.positions.length);
    expect(r.pieces?.reference?.length).toBe(2 * r.indices.length);
    // Every corner of a drawn triangle lies in its source triangle (u, v >= 0, u + v <= 1).
    const ref = r.pieces!.reference!;
    for (let i = 0; i < ref.length; i += 2) {
      expect(Math.min(ref[i], ref[i + 1], 1 - ref[i] - ref[i + 1])).toBeGreaterThan(-1e-9);
    }
  });

  it('returns the pieces that prepareForOrdering (loadScene: the CLI, the render page) gives the same mesh', async () => {
    const { client } = connected();
    const grids = crossingGrids();
    const normals = computeVertexNormals(grids.positions, grids.indices);
    const model = { name: 'grids', mesh: { ...grids, normals, bounds: computeBounds(grids.positions) } } as unknown as Model;
    const onPage = prepareForOrdering(model, 'all');
    const r = await client.build({ ...grids, normals }, { prepare: 'all' });
    expect(onPage.pieces).toBeDefined();
    expect(r.indices).toEqual(onPage.mesh.indices);
    expect(r.positions).toEqual(onPage.mesh.positions);
    expect(r.sourceTriangles).toEqual(onPage.pieces!.source);
    expect(r.pieces!.reference).toEqual(onPage.pieces!.reference);
    expect(r.pieces!.original.normals).toEqual(normals);
  });

  it('sends no pieces back when nothing was split', async () => {
    const { client } = connected();
    const small = { positions: new Float32Array([0, 0, 0, 1, 0, 0, 0, 1, 0]), indices: new Uint32Array([0, 1, 2]) };
    expect((await client.build(small, { prepare: 'all' })).pieces).toBeNull();
    expect((await client.build(crossingGrids())).pieces).toBeNull();
  });

  it('runs several builds at once, each resolving with its own mesh', async () => {
    const { client } = connected();
    const small = { positions: new Float32Array([0, 0, 0, 1, 0, 0, 0, 1, 0]), indices: new Uint32Array([0, 1, 2]) };
    const [a, b] = await Promise.all([client.build(crossingGrids()), client.build(small)]);
    expect(a.orders.triangleCount).toBe(64);
    expect(b.orders.triangleCount).toBe(1);
  });

  it('rejects bad input with the reason (non-finite position, index out of range)', async () => {
    const { client } = connected();
    const nan = { positions: new Float32Array([0, 0, 0, NaN, 0, 0, 0, 1, 0]), indices: new Uint32Array([0, 1, 2]) };
    await expect(client.build(nan)).rejects.toThrow(/position value NaN at 3 \(vertex 1\) is not finite/);
    const range = { positions: new Float32Array([0, 0, 0, 1, 0, 0, 0, 1, 0]), indices: new Uint32Array([0, 1, 7]) };
    await expect(client.build(range)).rejects.toBeInstanceOf(OctosortWorkerError);
    await expect(client.build(range)).rejects.toThrow(/index 7 at 2 is out of range for 3 vertices/);
  });

  it('rejects pending and later builds when the worker fails to load, and ignores foreign messages', async () => {
    const { client, page, worker } = connected();
    // A message of the app's own protocol on the same worker: ignored by both sides.
    worker.listeners.message.forEach((l) => l({ data: { kind: 'file' } }));
    page.listeners.message.forEach((l) => l({ data: { type: 'progress', stage: 'read' } }));
    worker.listeners.message.length = 0; // the worker script never ran
    const pending = client.build(crossingGrids());
    page.listeners.error.forEach((l) => l({ data: undefined, message: 'SyntaxError in orders-worker.js' }));
    await expect(pending).rejects.toThrow(/octosort worker failed: SyntaxError in orders-worker.js/);
    await expect(client.build(crossingGrids())).rejects.toThrow(/SyntaxError/);
    client.terminate();
    expect(page.terminated).toBe(true);
  });

  it('builds the expanded form when asked, and refuses a build over its memory budget before allocating', async () => {
    const { client } = connected();
    const mesh = crossingGrids();
    const expanded = await client.build(mesh, { indexData: 'expanded' });
    expect(expanded.orders.orders.indices).toEqual(buildMeshOrders(mesh, { indexData: 'expanded' }).orders.indices);
    expect(orderIndexData(expanded.orders)).toEqual(orderIndexData(buildMeshOrders(mesh)));
    const need = meshOrdersBuildBytes(64, 50, {});
    const refused = await client.build(mesh, { memoryBudget: need - 1 }).catch((e: Error) => e);
    expect(refused).toBeInstanceOf(OctosortWorkerError);
    expect((refused as Error).message).toMatch(/the orders of 64 triangles need about 0 MB to build \(0 MB kept\), over the 0 MB memory budget; try outside: 'off'/);
    expect((await client.build(mesh, { memoryBudget: need })).orders.triangleCount).toBe(64);
    expect(() => buildMeshOrders(mesh, { memoryBudget: need - 1 })).toThrow(MeshOrdersBudgetError);
  });
});
