// Issue 17: the GPU fragment cost of raster-neutral drawing, counted (count shading: every
// fragment adds 1/255 to red, additively; the sum over pixels is the fragments the frame
// rasterised and kept). Per view, through the render page (SwiftShader in headless Chromium):
//   none      method none on the unsplit mesh: the mesh's own fragments
//   octosort  method octosort on the unsplit mesh (clipped passes, ray test off in count
//             shading: every fragment the clipped passes rasterise)
//   neutral   octosort:prepare=all raster-neutral with countKeepsPieceTest=false: every
//             fragment of every piece drawn as its source triangle (the piece test disabled)
//   kept      the same with the piece test on: must equal `octosort` per pixel
//   retess    octosort:prepare=all raster=retess: the re-tessellated mesh (each piece once)
//   clipped   as neutral with pieceClip=true: each source clipped to its piece plus a band
// KINDS=octosort,clipped (env) measures only those (octosort is always needed: the ratios' base).
// and the area-weighted estimate (sum over pieces of the source's area / the mesh's area).
//   npx tsx docs/results/split/scripts/fragment-cost.mts OUT.jsonl SIZE VIEWS SCENE...
import { appendFileSync, readFileSync } from 'node:fs';
import { basename } from 'node:path';
import type { RenderRequest } from '../../../../app/render-api';
import { HeadlessSession } from '../../../../cli/headless';
import { sceneFields } from '../../../../cli/scene-arg';
import type { Mesh } from '../../../../src/core/mesh';
import { prepareForOrdering } from '../../../../src/core/prepared-model';
import { singleModelScene } from '../../../../src/core/scenes/default-scene';
import { insideViews, testPathViews, type ViewSpec } from '../../../../src/core/view';
import { loadModelFile } from '../../../../src/io/load';
import { loadScene } from '../../../../src/io/scenes';

const [out, size, nViews, ...scenes] = process.argv.slice(2);
const n = Number(size);

function area(m: Mesh, t: number): number {
  const p = m.positions, i = m.indices;
  const a = i[t * 3] * 3, b = i[t * 3 + 1] * 3, c = i[t * 3 + 2] * 3;
  const ux = p[b] - p[a], uy = p[b + 1] - p[a + 1], uz = p[b + 2] - p[a + 2];
  const vx = p[c] - p[a], vy = p[c + 1] - p[a + 1], vz = p[c + 2] - p[a + 2];
  return 0.5 * Math.hypot(uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx);
}

async function estimate(scene: string): Promise<{ tin: number; tout: number; areaCost: number }> {
  const s = scene.endsWith('.obj')
    ? singleModelScene(await loadModelFile(basename(scene), readFileSync(scene).buffer as ArrayBuffer))
    : await loadScene(scene);
  let tin = 0, tout = 0, src = 0, drawn = 0;
  for (const o of s.objects) {
    const p = prepareForOrdering(o.model, 'all');
    const m = o.model.mesh, T = m.indices.length / 3;
    let a = 0;
    for (let t = 0; t < T; t++) a += area(m, t);
    tin += T; tout += p.mesh.indices.length / 3; src += a;
    if (!p.pieces) drawn += a;
    else for (const st of p.pieces.source) drawn += area(m, st);
  }
  return { tin, tout, areaCost: drawn / src };
}

const session = await HeadlessSession.start();
await session.openRenderPage();
try {
  for (const scene of scenes) {
    const fields = sceneFields(scene);
    const desc = await session.describeScene(fields);
    const views: ViewSpec[] = [
      ...testPathViews(Number(nViews)),
      ...insideViews({ objects: desc.objects.map((x) => ({ modelMatrix: new Float32Array(x.modelMatrix) })) }, Number(nViews)),
    ];
    const kinds = {
      none: { method: 'none', methodOptions: {} },
      octosort: { method: 'octosort', methodOptions: {} },
      neutral: { method: 'octosort', methodOptions: { countKeepsPieceTest: false }, prepare: 'all' as const },
      kept: { method: 'octosort', methodOptions: {}, prepare: 'all' as const },
      retess: { method: 'octosort', methodOptions: { raster: 'retess' }, prepare: 'all' as const },
      clipped: { method: 'octosort', methodOptions: { countKeepsPieceTest: false, pieceClip: true }, prepare: 'all' as const },
    };
    const wanted = process.env.KINDS?.split(',') ?? ['none', 'octosort', 'neutral', 'kept', 'retess'];
    for (const k of Object.keys(kinds)) if (!wanted.includes(k)) delete (kinds as Record<string, unknown>)[k];
    const sums: Record<string, number> = Object.fromEntries(Object.keys(kinds).map((k) => [k, 0]));
    let saturated = 0, keptDiffers = 0, renderer = '';
    for (const view of views) {
      const reds: Record<string, Uint8Array> = {};
      for (const [k, r] of Object.entries(kinds)) {
        const req: RenderRequest = { ...fields, ...r, view, width: n, height: n, alpha: 1, background: 'dark', shading: 'count' };
        const res = await session.render(req);
        renderer = res.info.renderer;
        const px = new Uint8Array(Buffer.from(res.pixels, 'base64'));
        const red = new Uint8Array(n * n);
        for (let i = 0; i < red.length; i++) {
          red[i] = px[i * 4];
          sums[k] += red[i];
          if (red[i] === 255) saturated++;
        }
        reds[k] = red;
      }
      // With the ray test off (count shading's default) the passes' margin bands count twice,
      // and which pieces a pass draws differs from the unsplit mesh: a few pixels may differ.
      if (reds.kept) for (let i = 0; i < n * n; i++) if (reds.kept[i] !== reds.octosort[i]) keptDiffers++;
    }
    const e = await estimate(scene);
    const row = {
      scene, size: n, views: views.length, renderer,
      ...e, fragments: sums, saturated, keptDiffers,
      neutralOverOctosort: sums.neutral / sums.octosort, retessOverOctosort: sums.retess / sums.octosort,
      neutralOverNone: sums.neutral / sums.none, octosortOverNone: sums.octosort / sums.none,
      clippedOverOctosort: sums.clipped / sums.octosort,
    };
    appendFileSync(out, JSON.stringify(row) + '\n');
    console.log(scene, `area ${e.areaCost.toFixed(2)}x`, `clipped/octosort ${row.clippedOverOctosort.toFixed(3)}x`, `neutral/octosort ${row.neutralOverOctosort.toFixed(2)}x`, `retess/octosort ${row.retessOverOctosort.toFixed(2)}x`, `octosort/none ${row.octosortOverNone.toFixed(2)}x`, `sat ${saturated} keptDiffers ${keptDiffers}`);
  }
  if (session.errors.length) throw new Error(session.errors.join('\n'));
} finally {
  await session.close();
}
