// Edge use counts by position, for watertightness checks: a closed mesh uses every geometric
// edge (ends keyed by bit-identical position, so seams of duplicated vertices count as one
// edge) exactly twice; a T-junction shows up as edges used once.
import type { Mesh } from '../../src/core/mesh';
import { weldByPosition } from '../../src/core/split/bvh';

/** Histogram: use count -> number of geometric edges used that many times (only triangles `keep` accepts). */
export function edgeUseHistogram(m: Mesh, keep: (t: number) => boolean = () => true): Map<number, number> {
  const canon = weldByPosition(m.positions);
  const use = new Map<number, number>();
  for (let t = 0; t < m.indices.length / 3; t++) {
    if (!keep(t)) continue;
    for (let k = 0; k < 3; k++) {
      const a = canon[m.indices[t * 3 + k]], b = canon[m.indices[t * 3 + (k + 1) % 3]];
      const key = Math.min(a, b) * 4294967296 + Math.max(a, b);
      use.set(key, (use.get(key) ?? 0) + 1);
    }
  }
  const hist = new Map<number, number>();
  for (const n of use.values()) hist.set(n, (hist.get(n) ?? 0) + 1);
  return hist;
}

/** Connected components of a mesh (triangles joined by shared corner positions): component id per triangle. */
export function components(m: Mesh): Uint32Array {
  const canon = weldByPosition(m.positions);
  const parent = new Int32Array(m.positions.length / 3).map((_, i) => i);
  const find = (x: number): number => {
    while (parent[x] !== x) { parent[x] = parent[parent[x]]; x = parent[x]; }
    return x;
  };
  for (let t = 0; t < m.indices.length; t += 3) {
    const a = find(canon[m.indices[t]]);
    for (let k = 1; k < 3; k++) { const b = find(canon[m.indices[t + k]]); if (a !== b) parent[b] = a; }
  }
  const out = new Uint32Array(m.indices.length / 3);
  for (let t = 0; t < out.length; t++) out[t] = find(canon[m.indices[t * 3]]);
  return out;
}

/** "2:1234, 4:12" for messages. */
export function describeHistogram(h: Map<number, number>): string {
  return [...h].sort((a, b) => a[0] - b[0]).map(([n, c]) => `${n}:${c}`).join(', ');
}
