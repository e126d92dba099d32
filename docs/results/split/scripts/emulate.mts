// Node-only emulation of `octosort` and `sort` against the exact CPU reference, used to choose
// the long-edge factor k and to separate ordering errors from re-tessellation differences.
//
//   npx tsx docs/results/split/scripts/emulate.mts SCENE VIEWS SIZE ALPHA CONFIG[,CONFIG...]
//     SCENE   default | a built-in name | path to a model file
//     VIEWS   test*N | inside*N | VIEW[;VIEW...] (view specs as the CLI takes them)
//     CONFIG  none | all:K | long:K | intersections   (K: long-edge factor; these leave the
//             close-layer split out, as when k was chosen)
//             | close:F:M:R:C   mode all with the close-layer split: factor F, minimum M x the
//             median longest edge, R rounds, minimum facing cosine C (default 4:1:1:0.5)
//   env BYOBJ=1: octosort's > 2 pixels per object (of the nearest fragment); PERVIEW=1.
//   env OUTSIDE=1: octosort with outside orders (a camera outside an object's box in a face or
//   edge region draws the whole object in the order of key s·centroid, s with zeros; core/orders.ts).
//
// What it renders, per view, with the reference rasteriser (float64 depths, 4-bit vertex
// snapping as SwiftShader; position shading):
//   truth       renderReference of the UNSPLIT scene (what the CLI's truth renders; no peel
//               equal-depth merging)
//   split truth renderReference of the split scene (same surface, other tessellation)
//   octosort    the split scene, each pixel's fragments composited in the fixed order of the
//               octant of that pixel's ray in each object's model space (what octosort.frag
//               keeps), objects back to front
//   sort        the split scene, fragments by squared centroid distance to the model-space eye
// and counts pixels over 2/255 and 8/255 among those any image covers. The emulation matched
// the GPU within a pixel or two (teapot, 12 Test-path views, 512x512: octosort 0.0459% vs
// 0.0455% on the GPU, prepare=all 0.0432% vs 0.0432%; sort 0.0009% both).
import { readFileSync } from 'node:fs';
import { basename } from 'node:path';
import { mat4 } from 'gl-matrix';
import { cameraForView, formatViewSpec, insideViews, parseViewSpec, testPathViews } from '../../../../src/core/view';
import { loadScene } from '../../../../src/io/scenes';
import { loadModelFile } from '../../../../src/io/load';
import { singleModelScene } from '../../../../src/core/scenes/default-scene';
import { Rasterizer } from '../../../../src/core/reference/rasterize';
import { mul4, renderReference, transformPositions } from '../../../../src/core/reference/render';
import { positionColours } from '../../../../src/core/reference/shading';
import { toUnorm8 } from '../../../../src/core/reference/fragments';
import { prepareMesh, type SplitMode } from '../../../../src/core/split/index';
import { buildFixedOrders, OUTSIDE_DIRECTIONS, outsideDirection } from '../../../../src/core/orders';
import { buildRepairedOrderRanks } from '../../../../src/core/order-repair';
import { triangleCentroids } from '../../../../src/core/sort/triangle-keys';
import { backToFront, type Scene } from '../../../../src/core/scene';
import type { Mesh } from '../../../../src/core/mesh';
import type { RgbaImage } from '../../../../src/core/image';

const [sceneArg, viewsArg, sizeS, alphaS, configsS] = process.argv.slice(2);
const size = Number(sizeS), alpha = Number(alphaS);
const scene: Scene = sceneArg.includes('/') ? singleModelScene(await loadModelFile(basename(sceneArg), readFileSync(sceneArg))) : await loadScene(sceneArg);
const views = viewsArg.startsWith('test*') ? testPathViews(Number(viewsArg.slice(5)))
  : viewsArg.startsWith('inside*') ? insideViews(scene, Number(viewsArg.slice(7)))
  : viewsArg.split(';').filter(Boolean).map((s) => parseViewSpec(s.trim()));

