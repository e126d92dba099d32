// The in-page benchmark: every selected method and load on one scene, frames uncapped.
// Each frame is submitted and then waited for with a 1-pixel readPixels (WebGL cannot block
// on a fence: clientWaitSync's timeout is capped at 0), so wall time is the work of the
// frame, not the display's 60 Hz. CPU time is the JS spent submitting; GPU time comes from
// timer queries where EXT_disjoint_timer_query_webgl2 exists.
import { addCounters, emptyCounters } from '../src/core/counters';
import { fitDistance } from '../src/core/view';
import { orbitCamera, testPathOrbit } from '../src/core/camera';
import type { GlContext } from '../src/gl/context';
import { GpuTimer } from '../src/gl/timer';
import { GpuScene } from '../src/methods/gpu-scene';
import { parseMethodSpec, type MethodSpec } from '../src/methods/method-spec';
import { createMethod } from '../src/methods/registry';
import { renderScene } from '../src/methods/render-scene';
import type { Frame, TransparencyMethod } from '../src/methods/types';
import { loadBenchScenes } from './bench-scenes';
import { summarise } from './stats';
import type { BenchConfig, BenchReport, BenchResult } from './types';

export type Progress = (message: string) => void;

interface Cell {
  label: string;
  load: number;
  wall: number[];
  cpu: number[];
  gpu: number[];
  counters: ReturnType<typeof emptyCounters>;
  frames: number;
}

const yieldToBrowser = () => new Promise<void>((r) => setTimeout(r, 0));

