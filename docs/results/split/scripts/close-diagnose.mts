// Why are the pixels of a prepared mesh still wrong? Every pair of pieces drawn out of depth
// order at a wrong pixel (> 2/255, CPU twin of the raster-neutral frame, test/support/neutral-draw.ts)
// is put in one class (test/support/misorder-class.ts): ambiguous (only a split resolves it),
// definite (a reorder fixes it), touching (crossing or coplanar pieces), other (the camera
// outside the order's cones). Pixels wrong with no misordered pair at all: "unordered".
// Per class: wrong pixels (by the first class of any pair there), pair-pixels, distinct pairs,
// those sharing a corner, the order kind (octant / outside), and for the ambiguous ones how
// many of the two sources were split and the larger piece's longest edge over the pieces' gap.
//
//   npx tsx docs/results/split/scripts/close-diagnose.mts SCENE SIZE VIEWS ALPHA CONFIG
//   (arguments as neutral-emulate.mts; one config)
import { cameraForView, insideViews, testPathViews, parseViewSpec } from '../../../../src/core/view';
import { loadScene } from '../../../../src/io/scenes';
import { loadModelFile } from '../../../../src/io/load';
import { singleModelScene } from '../../../../src/core/scenes/default-scene';
import { prepareMesh } from '../../../../src/core/split/index';
import { triangleDistance } from '../../../../src/core/split/triangle-distance';
import { weldByPosition } from '../../../../src/core/split/bvh';
import { neutralDrawData, neutralFrame } from '../../../../test/support/neutral-draw';
import { misorderClass, type MisorderClass } from '../../../../test/support/misorder-class';
import { configOptions } from './neutral-configs.mts';
import { readFileSync } from 'node:fs';
import { basename } from 'node:path';
import type { Scene } from '../../../../src/core/scene';

const [sceneArg, sizeS, viewsArg, alphaS, cfg] = process.argv.slice(2);
const size = Number(sizeS), alpha = Number(alphaS);
const scene: Scene = /\.(obj|stl|ply|glb|gltf)$/.test(sceneArg)
  ? singleModelScene(await loadModelFile(basename(sceneArg), readFileSync(sceneArg).buffer as ArrayBuffer))
  : await loadScene(sceneArg);
const views = viewsArg.startsWith('test*') ? testPathViews(Number(viewsArg.slice(5)))
  : viewsArg.startsWith('inside*') ? insideViews(scene, Number(viewsArg.slice(7)))
  : viewsArg.split(';').filter(Boolean).map((s) => parseViewSpec(s.trim()));
const opt = configOptions(cfg);
const data = scene.objects.map((o) => neutralDrawData({ original: o.model.mesh, modelMatrix: o.modelMatrix, prepared: opt ? prepareMesh(o.model.mesh, opt) : null }));

type Class = MisorderClass;
const welded = data.map((d) => weldByPosition((d.object.prepared?.mesh ?? d.object.original).positions));
const memo = new Map<string, Class>();
/** Pairs (by memo id) whose pieces share a corner position (neighbours on the surface, or a cut's pieces). */
const adjacentPairs = new Set<string>();
function classify(object: number, near: number, far: number, order: number): Class {
  const id = `${object}:${near}:${far}:${order}`;
  const got = memo.get(id);
  if (got) return got;
  const mesh = data[object].object.prepared?.mesh ?? data[object].object.original;
  const { cls: c, adjacent } = misorderClass(mesh.positions, mesh.indices, welded[object], near, far, order);
  if (adjacent) adjacentPairs.add(id);
  memo.set(id, c);
  return c;
}

