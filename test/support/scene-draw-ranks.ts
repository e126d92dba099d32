// Where a scope=scene frame draws each fragment, on the CPU: the reference rasteriser draws the
// cut scene triangle by triangle (so every fragment knows its triangle), and each fragment gets
// the rank the GPU draws it at: the cell's position in the plan, then the pass, then the
// triangle's position in that pass's order. A clipped cell's fragment goes to the pass of its
// world point's octant around the eye, as the clip planes at the camera do. Per pixel, a pair of
// fragments whose ranks disagree with their depths is drawn out of order; the pairs say whether
// the cell order (across cells), the choice of passes (across passes of one cell) or the fixed
// order itself (within one pass) put them so. Used by test/core/scene-tree.test.ts and
// docs/results/scene-tree/scripts/inside-pairs.mts.
import { mat4, vec4 } from 'gl-matrix';
import type { ScenePlan, SceneTree } from '../../src/core/scene-tree/index';
import { scenePassOffset, sceneOrderIndices } from '../../src/core/scene-tree/index';
import { octantOf } from '../../src/core/orders';
import { FragmentBuffer } from '../../src/core/reference/fragments';
import { Rasterizer } from '../../src/core/reference/rasterize';
import { transformPositions } from '../../src/core/reference/render';
import { positionColours } from '../../src/core/reference/shading';

export interface MisorderedPair {
  /** Triangles of the cut scene: the farther fragment's and the nearer one's. */
  readonly far: number;
  readonly near: number;
  readonly cellFar: number;
  readonly cellNear: number;
  /** Pass index within its cell's plan. */
  readonly passFar: number;
  readonly passNear: number;
  readonly pixel: number;
}

export interface DrawRankReport {
  covered: number;
  /** Pixels with at least one pair drawn out of depth order. */
  badPixels: number;
  /** Fragments no pass draws (clipped away, range-limited or culled): a conservative plan has none. */
  notDrawn: number;
  crossCell: number;
  crossPass: number;
  samePass: number;
  pairs: MisorderedPair[];
  /** Per fragment (collection order): triangle and depth, for a caller's own analysis. */
  fragments: FragmentBuffer;
  fragmentTriangle: Int32Array;
}

/** Fragments closer than this in window z are taken as ties (not an order to check). */
const DEPTH_TIE = 1e-7;

export function sceneDrawRanks(tree: SceneTree, plan: ScenePlan, eye: ArrayLike<number>, viewProjection: ArrayLike<number>, size: number): DrawRankReport {
  const data = sceneOrderIndices(tree);
  const T = tree.triangleCount;
  const key = (a: number, b: number, c: number): string => `${a},${b},${c}`;
  const triOf = new Map<string, number>();
  for (let t = 0; t < T; t++) triOf.set(key(tree.indices[t * 3], tree.indices[t * 3 + 1], tree.indices[t * 3 + 2]), t);
  const cellOf = new Int32Array(T);
  tree.cells.forEach((c, i) => cellOf.fill(i, c.first, c.first + c.count));
  const cellRank = new Int32Array(tree.cells.length).fill(-1);
  for (let i = 0; i < plan.count; i++) cellRank[plan.cells[i]] = i;
  // Per (cell, pass): each of the cell's triangles' position in the pass (-1: not in its range).
  const posIn = new Map<number, Int32Array>();
  for (let i = 0; i < plan.count; i++) {
    const ci = plan.cells[i], cell = tree.cells[ci];
    plan.plans[ci].passes.forEach((pass, p) => {
      const pos = new Int32Array(cell.count).fill(-1);
      const at = scenePassOffset(cell, pass);
      for (let j = 0; j < pass.count; j++) pos[triOf.get(key(data[at + 3 * j], data[at + 3 * j + 1], data[at + 3 * j + 2]))! - cell.first] = j;
      posIn.set(ci * 32 + p, pos);
    });
  }
  const frags = new FragmentBuffer(1 << 18);
  const raster = new Rasterizer(size, size, frags, 4);
  const clip = transformPositions(viewProjection, tree.positions);
  const colours = positionColours(tree.positions, 0.5);
  let fragTri = new Int32Array(1 << 18);
  for (let t = 0; t < T; t++) {
    const f0 = frags.count;
    raster.triangle(clip, colours, tree.indices[t * 3], tree.indices[t * 3 + 1], tree.indices[t * 3 + 2]);
    if (frags.count > fragTri.length) { const g = new Int32Array(Math.max(frags.count, fragTri.length * 2)); g.set(fragTri); fragTri = g; }
    fragTri.fill(t, f0, frags.count);
  }
  const inv = mat4.invert(mat4.create(), viewProjection as unknown as mat4);
  if (!inv) throw new Error("sceneDrawRanks: the view-projection matrix is singular");
  const rank = new Float64Array(frags.count);
  const passOf = new Int32Array(frags.count);
  const world = vec4.create(), ndc = vec4.create();
  let notDrawn = 0;
  for (let f = 0; f < frags.count; f++) {
    const t = fragTri[f], ci = cellOf[t], cr = cellRank[ci];
    let p = 0;
    if (cr >= 0 && plan.clipped[ci]) {
      const px = frags.pixel[f] % size, py = Math.floor(frags.pixel[f] / size);
      vec4.set(ndc, ((px + 0.5) / size) * 2 - 1, 1 - ((py + 0.5) / size) * 2, frags.depth[f] * 2 - 1, 1);
      vec4.transformMat4(world, ndc, inv);
      const o = octantOf([world[0] / world[3], world[1] / world[3], world[2] / world[3]], eye);
      p = plan.plans[ci].passes.findIndex((q) => q.octant === o);
    }
    const pos = cr < 0 || p < 0 ? -1 : posIn.get(ci * 32 + p)![t - tree.cells[ci].first];
    if (pos < 0) { rank[f] = -1; notDrawn++; continue; }
    rank[f] = cr * 1e7 + p * 1e6 + pos;
    passOf[f] = p;
  }
  const byPixel: number[][] = Array.from({ length: size * size }, () => []);
  for (let f = 0; f < frags.count; f++) byPixel[frags.pixel[f]].push(f);
  const report: DrawRankReport = { covered: 0, badPixels: 0, notDrawn, crossCell: 0, crossPass: 0, samePass: 0, pairs: [], fragments: frags, fragmentTriangle: fragTri };
  for (const list of byPixel) {
    if (!list.length) continue;
    report.covered++;
    list.sort((a, b) => frags.depth[b] - frags.depth[a]);
    let wrong = false;
    for (let i = 0; i < list.length; i++) {
      for (let j = i + 1; j < list.length; j++) {
        const far = list[i], near = list[j];
        if (rank[far] < 0 || rank[near] < 0 || rank[far] <= rank[near] || frags.depth[far] - frags.depth[near] < DEPTH_TIE) continue;
        wrong = true;
        const pair: MisorderedPair = { far: fragTri[far], near: fragTri[near], cellFar: cellOf[fragTri[far]], cellNear: cellOf[fragTri[near]], passFar: passOf[far], passNear: passOf[near], pixel: frags.pixel[far] };
        if (pair.cellFar !== pair.cellNear) report.crossCell++;
        else if (pair.passFar !== pair.passNear) report.crossPass++;
        else report.samePass++;
        report.pairs.push(pair);
      }
    }
    if (wrong) report.badPixels++;
  }
  return report;
}
