// Issue 15 diagnosis: which fragment pairs does scope=scene draw out of depth order in inside
// views of the assembly, and why? test/support/scene-draw-ranks.ts gives every fragment of the
// cut scene the rank the GPU draws it at (cell, pass, position in the pass's order); here the
// pairs drawn against depth order are counted by where they come from (across cells, across
// passes of a cell, within one pass), and for pairs within one pass the two triangles' order
// keys (s·centroid) and whether they swap depth order over the pixels they share.
// Run: [VIEW=k] [DETAIL=1] [CUTSIDES=one] npx tsx docs/results/scene-tree/scripts/inside-pairs.mts [size] [views] [seed] [on|off]
import { generateBuiltin } from '../../../../src/core/scenes/builtins';
import { assemblyScene } from '../../../../src/core/scenes/assembly-scene';
import { buildSceneTree, planScene } from '../../../../src/core/scene-tree/index';
import { cameraForView, insideViews, testPathViews } from '../../../../src/core/view';
import { mul4 } from '../../../../src/core/reference/render';
import { sceneDrawRanks, type DrawRankReport } from '../../../../test/support/scene-draw-ranks';
import type { SplitMode } from '../../../../src/core/split/index';
import { partSplitFromEnv } from './part-split-env';

const [sizeArg = '256', viewsArg = '8', seedArg = '11', outsideArg = 'on'] = process.argv.slice(2);
const size = Number(sizeArg);
const scene = assemblyScene({ sponge: generateBuiltin('sponge'), sphere: generateBuiltin('sphere'), teapot: generateBuiltin('teapot'), bunny: generateBuiltin('bunny') });
// ORDERS=repaired builds the cells' octant orders with order repair (core/order-repair.ts).
// PREPARE=all|long|none: the whole-scene preprocessing (SceneTreeOptions.prepare; default intersections).
// PARTS=rounds[,minEdgeOfMedian] or PARTS=off: the cross-part at-risk split (SceneTreeOptions.partSplit).
// LEAF=n: SceneTreeOptions.leafTriangles (default: the build's).
const tree = buildSceneTree(scene.objects.map((o) => ({ mesh: o.model.mesh, modelMatrix: o.modelMatrix })), {
  ...(process.env.LEAF ? { leafTriangles: Number(process.env.LEAF) } : {}),
  orders: process.env.ORDERS === 'repaired' ? 'repaired' : 'key', cutSides: process.env.CUTSIDES === 'one' ? 'one' : 'both', ...(process.env.PREPARE ? { prepare: process.env.PREPARE as SplitMode } : {}), ...partSplitFromEnv(),
});
console.log(`tree: ${tree.report.sourceTriangles} -> ${tree.report.afterIntersections} after preprocessing (${tree.report.partsSplit} split across parts in ${tree.report.partRounds} rounds) -> ${tree.triangleCount} after cuts, ${tree.cells.length} cells, ${(tree.report.ms / 1000).toFixed(1)} s`);
const objectOf = (t: number): number => tree.objectIds[tree.indices[t * 3]];
let allBad = 0, allCovered = 0;

// VIEWS=test: the Test path's views (testPathViews(views)) instead of inside views.
const viewList = process.env.VIEWS === 'test' ? testPathViews(Number(viewsArg)) : insideViews(scene, Number(viewsArg), Number(seedArg));
for (const [vi, view] of viewList.entries()) {
  if (process.env.VIEW && Number(process.env.VIEW) !== vi) continue;
  const cam = cameraForView(view, scene.radius, 1);
  const vp = mul4(cam.projection, cam.view);
  const plan = planScene(tree, { camera: cam.eye, viewProjection: vp, outside: outsideArg !== 'off' });
  const r = sceneDrawRanks(tree, plan, cam.eye, vp, size);
  allBad += r.badPixels;
  allCovered += r.covered;
  console.log(`view ${vi}: eye ${cam.eye.map((v) => v.toFixed(3))} cells ${plan.count} clipped ${plan.clippedCells} camera cell ${plan.cameraCell}; misordered pixels ${r.badPixels}/${r.covered} = ${((100 * r.badPixels) / r.covered).toFixed(3)}%, fragments not drawn ${r.notDrawn}; misordered fragment pairs: ${r.crossCell} across cells, ${r.crossPass} across passes of a cell, ${r.samePass} within one pass; between two parts: ${r.pairs.filter((p) => objectOf(p.far) !== objectOf(p.near)).length}`);
  const kinds = new Map<string, number>();
  for (const p of r.pairs) {
    const c = p.cellFar;
    const k = p.cellFar !== p.cellNear ? `cells ${p.cellFar}/${p.cellNear}` : `cell ${c} ${plan.clipped[c] ? `clipped, octant ${plan.plans[c].passes[p.passFar].octant}` : `plain, order ${plan.plans[c].passes[0].octant}`}${c === plan.cameraCell ? ' (camera cell)' : ''}, objects ${objectOf(p.far)}/${objectOf(p.near)}`;
    kinds.set(k, (kinds.get(k) ?? 0) + 1);
  }
  for (const [k, n] of [...kinds].sort((a, b) => b[1] - a[1]).slice(0, 6)) console.log(`  ${n} pairs: ${k}`);
  if (process.env.DETAIL) detail(r, plan.plans, cam.eye);
}
console.log(`all views: ${allBad}/${allCovered} = ${((100 * allBad) / allCovered).toFixed(3)}% of covered pixels misordered`);

