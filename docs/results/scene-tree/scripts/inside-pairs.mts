// Issue 15 diagnosis: which fragment pairs does scope=scene draw out of depth order in inside
// views of the assembly? The CPU reference rasterises the cut scene triangle by triangle (so
// every fragment knows its triangle), each fragment is given the rank the GPU draws it at
// (cell position in the plan, then pass, then position in that pass's order; a clipped cell's
// fragment goes to the pass of its world point's octant around the eye, as the clip planes
// do), and per pixel every pair drawn against depth order is reported with its cells/passes.
// Run: npx tsx docs/results/scene-tree/scripts/inside-pairs.mts [size] [views] [seed]
import { mat4, vec4 } from 'gl-matrix';
import { generateBuiltin } from '../../../../src/core/scenes/builtins';
import { assemblyScene } from '../../../../src/core/scenes/assembly-scene';
import { buildSceneTree, planScene, scenePassOffset, sceneOrderIndices } from '../../../../src/core/scene-tree/index';
import { cameraForView, insideViews } from '../../../../src/core/view';
import { octantOf } from '../../../../src/core/orders';
import { FragmentBuffer } from '../../../../src/core/reference/fragments';
import { Rasterizer } from '../../../../src/core/reference/rasterize';
import { transformPositions, mul4 } from '../../../../src/core/reference/render';
import { positionColours } from '../../../../src/core/reference/shading';

const [sizeArg = '256', viewsArg = '8', seedArg = '11', outsideArg = 'on'] = process.argv.slice(2);
const size = Number(sizeArg);
const scene = assemblyScene({ sponge: generateBuiltin('sponge'), sphere: generateBuiltin('sphere'), teapot: generateBuiltin('teapot'), bunny: generateBuiltin('bunny') });
const tree = buildSceneTree(scene.objects.map((o) => ({ mesh: o.model.mesh, modelMatrix: o.modelMatrix })));
const data = sceneOrderIndices(tree);
const T = tree.triangleCount;
const key = (a: number, b: number, c: number): string => `${a},${b},${c}`;
const triOf = new Map<string, number>();
for (let t = 0; t < T; t++) triOf.set(key(tree.indices[t * 3], tree.indices[t * 3 + 1], tree.indices[t * 3 + 2]), t);
const cellOf = new Int32Array(T);
tree.cells.forEach((c, i) => cellOf.fill(i, c.first, c.first + c.count));
const colours = positionColours(tree.positions, 0.5);

for (const [vi, view] of insideViews(scene, Number(viewsArg), Number(seedArg)).entries()) {
  if (process.env.VIEW && Number(process.env.VIEW) !== vi) continue;
  const cam = cameraForView(view, scene.radius, 1);
  const vp = mul4(cam.projection, cam.view);
  const plan = planScene(tree, { camera: cam.eye, viewProjection: vp, outside: outsideArg !== 'off' });
  // Per triangle: per pass of its cell, its position in that pass (-1: not in the pass's range).
  const cellRank = new Int32Array(tree.cells.length).fill(-1);
  for (let i = 0; i < plan.count; i++) cellRank[plan.cells[i]] = i;
  const posIn = new Map<number, Int32Array>(); // cell*16+pass -> per triangle-in-cell position
  for (let i = 0; i < plan.count; i++) {
    const ci = plan.cells[i], cell = tree.cells[ci];
    plan.plans[ci].passes.forEach((pass, p) => {
      const pos = new Int32Array(cell.count).fill(-1);
      const at = scenePassOffset(cell, pass);
      for (let j = 0; j < pass.count; j++) {
        const t = triOf.get(key(data[at + 3 * j], data[at + 3 * j + 1], data[at + 3 * j + 2]))!;
        pos[t - cell.first] = j;
      }
      posIn.set(ci * 16 + p, pos);
    });
  }
  // Rasterise every triangle of the cut scene, remembering whose fragments are whose.
  const frags = new FragmentBuffer(1 << 20);
  const raster = new Rasterizer(size, size, frags, 4);
  const clip = transformPositions(vp, tree.positions);
  const fragTri = new Int32Array(1 << 23);
  for (let t = 0; t < T; t++) {
    const f0 = frags.count;
    raster.triangle(clip, colours, tree.indices[t * 3], tree.indices[t * 3 + 1], tree.indices[t * 3 + 2]);
    fragTri.fill(t, f0, frags.count);
  }
  const inv = mat4.invert(mat4.create(), vp as unknown as mat4);
  const rank = new Float64Array(frags.count); // cell rank * 1e7 + pass * 1e6 + position
  const passOf = new Int32Array(frags.count);
  let missing = 0;
  const world = vec4.create();
  for (let f = 0; f < frags.count; f++) {
    const t = fragTri[f], ci = cellOf[t], cr = cellRank[ci];
    if (cr < 0) { rank[f] = -1; missing++; continue; }
    const passes = plan.plans[ci].passes;
    let p = 0;
    if (plan.clipped[ci]) {
      const px = frags.pixel[f] % size, py = Math.floor(frags.pixel[f] / size);
      const ndc = [((px + 0.5) / size) * 2 - 1, 1 - ((py + 0.5) / size) * 2, frags.depth[f] * 2 - 1, 1];
      vec4.transformMat4(world, ndc as unknown as vec4, inv);
      const o = octantOf([world[0] / world[3], world[1] / world[3], world[2] / world[3]], cam.eye);
      p = passes.findIndex((q) => q.octant === o);
    }
    const pos = p < 0 ? -1 : posIn.get(ci * 16 + p)![t - tree.cells[ci].first];
    if (pos < 0) { rank[f] = -1; missing++; continue; }
    rank[f] = cr * 1e7 + p * 1e6 + pos;
    passOf[f] = p;
  }
  // Per pixel: fragments far to near must have increasing rank.
  const byPixel: number[][] = Array.from({ length: size * size }, () => []);
  for (let f = 0; f < frags.count; f++) byPixel[frags.pixel[f]].push(f);
  let covered = 0, bad = 0;
  const pairs = new Map<string, number>();
  let crossCell = 0, crossPass = 0, samePass = 0;
  const badPairs = new Map<string, { tf: number; tn: number; pixel: number }>();
  for (const list of byPixel) {
    if (!list.length) continue;
    covered++;
    list.sort((a, b) => frags.depth[b] - frags.depth[a]);
    let wrong = false;
    for (let i = 0; i < list.length; i++) for (let j = i + 1; j < list.length; j++) {
      const far = list[i], near = list[j];
      if (rank[far] < 0 || rank[near] < 0 || rank[far] <= rank[near]) continue;
      if (frags.depth[far] - frags.depth[near] < 1e-7) continue;
      wrong = true;
      if (cellOf[fragTri[far]] !== cellOf[fragTri[near]]) crossCell++; else if (passOf[far] !== passOf[near]) crossPass++; else samePass++;
      const tf = fragTri[far], tn = fragTri[near], cf = cellOf[tf], cn = cellOf[tn];
      const desc = cf === cn
        ? `same cell ${cf} (${plan.clipped[cf] ? 'clipped' : 'plain'}${plan.clipped[cf] ? ` passes ${passOf[far]}/${passOf[near]}` : ` order ${plan.plans[cf].outsideOrder}`}${cf === plan.cameraCell ? ', camera cell' : ''})`
        : `cells far ${cf}@${cellRank[cf]} drawn after near ${cn}@${cellRank[cn]}`;
      const k = `${desc} objects ${tree.objectIds[tree.indices[tf * 3]]}/${tree.objectIds[tree.indices[tn * 3]]}`;
      pairs.set(k, (pairs.get(k) ?? 0) + 1);
      if (cf === cn) { const pk = `${tf},${tn},${plan.plans[cf].passes[passOf[far]]?.octant ?? -1}`; if (!badPairs.has(pk)) badPairs.set(pk, { tf, tn, pixel: frags.pixel[far] }); }
    }
    if (wrong) bad++;
  }
  console.log(`view ${vi}: eye ${cam.eye.map((v) => v.toFixed(3))} cells ${plan.count} clipped ${plan.clippedCells} camera cell ${plan.cameraCell}; misordered pixels ${bad}/${covered} = ${((100 * bad) / covered).toFixed(3)}%, fragments not drawn ${missing}; misordered fragment pairs: ${crossCell} across cells, ${crossPass} across passes of a cell, ${samePass} within one pass`);
  for (const [k, n] of [...pairs].sort((a, b) => b[1] - a[1]).slice(0, 8)) console.log(`  ${n} pairs: ${k}`);
  if (process.env.DETAIL) detail(badPairs, frags, fragTri, byPixel, cam.eye);
}

