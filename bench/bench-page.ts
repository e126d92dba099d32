// bench.html: a form to choose methods, scene and loads; runs the harness on this device and
// shows tables and charts, with a JSON download. `octosort bench` drives the same page
// through window.octosortBench.
import { GlContext } from '../src/gl/context';
import { sceneNames } from '../src/io/scenes';
import '../src/methods/all';
import { availability } from '../src/methods/registry';
import { WebGpuContext, webGpuUnavailableReason } from '../src/webgpu/device';
import { runBenchmark } from './harness';
import { runWebGpuBenchmark } from './webgpu-harness';
import { benchMarkdown, fpsChart, ratioChart, timeChart } from './report';
import { DEFAULT_BENCH, DEFAULT_WEBGPU_BENCH_METHODS, type BenchConfig, type BenchReport } from './types';

const $ = <T extends HTMLElement>(id: string) => document.getElementById(id) as T;
const canvas = $<HTMLCanvasElement>('canvas');
const status = $<HTMLParagraphElement>('status');
const results = $<HTMLElement>('results');
let lastReport: BenchReport | null = null;
let running = false;

function setStatus(text: string, error = false): void {
  status.textContent = text;
  status.classList.toggle('error', error);
}

let ctx: GlContext | null = null;
try {
  ctx = new GlContext(canvas);
} catch (e) {
  setStatus((e as Error).message, true);
}

// WebGPU's device is made on first use (a page that only measures WebGL2 never asks for an
// adapter), and made again after a loss.
let gpu: Promise<WebGpuContext> | null = null;
async function webGpuContext(): Promise<WebGpuContext> {
  gpu ??= WebGpuContext.create();
  gpu.catch(() => (gpu = null));
  const c = await gpu;
  if (c.lost) await c.restore();
  return c;
}

type Backend = NonNullable<BenchConfig['backend']>;

function methodChoices(backend: Backend): Array<{ id: string; label: string; reason: string | null; checked: boolean }> {
  if (backend === 'webgpu') {
    const reason = webGpuUnavailableReason();
    return [...DEFAULT_WEBGPU_BENCH_METHODS, 'gpusort:timing=on'].map((id) => ({
      id, label: `WebGPU ${id}`, reason, checked: !reason && DEFAULT_WEBGPU_BENCH_METHODS.includes(id),
    }));
  }
  return (ctx ? availability(ctx.caps) : []).map((m) => ({ id: m.id, label: m.label, reason: m.reason, checked: DEFAULT_BENCH.methods.includes(m.id) && !m.reason }));
}

function backendOf(): Backend {
  return $<HTMLSelectElement>('backend').value === 'webgpu' ? 'webgpu' : 'webgl';
}

function buildMethods(): void {
  const box = $<HTMLFieldSetElement>('methods');
  box.querySelectorAll('label').forEach((l) => l.remove());
  for (const m of methodChoices(backendOf())) {
    const label = document.createElement('label');
    const input = document.createElement('input');
    input.type = 'checkbox';
    input.value = m.id;
    input.checked = m.checked;
    input.disabled = !!m.reason;
    label.append(input, ` ${m.id}`);
    label.title = m.reason ? `unavailable: ${m.reason}` : m.label;
    if (m.reason) label.classList.add('unavailable');
    box.append(label);
  }
}

function buildForm(): void {
  buildMethods();
  $<HTMLSelectElement>('backend').addEventListener('change', buildMethods);
  const select = $<HTMLSelectElement>('scene');
  for (const name of [...sceneNames(), 'sphere@100k', 'sphere@1m', 'sponge@100k', 'sponge@1m']) {
    const o = document.createElement('option');
    o.value = o.textContent = name;
    select.append(o);
  }
}

function readForm(): BenchConfig {
  const methods = [...document.querySelectorAll<HTMLInputElement>('#methods input:checked')].map((i) => i.value);
  const loads = $<HTMLInputElement>('loads').value.split(',').map((s) => Math.round(Number(s.trim()))).filter((v) => v >= 1 && v <= 1000);
  const m = /^(\d+)x(\d+)$/.exec($<HTMLInputElement>('size').value.trim());
  if (!methods.length) throw new Error('choose at least one method');
  if (!loads.length) throw new Error('loads must be numbers 1..1000, e.g. 1,10,50');
  if (!m) throw new Error('size must be WIDTHxHEIGHT');
  // `none` is always measured: every ratio is to the unsorted draw in the same run.
  if (!methods.includes('none')) methods.unshift('none');
  return {
    ...DEFAULT_BENCH,
    backend: backendOf(),
    methods,
    scene: $<HTMLSelectElement>('scene').value,
    loads,
    frames: Math.max(1, Number($<HTMLInputElement>('frames').value) || 1),
    rounds: Math.max(1, Number($<HTMLInputElement>('rounds').value) || 1),
    width: Number(m[1]),
    height: Number(m[2]),
  };
}