interface Prepared { meshes: Mesh[]; ranks: Uint32Array[][]; outsideRanks: Uint32Array[][]; cents: Float32Array[]; growth: number; tris: number }

/** rank[t] of every triangle when sorted by key descending, ties by triangle id (a stable sort). */
function rankBy(key: Float32Array): Uint32Array {
  const ids = Array.from(key, (_, i) => i).sort((a, b) => key[b] - key[a] || a - b);
  const r = new Uint32Array(key.length);
  ids.forEach((t, i) => { r[t] = i; });
  return r;
}
function prepare(cfg: string): Prepared {
  const [mode, k] = cfg.split(':');
  let tin = 0, tout = 0;
  const meshes = scene.objects.map((o) => {
    let m = o.model.mesh;
    if (mode === 'close') {
      const [, F, M, R, C] = cfg.split(':');
      m = prepareMesh(m, { mode: 'all', closeLayers: { factor: Number(F), minEdgeOfMedian: Number(M), rounds: Number(R ?? 1), minFacing: Number(C ?? 0.5) } }).mesh;
    } else if (mode !== 'none') {
      m = prepareMesh(m, { mode: mode as SplitMode, longEdgeFactor: k ? Number(k) : undefined, closeLayers: null }).mesh;
    }
    tin += o.model.mesh.indices.length / 3; tout += m.indices.length / 3;
    return m;
  });
  // rank[o][t]: position of triangle t in fixed order o (0 = farthest, drawn first).
  // env ORDERS=repaired: the octant orders with order repair (core/order-repair.ts).
  const ranks = meshes.map((m) => (process.env.ORDERS === 'repaired' ? buildRepairedOrderRanks(m) : buildFixedOrders(m)).triangleOrder.map((ord) => {
    const r = new Uint32Array(ord.length);
    for (let i = 0; i < ord.length; i++) r[ord[i]] = i;
    return r;
  }));
  const cents = meshes.map((m) => triangleCentroids(m));
  const outsideRanks = process.env.OUTSIDE ? cents.map((c) => OUTSIDE_DIRECTIONS.map(([sx, sy, sz]) => {
    const key = new Float32Array(c.length / 3);
    for (let t = 0; t < key.length; t++) key[t] = sx * c[t * 3] + sy * c[t * 3 + 1] + sz * c[t * 3 + 2];
    return rankBy(key);
  })) : [];
  return { meshes, ranks, outsideRanks, cents, growth: tout / tin, tris: tout };
}

/** Fragments with their object and triangle (the reference renderer's buffer has neither). */
class Frags {
  n = 0; cap = 1 << 20;
  pix = new Uint32Array(this.cap); depth = new Float64Array(this.cap); rgba = new Float32Array(4 * this.cap);
  obj = new Uint8Array(this.cap); tri = new Uint32Array(this.cap);
  curObj = 0; curTri = 0;
  push(pixel: number, depth: number, r: number, g: number, b: number, a: number): void {
    if (this.n === this.cap) this.grow();
    const f = this.n++;
    this.pix[f] = pixel; this.depth[f] = depth; this.obj[f] = this.curObj; this.tri[f] = this.curTri;
    this.rgba[f * 4] = r; this.rgba[f * 4 + 1] = g; this.rgba[f * 4 + 2] = b; this.rgba[f * 4 + 3] = a;
  }
  private grow(): void {
    this.cap *= 2;
    const pix = new Uint32Array(this.cap), depth = new Float64Array(this.cap), rgba = new Float32Array(4 * this.cap), obj = new Uint8Array(this.cap), tri = new Uint32Array(this.cap);
    pix.set(this.pix); depth.set(this.depth); rgba.set(this.rgba); obj.set(this.obj); tri.set(this.tri);
    Object.assign(this, { pix, depth, rgba, obj, tri });
  }
}

