// Raster-neutral octosort on the CPU (test/support/neutral-draw.ts: the GPU plan's orders, the
// piece test, the reference rasteriser at 4 sub-pixel bits) against the exact reference of the
// UNSPLIT mesh: issue 17's "never worse than none" and "<= 0.01%" without a browser, and the
// misordered pairs behind a difference.
//
//   npx tsx docs/results/split/scripts/neutral-emulate.mts SCENE SIZE VIEWS ALPHA CONFIG[,CONFIG...]
//     SCENE   a scene name as loadScene takes it (teapot, stress:thin-shell, ...) or a model file
//     VIEWS   test*N | inside*N | VIEW[;VIEW...] (view specs as the CLI takes them); several sets
//             separated by | (one preparation for all: 'test*8|inside*8')
//     ALPHA   one or more, separated by commas (1,0.5)
//     CONFIG  none | all (prepare=all, defaults) | close:F:M:R[:C[:P]] (prepare=all with the close-layer
//             split at factor F, minimum M x the median longest edge, R rounds, facing C, P=1: partners split too, Q=1: orderCheck 'reject', Q=2: 'split')
//             | noclose (prepare=all without the close-layer split)
//             | keys[:S[:TIES[:MARGIN]]] (prepare=all, pieceKeys 'chosen': S lines per split source, ties 'own' or 'inherit', the own keys' margin)
//             | inherit (prepare=all, every piece its source's key: must give none's image)
//   env ORDERS=repaired: every config's orders repaired (octosort:orders=repaired). PERVIEW=1: per view figures. DIAG=1: pixels wrong (> 2/255) with a config but right with
//   the first one; the piece pairs drawn out of depth order there, most frequent first, with their
//   sources and keys (what the split changed).
import { readFileSync } from 'node:fs';
import { basename } from 'node:path';
import { cameraForView, formatViewSpec, insideViews, parseViewSpec, testPathViews } from '../../../../src/core/view';
import { loadScene } from '../../../../src/io/scenes';
import { loadModelFile } from '../../../../src/io/load';
import { singleModelScene } from '../../../../src/core/scenes/default-scene';
import { prepareMesh } from '../../../../src/core/split/index';
import { OUTSIDE_DIRECTIONS } from '../../../../src/core/orders';
import type { Scene } from '../../../../src/core/scene';
import { neutralDrawData, neutralFrame, type NeutralDrawData } from '../../../../test/support/neutral-draw';
import { configOptions } from './neutral-configs.mts';

const [sceneArg, sizeS, viewSetsS, alphaS, configsS] = process.argv.slice(2);
const viewSets = viewSetsS.split('|'), alphas = alphaS.split(',').map(Number);
const size = Number(sizeS);
const scene: Scene = /\.(obj|stl|ply|glb|gltf)$/.test(sceneArg)
  ? singleModelScene(await loadModelFile(basename(sceneArg), readFileSync(sceneArg).buffer as ArrayBuffer))
  : await loadScene(sceneArg);
const viewsOf = (arg: string) => arg.startsWith('test*') ? testPathViews(Number(arg.slice(5)))
  : arg.startsWith('inside*') ? insideViews(scene, Number(arg.slice(7)))
  : arg.split(';').filter(Boolean).map((s) => parseViewSpec(s.trim()));

const options = configOptions;

