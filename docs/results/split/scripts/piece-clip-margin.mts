// Issue 17/15 (x17c): how wide pieceClip's band must be, and what it costs, per mesh.
// Per view, through the render page (SwiftShader in headless Chromium), count shading (each
// fragment adds 1/255 to red, additively) at SIZE x SIZE:
//   none      method none on the unsplit mesh (or scene): the reference coverage
//   kept m    octosort, split mesh drawn raster-neutrally, pieceClip on at pieceClipMarginPx=m,
//             ray and piece tests kept: pixels whose count differs from none's ("off")
//   cost m    the same with the piece test skipped (countKeepsPieceTest=false): every fragment
//             rasterised; sum over none's sum = the fragment ratio
//   cost off  pieceClip=false, the piece test skipped: the cost without the clip
//   kept off  pieceClip=false, both tests kept: pixels off none's without the clip ("offWithout":
//             what the views give anyway, e.g. the octant passes' seams), and the pixels where
//             kept m differs from it ("vsWithout": what the clip itself changes)
// and, at alpha 0.5 in position shading, the image with pieceClip=false against pieceClip=true
// at each margin of IMAGE_MARGINS: pixels that differ at all (any channel).
// SCOPE=scene draws with scope=scene (no prepare: the scene's own cuts); else prepare=all.
//   npx tsx docs/results/split/scripts/piece-clip-margin.mts OUT.jsonl SIZE VIEWS SCENE...
// env MARGINS (default 0.25,0.0625,0.015625,0), IMAGE_MARGINS (default 0.0625), EDGES=1 adds
// 8 edge-region orbit views (gpu-quality.mts's `edges`), INSIDE=0 drops the inside views.
import { appendFileSync } from 'node:fs';
import type { RenderRequest } from '../../../../app/render-api';
import { HeadlessSession } from '../../../../cli/headless';
import { sceneFields } from '../../../../cli/scene-arg';
import { fitDistance, insideViews, testPathViews, type ViewSpec } from '../../../../src/core/view';

const [out, size, nViews, ...scenes] = process.argv.slice(2);
const n = Number(size);
const margins = (process.env.MARGINS ?? '0.25,0.0625,0.015625,0').split(',').map(Number);
const imageMargins = (process.env.IMAGE_MARGINS ?? '0.0625').split(',').filter((s) => s !== '').map(Number);
const scope = process.env.SCOPE === 'scene' ? 'scene' : 'object';