const err = (a: Uint8Array | number[], ao: number, b: Uint8Array, bo: number): number =>
  Math.max(Math.abs(a[ao] - b[bo]), Math.abs(a[ao + 1] - b[bo + 1]), Math.abs(a[ao + 2] - b[bo + 2]));

const configs = configsS.split(',');
const preps = configs.map(prepare);
const byObj = new Map<string, number>();
const totals = configs.map(() => ({ px: 0, tess2: 0, octo2: 0, octo8: 0, sort2: 0, sort8: 0, octoOrd2: 0, octoOrd8: 0, sortOrd2: 0, sortOrd8: 0 }));
for (const view of views) {
  const cam = cameraForView(view, scene.radius, 1);
  const ref = (objects: Scene['objects']): RgbaImage => renderReference({ objects, view: cam.view, projection: cam.projection, width: size, height: size, alpha, background: [0, 0, 0], subpixelBits: 4 });
  const truth = ref(scene.objects);
  const objRank = new Uint32Array(scene.objects.length);
  backToFront(scene.objects, cam.eye).forEach((o, i) => { objRank[o] = i; });
  const inv = mat4.invert(mat4.create(), mul4(cam.projection, cam.view) as unknown as mat4);
  for (const [ci, P] of preps.entries()) {
    const truth2 = ref(scene.objects.map((o, i) => ({ ...o, model: { ...o.model, mesh: P.meshes[i] } })));
    const F = new Frags();
    const ras = new Rasterizer(size, size, F, 4);
    const camModel: number[][] = [], invModel: mat4[] = [], outsideDir: number[] = [];
    for (const [oi, o] of scene.objects.entries()) {
      const mesh = P.meshes[oi];
      const clip = transformPositions(mul4(mul4(cam.projection, cam.view), o.modelMatrix), mesh.positions);
      const col = positionColours(mesh.positions, alpha);
      F.curObj = oi;
      for (let t = 0; t < mesh.indices.length / 3; t++) { F.curTri = t; ras.triangle(clip, col, mesh.indices[t * 3], mesh.indices[t * 3 + 1], mesh.indices[t * 3 + 2]); }
      const mi = mat4.invert(mat4.create(), o.modelMatrix as unknown as mat4);
      invModel.push(mi);
      const e = cam.eye;
      camModel.push([0, 1, 2].map((r) => mi[r] * e[0] + mi[4 + r] * e[1] + mi[8 + r] * e[2] + mi[12 + r]));
      outsideDir.push(process.env.OUTSIDE ? outsideDirection(mesh.bounds, camModel[oi]) : -1);
    }
    const start = new Uint32Array(size * size + 1);
    for (let f = 0; f < F.n; f++) start[F.pix[f] + 1]++;
    for (let p = 0; p < size * size; p++) start[p + 1] += start[p];
    const cur = start.slice(0, size * size), order = new Uint32Array(F.n);
    for (let f = 0; f < F.n; f++) order[cur[F.pix[f]]++] = f;
    const composite = (list: number[], keyOf: (f: number) => number): number[] => {
      list.sort((a, b) => keyOf(b) - keyOf(a) || a - b);
      let r = 0, g = 0, b = 0;
      for (const f of list) { const o = f * 4, a = F.rgba[o + 3]; r = F.rgba[o] + (1 - a) * r; g = F.rgba[o + 1] + (1 - a) * g; b = F.rgba[o + 2] + (1 - a) * b; }
      return [toUnorm8(r), toUnorm8(g), toUnorm8(b)];
    };
    const t = totals[ci];
    for (let p = 0; p < size * size; p++) {
      const s = start[p], e = start[p + 1], to = p * 4;
      const covered = s < e || truth.data[to] + truth.data[to + 1] + truth.data[to + 2] > 0 || truth2.data[to] + truth2.data[to + 1] + truth2.data[to + 2] > 0;
      if (!covered) continue;
      t.px++;
      if (err(truth2.data, to, truth.data, to) > 2) t.tess2++;
      const list = Array.from(order.subarray(s, e));
      // The pixel's ray direction (world), then its octant in each object's model space.
      const x = ((p % size) + 0.5) / size * 2 - 1, y = 1 - (Math.floor(p / size) + 0.5) / size * 2;
      const w = [0, 0, 0, 0];
      for (let r = 0; r < 4; r++) w[r] = inv[r] * x + inv[4 + r] * y + inv[8 + r] + inv[12 + r];
      const dirW = [w[0] / w[3] - cam.eye[0], w[1] / w[3] - cam.eye[1], w[2] / w[3] - cam.eye[2]];
      const oct = invModel.map((mi) => {
        const d = [0, 1, 2].map((r) => mi[r] * dirW[0] + mi[4 + r] * dirW[1] + mi[8 + r] * dirW[2]);
        return (d[0] > 0 ? 1 : 0) | (d[1] > 0 ? 2 : 0) | (d[2] > 0 ? 4 : 0);
      });
      const octoKey = (f: number): number => {
        const oi = F.obj[f], d = outsideDir[oi];
        return -(objRank[oi] * 1e8 + (d >= 0 ? P.outsideRanks[oi][d] : P.ranks[oi][oct[oi]])[F.tri[f]]);
      };
      const sortKey = (f: number): number => {
        const oi = F.obj[f], c = P.cents[oi], tr = F.tri[f], cm = camModel[oi];
        return -objRank[oi] * 1e8 + Math.fround((c[tr * 3] - cm[0]) ** 2 + (c[tr * 3 + 1] - cm[1]) ** 2 + (c[tr * 3 + 2] - cm[2]) ** 2);
      };
      for (const [which, keyOf] of [['octo', octoKey], ['sort', sortKey]] as const) {
        const c = composite(list.slice(), keyOf);
        const e1 = err(c, 0, truth.data, to), e2 = err(c, 0, truth2.data, to);
        if (e1 > 2) t[`${which}2`]++;
        if (e1 > 8) t[`${which}8`]++;
        if (e2 > 2) t[`${which}Ord2`]++;
        if (e2 > 8) t[`${which}Ord8`]++;
        if (which === 'octo' && e1 > 2 && process.env.BYOBJ) {
          let near = -1, nd = Infinity;
          for (const f of list) if (F.depth[f] < nd) { nd = F.depth[f]; near = F.obj[f]; }
          const key = `${configs[ci]}:${scene.objects[near]?.model.name}`;
          byObj.set(key, (byObj.get(key) ?? 0) + 1);
        }
      }
    }
  }
  if (process.env.PERVIEW) console.log(formatViewSpec(view), totals.map((x) => `${x.octo2}/${x.sort2}`).join(' '));
}
const pct = (k: number, n: number): string => (100 * k / n).toFixed(4);
for (const [ci, c] of configs.entries()) {
  const t = totals[ci];
  console.log(`${sceneArg} ${viewsArg} ${size} a${alpha} ${c.padEnd(12)} growth ${preps[ci].growth.toFixed(3)} tris ${preps[ci].tris} | ` +
    `octosort >2 ${pct(t.octo2, t.px)}% >8 ${pct(t.octo8, t.px)}% | sort >2 ${pct(t.sort2, t.px)}% >8 ${pct(t.sort8, t.px)}% (${t.px} px) || ` +
    `vs split truth: octosort >2 ${pct(t.octoOrd2, t.px)}% >8 ${pct(t.octoOrd8, t.px)}% sort >2 ${pct(t.sortOrd2, t.px)}% >8 ${pct(t.sortOrd8, t.px)}% | ` +
    `tessellation >2 ${pct(t.tess2, t.px)}%`);
}
if (process.env.BYOBJ) console.log(Object.fromEntries(byObj));
