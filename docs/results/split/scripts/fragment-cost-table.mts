// Markdown table of fragment-cost.mts (counted on the GPU) beside hybrid-estimate.mts (static).
//   npx tsx docs/results/split/scripts/fragment-cost-table.mts COST.jsonl [HYBRID.jsonl] [CLIP.jsonl]
// CLIP.jsonl: a KINDS=octosort,clipped run (option pieceClip), its own unsplit count as base.
import { existsSync, readFileSync } from 'node:fs';
import { basename } from 'node:path';

const [costFile, hybridFile, clipFile] = process.argv.slice(2);
const lines = (f: string) => readFileSync(f, 'utf8').trim().split('\n').filter(Boolean).map((l) => JSON.parse(l));
const name = (s: string) => basename(s).replace(/\.obj$/, '');
const hybrid = hybridFile && existsSync(hybridFile) ? lines(hybridFile) : [];
// Per scene, the area-weighted hybrid cost over its objects (weights: the objects' neutral cost shares are not
// known here, so a multi-object scene shows '-').
const hybridOf = (scene: string) => {
  const h = hybrid.filter((x) => x.scene === scene);
  return h.length === 1 ? `${h[0].hybridCost.toFixed(2)}x` : '-';
};
const clip = clipFile && existsSync(clipFile) ? lines(clipFile) : [];
const clipOf = (scene: string) => {
  const c = clip.find((x) => x.scene === scene);
  return c ? `${c.clippedOverOctosort.toFixed(3)}x` : '-';
};
console.log('| mesh | triangles | pieces | area estimate | counted: neutral / unsplit | counted: re-tessellated / unsplit | counted: neutral + pieceClip / unsplit | flat-edge hybrid (estimate) |');
console.log('|---|---:|---:|---:|---:|---:|---:|---:|');
for (const r of lines(costFile)) {
  console.log(`| ${name(r.scene)} | ${r.tin} | ${r.tout} | ${r.areaCost.toFixed(2)}x | ${r.neutralOverOctosort.toFixed(2)}x | ${r.retessOverOctosort.toFixed(2)}x | ${clipOf(r.scene)} | ${hybridOf(r.scene)} |`);
}
