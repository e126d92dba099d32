// Work of octosort:scope=scene from the pure plan (deterministic, what the method submits):
// mean triangles submitted over the Test path (24 views) and 50 inside views, over the scene's
// unsplit triangles, beside scope=object's plan; and the partition's growth and index bytes.
// WHOLE=both|one: the method's wholeOutside (a one-cell tree for cameras outside the scene's box).
// Run: [PARTS=... (part-split-env.ts)] [RULE=sweep|fewest-cuts|median] [BALANCE=w] [MINSIDE=f] [CUTSIDES=both|one] [WHOLE=both|one] [INSIDE=n,seed] npx tsx docs/results/scene-tree/scripts/work.mts SCENE [leaf...]
//   SCENE: default | assembly | assembly-1m; leaf 'auto': the build's default for the scene's size
import { mat4 } from 'gl-matrix';
import { generateBuiltin } from '../../../../src/core/scenes/builtins';
import { defaultScene } from '../../../../src/core/scenes/default-scene';
import { assemblyScene } from '../../../../src/core/scenes/assembly-scene';
import { buildSceneTree, planScene, scenePieceLayout } from '../../../../src/core/scene-tree/index';
import { buildFixedOrders, OCTANTS, OUTSIDE_ORDER_COUNT } from '../../../../src/core/orders';
import { planObject } from '../../../../src/core/octosort-plan';
import { ObjectMatrices } from '../../../../src/core/object-matrices';
import { ALL_CULLING, PassPlan } from '../../../../src/core/plan';
import { cameraForView, insideViews, testPathViews } from '../../../../src/core/view';
import { indexBytesFor } from '../../../../src/core/mesh';
import { loadSuzanne } from '../../../../src/io/suzanne';
import type { Scene } from '../../../../src/core/scene';
import { partSplitFromEnv } from './part-split-env';

const [name = 'assembly', ...leafArgs] = process.argv.slice(2);
const leaves = leafArgs.length ? leafArgs.map((a) => (a === 'auto' ? undefined : Number(a))) : [undefined];
const rule = process.env.RULE as 'sweep' | 'fewest-cuts' | 'median' | undefined;
const balanceWeight = process.env.BALANCE === undefined ? undefined : Number(process.env.BALANCE);
const minSide = process.env.MINSIDE === undefined ? undefined : Number(process.env.MINSIDE);
const cutSides = process.env.CUTSIDES as 'both' | 'one' | undefined;
const wholeCut = process.env.WHOLE as 'both' | 'one' | undefined;
async function sceneFor(n: string): Promise<Scene> {
  if (n === 'default') return defaultScene({ sphere: generateBuiltin('sphere'), sponge: generateBuiltin('sponge'), teapot: generateBuiltin('teapot'), suzanne: await loadSuzanne() });
  if (n === 'assembly') return assemblyScene({ sponge: generateBuiltin('sponge'), sphere: generateBuiltin('sphere'), teapot: generateBuiltin('teapot'), bunny: generateBuiltin('bunny') });
  if (n === 'assembly-1m') return assemblyScene({ sponge: generateBuiltin('sponge@1m'), sphere: generateBuiltin('sphere@100k'), teapot: generateBuiltin('teapot@100k'), bunny: generateBuiltin('bunny@100k') });
  throw new Error(`unknown scene ${n}`);
}
const scene = await sceneFor(name);
const source = scene.objects.reduce((n, o) => n + o.model.mesh.indices.length / 3, 0);
// INSIDE=n[,seed]: another inside sample (default 50 views, seed 1).
const [insideCount = 50, insideSeed = 1] = (process.env.INSIDE ?? '').split(',').filter(Boolean).map(Number);
const views = { test: testPathViews(24), inside: insideViews(scene, insideCount, insideSeed) };

// scope=object: every object's own plan with all 18 outside orders (the default at these sizes).
const orders = new Map(scene.objects.map((o) => [o.model, buildFixedOrders(o.model.mesh)]));
const u = new ObjectMatrices(), plan = new PassPlan();
const objectMean: Record<string, number> = {};
for (const [kind, list] of Object.entries(views)) {
  let sum = 0;
  for (const v of list) {
    const cam = cameraForView(v, scene.radius, 16 / 9);
    for (const o of scene.objects) {
      u.updateFor({ view: cam.view, projection: cam.projection }, o);
      sum += planObject(u, o.model.mesh.bounds, orders.get(o.model)!, ALL_CULLING, plan, true).trianglesSubmitted;
    }
  }
  objectMean[kind] = sum / list.length / source;
}
const objectBytes = scene.objects.reduce((n, o) => {
  const T = o.model.mesh.indices.length / 3;
  return n + (OCTANTS + OUTSIDE_ORDER_COUNT) * 3 * T * indexBytesFor(o.model.mesh.positions.length / 3);
}, 0);

