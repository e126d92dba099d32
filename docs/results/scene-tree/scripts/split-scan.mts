// CPU reference (scene-draw-ranks.ts) of scope=scene inside views of the assembly: the method default vs the split off (scenePartRounds=0).
// Run: [ROUNDS=n] [MINEDGE=f] [SIZE=128] [VIEWS=n,seed] npx tsx docs/results/scene-tree/scripts/split-scan.mts
import { mat4 } from 'gl-matrix';
import { generateBuiltin } from '../../../../src/core/scenes/builtins';
import { assemblyScene } from '../../../../src/core/scenes/assembly-scene';
import { buildSceneTree, planScene, sceneTreeOptionsOf } from '../../../../src/core/scene-tree/index';
import { octosortOptions } from '../../../../src/core/octosort-options';
import { cameraForView, insideViews } from '../../../../src/core/view';
import { sceneDrawRanks } from '../../../../test/support/scene-draw-ranks';
const scene = assemblyScene({ sponge: generateBuiltin('sponge'), sphere: generateBuiltin('sphere'), teapot: generateBuiltin('teapot'), bunny: generateBuiltin('bunny') });
const parts = scene.objects.map((o) => ({ mesh: o.model.mesh, modelMatrix: o.modelMatrix }));
const size = Number(process.env.SIZE ?? 128);
const t0 = performance.now();
const off = buildSceneTree(parts, sceneTreeOptionsOf(octosortOptions({ scope: 'scene', scenePartRounds: '0' })));
const t1 = performance.now();
const on = buildSceneTree(parts, sceneTreeOptionsOf(octosortOptions({ scope: 'scene', ...(process.env.ROUNDS ? { scenePartRounds: process.env.ROUNDS } : {}), ...(process.env.MINEDGE ? { scenePartMinEdge: process.env.MINEDGE } : {}) })));
console.log('builds', Math.round(t1 - t0), Math.round(performance.now() - t1), off.triangleCount, off.cells.length, on.triangleCount, on.cells.length);
const [n, seed] = (process.env.VIEWS ?? '16,11').split(',').map(Number);
for (const [i, v] of insideViews(scene, n, seed).entries()) {
  const cam = cameraForView(v, scene.radius, 1);
  const vp = mat4.multiply(mat4.create(), cam.projection, cam.view);
  const f = (tree: typeof on) => { const r = sceneDrawRanks(tree, planScene(tree, { camera: cam.eye, viewProjection: vp }), cam.eye, vp, size); return (100 * r.badPixels / r.covered).toFixed(3) + '% ' + r.badPixels + (r.notDrawn ? ' NOTDRAWN ' + r.notDrawn : '') + (r.crossCell + r.crossPass ? ' CROSS ' + JSON.stringify(r.pairs.filter((p) => p.cellFar !== p.cellNear || p.passFar !== p.passNear)) : ''); };
  console.log(i, f(off), f(on));
}
