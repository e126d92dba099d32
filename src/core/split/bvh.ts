// Spatial acceleration for the intersection search: per-triangle boxes, a bounding volume
// hierarchy over them, its self-overlap traversal, and the exact-position vertex weld that
// tells the pair test which corners coincide.
//
// Why a BVH and not a uniform grid: the intersection pass also runs on meshes that were not
// long-edge split first (mode 'intersections'), where one triangle may span the whole model.
// A grid must either insert such a triangle into thousands of cells or keep a side list that
// is tested against everything; a BVH just has a big box near that triangle's leaf. For a
// well-shaped 1M mesh both are linear in practice.
//
// Memory layout (all typed arrays, nothing allocated per triangle):
//   boxes      Float32Array, 6 per triangle: minX minY minZ maxX maxY maxZ. The input
//              positions are float32, so min/max are exact: no box ever excludes its triangle.
//   nodeBox    Float32Array, 6 per node, same order.
//   nodeLeft   Int32Array: first child of an internal node (the second is nodeLeft + 1),
//              -1 for a leaf.
//   nodeStart, nodeCount: the leaf's range in `order`.
//   order      the triangle ids, permuted so every leaf is a contiguous run.

/** Axis-aligned box of every triangle (6 floats each). */
export function triangleBoxes(positions: Float32Array, indices: Uint32Array): Float32Array {
  const n = indices.length / 3;
  const boxes = new Float32Array(n * 6);
  for (let t = 0; t < n; t++) {
    const a = indices[t * 3] * 3, b = indices[t * 3 + 1] * 3, c = indices[t * 3 + 2] * 3;
    for (let k = 0; k < 3; k++) {
      const x = positions[a + k], y = positions[b + k], z = positions[c + k];
      boxes[t * 6 + k] = Math.min(x, y, z);
      boxes[t * 6 + 3 + k] = Math.max(x, y, z);
    }
  }
  return boxes;
}

export interface Bvh {
  readonly nodeCount: number;
  readonly nodeBox: Float32Array;
  readonly nodeLeft: Int32Array;
  readonly nodeStart: Uint32Array;
  readonly nodeSize: Uint32Array;
  readonly order: Uint32Array;
  /** The triangle boxes permuted into `order`: leaf tests read memory sequentially. */
  readonly leafBoxes: Float32Array;
}

const LEAF_SIZE = 8;

/** Spreads the low 10 bits of x to every third bit (Morton code helper). */
function spread10(x: number): number {
  x &= 0x3ff;
  x = (x | (x << 16)) & 0x030000ff;
  x = (x | (x << 8)) & 0x0300f00f;
  x = (x | (x << 4)) & 0x030c30c3;
  x = (x | (x << 2)) & 0x09249249;
  return x;
}

/**
 * Builds a BVH over the triangles listed in `ids` (degenerate ones are simply left out).
 * A linear BVH: box centres get 30-bit Morton codes (10 bits per axis over the centres'
 * bounds), an LSD radix sort orders them, and each node splits its range where the highest
 * differing code bit flips (in the middle when all codes are equal). Node boxes are then
 * filled bottom-up. O(n) apart from one binary search per node: a 1M-triangle tree takes
 * tens of milliseconds, where a top-down split that rescans every level took ~10x longer.
 */
