// Issue 17: what a cheaper raster-neutral variant could save (a static, area-weighted estimate,
// nothing drawn). Re-tessellation changes coverage only where a new vertex lies on an edge of
// its source that can be a contour or a boundary: a vertex on an edge between two coplanar,
// equally wound triangles ("flat") only moves pixels between two triangles of one surface,
// the union keeps its coverage. So a group of sources could be drawn re-tessellated (each
// piece once) when none of its split source edges can be a contour. The groups must agree
// along every split edge (a neutral source draws the edge without the new vertex, a
// re-tessellated neighbour with it: cracks), so they are the connected components of "shares
// a source edge that carries a new vertex". A component with one non-flat split edge (a
// crease, an open or non-manifold edge) stays raster-neutral.
//   npx tsx docs/results/split/scripts/hybrid-estimate.mts OUT.jsonl SCENE...
import { appendFileSync, readFileSync } from 'node:fs';
import { basename } from 'node:path';
import type { Mesh } from '../../../../src/core/mesh';
import { singleModelScene } from '../../../../src/core/scenes/default-scene';
import { prepareMesh } from '../../../../src/core/split/index';
import { loadModelFile } from '../../../../src/io/load';
import { loadScene } from '../../../../src/io/scenes';

const [out, ...scenes] = process.argv.slice(2);
const ON = 1e-12;

function triArea(p: ArrayLike<number>, a: number, b: number, c: number): number {
  const ux = p[b * 3] - p[a * 3], uy = p[b * 3 + 1] - p[a * 3 + 1], uz = p[b * 3 + 2] - p[a * 3 + 2];
  const vx = p[c * 3] - p[a * 3], vy = p[c * 3 + 1] - p[a * 3 + 1], vz = p[c * 3 + 2] - p[a * 3 + 2];
  return 0.5 * Math.hypot(uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx);
}

function unitNormal(p: ArrayLike<number>, a: number, b: number, c: number): [number, number, number] {
  const ux = p[b * 3] - p[a * 3], uy = p[b * 3 + 1] - p[a * 3 + 1], uz = p[b * 3 + 2] - p[a * 3 + 2];
  const vx = p[c * 3] - p[a * 3], vy = p[c * 3 + 1] - p[a * 3 + 1], vz = p[c * 3 + 2] - p[a * 3 + 2];
  const n: [number, number, number] = [uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx];
  const l = Math.hypot(...n) || 1;
  return [n[0] / l, n[1] / l, n[2] / l];
}

function estimate(m: Mesh): { pieces: number; split: number; neutralCost: number; hybridCost: number; sourcesSplit: number; sourcesRetess: number } {
  const { mesh: s, source, reference } = prepareMesh(m, { mode: 'all' });
  const p = m.positions, ix = m.indices, T = ix.length / 3;
  if (s === m) return { pieces: T, split: 0, neutralCost: 1, hybridCost: 1, sourcesSplit: 0, sourcesRetess: 0 };
  const key = (v: number) => `${p[v * 3]},${p[v * 3 + 1]},${p[v * 3 + 2]}`;
  const edgeKey = (a: number, b: number) => { const ka = key(a), kb = key(b); return ka < kb ? `${ka}|${kb}` : `${kb}|${ka}`; };
  // Source edge j of triangle t: corners (j, j+1).
  const users = new Map<string, number[]>();
  for (let t = 0; t < T; t++) for (let j = 0; j < 3; j++) {
    const k = edgeKey(ix[t * 3 + j], ix[t * 3 + (j + 1) % 3]);
    let u = users.get(k);
    if (!u) users.set(k, (u = []));
    u.push(t);
  }
  const flat = (k: string): boolean => {
    const u = users.get(k)!;
    if (u.length !== 2) return false;
    const a = unitNormal(p, ix[u[0] * 3], ix[u[0] * 3 + 1], ix[u[0] * 3 + 2]);
    const b = unitNormal(p, ix[u[1] * 3], ix[u[1] * 3 + 1], ix[u[1] * 3 + 2]);
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] > 1 - 1e-9;
  };
  // Which source edges carry a new vertex: a piece corner on edge AB (v = 0), AC (u = 0) or BC (u + v = 1), not at a corner.
  const splitEdges = new Set<string>();
  const pieces = source.length;
  const count = new Uint32Array(T);
  for (let q = 0; q < pieces; q++) {
    const t = source[q];
    count[t]++;
    for (let c = 0; c < 3; c++) {
      const u = reference[q * 6 + c * 2], v = reference[q * 6 + c * 2 + 1];
      const corner = (Math.abs(u) < ON && Math.abs(v) < ON) || (Math.abs(u - 1) < ON && Math.abs(v) < ON) || (Math.abs(u) < ON && Math.abs(v - 1) < ON);
      if (corner) continue;
      const A = ix[t * 3], B = ix[t * 3 + 1], C = ix[t * 3 + 2];
      if (Math.abs(v) < ON) splitEdges.add(edgeKey(A, B));
      else if (Math.abs(u) < ON) splitEdges.add(edgeKey(C, A));
      else if (Math.abs(u + v - 1) < ON) splitEdges.add(edgeKey(B, C));
    }
  }
  const parent = Int32Array.from({ length: T }, (_, i) => i);
  const find = (i: number): number => { while (parent[i] !== i) i = parent[i] = parent[parent[i]]; return i; };
  const mustNeutral = new Uint8Array(T);
  for (const k of splitEdges) {
    const u = users.get(k)!;
    for (let i = 1; i < u.length; i++) parent[find(u[i])] = find(u[0]);
    if (!flat(k)) for (const t of u) mustNeutral[t] = 1;
  }
  const compNeutral = new Uint8Array(T);
  for (let t = 0; t < T; t++) if (mustNeutral[t]) compNeutral[find(t)] = 1;
  let total = 0, neutral = 0, hybrid = 0, sourcesSplit = 0, sourcesRetess = 0;
  for (let t = 0; t < T; t++) {
    total += triArea(p, ix[t * 3], ix[t * 3 + 1], ix[t * 3 + 2]);
    if (count[t] > 1) { sourcesSplit++; if (!compNeutral[find(t)]) sourcesRetess++; }
  }
  for (let q = 0; q < pieces; q++) {
    const t = source[q];
    const a = triArea(p, ix[t * 3], ix[t * 3 + 1], ix[t * 3 + 2]);
    neutral += a;
    // A source left whole is drawn as itself either way; a re-tessellated component's piece once.
    hybrid += count[t] === 1 || compNeutral[find(t)] ? a : triArea(s.positions, s.indices[q * 3], s.indices[q * 3 + 1], s.indices[q * 3 + 2]);
  }
  return { pieces, split: splitEdges.size, neutralCost: neutral / total, hybridCost: hybrid / total, sourcesSplit, sourcesRetess };
}

for (const scene of scenes) {
  const sc = scene.endsWith('.obj')
    ? singleModelScene(await loadModelFile(basename(scene), readFileSync(scene).buffer as ArrayBuffer))
    : await loadScene(scene);
  // Per object, weighted by each object's area share (the default scene has four).
  for (const o of sc.objects) {
    const r = { scene, object: o.name, triangles: o.model.mesh.indices.length / 3, ...estimate(o.model.mesh) };
    appendFileSync(out, JSON.stringify(r) + '\n');
    console.log(scene, o.name, `neutral ${r.neutralCost.toFixed(2)}x hybrid ${r.hybridCost.toFixed(2)}x`, `sources split ${r.sourcesSplit}, re-tessellable ${r.sourcesRetess}`);
  }
}
