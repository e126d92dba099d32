// Issue 15: the pairs of different objects at risk (the test of split/parts-at-risk.ts, with
// objects for parts) of the assembly after the
// intersection cut, by gap over the larger triangle's longest edge, shared corners and parts:
// where the cross-part split would spend its triangles.
// Run: npx tsx docs/results/scene-tree/scripts/part-pairs.mts
import { generateBuiltin } from '../../../../src/core/scenes/builtins';
import { assemblyScene } from '../../../../src/core/scenes/assembly-scene';
import { worldGeometry } from '../../../../src/core/scene-tree/world-geometry';
import { buildBvh, queryBox, triangleBoxes, weldByPosition } from '../../../../src/core/split/bvh';
import { OrderRisk } from '../../../../src/core/split/order-risk';
import { triangleDistance } from '../../../../src/core/split/triangle-distance';

const scene = assemblyScene({ sponge: generateBuiltin('sponge'), sphere: generateBuiltin('sphere'), teapot: generateBuiltin('teapot'), bunny: generateBuiltin('bunny') });
const { geometry: g } = worldGeometry(scene.objects.map((o) => ({ mesh: o.model.mesh, modelMatrix: o.modelMatrix })), 'intersections');
const p = g.positions, ix = g.indices.subarray(0, g.triangleCount * 3);
const n = g.triangleCount;
const part = new Uint32Array(n);
for (let t = 0; t < n; t++) part[t] = g.tags[ix[t * 3]];
const L = new Float64Array(n);
for (let t = 0; t < n; t++) for (let k = 0; k < 3; k++) {
  const a = ix[t * 3 + k] * 3, b = ix[t * 3 + (k + 1) % 3] * 3;
  L[t] = Math.max(L[t], Math.hypot(p[a] - p[b], p[a + 1] - p[b + 1], p[a + 2] - p[b + 2]));
}
const risk = new OrderRisk(p, ix);
const canon = weldByPosition(p);
const boxes = triangleBoxes(p, ix);
for (let t = 0; t < n; t++) for (let k = 0; k < 3; k++) { boxes[t * 6 + k] -= risk.radius[t] * 1.001; boxes[t * 6 + 3 + k] += risk.radius[t] * 1.001; }
const ids = Uint32Array.from({ length: n }, (_, t) => t);
const bvh = buildBvh(boxes, ids);
let found = new Uint32Array(4096);
const scratch = { stack: new Int32Array(256) };
const bins = [0, 0.125, 0.25, 0.5, 1, 2, Infinity];
const hist = new Map<string, number[]>();
const tris = new Map<string, Set<number>>();
let t0 = Date.now(), candidates = 0;
for (let t = 0; t < n; t++) {
  let count = queryBox(bvh, boxes, t * 6, found, scratch);
  while (count === found.length) { found = new Uint32Array(found.length * 2); count = queryBox(bvh, boxes, t * 6, found, scratch); }
  for (let i = 0; i < count; i++) {
    const u = found[i];
    if (u <= t || part[u] === part[t]) continue;
    candidates++;
    let shared = 0;
    for (let a = 0; a < 3; a++) for (let b = 0; b < 3; b++) if (canon[ix[t * 3 + a]] === canon[ix[u * 3 + b]]) shared++;
    if (shared >= 2 || !risk.pairAtRisk(t, u)) continue;
    const d = triangleDistance(p, ix, t, u) / Math.max(L[t], L[u]);
    const bin = bins.findIndex((b, k) => d >= b && d < bins[k + 1]);
    const key = `${Math.min(part[t], part[u])}/${Math.max(part[t], part[u])} shared ${shared}`;
    const h = hist.get(key) ?? new Array(bins.length - 1).fill(0);
    h[bin]++;
    hist.set(key, h);
    const s = tris.get(key) ?? new Set();
    s.add(L[t] >= L[u] ? t : u);
    tris.set(key, s);
  }
}
console.log(`${n} triangles, ${candidates} cross-part candidate pairs, ${(Date.now() - t0) / 1000} s; parts 0 housing (sponge), 1 core (sphere), 2 spout (teapot), 3 rabbit (bunny)`);
console.log(`pairs at risk by gap / larger longest edge: ${bins.slice(0, -1).map((b, k) => `[${b},${bins[k + 1]})`).join(' ')}; larger triangles`);
for (const [k, h] of [...hist].sort()) console.log(`${k}: ${h.join(' ')}; ${tris.get(k)!.size}`);
