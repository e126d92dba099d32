// The memory a load will need, computed from the counts a file declares before the arrays
// for them are allocated, and refused when over a budget the caller sets.
//
// A browser tab that runs out of memory dies without an error we could show, so the check has
// to come first: each reader calls it as soon as it knows its counts (the binary STL header,
// the PLY element counts, the glTF accessors and instances), never after the allocation.
import { ModelLoadError } from './errors';

/**
 * Default budget for one load: 4 GiB, about what a desktop browser tab can hold before it is
 * killed. A 1 GiB binary STL (the largest file we accept, about 21M triangles) needs about
 * 4 GB by the estimates below, so every file under the size limit that is not amplified
 * (glTF instances, zero-filled accessors) fits. Phones need a lower budget, set by the caller.
 */
export const DEFAULT_MEMORY_BUDGET = 2 ** 32;

/**
 * Bytes a loaded mesh of `vertices` and `triangles` occupies while it is being read: the
 * reader's arrays (float32 positions and normals, 12 bytes each per vertex; uint32 indices,
 * 12 bytes per triangle) and prepareModel's copies of the same, which exist at the same time.
 */
export function meshLoadBytes(vertices: number, triangles: number): number {
  return 2 * (vertices * 24 + triangles * 12);
}

/**
 * Bytes weldSoup (core/weld.ts) needs for a soup of `triangles`: its key copy (36 bytes per
 * triangle), its hash table (up to 4 int32 slots per corner) and two uint32 arrays per corner.
 */
export function weldBytes(triangles: number): number {
  return triangles * (36 + 48 + 24);
}

export function formatBytes(n: number): string {
  if (n >= 2 ** 30) return `${+(n / 2 ** 30).toFixed(2)} GiB`;
  if (n >= 2 ** 20) return `${+(n / 2 ** 20).toFixed(2)} MiB`;
  if (n >= 2 ** 10) return `${+(n / 2 ** 10).toFixed(2)} KiB`;
  return `${n} bytes`;
}

/** Big counts as '21.4M', so the message reads at a glance. */
function formatCount(n: number): string {
  if (n >= 1e9) return `${+(n / 1e9).toFixed(2)}G`;
  if (n >= 1e6) return `${+(n / 1e6).toFixed(2)}M`;
  if (n >= 1e4) return `${+(n / 1e3).toFixed(1)}k`;
  return String(n);
}

/**
 * Throws when `bytes` (what `what` needs, e.g. the mesh's vertices and triangles) is over
 * `budget`. The message says how much, the budget, and what the user can do.
 */
export function checkBudget(file: string, bytes: number, budget: number, what: { vertices: number; triangles: number } | string): void {
  if (bytes <= budget) return;
  const subject = typeof what === 'string'
    ? what
    : `${formatCount(what.vertices)} ${what.vertices === 1 ? 'vertex' : 'vertices'} and ${formatCount(what.triangles)} triangle${what.triangles === 1 ? '' : 's'}`;
  throw new ModelLoadError(
    file,
    `${subject} need about ${formatBytes(bytes)} to load, over the ${formatBytes(budget)} memory budget; ` +
      'simplify or split the model, or raise LoadOptions.memoryBudget if this device has the memory',
  );
}
