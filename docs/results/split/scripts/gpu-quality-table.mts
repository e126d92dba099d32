// Markdown table of gpu-quality.mts's output: per scene, alpha and view set, % of covered
// pixels over 2/255 against peel of the unsplit mesh for prepare=none, prepare=all drawn
// raster-neutrally and re-tessellated; triangle growth and raster-neutral fragment cost.
//   npx tsx docs/results/split/scripts/gpu-quality-table.mts OUT [WEBGL_OUT]
// With WEBGL_OUT (a WebGL2 run's directory) and OUT a BACKEND=webgpu run, also the WebGPU
// figures beside WebGL2's per configuration, and WebGPU against WebGL2 (agreement.jsonl).
import { existsSync, readFileSync } from 'node:fs';
import { basename, join } from 'node:path';

const out = process.argv[2];
const lines = (f: string) => readFileSync(join(out, f), 'utf8').trim().split('\n').filter(Boolean).map((l) => JSON.parse(l));
const growth = new Map(lines('growth.jsonl').map((g) => [g.scene, g]));
const rows = lines('quality.jsonl');
const name = (s: string) => basename(s).replace(/\.obj$/, '');
const pct = (v: number) => v.toFixed(4);
console.log('| mesh | triangles | growth | fragment cost | view set | alpha | none | all (neutral) | all (retess) | neutral: > 8/255, max | never worse | <= 0.01% |');
console.log('|---|---:|---:|---:|---|---:|---:|---:|---:|---:|---|---|');
for (const r of rows) {
  const g = growth.get(r.scene);
  // A run without the re-tessellated drawing (METHODS=octosort,octosort:prepare=all) shows '-'.
  const [none, neutral, retess] = r.summary.map((x: { pctOver2: number }) => x.pctOver2);
  const n8 = `${r.summary[1].pctOver8.toFixed(4)}, ${r.summary[1].maxError}`;
  const views = String(r.views).startsWith('inside') ? 'inside' : 'Test path';
  console.log(`| ${name(r.scene)} | ${g.tin} | x${(g.tout / g.tin).toFixed(4)} | ${g.cost.toFixed(2)}x | ${views} | ${r.alpha} | ${pct(none)} | ${pct(neutral)} | ${retess === undefined ? '-' : pct(retess)} | ${n8} | ${neutral <= none ? 'yes' : '**no**'} | ${neutral <= 0.01 ? 'yes' : '**no**'} |`);
}

// One row per mesh (the README's form): each cell "none / all (neutral)", bold where all is worse.
console.log('\n| mesh | triangles | growth | fragment cost | Test path, alpha 1 | inside, alpha 1 | Test path, alpha 0.5 | inside, alpha 0.5 |');
console.log('|---|---:|---:|---:|---|---|---|---|');
const scenes = [...new Set(rows.map((r) => r.scene))];
for (const sc of scenes) {
  const g = growth.get(sc);
  const cell = (alpha: number, inside: boolean) => {
    const r = rows.find((x) => x.scene === sc && x.alpha === alpha && String(x.views).startsWith('inside') === inside);
    if (!r) return '-';
    const [none, neutral] = r.summary.map((x: { pctOver2: number }) => x.pctOver2);
    const t = `${pct(none)} / ${pct(neutral)}`;
    return neutral > none ? `**${t}**` : t;
  };
  console.log(`| ${name(sc)} | ${g.tin} | x${(g.tout / g.tin).toFixed(3)} | ${g.cost.toFixed(2)}x | ${cell(1, false)} | ${cell(1, true)} | ${cell(0.5, false)} | ${cell(0.5, true)} |`);
}

// WebGPU beside WebGL2 (same meshes, views, alpha; both against WebGL2 peel of the unsplit mesh).
const webgl = process.argv[3];
if (webgl) {
  const other = readFileSync(join(webgl, 'quality.jsonl'), 'utf8').trim().split('\n').filter(Boolean).map((l) => JSON.parse(l));
  console.log('\n| mesh | view set | alpha | WebGPU none | WebGPU all (neutral) | WebGPU all (retess) | WebGL2 none | WebGL2 all (neutral) | WebGL2 all (retess) |');
  console.log('|---|---|---:|---:|---:|---:|---:|---:|---:|');
  for (const r of rows) {
    const w = other.find((x) => x.scene === r.scene && x.alpha === r.alpha && x.views === r.views);
    const cells = (q: { summary: Array<{ pctOver2: number }> } | undefined) => (q ? q.summary.map((x) => pct(x.pctOver2)) : ['-', '-', '-']);
    const views = String(r.views).startsWith('inside') ? 'inside' : 'Test path';
    console.log(`| ${name(r.scene)} | ${views} | ${r.alpha} | ${cells(r).join(' | ')} | ${cells(w).join(' | ')} |`);
  }
}
if (existsSync(join(out, 'agreement.jsonl'))) {
  console.log('\n| mesh | views | alpha | WebGPU octosort:prepare=all vs WebGL2\'s: % over 1/255 | % over 2/255 | max error | same work (views) |');
  console.log('|---|---:|---:|---:|---:|---:|---:|');
  for (const a of lines('agreement.jsonl')) console.log(`| ${name(a.scene)} | ${a.views} | ${a.alpha} | ${pct(a.pctOver1)} | ${pct(a.pctOver2)} | ${a.maxError} | ${a.sameWorkViews} |`);
}
