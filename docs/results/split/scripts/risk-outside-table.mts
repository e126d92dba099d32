// Markdown tables of a gpu-quality.mts run with
//   METHODS=octosort,octosort:prepare=all,octosort:prepare=all/riskOutsideOrders=true
//   VIEWSETS='8|edges|inside:8' GROWTH_OUTSIDE=1
// (issue 17, w17m): per scene, alpha and view set, % of covered pixels over 2/255 against peel
// of the unsplit mesh without preprocessing, prepare=all (octant risk test) and prepare=all
// with the outside orders in the risk test; growth and split time of both.
//   npx tsx docs/results/split/scripts/risk-outside-table.mts DIR
import { readFileSync } from 'node:fs';
import { basename, join } from 'node:path';

const dir = process.argv[2];
const lines = (f: string) => readFileSync(join(dir, f), 'utf8').trim().split('\n').filter(Boolean).map((l) => JSON.parse(l));
const growth = lines('growth.jsonl');
const rows = lines('quality.jsonl');
const name = (s: string) => basename(s).replace(/\.obj$/, '');
const pct = (v: number) => v.toFixed(4);
const setName = (v: string) => (v === 'edges' ? 'edge views' : v.startsWith('inside') ? 'inside' : 'Test path');

console.log('| mesh | view set | alpha | none | all | all + outside | outside: > 8/255, max | outside vs all |');
console.log('|---|---|---:|---:|---:|---:|---:|---|');
let worse = 0, better = 0, same = 0;
for (const r of rows) {
  const [none, all, out] = r.summary as Array<{ pctOver2: number; pctOver8: number; maxError: number }>;
  const cmp = out.pctOver2 > all.pctOver2 ? '**worse**' : out.pctOver2 < all.pctOver2 ? 'better' : 'same';
  if (cmp === 'same') same++;
  else if (cmp === 'better') better++;
  else worse++;
  console.log(`| ${name(r.scene)} | ${setName(r.views)} | ${r.alpha} | ${pct(none.pctOver2)} | ${pct(all.pctOver2)} | ${pct(out.pctOver2)} | ${pct(out.pctOver8)}, ${out.maxError} | ${cmp} |`);
}
console.log(`\n${rows.length} configurations: outside orders counted better in ${better}, the same in ${same}, worse in ${worse}.\n`);

console.log('| mesh | triangles | all: growth, split ms | all + outside: growth, split ms |');
console.log('|---|---:|---:|---:|');
for (const g of growth.filter((x) => !x.riskOutsideOrders)) {
  const o = growth.find((x) => x.riskOutsideOrders && x.scene === g.scene);
  const cell = (x: { tin: number; tout: number; ms: number }) => `x${(x.tout / x.tin).toFixed(4)}, ${Math.round(x.ms)}`;
  console.log(`| ${name(g.scene)} | ${g.tin} | ${cell(g)} | ${o ? cell(o) : '-'} |`);
}