export async function runBenchmark(ctx: GlContext, canvas: HTMLCanvasElement, config: BenchConfig, progress: Progress = () => {}): Promise<BenchReport> {
  const gl = ctx.gl;
  canvas.width = config.width;
  canvas.height = config.height;
  const timer = new GpuTimer(ctx);
  const specs = config.methods.map(parseMethodSpec);
  const scenes = await loadBenchScenes(config, specs, (loaded) => new GpuScene(ctx, loaded), progress);
  const sceneOf = (spec: MethodSpec) => scenes.get(spec.prepare ?? 'none')!;
  // The unsplit scene (or the first one) defines the camera path and the reported triangle count.
  const scene = (scenes.get('none') ?? [...scenes.values()][0]).scene;
  const methods = new Map<string, { method: TransparencyMethod; prepare: BenchResult['prepare']; spec: MethodSpec; orders: BenchResult['orders'] }>();
  try {
    for (const spec of specs) {
      progress(`preparing ${spec.label}`);
      const method = createMethod(spec.id, ctx, spec.options);
      const prepare: BenchResult['prepare'] = [];
      const seen = new Set<number>();
      // Orders that came with the model (a baked file) are used as they are (fixedOrdersFor).
      let orders: BenchResult['orders'] = 'baked';
      for (const o of sceneOf(spec).scene.objects) {
        if (seen.has(o.mesh.id)) continue;
        seen.add(o.mesh.id);
        if (!o.mesh.model.fixedOrders) orders = 'built';
        const t0 = performance.now();
        method.prepare(o.mesh);
        prepare.push({ mesh: o.mesh.model.name, triangles: o.mesh.triangleCount, ms: performance.now() - t0 });
      }
      method.resize(config.width, config.height);
      methods.set(spec.label, { method, prepare, spec, orders });
    }
    const radius = scene.scene.radius;
    const distance = fitDistance(radius);
    const target = { framebuffer: null, width: config.width, height: config.height };
    const pixel = new Uint8Array(4);
    const cells = new Map<string, Cell>();
    const framesPerRound = Math.max(1, Math.ceil(config.frames / config.rounds));

    const frameAt = (index: number): Frame => {
      const cam = orbitCamera(testPathOrbit(index, distance), config.width / config.height, radius);
      return { view: cam.view, projection: cam.projection, eye: cam.eye, alpha: config.alpha, shading: 'lit', background: [0, 0, 0] };
    };

    for (const load of config.loads) {
      for (let round = 0; round < config.rounds; round++) {
        // Interleave methods within each round (A B C, A B C, ...) so slow drift of a shared
        // machine spreads over every method instead of favouring the first.
        for (const spec of specs) {
          const key = `${spec.label}@${load}`;
          let cell = cells.get(key);
          if (!cell) {
            cell = { label: spec.label, load, wall: [], cpu: [], gpu: [], counters: emptyCounters(), frames: 0 };
            cells.set(key, cell);
          }
          const { method } = methods.get(spec.label)!;
          const objects = sceneOf(spec).scene.objects;
          const first = round * framesPerRound;
          const last = Math.min(config.frames, first + framesPerRound);
          for (let w = 0; w < config.warmup; w++) {
            renderScene(ctx, method, frameAt(first + w), objects, target, { load });
            gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);
          }
          timer.poll();
          for (let f = first; f < last; f++) {
            const frame = frameAt(f);
            const t0 = performance.now();
            timer.begin();
            const counters = renderScene(ctx, method, frame, objects, target, { load });
            timer.end();
            const t1 = performance.now();
            gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);
            const t2 = performance.now();
            cell.cpu.push(t1 - t0);
            cell.wall.push(t2 - t0);
            addCounters(cell.counters, { passes: counters.passes, drawCalls: counters.drawCalls, triangles: counters.triangles });
            cell.frames++;
            cell.gpu.push(...timer.poll());
          }
          // Let late timer queries resolve, and keep the page responsive between methods.
          await yieldToBrowser();
          cell.gpu.push(...timer.poll());
          ctx.checkError(`benchmark ${spec.label} load ${load}`);
          progress(`${spec.label} load ${load} round ${round + 1}/${config.rounds}: median ${summarise(cell.wall).median.toFixed(2)} ms`);
        }
      }
    }

    const results: BenchResult[] = [];
    for (const cell of cells.values()) {
      const { method, prepare, spec, orders } = methods.get(cell.label)!;
      const own = sceneOf(spec);
      const wall = summarise(cell.wall), cpu = summarise(cell.cpu), gpu = summarise(cell.gpu);
      const prepareMs = prepare.reduce((s, p) => s + p.ms, 0);
      const prepareTriangles = prepare.reduce((s, p) => s + p.triangles, 0);
      results.push({
        method: cell.label,
        scene: config.scene,
        load: cell.load,
        frames: cell.frames,
        wallMs: { median: wall.median, p95: wall.p95 },
        cpuMs: { median: cpu.median, p95: cpu.p95 },
        gpuMs: cell.gpu.length ? { median: gpu.median, p95: gpu.p95 } : null,
        fps: 1000 / wall.median,
        ratioToNone: null,
        counters: {
          passes: cell.counters.passes / cell.frames,
          drawCalls: cell.counters.drawCalls / cell.frames,
          triangles: cell.counters.triangles / cell.frames,
        },
        memoryBytes: method.byteLength + own.scene.byteLength,
        methodBytes: method.byteLength,
        prepareMs,
        prepareTrianglesPerSecond: prepareMs > 0.5 ? (prepareTriangles / prepareMs) * 1000 : null,
        prepare,
        split: spec.prepare && spec.prepare !== 'none' ? { mode: spec.prepare, ms: own.splitMs, triangles: own.scene.triangleCount } : null,
        orders,
      });
    }
    for (const r of results) {
      const none = results.find((x) => x.method === 'none' && x.load === r.load);
      r.ratioToNone = none ? r.wallMs.median / none.wallMs.median : null;
    }
    return {
      env: {
        renderer: ctx.caps.renderer,
        vendor: ctx.caps.vendor,
        browser: navigator.userAgent,
        size: [config.width, config.height],
        devicePixelRatio: window.devicePixelRatio || 1,
        date: new Date().toISOString(),
        scene: config.scene,
        sceneTriangles: scene.triangleCount,
        frames: config.frames,
        warmup: config.warmup,
        rounds: config.rounds,
        timerQuery: timer.available,
        sync: 'readPixels',
      },
      results,
    };
  } finally {
    for (const { method } of methods.values()) method.dispose();
    for (const s of scenes.values()) s.scene.dispose();
  }
}
