// Messages between the page and the loading worker (load-worker.ts). Only plain data and
// typed arrays cross: a Scene is taken apart on one side (its mesh buffers transferred, not
// copied) and rebuilt on the other.
import type { Model } from '../src/core/mesh';
import type { SplitMode } from '../src/core/prepared-model';
import type { Scene } from '../src/core/scene';

/** A user's file, or a built-in scene that needs preprocessing (splitting takes seconds). */
export type LoadJob = { kind: 'file'; file: File; prepare: SplitMode } | { kind: 'scene'; name: string; prepare: SplitMode };

/** read: bytes of the file so far; parse: the format reader; split: preprocessing for orders; orders: the 8 fixed orders (and the outside orders); the last two run as octosort/worker requests. */
export type LoadStage = 'read' | 'parse' | 'split' | 'orders';

export type LoadReply =
  | { type: 'progress'; stage: LoadStage; loaded: number; total: number }
  | { type: 'parsed'; scene: Scene }
  /** What the loader skipped or changed in a file that loads (LoadOptions.onNotice). */
  | { type: 'notice'; message: string }
  | { type: 'error'; message: string };

/**
 * The scene as it is posted: structured clone copies everything, and the mesh buffers go in
 * the transfer list. Arrays may share one buffer, and listing a buffer twice is a
 * DataCloneError, hence the set.
 */
export function transferList(scene: Scene): Transferable[] {
  const buffers = new Set<ArrayBufferLike>();
  for (const o of scene.objects) {
    const m = o.model.mesh;
    buffers.add(m.positions.buffer).add(m.normals.buffer).add(m.indices.buffer);
    const f = o.model.fixedOrders ?? o.model.orderRanks;
    if (f) {
      buffers.add(f.reach.buffer);
      if (f.indices) buffers.add(f.indices.buffer);
      for (const t of f.triangleOrder) buffers.add(t.buffer);
    }
    if (o.model.outsideOrders) buffers.add(o.model.outsideOrders.indices.buffer);
    if (o.model.outsideRanks) buffers.add(o.model.outsideRanks.triangleOrder.buffer);
  }
  return [...buffers] as Transferable[];
}

/** Structured clone keeps the fields but not prototypes: rebuild the plain shape explicitly. */
export function receivedScene(s: Scene): Scene {
  const model = (m: Model): Model => ({ ...m, mesh: { ...m.mesh } });
  return { name: s.name, radius: s.radius, objects: s.objects.map((o) => ({ name: o.name, modelMatrix: o.modelMatrix, model: model(o.model) })) };
}
