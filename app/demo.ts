// The demo's decisions: what each settings change does (switch the method, load a scene,
// restart the averages, update the URL) and how a user's file becomes a scene. The parts it
// drives each do one thing; this is where they meet.
import { DEFAULT_GPU_BUDGET_BYTES } from '../src/methods/gpu-budget';
import type { GlContext } from '../src/gl/context';
import { GpuTimer } from '../src/gl/timer';
import { parseMethodSpec } from '../src/methods/method-spec';
import { availability, getMethod } from '../src/methods/registry';
import { OctosortMethod } from '../src/methods/octosort';
import { SceneOctosortMethod, type SceneBuildStatus } from '../src/methods/octosort-scene';
import { piecesOf } from '../src/methods/piece-mesh';
import { CameraRig } from './camera/rig';
import { InputTracker } from './camera/input';
import { CompareOverlay } from './compare-overlay';
import { attachFileInput } from './file-drop';
import { FrameLoop } from './frame-loop';
import { Menu, type MethodChoice } from './menu';
import type { LoadProgress } from './model-loader';
import type { SplitMode } from '../src/core/prepared-model';
import type { Notices } from './notices';
import { Pipeline } from './pipeline';
import { SceneLibrary } from './scene-library';
import { affectsPerformance, defaultSettings, listedMethod, SPLIT_LABELS, type SettingKey, type Settings } from './settings';
import { StatsAccumulator } from './stats';
import { StatsView } from './stats-view';
import { settingsFromQuery, writeSettingsToUrl } from './url-state';
import { isWebGpuMethod, webGlTwin, webGpuChoices, type WebGpuView } from './webgpu-view';

/** WebGPU as the page found it: a view over the canvas, or why there is none. */
export interface DemoWebGpu {
  view: WebGpuView | null;
  /** Why the WebGPU methods are unavailable (no navigator.gpu, no adapter), else null. */
  reason: string | null;
}

/**
 * Method specs the menu offers beside the plain method ids: the same `ID:KEY=VALUE` text the
 * CLI's --method and the benchmark take, created through the same parser (Pipeline.build), so
 * `?method=octosort:scope=scene` in the URL works too.
 */
const METHOD_VARIANTS: readonly string[] = ['octosort:scope=scene'];

/** A variant is available where its method is; its description names what the options change. */
function variantChoice(spec: string, ctx: GlContext): MethodChoice {
  const { id } = parseMethodSpec(spec);
  const d = getMethod(id);
  return { id: spec, label: spec, reason: d.unavailableReason(ctx.caps), description: `${d.description} One kd-tree over the whole static scene: cells ordered back to front, exact across objects.` };
}

export class Demo {
  readonly settings: Settings;
  readonly rig = new CameraRig();
  readonly stats = new StatsAccumulator(performance.now());
  readonly library = new SceneLibrary();
  readonly loop: FrameLoop;
  private readonly methods: MethodChoice[];
  private readonly pipeline: Pipeline;
  private readonly menu: Menu;
  private readonly overlay = new CompareOverlay();
  private sceneRequest = 0;
  private shownScene: string | null = null;
  private loads = 0;

