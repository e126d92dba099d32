// Markdown table of neutral-sweep.sh output: per mesh, view set and alpha, % of covered pixels
// over 2/255 for each config, "worse" marks where a config is above the first one (none).
//   npx tsx docs/results/split/scripts/neutral-sweep-table.mts FILE...
import { readFileSync } from 'node:fs';
import { basename } from 'node:path';

interface Row { mesh: string; views: string; size: string; alpha: string; cfg: string; growth: string; over2: number; max: string }
const rows: Row[] = [];
for (const f of process.argv.slice(2)) {
  for (const line of readFileSync(f, 'utf8').split('\n')) {
    const m = /^(\S+) (\S+) (\d+) a(\S+) (\S+)\s+growth (\S+) tris \d+ \| >2 (\S+)% >8 \S+% max (\d+)/.exec(line);
    if (m) rows.push({ mesh: basename(m[1]).replace(/\.obj$/, ''), views: m[2].startsWith('test') ? 'Test path' : 'inside', size: m[3], alpha: m[4], cfg: m[5], growth: m[6], over2: Number(m[7]), max: m[8] });
  }
}
const configs = [...new Set(rows.map((r) => r.cfg))];
console.log(`| mesh | size | views | alpha | ${configs.join(' | ')} | growth (${configs.slice(1).join(', ')}) |`);
console.log(`|---|---:|---|---:|${configs.map(() => '---:|').join('')}---|`);
const keys = [...new Set(rows.map((r) => `${r.mesh}|${r.size}|${r.views}|${r.alpha}`))];
for (const k of keys) {
  const [mesh, size, views, alpha] = k.split('|');
  const get = (c: string) => rows.find((r) => `${r.mesh}|${r.size}|${r.views}|${r.alpha}` === k && r.cfg === c);
  const base = get(configs[0]);
  const cells = configs.map((c, i) => {
    const r = get(c);
    if (!r) return '';
    const v = r.over2.toFixed(4);
    return i > 0 && base && r.over2 > base.over2 ? `**${v}**` : v;
  });
  console.log(`| ${mesh} | ${size} | ${views} | ${alpha} | ${cells.join(' | ')} | ${configs.slice(1).map((c) => `x${get(c)?.growth ?? '?'}`).join(', ')} |`);
}