/** Same-pass pairs: the order keys, the sizes, and whether the two triangles swap depth order
 * across the pixels they share (they interpenetrate: an uncut intersection) or not (one is
 * behind the other everywhere, and the centroid key alone puts the far one after the near). */
function detail(r: DrawRankReport, plans: ReturnType<typeof planScene>['plans'], eye: ArrayLike<number>): void {
  const vertex = (t: number, i: number, a: number): number => tree.positions[tree.indices[t * 3 + i] * 3 + a];
  const centroid = (t: number): number[] => [0, 1, 2].map((a) => (vertex(t, 0, a) + vertex(t, 1, a) + vertex(t, 2, a)) / 3);
  const extent = (t: number): number => Math.max(...[0, 1, 2].map((a) => Math.max(vertex(t, 0, a), vertex(t, 1, a), vertex(t, 2, a)) - Math.min(vertex(t, 0, a), vertex(t, 1, a), vertex(t, 2, a))));
  const depthsOf = new Map<number, Map<number, number>>(); // triangle -> pixel -> depth
  for (let f = 0; f < r.fragments.count; f++) {
    const t = r.fragmentTriangle[f];
    let m = depthsOf.get(t);
    if (!m) depthsOf.set(t, (m = new Map()));
    m.set(r.fragments.pixel[f], r.fragments.depth[f]);
  }
  const seen = new Map<string, { row: string; pixels: number; crossing: boolean }>();
  for (const p of r.pairs) {
    if (p.cellFar !== p.cellNear || p.passFar !== p.passNear) continue;
    const id = `${p.far},${p.near}`;
    if (seen.has(id)) continue;
    const o = plans[p.cellFar].passes[p.passFar].octant;
    const s = [o & 1 ? 1 : -1, o & 2 ? 1 : -1, o & 4 ? 1 : -1];
    const key = (t: number): number => centroid(t).reduce((acc, v, a) => acc + s[a] * v, 0);
    let farBehind = 0, nearBehind = 0;
    const dn = depthsOf.get(p.near)!;
    for (const [px, df] of depthsOf.get(p.far)!) {
      const d = dn.get(px);
      if (d === undefined) continue;
      if (df > d) farBehind++; else if (d > df) nearBehind++;
    }
    seen.set(id, { pixels: farBehind, crossing: nearBehind > 0, row: `    far t${p.far} (object ${objectOf(p.far)}, key ${key(p.far).toFixed(4)}, extent ${extent(p.far).toFixed(4)}), near t${p.near} (object ${objectOf(p.near)}, key ${key(p.near).toFixed(4)}, extent ${extent(p.near).toFixed(4)}), octant ${o}, s·eye ${s.reduce((a, v, i) => a + v * eye[i], 0).toFixed(4)}; shared pixels: far behind ${farBehind}, near behind ${nearBehind}` });
  }
  const rows = [...seen.values()];
  for (const x of rows.sort((a, b) => b.pixels - a.pixels).slice(0, 6)) console.log(x.row);
  console.log(`  distinct same-pass pairs ${rows.length}: ${rows.filter((x) => !x.crossing).length} one behind the other everywhere, ${rows.filter((x) => x.crossing).length} swap depth order (interpenetrate)`);
}