const pairPixels = { ambiguous: 0, definite: 0, touching: 0, other: 0 };
const pixelsByClass = { ambiguous: 0, definite: 0, touching: 0, other: 0, unordered: 0 };
const adjacentPixels = { ambiguous: 0, definite: 0, touching: 0, other: 0 };
const pairsByClass = { ambiguous: new Set<string>(), definite: new Set<string>(), touching: new Set<string>(), other: new Set<string>() };
const byOrderKind = { octant: { ambiguous: 0, definite: 0, touching: 0, other: 0 }, outside: { ambiguous: 0, definite: 0, touching: 0, other: 0 } };
let covered = 0, over2 = 0;
const rank: Class[] = ['ambiguous', 'definite', 'touching', 'other'];
// Ambiguous pair-pixels by how many of the two sources were split (0, 1, 2) and by the larger
// piece's longest edge over the pieces' gap (what the close-layer rule compares with its factor).
const ambiguousSplit = [0, 0, 0];
const ambiguousRatio: number[] = [];
function longest(p: Float32Array, ix: Uint32Array, t: number): number {
  let m = 0;
  for (let k = 0; k < 3; k++) {
    const a = ix[t * 3 + k] * 3, b = ix[t * 3 + (k + 1) % 3] * 3;
    m = Math.max(m, Math.hypot(p[a] - p[b], p[a + 1] - p[b + 1], p[a + 2] - p[b + 2]));
  }
  return m;
}
for (const view of views) {
  const cam = cameraForView(view, scene.radius, 1);
  const r = neutralFrame(data, cam, size, alpha, { collectPairs: true });
  covered += r.covered; over2 += r.over2;
  const worst = new Map<number, number>();
  for (const q of r.pairs) {
    const c = classify(q.object, q.near, q.far, q.order);
    pairPixels[c]++;
    if (adjacentPairs.has(`${q.object}:${q.near}:${q.far}:${q.order}`)) adjacentPixels[c]++;
    if (c === 'ambiguous') {
      const d = data[q.object], mesh = d.object.prepared?.mesh ?? d.object.original;
      const pieces = (t: number): number => d.pieceStart[d.source[t] + 1] - d.pieceStart[d.source[t]];
      ambiguousSplit[(pieces(q.near) > 1 ? 1 : 0) + (pieces(q.far) > 1 ? 1 : 0)]++;
      ambiguousRatio.push(Math.max(longest(mesh.positions, mesh.indices, q.near), longest(mesh.positions, mesh.indices, q.far)) / triangleDistance(mesh.positions, mesh.indices, q.near, q.far));
    }
    byOrderKind[q.order < 8 ? 'octant' : 'outside'][c]++;
    pairsByClass[c].add(`${q.object}:${Math.min(q.near, q.far)}:${Math.max(q.near, q.far)}:${q.order}`);
    const k = rank.indexOf(c);
    worst.set(q.pixel, Math.min(worst.get(q.pixel) ?? 9, k));
  }
  for (const k of worst.values()) pixelsByClass[rank[k]]++;
  pixelsByClass.unordered += r.over2 - worst.size;
}
const tris = data.reduce((s, d) => s + d.pieceCount, 0), tin = scene.objects.reduce((s, o) => s + o.model.mesh.indices.length / 3, 0);
console.log(`${sceneArg} ${viewsArg} ${size} a${alpha} ${cfg} growth ${(tris / tin).toFixed(4)} | >2 ${(100 * over2 / covered).toFixed(4)}% (${over2} of ${covered} px)`);
console.log(`  wrong pixels by first class (ambiguous > definite > touching > other): ${JSON.stringify(pixelsByClass)}`);
console.log(`  pair-pixels: ${JSON.stringify(pairPixels)}; distinct pairs: ${JSON.stringify(Object.fromEntries(Object.entries(pairsByClass).map(([k, v]) => [k, v.size])))}`);
console.log(`  of them pairs sharing a corner: ${JSON.stringify(adjacentPixels)}`);
console.log(`  pair-pixels by order kind: ${JSON.stringify(byOrderKind)}`);
ambiguousRatio.sort((a, b) => a - b);
const quant = (f: number): string => ambiguousRatio.length ? ambiguousRatio[Math.min(ambiguousRatio.length - 1, Math.floor(f * ambiguousRatio.length))].toFixed(1) : '-';
console.log(`  ambiguous pair-pixels by split sources (none, one, both): ${ambiguousSplit.join(', ')}; longest edge / gap: min ${quant(0)} median ${quant(0.5)} max ${quant(1)}`);
