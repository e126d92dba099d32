// The in-page benchmark on WebGPU: runBenchmark's twin (same config, same report, same Test
// path, same interleaved rounds), with the WebGPU methods of `octosort/webgpu`. Each frame is
// submitted and then waited for with queue.onSubmittedWorkDone(), so wall time is the work of
// the frame (CPU and GPU together), not the display rate; CPU time is the JS to the last
// submit (abuffer's includes its wait for the node counter: its build is a CPU round trip).
// There is no frame-wide GPU timer (each method submits its own command buffers); gpusort's
// sort time alone comes from `gpusort:timing=on` (timestamp-query) as extra.sortMs.
import { addCounters, emptyCounters, type FrameCounters } from '../src/core/counters';
import { orbitCamera, testPathOrbit } from '../src/core/camera';
import type { SplitMode } from '../src/core/prepared-model';
import { fitDistance } from '../src/core/view';
import { parseMethodSpec, type MethodSpec } from '../src/methods/method-spec';
import type { WebGpuContext } from '../src/webgpu/device';
import { createWebGpuMethod } from '../src/webgpu/registry';
import { createTarget, renderWebGpuScene } from '../src/webgpu/render-scene';
import { WebGpuScene } from '../src/webgpu/scene';
import type { Frame, WebGpuMethod } from '../src/webgpu/types';
import type { Progress } from './harness';
import { loadBenchScenes, type BenchScene } from './bench-scenes';
import { summarise } from './stats';
import type { BenchConfig, BenchReport, BenchResult } from './types';

interface Cell {
  label: string;
  load: number;
  wall: number[];
  cpu: number[];
  counters: FrameCounters;
  /** Sums of the numeric extra counters (e.g. gpusort's sortMs, abuffer's layers), for means. */
  extra: Map<string, number>;
  frames: number;
}

const yieldToBrowser = () => new Promise<void>((r) => setTimeout(r, 0));