const configs = configsS.split(',');
const t0 = Date.now();
const data: NeutralDrawData[][] = configs.map((cfg) => scene.objects.map((o) => {
  const opt = options(cfg);
  return neutralDrawData({ original: o.model.mesh, modelMatrix: o.modelMatrix, prepared: opt ? prepareMesh(o.model.mesh, opt) : null, orders: process.env.ORDERS === 'repaired' ? 'repaired' : 'key' });
}));
const tris = (ds: NeutralDrawData[]): number => ds.reduce((s, d) => s + d.pieceCount, 0);
const tin = scene.objects.reduce((s, o) => s + o.model.mesh.indices.length / 3, 0);
const prepMs = Date.now() - t0;
for (const viewsArg of viewSets) for (const alpha of alphas) {
const totals = configs.map(() => ({ covered: 0, over2: 0, over8: 0, max: 0, notKeptOnce: 0 }));
const diag = new Map<string, { count: number; ci: number; object: number; near: number; far: number; order: number }>();
let worsePixels = 0, betterPixels = 0;
for (const view of viewsOf(viewsArg)) {
  const cam = cameraForView(view, scene.radius, 1);
  const reports = data.map((ds) => neutralFrame(ds, cam, size, alpha, { collectPairs: !!process.env.DIAG }));
  for (const [ci, r] of reports.entries()) {
    const t = totals[ci];
    t.covered += r.covered; t.over2 += r.over2; t.over8 += r.over8; t.max = Math.max(t.max, r.maxError); t.notKeptOnce += r.notKeptOnce;
    if (ci === 0 || !process.env.DIAG) continue;
    const base = reports[0].error;
    const worse = new Set<number>();
    for (let p = 0; p < base.length; p++) {
      if (r.error[p] > 2 && base[p] <= 2) { worse.add(p); worsePixels++; }
      if (r.error[p] <= 2 && base[p] > 2) betterPixels++;
    }
    for (const q of r.pairs) {
      if (!worse.has(q.pixel)) continue;
      const key = `${ci}:${q.object}:${q.near}:${q.far}:${q.order}`;
      const e = diag.get(key);
      if (e) e.count++; else diag.set(key, { count: 1, ci, object: q.object, near: q.near, far: q.far, order: q.order });
    }
  }
  if (process.env.PERVIEW) console.log(formatViewSpec(view), reports.map((r) => `${(100 * r.over2 / r.covered).toFixed(4)}% max ${r.maxError}`).join(' | '));
}
for (const [ci, c] of configs.entries()) {
  const t = totals[ci];
  const pk = data[ci].map((d) => d.object.prepared?.report.pieceKeys).filter((r) => r);
  if (pk.length && viewsArg === viewSets[0] && alpha === alphas[0]) console.log(`${c}: piece keys ${pk.map((r) => `${r!.inherited}/${22 * r!.splitSources} inherited, ${r!.lines} lines, ${r!.constraints} constraints, ${r!.ms.toFixed(0)} ms`).join('; ')}`);
  console.log(`${sceneArg} ${viewsArg} ${size} a${alpha} ${c.padEnd(14)} growth ${(tris(data[ci]) / tin).toFixed(4)} tris ${tris(data[ci])} | ` +
    `>2 ${(100 * t.over2 / t.covered).toFixed(4)}% >8 ${(100 * t.over8 / t.covered).toFixed(4)}% max ${t.max} (${t.covered} px)` +
    (t.notKeptOnce ? ` NOT KEPT ONCE ${t.notKeptOnce}` : ''));
}
if (process.env.DIAG) {
  console.log(`pixels worse than ${configs[0]}: ${worsePixels}, better: ${betterPixels}`);
  const top = [...diag.values()].sort((a, b) => b.count - a.count).slice(0, Number(process.env.DIAG_TOP ?? 25));
  for (const e of top) {
    const d = data[e.ci][e.object];
    const s = e.order >= 8 ? OUTSIDE_DIRECTIONS[e.order - 8] : [e.order & 1 ? 1 : -1, e.order & 2 ? 1 : -1, e.order & 4 ? 1 : -1];
    const key = (t: number): number => s[0] * d.centroids[t * 3] + s[1] * d.centroids[t * 3 + 1] + s[2] * d.centroids[t * 3 + 2];
    const split = d.object.prepared;
    const pieces = (t: number): number => d.pieceStart[d.source[t] + 1] - d.pieceStart[d.source[t]];
    console.log(`${configs[e.ci]} ${e.count} px: order ${e.order >= 8 ? `outside ${s.join(',')}` : `octant ${s.join(',')}`} near piece ${e.near} (source ${d.source[e.near]}, ${pieces(e.near)} pieces, key ${key(e.near).toFixed(5)}) ` +
      `drawn before far ${e.far} (source ${d.source[e.far]}, ${pieces(e.far)} pieces, key ${key(e.far).toFixed(5)})${split ? '' : ''}`);
  }
}
}
console.log(`(prepare + orders ${prepMs} ms)`);