  constructor(
    private readonly ctx: GlContext,
    canvas: HTMLCanvasElement,
    private readonly notices: Notices,
    menuContainer: HTMLElement,
    private readonly webgpu: DemoWebGpu = { view: null, reason: 'WebGPU was not probed' },
  ) {
    this.methods = [
      ...availability(ctx.caps).map((a) => ({ ...a, description: getMethod(a.id).description })),
      ...METHOD_VARIANTS.map((spec) => variantChoice(spec, ctx)),
      ...webGpuChoices(webgpu.view ? null : webgpu.reason ?? 'WebGPU is not available'),
    ];
    const runnable = this.methods.filter((m) => !m.reason).map((m) => m.id);
    this.settings = settingsFromQuery(location.search, { methods: runnable, scenes: this.library.names() });
    if (!listedMethod(this.settings.method, runnable)) this.settings.method = runnable[0] ?? defaultSettings().method;
    // A WebGPU method from the URL: WebGL2 keeps the scene (and its twin) ready to fall back to.
    if (isWebGpuMethod(this.settings.method)) {
      if (this.settings.compare) this.settings.compare = false;
      webgpu.view!.setMethod(this.settings.method);
    }
    const glMethod = isWebGpuMethod(this.settings.method) ? webGlTwin(this.settings.method) : this.settings.method;
    this.pipeline = new Pipeline(ctx, glMethod, gpuBudgetFromUrl(notices));
    this.rig.setMode(this.settings.camera);
    const files = attachFileInput((list) => void this.loadFiles(list));
    this.menu = new Menu(menuContainer, this.settings, this.methods, this.library.names(), {
      change: (key, value) => this.change(key, value),
      pickFile: () => files.pick(),
    });
    const timer = new GpuTimer(ctx);
    this.stats.gpuAvailable = timer.available;
    new StatsView(this.menu.statsContainer, () => this.stats.snapshot(performance.now()));
    this.loop = new FrameLoop(
      {
        ctx,
        canvas,
        pipeline: this.pipeline,
        rig: this.rig,
        input: new InputTracker(canvas),
        stats: this.stats,
        timer,
        overlay: this.overlay,
        settings: () => this.settings,
        onResize: () => this.resetStats(),
        onFailure: (e) => {
          if (isWebGpuMethod(this.settings.method)) this.fallBackToWebGl(`Rendering with ${this.settings.method} failed: ${e.message}`);
          else notices.showError(`Rendering with ${this.settings.method} failed: ${e.message}`);
        },
        webgpu: webgpu.view,
      },
      () => (document.title = 'octosort: ready'),
    );
    // Every resource rebuilds itself on restore (GlContext); the demo's own state is plain JS
    // and needs nothing but a pause and fresh averages.
    ctx.onLost(() => {
      this.stats.forgetPendingGpu();
      notices.showMessage('The WebGL context was lost; rendering is paused until the browser restores it\u2026');
    });
    ctx.onRestored(() => {
      notices.hideMessage();
      this.stats.gpuAvailable = timer.available;
      this.resetStats();
    });
    webgpu.view?.ctx.onLost((loss) => {
      webgpu.view?.drop();
      if (isWebGpuMethod(this.settings.method)) this.fallBackToWebGl(`The WebGPU device was lost (${loss.reason}): ${loss.message || 'no message'}`);
    });
    writeSettingsToUrl(this.settings);
    // scope=scene builds its tree in octosort/worker; the frames go on meanwhile, so its
    // progress is polled rather than waited for.
    setInterval(() => this.showSceneBuild(), 200);
  }

  private sceneBuildShown: SceneBuildStatus | null = null;

  /** The scope=scene tree's build as a progress bar, and its failure as an error (the method draws scope=object then). */
  private showSceneBuild(): void {
    const m = this.pipeline.method;
    const s = m instanceof SceneOctosortMethod ? m.buildStatus : null;
    const was = this.sceneBuildShown;
    if (s === was) return;
    this.sceneBuildShown = s;
    if (s?.state === 'building') {
      const stage = s.stage ? `: ${s.stage}` : '';
      this.notices.showProgress(`Building the scene tree of ${s.triangles.toLocaleString('en-US')} triangles in a worker${stage} (drawing per-object octosort meanwhile)\u2026`, s.stage ? s.fraction : null);
    } else if (was?.state === 'building' && this.loads === 0) {
      this.notices.hideProgress();
    }
    if (s?.state === 'failed' && was?.state !== 'failed') this.notices.showError(`octosort:scope=scene could not build the scene tree: ${s.message}. Drawing per-object octosort (scope=object) instead.`);
  }

  /**
   * WebGPU failed or went away: say so and show the WebGL2 twin of the method (the WebGPU
   * entries stay: choosing one again restores the device and rebuilds from the CPU scene).
   */
  private fallBackToWebGl(why: string): void {
    const twin = webGlTwin(this.settings.method);
    this.change('method', twin);
    this.notices.showError(`${why}. Showing WebGL2 ${twin} instead.`);
    this.loop.resume();
  }

  /** The WebGPU view, for the test hook (null without WebGPU). */
  get webGpuView(): WebGpuView | null {
    return this.webgpu.view;
  }