for (const leaf of leaves) {
  const input = scene.objects.map((o) => ({ mesh: o.model.mesh, modelMatrix: o.modelMatrix }));
  const tree = buildSceneTree(input, { leafTriangles: leaf, rule, balanceWeight, minSide, cutSides, ...partSplitFromEnv() });
  const whole = wholeCut ? buildSceneTree(input, { leafTriangles: Number.MAX_SAFE_INTEGER, cutSides: wholeCut }) : null;
  const inBox = (e: ArrayLike<number>, b: { min: ArrayLike<number>; max: ArrayLike<number> }): boolean => [0, 1, 2].every((a) => e[a] >= b.min[a] && e[a] <= b.max[a]);
  let wholeViews = 0;
  const mean: Record<string, number> = {};
  const clipped: Record<string, number> = {};
  for (const [kind, list] of Object.entries(views)) {
    let sum = 0, c = 0;
    for (const v of list) {
      const cam = cameraForView(v, scene.radius, 16 / 9);
      const vp = mat4.multiply(mat4.create(), cam.projection, cam.view);
      const useWhole = whole !== null && !inBox(cam.eye, whole.bounds);
      if (useWhole) wholeViews++;
      const p = planScene(useWhole ? whole : tree, { camera: cam.eye, viewProjection: vp });
      sum += p.trianglesSubmitted;
      c += p.clippedCells;
    }
    mean[kind] = sum / list.length / source;
    clipped[kind] = c / list.length;
  }
  // Raster-neutral drawing rasterises each piece's SOURCE triangle: fragments over the uncut
  // scene's, by world area (a view-independent proxy for the fragments rasterised).
  const o = tree.original, area = (t: number) => {
    const a = o.indices[t * 3] * 3, b = o.indices[t * 3 + 1] * 3, c = o.indices[t * 3 + 2] * 3, P = o.positions;
    const ux = P[b] - P[a], uy = P[b + 1] - P[a + 1], uz = P[b + 2] - P[a + 2], vx = P[c] - P[a], vy = P[c + 1] - P[a + 1], vz = P[c + 2] - P[a + 2];
    return Math.hypot(uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx);
  };
  let rasterised = 0, uncut = 0;
  for (let t = 0; t < tree.triangleCount; t++) rasterised += area(tree.source[t]);
  for (let t = 0; t < o.indices.length / 3; t++) uncut += area(t);
  // The piece stream: 88 B per vertex (3 per cut piece, shared for a whole source) and its indices.
  const layout = scenePieceLayout(tree);
  const pieceBytes = 88 * layout.vertexCount + (OCTANTS + OUTSIDE_ORDER_COUNT) * 3 * tree.triangleCount * (layout.vertexCount <= 65536 ? 2 : 4);
  const sceneBytes = (OCTANTS + OUTSIDE_ORDER_COUNT) * 3 * tree.triangleCount * indexBytesFor(tree.vertexCount);
  console.log(JSON.stringify({
    scene: name, insideViews: insideCount, insideSeed, whole: wholeCut ?? 'off', wholeViews, wholeTriangles: whole?.triangleCount, wholeBuildMs: whole ? Math.round(whole.report.ms) : undefined, leaf: leaf ?? 'auto', rule: rule ?? 'default', balanceWeight, minSide, cutSides: cutSides ?? 'both', sourceTriangles: source, afterIntersections: tree.report.afterIntersections, partsSplit: tree.report.partsSplit, partRounds: tree.report.partRounds, cutTriangles: tree.triangleCount,
    growth: +(tree.triangleCount / source).toFixed(3), cells: tree.cells.length, buildMs: Math.round(tree.report.ms),
    submittedTest: +mean.test.toFixed(3), submittedInside: +mean.inside.toFixed(3), clippedCellsTest: clipped.test, clippedCellsInside: clipped.inside,
    objectSubmittedTest: +objectMean.test.toFixed(3), objectSubmittedInside: +objectMean.inside.toFixed(3),
    indexBytesPerSourceTriangle: +(sceneBytes / source).toFixed(1), objectIndexBytesPerTriangle: +(objectBytes / source).toFixed(1),
    vertexCount: tree.vertexCount, cutPieces: layout.pieceCount, pieceStreamVertices: layout.vertexCount, neutralFragmentsByArea: +(rasterised / uncut).toFixed(3),
    neutralBytesPerSourceTriangle: +(pieceBytes / source).toFixed(1), retessVertexBytesPerSourceTriangle: +(40 * tree.vertexCount / source).toFixed(1),
  }));
}