export function buildBvh(boxes: Float32Array, ids: Uint32Array): Bvh {
  const n = ids.length;
  let c0x = Infinity, c0y = Infinity, c0z = Infinity, c1x = -Infinity, c1y = -Infinity, c1z = -Infinity;
  for (let i = 0; i < n; i++) {
    const o = ids[i] * 6;
    const x = boxes[o] + boxes[o + 3], y = boxes[o + 1] + boxes[o + 4], z = boxes[o + 2] + boxes[o + 5];
    if (x < c0x) c0x = x; if (x > c1x) c1x = x;
    if (y < c0y) c0y = y; if (y > c1y) c1y = y;
    if (z < c0z) c0z = z; if (z > c1z) c1z = z;
  }
  const sx = c1x > c0x ? 1023.99 / (c1x - c0x) : 0, sy = c1y > c0y ? 1023.99 / (c1y - c0y) : 0, sz = c1z > c0z ? 1023.99 / (c1z - c0z) : 0;
  let keys = new Uint32Array(n);
  let order = ids.slice();
  for (let i = 0; i < n; i++) {
    const o = order[i] * 6;
    keys[i] = (spread10(((boxes[o] + boxes[o + 3] - c0x) * sx) | 0) << 2) |
      (spread10(((boxes[o + 1] + boxes[o + 4] - c0y) * sy) | 0) << 1) |
      spread10(((boxes[o + 2] + boxes[o + 5] - c0z) * sz) | 0);
  }
  // LSD radix sort of (key, id), three 10-bit digits.
  let k2 = new Uint32Array(n), o2 = new Uint32Array(n);
  const count = new Uint32Array(1024);
  for (let shift = 0; shift < 30; shift += 10) {
    count.fill(0);
    for (let i = 0; i < n; i++) count[(keys[i] >>> shift) & 1023]++;
    let sum = 0;
    for (let d = 0; d < 1024; d++) { const c = count[d]; count[d] = sum; sum += c; }
    for (let i = 0; i < n; i++) {
      const d = (keys[i] >>> shift) & 1023, j = count[d]++;
      k2[j] = keys[i]; o2[j] = order[i];
    }
    [keys, k2] = [k2, keys];
    [order, o2] = [o2, order];
  }

  const maxNodes = Math.max(1, 2 * n);
  const nodeBox = new Float32Array(maxNodes * 6);
  const nodeLeft = new Int32Array(maxNodes).fill(-1);
  const nodeStart = new Uint32Array(maxNodes);
  const nodeSize = new Uint32Array(maxNodes);
  let nodes = 1;
  nodeSize[0] = n;
  // Nodes are created parent before children, so a reverse sweep fills boxes bottom-up.
  for (let node = 0; node < nodes; node++) {
    const start = nodeStart[node], size = nodeSize[node], end = start + size;
    if (size <= LEAF_SIZE) continue;
    const a = keys[start], b = keys[end - 1];
    let mid: number;
    if (a === b) {
      mid = start + (size >> 1);
    } else {
      const bit = 1 << (31 - Math.clz32(a ^ b));
      // First index in [start, end) whose key has `bit` set (keys are sorted; above the
      // bit they agree, so the bit is monotone over the range).
      let lo = start, hi = end - 1;
      while (lo < hi) {
        const m = (lo + hi) >>> 1;
        if (keys[m] & bit) hi = m; else lo = m + 1;
      }
      mid = lo;
    }
    const left = nodes;
    nodes += 2;
    nodeLeft[node] = left;
    nodeStart[left] = start; nodeSize[left] = mid - start;
    nodeStart[left + 1] = mid; nodeSize[left + 1] = end - mid;
  }
  const leafBoxes = new Float32Array(n * 6);
  for (let i = 0; i < n; i++) for (let k = 0; k < 6; k++) leafBoxes[i * 6 + k] = boxes[order[i] * 6 + k];
  for (let node = nodes - 1; node >= 0; node--) {
    const nb = node * 6, l = nodeLeft[node];
    if (l >= 0) {
      for (let k = 0; k < 3; k++) {
        nodeBox[nb + k] = Math.min(nodeBox[l * 6 + k], nodeBox[l * 6 + 6 + k]);
        nodeBox[nb + 3 + k] = Math.max(nodeBox[l * 6 + 3 + k], nodeBox[l * 6 + 9 + k]);
      }
      continue;
    }
    let x0 = Infinity, y0 = Infinity, z0 = Infinity, x1 = -Infinity, y1 = -Infinity, z1 = -Infinity;
    for (let i = nodeStart[node], e = i + nodeSize[node]; i < e; i++) {
      const o = i * 6;
      if (leafBoxes[o] < x0) x0 = leafBoxes[o];
      if (leafBoxes[o + 1] < y0) y0 = leafBoxes[o + 1];
      if (leafBoxes[o + 2] < z0) z0 = leafBoxes[o + 2];
      if (leafBoxes[o + 3] > x1) x1 = leafBoxes[o + 3];
      if (leafBoxes[o + 4] > y1) y1 = leafBoxes[o + 4];
      if (leafBoxes[o + 5] > z1) z1 = leafBoxes[o + 5];
    }
    nodeBox[nb] = x0; nodeBox[nb + 1] = y0; nodeBox[nb + 2] = z0;
    nodeBox[nb + 3] = x1; nodeBox[nb + 4] = y1; nodeBox[nb + 5] = z1;
  }
  return { nodeCount: nodes, nodeBox, nodeLeft, nodeStart, nodeSize, order, leafBoxes };
}