/** For the first bad same-pass pairs: the order keys, the triangles' sizes, and whether the two
 * triangles swap depth order across the pixels they share (they interpenetrate: an uncut
 * intersection) or not (one is behind the other everywhere: the centroid key misorders them). */
function detail(bad: Map<string, { tf: number; tn: number; pixel: number }>, frags: FragmentBuffer, fragTri: Int32Array, byPixel: number[][], eye: ArrayLike<number>): void {
  const centroid = (t: number): number[] => [0, 1, 2].map((a) => (tree.positions[tree.indices[t * 3] * 3 + a] + tree.positions[tree.indices[t * 3 + 1] * 3 + a] + tree.positions[tree.indices[t * 3 + 2] * 3 + a]) / 3);
  const extent = (t: number): number => Math.max(...[0, 1, 2].map((a) => { const v = [0, 1, 2].map((i) => tree.positions[tree.indices[t * 3 + i] * 3 + a]); return Math.max(...v) - Math.min(...v); }));
  let shown = 0;
  const rows: Array<[number, string]> = [];
  let crossing = 0, separated = 0;
  for (const [pk, { tf, tn }] of bad) {
    const o = Number(pk.split(',')[2]);
    const s = [o & 1 ? 1 : -1, o & 2 ? 1 : -1, o & 4 ? 1 : -1];
    const key = (t: number): number => centroid(t).reduce((acc, v, a) => acc + s[a] * v, 0);
    let farFirst = 0, nearFirst = 0;
    for (const list of byPixel) {
      let df = -1, dn = -1;
      for (const f of list) { if (fragTri[f] === tf) df = frags.depth[f]; if (fragTri[f] === tn) dn = frags.depth[f]; }
      if (df < 0 || dn < 0) continue;
      if (df > dn) farFirst++; else if (dn > df) nearFirst++;
    }
    if (nearFirst > 0) crossing++; else separated++;
    rows.push([farFirst, `    far t${tf} (obj ${tree.objectIds[tree.indices[tf * 3]]}, key ${key(tf).toFixed(4)}, extent ${extent(tf).toFixed(4)}) near t${tn} (obj ${tree.objectIds[tree.indices[tn * 3]]}, key ${key(tn).toFixed(4)}, extent ${extent(tn).toFixed(4)}) octant ${o} s·eye ${s.reduce((a, v, i) => a + v * eye[i], 0).toFixed(4)}; shared pixels far-behind ${farFirst}, near-behind ${nearFirst}`]);
  }
  for (const [, r] of rows.sort((a, b) => b[0] - a[0]).slice(0, 8)) console.log(r);
  console.log(`  distinct same-pass pairs ${bad.size}: ${separated} one behind the other everywhere, ${crossing} swap depth order (interpenetrate)`);
}
