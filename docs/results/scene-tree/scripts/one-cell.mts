// Run: [SIZE=128] npx tsx docs/results/scene-tree/scripts/one-cell.mts
// CPU: the assembly drawn in the plan's order against the exact per-pixel sort, Test-path views,
// for the default cells and for ONE cell (no plane cut): what a whole-scene outside draw would cost in image error.
import { mat4 } from 'gl-matrix';
import { generateBuiltin } from '../../../../src/core/scenes/builtins';
import { assemblyScene } from '../../../../src/core/scenes/assembly-scene';
import { buildSceneTree, planScene, scenePassOffset, sceneOrderIndices } from '../../../../src/core/scene-tree/index';
import { cameraForView, testPathViews } from '../../../../src/core/view';
import { renderInOrder, renderReference, type ReferenceInput } from '../../../../src/core/reference/render';
import { compareImages, coverageMask } from '../../../../src/core/metrics';
const scene = assemblyScene({ sponge: generateBuiltin('sponge'), sphere: generateBuiltin('sphere'), teapot: generateBuiltin('teapot'), bunny: generateBuiltin('bunny') });
const objects = scene.objects.map((o) => ({ mesh: o.model.mesh, modelMatrix: o.modelMatrix }));
const size = Number(process.env.SIZE ?? 128);
for (const leaf of [undefined, 1e9]) {
  const tree = buildSceneTree(objects, { cutSides: 'one', leafTriangles: leaf });
  const mesh = { positions: tree.positions, normals: tree.normals, indices: tree.indices, bounds: tree.bounds };
  const data = sceneOrderIndices(tree);
  let over = 0, cov = 0, worst = 0, clippedAny = 0;
  for (const vi of [0, 3, 6, 9, 12, 15, 18, 21]) {
    const cam = cameraForView(testPathViews(24)[vi], scene.radius, 1);
    const vpm = mat4.multiply(mat4.create(), cam.projection, cam.view);
    const plan = planScene(tree, { camera: cam.eye, viewProjection: vpm });
    clippedAny += plan.clippedCells;
    const drawn: number[] = [];
    for (let i = 0; i < plan.count; i++) { const c = tree.cells[plan.cells[i]]; for (const pass of plan.plans[plan.cells[i]].passes) { const at = scenePassOffset(c, pass); for (let j = 0; j < pass.count * 3; j++) drawn.push(data[at + j]); } }
    const input = (indices: number[] | Uint32Array): ReferenceInput => ({ objects: [{ model: { mesh }, modelMatrix: mat4.create() as any }], view: cam.view, projection: cam.projection, width: size, height: size, alpha: 0.5, background: [0, 0, 0], order: { indices: [indices] }, subpixelBits: 4 });
    const exact = renderReference(input(tree.indices));
    const img = renderInOrder(input(drawn));
    const mask = coverageMask([exact], [0, 0, 0]);
    const e = compareImages(exact, img, mask);
    const n = mask.reduce((a: number, b: number) => a + (b ? 1 : 0), 0);
    over += e.pctOver2 * n / 100; cov += n; worst = Math.max(worst, e.pctOver2);
  }
  console.log(JSON.stringify({ leaf: leaf ?? 'auto', cells: tree.cells.length, triangles: tree.triangleCount, growth: +(tree.triangleCount / tree.report.sourceTriangles).toFixed(3), clippedCellsOnPath: clippedAny, pctOver2: +(100 * over / cov).toFixed(4), worst: +worst.toFixed(3) }));
}