function boxesOverlap(a: Float32Array, ia: number, b: Float32Array, ib: number): boolean {
  // Closed boxes: triangles that merely touch (shared vertices, T-contacts) must still meet
  // the exact test, which decides whether touching counts.
  return a[ia] <= b[ib + 3] && b[ib] <= a[ia + 3] &&
    a[ia + 1] <= b[ib + 4] && b[ib + 1] <= a[ia + 4] &&
    a[ia + 2] <= b[ib + 5] && b[ib + 2] <= a[ia + 5];
}

/** Pairs are handed over in chunks of this many (s, t) pairs: no call per pair. */
const CHUNK = 16384;

/**
 * Hands every unordered pair of distinct triangles whose boxes overlap to `sink`, in chunks
 * (pairs[2i], pairs[2i + 1], i < count); the buffer is reused after `sink` returns. A
 * simultaneous descent of the tree against itself: (node, node) expands into its children's
 * three pairs, (a, b) descends the larger node, so every triangle pair is reached along exactly
 * one path and no de-duplication is needed. Returns the number of box-overlapping pairs.
 * `descend(a, b)` (optional; a === b for a node against itself): false prunes that node pair,
 * for a caller that knows none of its triangle pairs can matter (the pairs below it are then
 * neither handed over nor counted).
 */
export function overlappingPairs(bvh: Bvh, sink: (pairs: Uint32Array, count: number) => void, descend?: (a: number, b: number) => boolean): number {
  const { nodeBox, nodeLeft, nodeStart, nodeSize, order, leafBoxes: lb6 } = bvh;
  if (bvh.nodeCount === 0 || nodeSize[0] === 0) return 0;
  const buf = new Uint32Array(CHUNK * 2);
  let fill = 0, total = 0;
  let stack = new Int32Array(1024);
  let sp = 0;
  stack[sp++] = 0; stack[sp++] = 0;
  while (sp > 0) {
    const b = stack[--sp], a = stack[--sp];
    if (descend && !descend(a, b)) continue;
    if (sp + 6 > stack.length) { const s = new Int32Array(stack.length * 2); s.set(stack); stack = s; }
    const la = nodeLeft[a], lb = nodeLeft[b];
    if (a === b) {
      if (la < 0) {
        const s0 = nodeStart[a], s1 = s0 + nodeSize[a];
        for (let i = s0; i < s1; i++) {
          for (let j = i + 1; j < s1; j++) {
            if (!boxesOverlap(lb6, i * 6, lb6, j * 6)) continue;
            buf[fill++] = order[i]; buf[fill++] = order[j];
            if (fill === buf.length) { sink(buf, fill >> 1); total += fill >> 1; fill = 0; }
          }
        }
      } else {
        stack[sp++] = la; stack[sp++] = la;
        stack[sp++] = la + 1; stack[sp++] = la + 1;
        stack[sp++] = la; stack[sp++] = la + 1;
      }
      continue;
    }
    if (!boxesOverlap(nodeBox, a * 6, nodeBox, b * 6)) continue;
    if (la < 0 && lb < 0) {
      const a0 = nodeStart[a], a1 = a0 + nodeSize[a], b0 = nodeStart[b], b1 = b0 + nodeSize[b];
      for (let i = a0; i < a1; i++) {
        for (let j = b0; j < b1; j++) {
          if (!boxesOverlap(lb6, i * 6, lb6, j * 6)) continue;
          buf[fill++] = order[i]; buf[fill++] = order[j];
          if (fill === buf.length) { sink(buf, fill >> 1); total += fill >> 1; fill = 0; }
        }
      }
    } else if (la < 0 || (lb >= 0 && nodeSize[b] > nodeSize[a])) {
      stack[sp++] = a; stack[sp++] = lb;
      stack[sp++] = a; stack[sp++] = lb + 1;
    } else {
      stack[sp++] = la; stack[sp++] = b;
      stack[sp++] = la + 1; stack[sp++] = b;
    }
  }
  if (fill > 0) { sink(buf, fill >> 1); total += fill >> 1; }
  return total;
}

