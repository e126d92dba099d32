// octosort/worker's scene build (OctosortWorker.buildScene), end to end in Node: the page's
// client and the worker's server joined by two fake endpoints that structured-clone every
// message with its transfer list, asynchronously, as postMessage does.
import { describe, expect, it } from 'vitest';
import { mat4 } from 'gl-matrix';
import { buildSceneTree, type SceneTree } from '../../src/core/scene-tree/build';
import { sceneTreeBuildBytes } from '../../src/core/scene-tree/check-input';
import { sceneTreeTransferables } from '../../src/core/scene-tree/transfer';
import type { SceneTreeObject } from '../../src/core/scene-tree/world-geometry';
import { sphereModel } from '../../src/core/scenes/sphere';
import { OctosortWorker, type WorkerLike } from '../../src/worker/client';
import { serveOrderRequests, type WorkerScopeLike } from '../../src/worker/serve';

type Listener = (e: { data: unknown }) => void;

class Endpoint {
  peer!: Endpoint;
  readonly listeners: Record<string, Listener[]> = { message: [], error: [] };
  postMessage(message: unknown, transfer: Transferable[] = []): void {
    const copy = structuredClone(message, { transfer: transfer as ArrayBuffer[] });
    setTimeout(() => this.peer.listeners.message.forEach((l) => l({ data: copy })), 0);
  }
  addEventListener(type: string, l: Listener): void {
    this.listeners[type].push(l);
  }
  terminate(): void {}
}

function connected(): { client: OctosortWorker; page: Endpoint; worker: Endpoint } {
  const page = new Endpoint(), worker = new Endpoint();
  page.peer = worker;
  worker.peer = page;
  serveOrderRequests(worker as unknown as WorkerScopeLike);
  return { client: new OctosortWorker(page as unknown as WorkerLike), page, worker };
}

/** Two spheres that interpenetrate (intersection cuts) and a third inside them, placed by matrices. */
function scene(): SceneTreeObject[] {
  const s = sphereModel(24, 12).mesh;
  const place = (x: number, scale: number) => Array.from(mat4.fromRotationTranslationScale(mat4.create(), [0.1, 0.2, 0, 0.97], [x, 0, 0], [scale, scale, scale]));
  return [{ mesh: s, modelMatrix: place(0, 1) }, { mesh: s, modelMatrix: place(0.9, 0.8) }, { mesh: s, modelMatrix: place(0.3, 0.3) }];
}

/** Every typed array of a tree with its path, the report's timing left out (it is the only field that differs between two builds). */
function arrays(tree: SceneTree): Map<string, ArrayBufferView> {
  const out = new Map<string, ArrayBufferView>();
  const visit = (v: unknown, path: string) => {
    if (v === null || typeof v !== 'object') return;
    if (ArrayBuffer.isView(v)) { out.set(path, v); return; }
    for (const [k, x] of Object.entries(v)) visit(x, `${path}.${k}`);
  };
  visit(tree, 'tree');
  return out;
}

const bytes = (a: ArrayBufferView) => Buffer.from(a.buffer, a.byteOffset, a.byteLength);

