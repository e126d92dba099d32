// x17c: the scene piece stream's vertex count and pieceClip's edge-scale bytes (12 B per stream vertex) per unsplit triangle, default and assembly scenes.
//   npx tsx docs/results/split/scripts/scene-piece-clip-bytes.mts
import { buildSceneTree } from '../../../../src/core/scene-tree/build';
import { scenePieceLayout } from '../../../../src/core/scene-tree/pieces';
import { loadScene } from '../../../../src/io/scenes';
for (const name of ['default', 'assembly']) {
  const s = await loadScene(name);
  const objects = s.objects.map((o) => ({ mesh: o.model.mesh, modelMatrix: o.modelMatrix }));
  const T = objects.reduce((n, o) => n + o.mesh.indices.length / 3, 0);
  const tree = buildSceneTree(objects, {});
  const L = scenePieceLayout(tree);
  console.log(name, 'unsplit', T, 'tree tris', tree.triangleCount, 'pieces', L.pieceCount, 'stream vertices', L.vertexCount, 'edge-scale B/unsplit tri', (12 * L.vertexCount / T).toFixed(1), 'stream B/unsplit', (88 * L.vertexCount / T).toFixed(1));
}
