// One frame of the demo: fit the canvas, move the camera, render the scene with the chosen
// method (timed: CPU around the call, GPU with a timer query) and, with the compare view on,
// the ground truth beside it. Everything the frame needs is allocated once, here or in the
// objects it drives; the methods' own per-frame work is theirs.
import type { ImageError } from '../src/core/metrics';
import { BACKGROUNDS } from './render-api';
import type { Frame, RenderTarget, TransparencyMethod } from '../src/methods/types';
import type { GlContext } from '../src/gl/context';
import type { GpuTimer } from '../src/gl/timer';
import { renderScene } from '../src/methods/render-scene';
import type { CameraRig } from './camera/rig';
import type { InputTracker } from './camera/input';
import { fitCanvas } from './canvas-size';
import { CompareView } from './compare-view';
import type { CompareOverlay } from './compare-overlay';
import { GROUND_TRUTH, type Pipeline } from './pipeline';
import type { Settings } from './settings';
import type { StatsAccumulator } from './stats';
import { isWebGpuMethod, type WebGpuView } from './webgpu-view';
import type { Scene } from '../src/core/scene';

type Mutable<T> = { -readonly [K in keyof T]: T[K] };

/** A longer gap (a background tab, a stall while preparing a mesh) is not camera motion. */
const MAX_DT_S = 0.1;

export interface FrameLoopParts {
  ctx: GlContext;
  canvas: HTMLCanvasElement;
  pipeline: Pipeline;
  rig: CameraRig;
  input: InputTracker;
  stats: StatsAccumulator;
  timer: GpuTimer;
  overlay: CompareOverlay;
  settings: () => Readonly<Settings>;
  /** The size changed: the averages restart. */
  onResize: () => void;
  /** A method threw while rendering: shown once, and the loop holds until `resume()`. */
  onFailure: (error: Error) => void;
  /** Draws the WebGPU methods (`webgpu:` ids) over the WebGL2 canvas; null without WebGPU. */
  webgpu?: WebGpuView | null;
}

export class FrameLoop {
  /** Frames rendered since the page loaded. */
  frames = 0;
  /** The compare view's last figures and the method they were measured for. */
  lastCompare: { method: string; error: ImageError } | null = null;
  private readonly frame: Mutable<Frame>;
  private readonly canvasTarget: Mutable<RenderTarget> = { framebuffer: null, width: 1, height: 1 };
  private readonly background: [number, number, number] = [0, 0, 0];
  private compare: CompareView | null = null;
  private last = -1;
  private held = false;
  /** A WebGPU frame is still on its way: the next ticks wait for it (its camera is `frame`'s). */
  private gpuBusy = false;
  private firstFrame: (() => void) | null;

  constructor(private readonly p: FrameLoopParts, onFirstFrame: () => void) {
    this.firstFrame = onFirstFrame;
    const rig = p.rig;
    this.frame = { view: rig.view, projection: rig.projection, eye: rig.eye, alpha: 0.5, shading: 'lit', background: [0, 0, 0] };
  }

  start(): void {
    const tick = (now: number) => {
      requestAnimationFrame(tick);
      this.tick(now);
    };
    requestAnimationFrame(tick);
  }

  /** After a failure: the next change (another method, scene, setting) tries again. */
  resume(): void {
    this.held = false;
  }

  /** The compare view's targets are full-screen: free them as soon as the view is off. */
  releaseCompare(): void {
    this.compare?.dispose();
    this.compare = null;
    this.lastCompare = null;
  }

  private tick(now: number): void {
    if (this.gpuBusy) return;
    const { ctx, canvas, pipeline, rig, input, stats, timer } = this.p;
    const dt = this.last < 0 ? 0 : Math.min(MAX_DT_S, (now - this.last) / 1000);
    this.last = now;
    const scene = pipeline.scene, method = pipeline.method;
    if (ctx.isLost || this.held || !scene || !method) return;
    const s = this.p.settings();
    if (fitCanvas(canvas)) {
      pipeline.setSize(canvas.width, canvas.height);
      this.compare?.resize(canvas.width, canvas.height);
      this.p.onResize();
    }
    const w = canvas.width, h = canvas.height;
    rig.update(input.current, dt, w / h, canvas.clientHeight || h);
    input.endFrame();
    const f = this.frame;
    f.alpha = s.alpha;
    f.shading = s.shading;
    const bg = BACKGROUNDS[s.bg];
    f.background = bg;
    this.canvasTarget.width = w;
    this.canvasTarget.height = h;
    const gpu = this.p.webgpu ?? null;
    const onGpu = !!gpu && isWebGpuMethod(s.method);
    gpu?.show(onGpu);
    if (onGpu) {
      this.tickWebGpu(gpu, f, scene.scene, w, h, s.load);
      return;
    }
    try {
      const truth = s.compare ? pipeline.groundTruth() : null;
      if (truth && !this.compare) this.compare = new CompareView(ctx, w, h);
      const target = truth && this.compare ? this.compare.methodTarget : this.canvasTarget;
      const t0 = performance.now();
      timer.begin();
      const counters = renderScene(ctx, method, f, scene.objects, target, { load: s.load });
      timer.end();
      const cpuMs = performance.now() - t0;
      stats.addFrame(cpuMs, counters, timer.available);
      stats.addGpuResults(timer.poll());
      stats.bytes = pipeline.byteLength;
      if (truth && this.compare) this.renderTruth(now, f, truth, bg, s.heatmap, method.id);
    } catch (e) {
      this.held = true;
      this.p.onFailure(e instanceof Error ? e : new Error(String(e)));
      return;
    }
    this.countFrame();
  }

  private countFrame(): void {
    this.frames++;
    if (this.firstFrame) {
      this.firstFrame();
      this.firstFrame = null;
    }
  }

  /** A WebGPU frame: asynchronous (submit, and for abuffer a node-count read back). */
  private tickWebGpu(gpu: WebGpuView, f: Frame, scene: Scene, w: number, h: number, load: number): void {
    const { stats } = this.p;
    this.gpuBusy = true;
    const t0 = performance.now();
    gpu
      .render(f, scene, w, h, load)
      .then(
        (counters) => {
          // No GPU timer on this path. The "CPU" figure is the call until its error scope
          // resolves, which waits for the GPU timeline: on WebGPU it is CPU and GPU together.
          stats.addFrame(performance.now() - t0, counters, false);
          stats.bytes = gpu.byteLength;
          this.countFrame();
        },
        (e) => {
          this.held = true;
          this.p.onFailure(e instanceof Error ? e : new Error(String(e)));
        },
      )
      .finally(() => (this.gpuBusy = false));
  }

  private renderTruth(now: number, f: Frame, truth: TransparencyMethod, bg: readonly number[], heatmap: boolean, methodId: string): void {
    const cmp = this.compare!;
    const { ctx, pipeline, overlay } = this.p;
    renderScene(ctx, truth, f, pipeline.scene!.objects, cmp.truthTarget);
    cmp.present();
    overlay.show(methodId, GROUND_TRUTH);
    if (cmp.measureDue(now)) {
      for (let i = 0; i < 3; i++) this.background[i] = Math.round(bg[i] * 255);
      const m = cmp.measure(now, this.background, heatmap);
      overlay.setError(m.error);
      this.lastCompare = { method: methodId, error: m.error };
      overlay.setHeatmap(m.heatmap);
    }
  }
}
