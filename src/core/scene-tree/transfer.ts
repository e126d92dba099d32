import type { SceneTree } from './build';

/**
 * Every ArrayBuffer a SceneTree's typed arrays live in, each once (listing one twice is a
 * DataCloneError), for postMessage's transfer list. Found by walking the tree's plain objects
 * and arrays, not by naming fields: a field added to the tree (or to its cells) later travels
 * without a change here. Views that share a buffer (the cells' orders are views into one)
 * give it once.
 */
export function sceneTreeTransferables(tree: SceneTree): ArrayBuffer[] {
  const buffers = new Set<ArrayBufferLike>();
  const seen = new Set<object>();
  const visit = (value: unknown): void => {
    if (value === null || typeof value !== 'object' || seen.has(value)) return;
    seen.add(value);
    if (ArrayBuffer.isView(value)) {
      buffers.add(value.buffer);
      return;
    }
    if (value instanceof ArrayBuffer) {
      buffers.add(value);
      return;
    }
    for (const v of Array.isArray(value) ? value : Object.values(value)) visit(v);
  };
  visit(tree);
  // A SharedArrayBuffer cannot be transferred (it is shared, not moved).
  return [...buffers].filter((b): b is ArrayBuffer => b instanceof ArrayBuffer);
}
