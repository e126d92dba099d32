// The three.js rows as a Markdown table: ratios to three's single draw and the image error
// against peel, which the project's table (report.ts) has no columns for.
import { loadsOf, methodsOf } from './report';
import type { BenchReport } from './types';

const n = (v: number | null | undefined, d = 2) => (v === null || v === undefined || !Number.isFinite(v) ? 'n/a' : v.toFixed(d));

export function threeBenchMarkdown(r: BenchReport): string {
  const e = r.env;
  const unit = r.results.find((x) => x.unit)?.unit ?? 'three:single';
  const views = r.results.find((x) => x.imageError)?.imageError?.views ?? 0;
  const lines = [
    `# three.js benchmark: ${e.scene} (${e.sceneTriangles} triangles), ${e.size[0]}x${e.size[1]}, three r${e.threeRevision ?? '?'}`,
    '',
    `Renderer: ${e.renderer}. ${e.date}. ${e.frames} frames per method and load on the Test path, ${e.warmup} warm-up frames, ${e.rounds} interleaved rounds; frames uncapped (each waited for with a 1-pixel read). Ratios to ${unit} at the same load, same run. Image error against peel (position shading, load 1, ${views} views on the Test path): % of covered pixels over 1/255 and 2/255.`,
    '',
    `| method | load | wall ms (median) | p95 | × ${unit} | CPU ms | passes | draws | triangles | > 1/255 vs peel | > 2/255 vs peel | memory MB | prepare ms |`,
    '|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|',
  ];
  for (const load of loadsOf(r)) {
    for (const m of methodsOf(r)) {
      const x = r.results.find((y) => y.method === m && y.load === load);
      if (!x) continue;
      lines.push(
        `| ${m} | ${load} | ${n(x.wallMs.median)} | ${n(x.wallMs.p95)} | ${n(x.ratioToUnit)} | ${n(x.cpuMs.median, 3)} | ${n(x.counters.passes, 1)} | ${n(x.counters.drawCalls, 1)} | ${Math.round(x.counters.triangles)} | ${n(x.imageError?.pctOver1)}% | ${n(x.imageError?.pctOver2)}% | ${n(x.memoryBytes / 1e6, 1)} | ${n(x.prepareMs, 1)} |`,
      );
    }
  }
  lines.push('');
  return lines.join('\n');
}
