// Triangle growth from cutting vs leaf size, for the default and assembly scenes (and a 1M one).
// Run: npx tsx docs/results/scene-tree/scripts/growth.mts [scene...]
import { generateBuiltin } from '../../../../src/core/scenes/builtins';
import { defaultScene } from '../../../../src/core/scenes/default-scene';
import { assemblyScene } from '../../../../src/core/scenes/assembly-scene';
import { buildSceneTree } from '../../../../src/core/scene-tree/index';
import type { Scene } from '../../../../src/core/scene';

const which = process.argv.slice(2);
const scenes: Record<string, () => Scene> = {
  default: () => defaultScene({ sphere: generateBuiltin('sphere'), sponge: generateBuiltin('sponge'), teapot: generateBuiltin('teapot'), suzanne: generateBuiltin('bunny') }),
  assembly: () => assemblyScene({ sponge: generateBuiltin('sponge'), sphere: generateBuiltin('sphere'), teapot: generateBuiltin('teapot'), bunny: generateBuiltin('bunny') }),
};
for (const name of which.length ? which : Object.keys(scenes)) {
  const scene = scenes[name]();
  const objects = scene.objects.map((o) => ({ mesh: o.model.mesh, modelMatrix: o.modelMatrix }));
  for (const rule of ['median', 'fewest-cuts'] as const) {
    for (const leaf of [512, 1024, 2048, 4096, 8192]) {
      const t = buildSceneTree(objects, { leafTriangles: leaf, rule });
      const r = t.report;
      console.log(JSON.stringify({ scene: name, rule, leaf, source: r.sourceTriangles, afterIntersections: r.afterIntersections, triangles: r.triangles, growth: +(r.triangles / r.sourceTriangles).toFixed(4), cells: r.cells, depth: r.depth, ms: Math.round(r.ms) }));
    }
  }
}