function table(report: BenchReport): HTMLTableElement {
  const t = document.createElement('table');
  const head = ['method', 'load', 'wall ms', 'p95', 'fps', '× none', 'CPU ms', 'GPU ms', 'passes', 'draws', 'triangles', 'memory MB', 'prepare ms'];
  const tr = t.insertRow();
  for (const h of head) {
    const th = document.createElement('th');
    th.textContent = h;
    tr.append(th);
  }
  const f = (v: number | null | undefined, d = 2) => (v === null || v === undefined || !Number.isFinite(v) ? 'n/a' : v.toFixed(d));
  for (const r of report.results) {
    const row = t.insertRow();
    for (const v of [
      r.method, String(r.load), f(r.wallMs.median), f(r.wallMs.p95), f(r.fps, 1), f(r.ratioToNone), f(r.cpuMs.median, 3),
      r.gpuMs ? f(r.gpuMs.median) : 'n/a', f(r.counters.passes, 1), f(r.counters.drawCalls, 1), String(Math.round(r.counters.triangles)),
      f(r.memoryBytes / 1e6, 1), f(r.prepareMs, 1),
    ]) row.insertCell().textContent = v;
  }
  return t;
}

function show(report: BenchReport): void {
  results.replaceChildren();
  const env = document.createElement('p');
  env.textContent = `${report.env.renderer} · ${report.env.browser} · ${report.env.size.join('x')} · ${report.env.date}`;
  results.append(env, table(report));
  // The SVG strings are generated by charts.ts, which escapes every label.
  for (const svg of [fpsChart(report), ratioChart(report), timeChart(report)]) {
    const div = document.createElement('div');
    div.className = 'chart';
    div.innerHTML = svg;
    results.append(div);
  }
}

async function run(config: BenchConfig, progress?: (s: string) => void): Promise<BenchReport> {
  if (config.backend !== 'webgpu' && !ctx) throw new Error('WebGL2 is not available');
  if (running) throw new Error('a benchmark is already running');
  running = true;
  try {
    const report = await measure(config, (s) => {
      setStatus(s);
      progress?.(s);
    });
    lastReport = report;
    show(report);
    $<HTMLButtonElement>('download').disabled = false;
    setStatus(`done: ${report.results.length} results`);
    return report;
  } finally {
    running = false;
  }
}

async function measure(config: BenchConfig, progress: (s: string) => void): Promise<BenchReport> {
  if (config.backend === 'webgpu') return runWebGpuBenchmark(await webGpuContext(), config, progress);
  return runBenchmark(ctx!, canvas, config, progress);
}

$<HTMLFormElement>('config').addEventListener('submit', (e) => {
  e.preventDefault();
  try {
    run(readForm()).catch((err) => setStatus(`benchmark failed: ${(err as Error).message}`, true));
  } catch (err) {
    setStatus((err as Error).message, true);
  }
});

$<HTMLButtonElement>('download').addEventListener('click', () => {
  if (!lastReport) return;
  const blob = new Blob([JSON.stringify(lastReport, null, 2)], { type: 'application/json' });
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob);
  a.download = `octosort-bench-${lastReport.env.scene}-${lastReport.env.date.slice(0, 10)}.json`;
  a.click();
  URL.revokeObjectURL(a.href);
});

buildForm();
(window as unknown as { octosortBench: unknown }).octosortBench = {
  run: (config: BenchConfig) => run(config, (s) => (window as unknown as { __benchProgress?: (s: string) => void }).__benchProgress?.(s)),
  markdown: benchMarkdown,
  charts: (r: BenchReport) => ({ fps: fpsChart(r), ratio: ratioChart(r), time: timeChart(r) }),
};
document.title = 'octosort benchmark: ready';