  async start(): Promise<void> {
    this.loop.start();
    await this.selectScene(this.settings.scene);
  }

  /** The compare view's error line, or null while it is off. */
  get compareFigure(): string | null {
    return this.settings.compare ? this.overlay.figureText : null;
  }

  /** Which orders each shown model arrived with, built in the loading worker or read from a baked file, and whether they are repaired (for tests). */
  prebuiltOrders(): Array<{ name: string; fixed: boolean; outside: boolean; repaired: boolean }> {
    return (this.pipeline.scene?.scene.objects ?? []).map((o) => ({
      name: o.name, fixed: !!(o.model.fixedOrders ?? o.model.orderRanks), outside: !!(o.model.outsideOrders ?? o.model.outsideRanks),
      repaired: !!(o.model.fixedOrders ?? o.model.orderRanks)?.repaired,
    }));
  }

  /**
   * Per shown object: whether its model carries its split's pieces (PreparedModel.pieces) and
   * whether the method draws it from them, raster-neutrally (octosort only, WebGL2's or,
   * while a WebGPU method is shown, WebGPU's; tests).
   */
  rasterNeutral(): Array<{ name: string; pieces: boolean; drawnAsPieces: boolean }> {
    if (isWebGpuMethod(this.settings.method) && this.webgpu.view) return this.webgpu.view.rasterNeutral();
    const method = this.pipeline.method;
    return (this.pipeline.scene?.objects ?? []).map((o) => ({
      name: o.mesh.model.name,
      pieces: piecesOf(o.mesh.model) !== null,
      drawnAsPieces: method instanceof OctosortMethod && method.drawsPieces(o.mesh),
    }));
  }

  /** The budget's estimate for the scene and methods shown, beside the bytes they hold (tests). */
  gpuEstimate(): { estimate: number; held: number } | null {
    const e = this.pipeline.estimate();
    return e ? { estimate: e.total, held: this.pipeline.meshAndMethodBytes } : null;
  }

  /** GPU bytes held by every live resource of the context (scene, methods, compare targets, timers). */
  get gpuBytes(): number {
    return this.ctx.bytesHeld();
  }

  get loading(): boolean {
    return this.loads > 0;
  }

  /** A change from the menu or the test hook; false refuses it (the menu snaps back). */
  change<K extends SettingKey>(key: K, value: Settings[K]): boolean {
    if (key === 'method' && !this.switchMethod(value as string)) return false;
    if (key === 'scene' || key === 'prepare') {
      const scene = key === 'scene' ? (value as string) : this.settings.scene;
      void this.selectScene(scene, key === 'prepare' ? (value as SplitMode) : this.settings.prepare);
      return true; // the settings follow once the scene is showing
    }
    if (key === 'camera') this.rig.setMode(value as Settings['camera']);
    if (key === 'compare' && value && isWebGpuMethod(this.settings.method)) {
      this.notices.showError('The compare view runs on WebGL2: choose a WebGL2 method to compare with the ground truth');
      return false;
    }
    if (key === 'compare' && value && !this.startCompare()) return false;
    if (key === 'compare' && !value) {
      this.overlay.hide();
      this.loop.releaseCompare();
      this.pipeline.releaseGroundTruth();
    }
    if (key === 'heatmap' && !value) this.overlay.setHeatmap(null);
    this.settings[key] = value;
    this.commit(key);
    this.menu.set(key, value);
    return true;
  }

  private commit(key: SettingKey): void {
    writeSettingsToUrl(this.settings);
    if (affectsPerformance(key)) this.resetStats();
    this.loop.resume();
  }

  private startCompare(): boolean {
    try {
      this.pipeline.groundTruth();
      return true;
    } catch (e) {
      this.notices.showError(`The compare view needs the ground truth method: ${(e as Error).message}`);
      return false;
    }
  }

  private resetStats(): void {
    this.stats.reset(performance.now());
  }