describe('octosort/worker: scene builds', () => {
  it('builds the same tree as buildSceneTree, bit for bit, with progress, and leaves the input usable', async () => {
    const { client } = connected();
    const objects = scene();
    const options = { leafTriangles: 300 };
    const stages: string[] = [];
    const fromWorker = await client.buildScene(objects, { ...options, onProgress: (stage, f) => stages.push(`${stage}:${f}`) });
    const direct = buildSceneTree(objects, options);
    expect(direct.cells.length).toBeGreaterThan(2);
    expect(direct.report.intersectingPairs).toBeGreaterThan(0);
    const a = arrays(direct), b = arrays(fromWorker);
    expect([...b.keys()]).toEqual([...a.keys()]);
    for (const [path, x] of a) {
      const y = b.get(path)!;
      expect(y.constructor, path).toBe(x.constructor);
      expect(bytes(y).equals(bytes(x)), path).toBe(true);
    }
    const { ms: _a, ...reportA } = direct.report, { ms: _b, ...reportB } = fromWorker.report;
    expect(reportB).toEqual(reportA);
    expect(fromWorker.cells.map((c) => [c.first, c.count, c.bounds])).toEqual(direct.cells.map((c) => [c.first, c.count, c.bounds]));
    expect(stages[0]).toBe('intersections:0');
    expect(stages).toContain('partition:1');
    expect(stages.at(-1)).toBe('orders:1');
    // Copied by default.
    expect(objects[0].mesh.positions.byteLength).toBeGreaterThan(0);
  });

  it('passes cutSides on: the one-sided tree is the direct build\'s, and not the conforming one', async () => {
    const { client } = connected();
    const objects = scene();
    const options = { leafTriangles: 300, cutSides: 'one' } as const;
    const fromWorker = await client.buildScene(objects, options);
    const direct = buildSceneTree(objects, options);
    expect(fromWorker.report.afterIntersections).toBe(direct.report.afterIntersections);
    expect(bytes(fromWorker.indices).equals(bytes(direct.indices))).toBe(true);
    expect(fromWorker.report.afterIntersections).toBeLessThan(buildSceneTree(objects, { leafTriangles: 300 }).report.afterIntersections);
  });

  it('collects the transferables from the typed arrays, whatever fields the tree has', () => {
    const tree = buildSceneTree(scene().slice(0, 1), { leafTriangles: 200 });
    // A field another part of the code might add later (piece data, say), nested in a cell.
    const extended = { ...tree, cells: tree.cells.map((c) => ({ ...c, pieces: { source: new Uint32Array(c.count) } })) } as SceneTree;
    const list = sceneTreeTransferables(extended);
    expect(new Set(list).size).toBe(list.length);
    structuredClone(extended, { transfer: list });
    // Every typed array of the tree was moved: nothing is left behind as a copy.
    for (const [path, a] of arrays(extended)) expect(a.byteLength, path).toBe(0);
  });

  it('refuses bad input with a clear message: non-finite positions, too many objects, over the memory budget', async () => {
    const { client, page, worker } = connected();
    const bad = scene();
    const positions = bad[1].mesh.positions.slice();
    positions[7] = NaN;
    bad[1] = { ...bad[1], mesh: { ...bad[1].mesh, positions } };
    await expect(client.buildScene(bad)).rejects.toThrow(/object 1 has a non-finite position \(NaN at vertex 2\)/);
    const many = Array.from({ length: 49 }, () => scene()[0]);
    await expect(client.buildScene(many, { maxObjects: 48 })).rejects.toThrow(/49 objects, at most 48/);
    const need = sceneTreeBuildBytes(3 * 24 * 12 * 2, 3 * 25 * 13);
    expect(need).toBeGreaterThan(1e6);
    await expect(client.buildScene(scene(), { memoryBudget: 1e6 })).rejects.toThrow(/need about \d+ MB to build, over the 1 MB memory budget/);
    // The worker checks too (a client of another version, or a message posted by hand).
    const replies: unknown[] = [];
    page.listeners.message.push((e) => replies.push(e.data));
    const o = bad[1].mesh;
    worker.listeners.message.forEach((l) => l({ data: { type: 'octosort:scene', id: 99, objects: [{ positions: o.positions, normals: o.normals, indices: o.indices, modelMatrix: new Float64Array(16) }] } }));
    await new Promise((r) => setTimeout(r, 10));
    expect(replies).toContainEqual({ type: 'octosort:error', id: 99, message: expect.stringMatching(/non-finite position/) });
    // The client still works afterwards.
    const tree = await client.buildScene(scene().slice(0, 1), { leafTriangles: 400 });
    expect(tree.triangleCount).toBeGreaterThan(0);
  });
});
