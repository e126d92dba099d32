// Build CPU time of the scene tree with the cross-part split off and on (process.cpuUsage: the
// process's own user + system time, less sensitive than wall time to the other jobs on a
// shared machine). Run: npx tsx docs/results/scene-tree/scripts/part-split-build-time.mts [assembly|default]
import { generateBuiltin } from '../../../../src/core/scenes/builtins';
import { assemblyScene } from '../../../../src/core/scenes/assembly-scene';
import { defaultScene } from '../../../../src/core/scenes/default-scene';
import { buildSceneTree, PART_SPLIT_SETTINGS } from '../../../../src/core/scene-tree/index';
import { loadSuzanne } from '../../../../src/io/suzanne';

const name = process.argv[2] ?? 'assembly';
const scene = name === 'default'
  ? defaultScene({ sphere: generateBuiltin('sphere'), sponge: generateBuiltin('sponge'), teapot: generateBuiltin('teapot'), suzanne: await loadSuzanne() })
  : assemblyScene({ sponge: generateBuiltin('sponge'), sphere: generateBuiltin('sphere'), teapot: generateBuiltin('teapot'), bunny: generateBuiltin('bunny') });
const objects = scene.objects.map((o) => ({ mesh: o.model.mesh, modelMatrix: o.modelMatrix }));
const cheap = { ...PART_SPLIT_SETTINGS, maxRounds: 3, minEdgeOfMedian: 1 };
for (const [label, partSplit] of [['off', null], ['cheap', cheap], ['preset', PART_SPLIT_SETTINGS], ['off', null]] as const) {
  const c0 = process.cpuUsage();
  const tree = buildSceneTree(objects, { partSplit });
  const c = process.cpuUsage(c0);
  console.log(JSON.stringify({ scene: name, partSplit: label, cpuS: +((c.user + c.system) / 1e6).toFixed(2), wallS: +(tree.report.ms / 1000).toFixed(2), triangles: tree.triangleCount, partsSplit: tree.report.partsSplit }));
}