  private switchMethod(id: string): boolean {
    const listed = listedMethod(id, this.methods.map((m) => m.id));
    const choice = this.methods.find((m) => m.id === listed);
    if (!choice || choice.reason) {
      this.notices.showError(`Method ${id} is not available in this browser: ${choice?.reason ?? 'unknown method'}`);
      return false;
    }
    if (isWebGpuMethod(id)) {
      if (this.settings.compare) {
        this.notices.showError('The compare view runs on WebGL2: turn it off to show a WebGPU method');
        return false;
      }
      try {
        this.webgpu.view!.setMethod(id);
      } catch (e) {
        this.notices.showError(`Could not switch to ${id}: ${(e as Error).message}`);
        return false;
      }
      return true;
    }
    try {
      this.pipeline.setMethod(id);
    } catch (e) {
      this.notices.showError(`Could not switch to ${id}: ${(e as Error).message}`);
      return false;
    }
    return true;
  }

  /**
   * Loads and shows a scene with a preprocessing; while it loads, the previous one keeps
   * rendering. A later request supersedes an earlier one still loading.
   */
  async selectScene(name: string, prepare: SplitMode = this.settings.prepare): Promise<boolean> {
    const request = ++this.sceneRequest;
    this.loads++;
    const what = prepare === 'none' ? name : `${name} (${SPLIT_LABELS[prepare]})`;
    this.notices.showProgress(`Loading ${what}\u2026`, null);
    try {
      const scene = await this.library.load(name, prepare, (p) => this.notices.showProgress(progressLabel(what, p), p.fraction));
      if (request !== this.sceneRequest) return false;
      this.notices.showProgress(`Preparing ${what} for ${this.settings.method}\u2026`, null);
      await nextPaint(); // uploading and the method's own preprocessing run on this thread
      if (request !== this.sceneRequest) return false;
      this.pipeline.setScene(scene);
      // A new scene is framed afresh; the same one with another preprocessing keeps the view.
      if (this.shownScene !== name) this.rig.frameScene(scene.radius);
      this.shownScene = name;
      this.settings.scene = name;
      this.settings.prepare = prepare;
      this.commit('scene');
      this.menu.set('scene', name);
      this.menu.set('prepare', prepare);
      return true;
    } catch (e) {
      this.notices.showError(`Could not show ${what}: ${(e as Error).message}`);
      this.menu.set('scene', this.settings.scene);
      this.menu.set('prepare', this.settings.prepare);
      return false;
    } finally {
      this.loads--;
      if (this.loads === 0) this.notices.hideProgress();
    }
  }

  /** User files, one after another; each good one becomes a scene, the last one is shown. */
  async loadFiles(files: readonly File[]): Promise<void> {
    for (const file of files) {
      this.loads++;
      try {
        const said: string[] = [];
        this.notices.hideNotices();
        const name = await this.library.addFile(file, this.settings.prepare, (p) => this.notices.showProgress(progressLabel(file.name, p), p.fraction), (m) => said.push(m));
        this.menu.setScenes(this.library.names());
        this.notices.hideError();
        this.notices.showNotices(said);
        await this.selectScene(name);
      } catch (e) {
        this.notices.showError((e as Error).message);
      } finally {
        this.loads--;
        if (this.loads === 0) this.notices.hideProgress();
      }
    }
  }
}

function progressLabel(what: string, p: LoadProgress): string {
  const verb = p.stage === 'read' ? 'Reading' : p.stage === 'parse' ? 'Parsing' : p.stage === 'orders' ? 'Building the 8 orders of' : 'Preprocessing';
  return `${verb} ${what}\u2026`;
}

/** Resolves after the browser has painted once (so a progress label is on screen). */
function nextPaint(): Promise<void> {
  return new Promise((r) => requestAnimationFrame(() => setTimeout(r, 0)));
}

/**
 * The GPU memory budget (?gpuBudget=MB, decimal megabytes; default 2 GB): a scene or method
 * that would need more is refused with what it needs instead of exhausting the device.
 */
function gpuBudgetFromUrl(notices: Notices): number {
  const text = new URLSearchParams(location.search).get('gpuBudget');
  if (text === null) return DEFAULT_GPU_BUDGET_BYTES;
  const mb = Number(text);
  if (Number.isFinite(mb) && mb > 0) return mb * 1e6;
  notices.showError(`gpuBudget=${text} is not a positive number of MB; using ${DEFAULT_GPU_BUDGET_BYTES / 1e6} MB`);
  return DEFAULT_GPU_BUDGET_BYTES;
}