/**
 * Writes to `out` the triangles whose boxes overlap `box` (6 floats at `at`), returns how many.
 * `stack` is the caller's scratch (grown as needed and returned in `scratch.stack`), so
 * a million queries allocate nothing.
 */
export function queryBox(bvh: Bvh, box: Float32Array, at: number, out: Uint32Array, scratch: { stack: Int32Array }): number {
  const { nodeBox, nodeLeft, nodeStart, nodeSize, order, leafBoxes } = bvh;
  if (bvh.nodeCount === 0 || nodeSize[0] === 0) return 0;
  let stack = scratch.stack;
  let sp = 0, n = 0;
  stack[sp++] = 0;
  while (sp > 0) {
    const node = stack[--sp];
    if (!boxesOverlap(nodeBox, node * 6, box, at)) continue;
    const left = nodeLeft[node];
    if (left < 0) {
      const s0 = nodeStart[node], s1 = s0 + nodeSize[node];
      for (let i = s0; i < s1; i++) if (boxesOverlap(leafBoxes, i * 6, box, at) && n < out.length) out[n++] = order[i];
      continue;
    }
    if (sp + 2 > stack.length) { const g = new Int32Array(stack.length * 2); g.set(stack); stack = scratch.stack = g; }
    stack[sp++] = left;
    stack[sp++] = left + 1;
  }
  return n;
}

/**
 * Canonical id of every vertex: the lowest index with bit-identical coordinates (-0 folded into
 * +0). The pair test treats corners with the same canonical id as the same point, which is
 * exact (identical floats are the same point) and cheaper than an orientation test that would
 * return exactly zero only after the slow adaptive stage. Open addressing over the float bits,
 * not a Map of strings: 1M vertices must hash in tens of milliseconds.
 */
export function weldByPosition(positions: Float32Array): Uint32Array {
  const n = positions.length / 3;
  const folded = new Float32Array(positions.length);
  for (let i = 0; i < positions.length; i++) folded[i] = positions[i] + 0;
  const bits = new Uint32Array(folded.buffer);
  let size = 16;
  while (size < n * 2) size *= 2;
  const mask = size - 1;
  const table = new Int32Array(size).fill(-1);
  const canon = new Uint32Array(n);
  for (let v = 0; v < n; v++) {
    const x = bits[v * 3], y = bits[v * 3 + 1], z = bits[v * 3 + 2];
    let h = (Math.imul(x, 0x9e3779b1) ^ Math.imul(y, 0x85ebca77) ^ Math.imul(z, 0xc2b2ae3d)) >>> 0;
    h = (h ^ (h >>> 15)) & mask;
    for (;;) {
      const w = table[h];
      if (w < 0) { table[h] = v; canon[v] = v; break; }
      if (bits[w * 3] === x && bits[w * 3 + 1] === y && bits[w * 3 + 2] === z) { canon[v] = w; break; }
      h = (h + 1) & mask;
    }
  }
  return canon;
}
