// Tables and charts from a BenchReport: shared by the bench page and `octosort bench`.
import { barChart, lineChart } from './charts';
import type { BenchReport, BenchResult } from './types';

const n = (v: number | null | undefined, d = 2) => (v === null || v === undefined || !Number.isFinite(v) ? 'n/a' : v.toFixed(d));

export function methodsOf(r: BenchReport): string[] {
  return [...new Set(r.results.map((x) => x.method))];
}

export function loadsOf(r: BenchReport): number[] {
  return [...new Set(r.results.map((x) => x.load))].sort((a, b) => a - b);
}

function find(r: BenchReport, method: string, load: number): BenchResult | undefined {
  return r.results.find((x) => x.method === method && x.load === load);
}

export function benchMarkdown(r: BenchReport): string {
  const e = r.env;
  const lines = [
    `# Benchmark: ${e.scene} (${e.sceneTriangles} triangles), ${e.size[0]}x${e.size[1]}`,
    '',
    `Renderer: ${e.renderer}. ${e.date}. ${e.frames} frames per method and load on the Test path, ${e.warmup} warm-up frames, ${e.rounds} interleaved rounds; frames uncapped (each waited for with ${e.sync === 'onSubmittedWorkDone' ? 'queue.onSubmittedWorkDone()' : 'a 1-pixel read'}).`,
    '',
    '| method | load | wall ms (median) | p95 | fps | × none | CPU ms | GPU ms | passes | draws | triangles | memory MB | prepare ms |',
    '|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|',
  ];
  for (const load of loadsOf(r)) {
    for (const m of methodsOf(r)) {
      const x = find(r, m, load);
      if (!x) continue;
      lines.push(
        `| ${m} | ${load} | ${n(x.wallMs.median)} | ${n(x.wallMs.p95)} | ${n(x.fps, 1)} | ${n(x.ratioToNone)} | ${n(x.cpuMs.median, 3)} | ${x.gpuMs ? n(x.gpuMs.median) : 'n/a'} | ${n(x.counters.passes, 1)} | ${n(x.counters.drawCalls, 1)} | ${Math.round(x.counters.triangles)} | ${n(x.memoryBytes / 1e6, 1)} | ${n(x.prepareMs, 1)} |`,
      );
    }
  }
  const baked = r.results.filter((x) => x.orders === 'baked').map((x) => x.method);
  if (baked.length) lines.push('', `Fixed orders read from the baked file (none built; prepare ms is their upload): ${[...new Set(baked)].join(', ')}.`);
  lines.push('');
  // WebGPU methods' own figures (gpusort:timing=on's sort time, abuffer's layers), per frame.
  const extras = r.results.filter((x) => x.extra && Object.keys(x.extra).length);
  if (extras.length) {
    lines.push('| method | load | per-frame extra counters (means) |', '|---|---:|---|');
    for (const x of extras) lines.push(`| ${x.method} | ${x.load} | ${Object.entries(x.extra!).map(([k, v]) => `${k} ${n(v, k.endsWith('Ms') ? 3 : 1)}`).join(', ')} |`);
    lines.push('');
  }
  return lines.join('\n');
}

export function fpsChart(r: BenchReport): string {
  const methods = methodsOf(r), loads = loadsOf(r);
  return barChart({
    title: `Frame rate (uncapped), ${r.env.scene}, ${r.env.size[0]}x${r.env.size[1]}`,
    yLabel: 'frames per second',
    groups: loads.map((l) => `load ${l}`),
    series: methods,
    values: loads.map((l) => methods.map((m) => find(r, m, l)?.fps ?? null)),
  });
}

export function timeChart(r: BenchReport): string {
  const methods = methodsOf(r);
  const load = loadsOf(r)[0];
  return barChart({
    title: `CPU and GPU time per frame at load ${load}`,
    yLabel: 'ms per frame (median)',
    groups: ['CPU (JS)', 'GPU (timer query)'],
    series: methods,
    values: [methods.map((m) => find(r, m, load)?.cpuMs.median ?? null), methods.map((m) => find(r, m, load)?.gpuMs?.median ?? null)],
  });
}

export function ratioChart(r: BenchReport): string {
  const methods = methodsOf(r), loads = loadsOf(r);
  return barChart({
    title: 'Frame time relative to the unsorted draw (none = 1)',
    yLabel: 'median wall ms / none',
    groups: loads.map((l) => `load ${l}`),
    series: methods,
    values: loads.map((l) => methods.map((m) => find(r, m, l)?.ratioToNone ?? null)),
  });
}

/** Cost against triangle count, one line per method, from several single-scene reports. */
export function scalingChart(reports: BenchReport[], metric: 'wall' | 'cpu'): string {
  const methods = [...new Set(reports.flatMap(methodsOf))];
  return lineChart({
    title: `${metric === 'wall' ? 'Frame time' : 'CPU time'} against triangle count (load 1)`,
    xLabel: 'triangles (log scale)',
    yLabel: `${metric === 'wall' ? 'wall' : 'CPU'} ms per frame (median)`,
    logX: true,
    series: methods.map((m) => ({
      name: m,
      points: reports
        .map((r) => {
          const x = r.results.find((y) => y.method === m && y.load === 1) ?? r.results.find((y) => y.method === m);
          return [r.env.sceneTriangles, x ? (metric === 'wall' ? x.wallMs.median : x.cpuMs.median) : NaN] as [number, number];
        })
        .sort((a, b) => a[0] - b[0]),
    })),
  });
}