export async function runWebGpuBenchmark(ctx: WebGpuContext, config: BenchConfig, progress: Progress = () => {}): Promise<BenchReport> {
  const device = ctx.device;
  const specs = config.methods.map(parseMethodSpec);
  let scenes = new Map<SplitMode, BenchScene<WebGpuScene>>();
  const methods = new Map<string, { method: WebGpuMethod; prepare: BenchResult['prepare']; spec: MethodSpec }>();
  const target = createTarget(device, config.width, config.height);
  try {
    scenes = await loadBenchScenes(config, specs, (loaded) => new WebGpuScene(device, loaded), progress);
    const sceneOf = (spec: MethodSpec) => scenes.get(spec.prepare ?? 'none')!;
    const scene = (scenes.get('none') ?? [...scenes.values()][0]).scene;
    for (const spec of specs) {
      progress(`preparing ${spec.label}`);
      const method = await ctx.scoped(`create ${spec.label}`, () => createWebGpuMethod(spec.id, ctx, spec.options));
      const prepare: BenchResult['prepare'] = [];
      const seen = new Set<number>();
      for (const o of sceneOf(spec).scene.objects) {
        if (seen.has(o.mesh.id)) continue;
        seen.add(o.mesh.id);
        const t0 = performance.now();
        method.prepare(o.mesh);
        prepare.push({ mesh: o.mesh.model.name, triangles: o.mesh.triangleCount, ms: performance.now() - t0 });
      }
      methods.set(spec.label, { method, prepare, spec });
    }
    const radius = scene.scene.radius;
    const distance = fitDistance(radius);
    const frameAt = (index: number): Frame => {
      const cam = orbitCamera(testPathOrbit(index, distance), config.width / config.height, radius);
      return { view: cam.view, projection: cam.projection, eye: cam.eye, alpha: config.alpha, shading: 'lit', background: [0, 0, 0] };
    };
    const cells = new Map<string, Cell>();
    const framesPerRound = Math.max(1, Math.ceil(config.frames / config.rounds));
    for (const load of config.loads) {
      for (let round = 0; round < config.rounds; round++) {
        // Interleaved, as on WebGL2: drift of a shared machine spreads over every method.
        for (const spec of specs) {
          const key = `${spec.label}@${load}`;
          let cell = cells.get(key);
          if (!cell) {
            cell = { label: spec.label, load, wall: [], cpu: [], counters: emptyCounters(), extra: new Map(), frames: 0 };
            cells.set(key, cell);
          }
          const { method } = methods.get(spec.label)!;
          const objects = sceneOf(spec).scene.objects;
          const first = round * framesPerRound;
          const last = Math.min(config.frames, first + framesPerRound);
          await ctx.scoped(`benchmark ${spec.label} load ${load}`, async () => {
            for (let w = 0; w < config.warmup; w++) {
              await renderWebGpuScene(device, method, frameAt(first + w), objects, target, { load });
              await device.queue.onSubmittedWorkDone();
            }
            for (let f = first; f < last; f++) {
              const frame = frameAt(f);
              const t0 = performance.now();
              const counters = await renderWebGpuScene(device, method, frame, objects, target, { load });
              const t1 = performance.now();
              await device.queue.onSubmittedWorkDone();
              const t2 = performance.now();
              cell!.cpu.push(t1 - t0);
              cell!.wall.push(t2 - t0);
              addCounters(cell!.counters, { passes: counters.passes, drawCalls: counters.drawCalls, triangles: counters.triangles });
              for (const [k, v] of Object.entries(counters.extra ?? {})) {
                if (typeof v === 'number' && Number.isFinite(v)) cell!.extra.set(k, (cell!.extra.get(k) ?? 0) + v);
              }
              cell!.frames++;
            }
          });
          if (ctx.lost) throw new Error(`WebGPU device lost during ${spec.label} load ${load}: ${ctx.losses.at(-1)?.message ?? ''}`);
          await yieldToBrowser();
          progress(`${spec.label} load ${load} round ${round + 1}/${config.rounds}: median ${summarise(cell.wall).median.toFixed(2)} ms`);
        }
      }
    }
    const results: BenchResult[] = [];
    for (const cell of cells.values()) {
      const { method, prepare, spec } = methods.get(cell.label)!;
      const own = sceneOf(spec);
      const wall = summarise(cell.wall), cpu = summarise(cell.cpu);
      const prepareMs = prepare.reduce((s, p) => s + p.ms, 0);
      const prepareTriangles = prepare.reduce((s, p) => s + p.triangles, 0);
      results.push({
        method: cell.label,
        scene: config.scene,
        load: cell.load,
        frames: cell.frames,
        wallMs: { median: wall.median, p95: wall.p95 },
        cpuMs: { median: cpu.median, p95: cpu.p95 },
        gpuMs: null,
        fps: 1000 / wall.median,
        ratioToNone: null,
        counters: {
          passes: cell.counters.passes / cell.frames,
          drawCalls: cell.counters.drawCalls / cell.frames,
          triangles: cell.counters.triangles / cell.frames,
        },
        extra: Object.fromEntries([...cell.extra].map(([k, v]) => [k, v / cell.frames])),
        memoryBytes: method.byteLength + own.scene.byteLength,
        methodBytes: method.byteLength,
        prepareMs,
        prepareTrianglesPerSecond: prepareMs > 0.5 ? (prepareTriangles / prepareMs) * 1000 : null,
        prepare,
        split: spec.prepare && spec.prepare !== 'none' ? { mode: spec.prepare, ms: own.splitMs, triangles: own.scene.triangleCount } : null,
        // 'baked' when every mesh came with its orders from its file (the WebGL2 harness's rule).
        orders: own.scene.objects.every((o) => o.mesh.model.fixedOrders) ? 'baked' : 'built',
      });
    }
    for (const r of results) {
      const none = results.find((x) => x.method === 'none' && x.load === r.load);
      r.ratioToNone = none ? r.wallMs.median / none.wallMs.median : null;
    }
    const info = ctx.adapter.info;
    return {
      env: {
        renderer: `WebGPU ${ctx.caps.adapter}`,
        vendor: info?.vendor ?? '',
        browser: navigator.userAgent,
        size: [config.width, config.height],
        devicePixelRatio: window.devicePixelRatio || 1,
        date: new Date().toISOString(),
        scene: config.scene,
        sceneTriangles: scene.triangleCount,
        frames: config.frames,
        warmup: config.warmup,
        rounds: config.rounds,
        timerQuery: ctx.caps.timestampQuery,
        sync: 'onSubmittedWorkDone',
        backend: 'webgpu',
      },
      results,
    };
  } finally {
    for (const { method } of methods.values()) method.destroy();
    for (const s of scenes.values()) s.scene.destroy();
    target.destroy();
  }
}