const session = await HeadlessSession.start();
await session.openRenderPage();
try {
  for (const scene of scenes) {
    const fields = sceneFields(scene);
    const desc = await session.describeScene(fields);
    const views: ViewSpec[] = [...testPathViews(Number(nViews))];
    if (process.env.INSIDE !== '0') views.push(...insideViews({ objects: desc.objects.map((x) => ({ modelMatrix: new Float32Array(x.modelMatrix) })) }, Number(nViews)));
    if (process.env.EDGES === '1') {
      const d = fitDistance(Math.sqrt(3));
      for (const y of [45, 135, 225, 315]) views.push({ kind: 'orbit', yaw: y, pitch: 0, distance: d });
      for (const [y, p] of [[0, 40], [90, -40], [180, 40], [270, -40]]) views.push({ kind: 'orbit', yaw: y, pitch: p, distance: d });
    }
    const base = scope === 'scene' ? { scope: 'scene' } : {};
    const prepare = scope === 'scene' ? {} : { prepare: 'all' as const };
    let renderer = '';
    const red = async (r: Partial<RenderRequest>, shading: 'count' | 'position' = 'count', alpha = 1): Promise<Uint8Array> => {
      const res = await session.render({ ...fields, method: 'octosort', ...r, view: r.view!, width: n, height: n, alpha, background: 'dark', shading } as RenderRequest);
      renderer = res.info.renderer;
      const px = new Uint8Array(Buffer.from(res.pixels, 'base64'));
      if (shading === 'position') return px;
      const c = new Uint8Array(n * n);
      for (let i = 0; i < c.length; i++) c[i] = px[i * 4];
      return c;
    };
    const sum = (a: Uint8Array): number => a.reduce((s, x) => s + x, 0);
    let none = 0, costOff = 0, saturated = 0, covered = 0, offWithout = 0;
    const vsWithout = new Map<number, number>();
    const off = new Map<number, number>(), cost = new Map<number, number>(), imageOff = new Map<number, number>();
    const worstView = new Map<number, string>();
    for (const view of views) {
      const plain = await red({ method: 'none', methodOptions: {}, view });
      none += sum(plain);
      for (const c of plain) if (c) covered++;
      const whole = await red({ methodOptions: { ...base, countKeepsRayTest: true, countKeepsPieceTest: false, pieceClip: false }, ...prepare, view });
      costOff += sum(whole);
      for (const c of whole) if (c === 255) saturated++;
      const keptWithout = await red({ methodOptions: { ...base, countKeepsRayTest: true, pieceClip: false }, ...prepare, view });
      for (let i = 0; i < keptWithout.length; i++) if (keptWithout[i] !== plain[i]) offWithout++;
      for (const m of margins) {
        const kept = await red({ methodOptions: { ...base, countKeepsRayTest: true, pieceClipMarginPx: m }, ...prepare, view });
        let d = 0;
        for (let i = 0; i < kept.length; i++) if (kept[i] !== plain[i]) d++;
        off.set(m, (off.get(m) ?? 0) + d);
        let w = 0;
        for (let i = 0; i < kept.length; i++) if (kept[i] !== keptWithout[i]) w++;
        vsWithout.set(m, (vsWithout.get(m) ?? 0) + w);
        if (d) worstView.set(m, `${worstView.get(m) ?? ''}${JSON.stringify(view)}:${d} `);
        const all = await red({ methodOptions: { ...base, countKeepsRayTest: true, countKeepsPieceTest: false, pieceClipMarginPx: m }, ...prepare, view });
        cost.set(m, (cost.get(m) ?? 0) + sum(all));
      }
      if (imageMargins.length) {
        const without = await red({ methodOptions: { ...base, pieceClip: false }, ...prepare, view }, 'position', 0.5);
        for (const m of imageMargins) {
          const withClip = await red({ methodOptions: { ...base, pieceClipMarginPx: m }, ...prepare, view }, 'position', 0.5);
          let d = 0;
          for (let i = 0; i < without.length; i += 4) if (without[i] !== withClip[i] || without[i + 1] !== withClip[i + 1] || without[i + 2] !== withClip[i + 2]) d++;
          imageOff.set(m, (imageOff.get(m) ?? 0) + d);
        }
      }
    }
    const row = {
      scene, scope, size: n, views: views.length, renderer, none, covered, saturated, costOffOverNone: costOff / none, offWithout,
      margins: margins.map((m) => ({ margin: m, countOff: off.get(m), vsWithout: vsWithout.get(m), costOverNone: cost.get(m)! / none, views: worstView.get(m) ?? '' })),
      images: imageMargins.map((m) => ({ margin: m, pixelsDiffering: imageOff.get(m) })),
    };
    appendFileSync(out, JSON.stringify(row) + '\n');
    console.log(scene, scope, `none ${none}, without clip ${row.costOffOverNone.toFixed(4)}x, off ${offWithout}`, row.margins.map((r) => `m=${r.margin}: off ${r.countOff} (vs without ${r.vsWithout}), ${r.costOverNone.toFixed(4)}x`).join('; '), row.images.map((r) => `img m=${r.margin}: ${r.pixelsDiffering} differ`).join('; '), `sat ${saturated}`);
  }
  if (session.errors.length) throw new Error(session.errors.join('\n'));
} finally {
  await session.close();
}
