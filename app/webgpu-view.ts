// The demo's WebGPU renderer: a second canvas over the WebGL2 one, shown while a WebGPU method
// is chosen. It draws the same scene (the CPU Scene the WebGL2 pipeline shows, uploaded again
// to the WebGPU device), with the same camera and settings, through octosort/webgpu.
// Methods render into an offscreen target whose rows are bottom up (as WebGL2 holds them, so
// SwiftShader gives exactly WebGL2's pixels); a present pass flips it onto the canvas.
// Everything on the device is dropped on a loss and made again from the CPU scene after
// `restore()`; the demo decides what to show meanwhile (it falls back to WebGL2).
import type { FrameCounters } from '../src/core/counters';
import type { PreparedModel } from '../src/core/prepared-model';
import type { Scene } from '../src/core/scene';
import { piecesOf } from '../src/core/split/piece-stream';
import { parseMethodSpec, type MethodSpec } from '../src/methods/method-spec';
import type { WebGpuContext } from '../src/webgpu/device';
import { octosortOptions } from '../src/core/octosort-options';
import { sceneBuilder } from '../src/methods/octosort-scene';
import { WebGpuOctosortMethod } from '../src/webgpu/methods/octosort';
import { WebGpuSceneOctosortMethod } from '../src/webgpu/methods/octosort-scene';
import { DEFAULT_TARGET_FORMAT } from '../src/webgpu/pipelines';
import { createWebGpuMethod, WEBGPU_METHODS } from '../src/webgpu/registry';
import { createTarget, readTarget, renderWebGpuScene } from '../src/webgpu/render-scene';
import { WebGpuScene } from '../src/webgpu/scene';
import type { Frame, WebGpuMethod } from '../src/webgpu/types';
import type { MethodChoice } from './menu';
import presentWgsl from './shaders/webgpu-present.wgsl?raw';

/** Demo method ids of the WebGPU methods: `webgpu:` and a bench-style method spec. */
export const WEBGPU_PREFIX = 'webgpu:';

/** The WebGPU entries of the demo's menu, in menu order (octosort per object and per scene, gpusort per object and batched). */
export const WEBGPU_DEMO_METHODS = ['none', 'octosort', 'octosort:scope=scene', 'gpusort', 'gpusort:batch=on', 'abuffer'].map((s) => WEBGPU_PREFIX + s);

export function isWebGpuMethod(id: string): boolean {
  return id.startsWith(WEBGPU_PREFIX);
}

/** The WebGL2 method showing the same thing, for falling back when WebGPU goes away. */
export function webGlTwin(id: string): string {
  const spec = parseMethodSpec(id.slice(WEBGPU_PREFIX.length));
  if (spec.id === 'octosort' && spec.options.scope === 'scene') return 'octosort:scope=scene';
  return ({ none: 'none', octosort: 'octosort', gpusort: 'sort', abuffer: 'peel' } as Record<string, string>)[spec.id] ?? 'octosort';
}

/** Menu entries; `reason` (no navigator.gpu, no adapter) disables every one of them. */
export function webGpuChoices(reason: string | null): MethodChoice[] {
  return WEBGPU_DEMO_METHODS.map((id) => {
    const spec = parseMethodSpec(id.slice(WEBGPU_PREFIX.length));
    const d = WEBGPU_METHODS.find((m) => m.id === spec.id)!;
    const batched = spec.options.batch === true || spec.options.batch === 'on';
    const scene = spec.options.scope === 'scene';
    return {
      id,
      label: `WebGPU ${d.label}${batched ? ' (one batched sort)' : ''}${scene ? ' (scope=scene: the whole scene as one kd-tree, built on the first frame)' : ''}`,
      description: d.description,
      reason,
    };
  });
}

/**
 * The method for a menu spec. scope=scene builds its tree in the page's octosort/worker (as the
 * WebGL2 entry does): the page keeps running and the WebGPU canvas shows the last frame until
 * the tree arrives. Every other spec as the CLI makes it.
 */
function makeMethod(spec: MethodSpec, ctx: WebGpuContext): WebGpuMethod {
  if (spec.id === 'octosort' && spec.options.scope === 'scene') {
    const options = octosortOptions({ sceneBuild: 'worker', ...spec.options });
    return new WebGpuSceneOctosortMethod(ctx, options, DEFAULT_TARGET_FORMAT, sceneBuilder());
  }
  return createWebGpuMethod(spec.id, ctx, spec.options);
}

export class WebGpuView {
  private readonly context: GPUCanvasContext;
  private readonly format: GPUTextureFormat;
  private spec: MethodSpec | null = null;
  private method: WebGpuMethod | null = null;
  private cpuScene: Scene | null = null;
  private scene: WebGpuScene | null = null;
  private target: ReturnType<typeof createTarget> | null = null;
  private present: { pipeline: GPURenderPipeline; group: GPUBindGroup | null; device: GPUDevice } | null = null;
  /** A frame is on its way (methods are async: abuffer waits for its node counter). */
  busy = false;

  constructor(readonly ctx: WebGpuContext, readonly canvas: HTMLCanvasElement) {
    const context = canvas.getContext('webgpu');
    if (!context) throw new Error('WebGPU: the canvas gave no webgpu context');
    this.context = context;
    this.format = navigator.gpu.getPreferredCanvasFormat();
  }

  /** Checks the id and remembers it; the method is made on the next frame, on the live device. */
  setMethod(id: string): void {
    if (!isWebGpuMethod(id)) throw new Error(`'${id}' is not a WebGPU method`);
    const spec = parseMethodSpec(id.slice(WEBGPU_PREFIX.length));
    if (!WEBGPU_METHODS.some((m) => m.id === spec.id)) throw new Error(`unknown WebGPU method '${spec.id}'`);
    this.method?.destroy();
    this.method = null;
    this.spec = spec;
  }

  show(on: boolean): void {
    this.canvas.hidden = !on;
  }

  /**
   * Per object on the device: whether its model carries its split's pieces and whether the
   * method draws it from them, raster-neutrally (WebGPU octosort only; the demo's test hook).
   */
  rasterNeutral(): Array<{ name: string; pieces: boolean; drawnAsPieces: boolean }> {
    const method = this.method;
    return (this.scene?.objects ?? []).map((o) => ({
      name: o.mesh.model.name,
      pieces: piecesOf(o.mesh.model as PreparedModel) !== null,
      drawnAsPieces: method instanceof WebGpuOctosortMethod && method.drawsPieces(o.mesh),
    }));
  }

  /** GPU bytes of the method and the scene's meshes on the WebGPU device. */
  get byteLength(): number {
    return (this.method?.byteLength ?? 0) + (this.scene?.byteLength ?? 0);
  }

  /** Renders one frame of `scene` and presents it at the WebGL canvas's size. */
  async render(frame: Frame, scene: Scene, width: number, height: number, load: number): Promise<FrameCounters> {
    if (!this.spec) throw new Error('WebGPU: no method chosen');
    if (this.ctx.lost) {
      this.drop();
      await this.ctx.restore();
    }
    const ctx = this.ctx, device = ctx.device;
    if (!this.present || this.present.device !== device) {
      this.context.configure({ device, format: this.format, alphaMode: 'opaque' });
      const module = device.createShaderModule({ label: 'demo:present', code: presentWgsl });
      const pipeline = device.createRenderPipeline({
        label: 'demo:present',
        layout: 'auto',
        vertex: { module, entryPoint: 'vs_main' },
        fragment: { module, entryPoint: 'fs_main', targets: [{ format: this.format }] },
        primitive: { topology: 'triangle-list' },
      });
      this.present = { pipeline, group: null, device };
    }
    if (this.cpuScene !== scene || !this.scene) {
      this.scene?.destroy();
      this.scene = new WebGpuScene(device, scene);
      this.cpuScene = scene;
      this.method?.destroy();
      this.method = null;
    }
    if (!this.method) {
      const spec = this.spec;
      this.method = await ctx.scoped(`create WebGPU ${spec.label}`, () => makeMethod(spec, ctx));
      this.scene.prepare(this.method);
    }
    if (!this.target || this.target.width !== width || this.target.height !== height) {
      this.target?.destroy();
      this.target = createTarget(device, width, height);
      this.present.group = null;
    }
    if (this.canvas.width !== width || this.canvas.height !== height) {
      this.canvas.width = width;
      this.canvas.height = height;
    }
    const present = this.present;
    present.group ??= device.createBindGroup({ layout: present.pipeline.getBindGroupLayout(0), entries: [{ binding: 0, resource: this.target.view }] });
    const method = this.method, objects = this.scene.objects, target = this.target;
    try {
      return await this.frame(device, method, objects, target, frame, load);
    } catch (e) {
      // A loss fails the pending error scopes first ("Instance dropped"): name the cause.
      const loss = await Promise.race([device.lost, new Promise<null>((r) => setTimeout(() => r(null), 200))]);
      if (loss) throw new Error(`The WebGPU device was lost (${loss.reason}): ${loss.message || 'no message'}`);
      throw e;
    }
  }

  private frame(device: GPUDevice, method: WebGpuMethod, objects: WebGpuScene['objects'], target: NonNullable<WebGpuView['target']>, frame: Frame, load: number): Promise<FrameCounters> {
    const present = this.present!;
    return this.ctx.scoped(`render WebGPU ${this.spec!.label}`, async () => {
      const counters = await renderWebGpuScene(device, method, frame, objects, target, { load });
      const encoder = device.createCommandEncoder({ label: 'demo:present' });
      const pass = encoder.beginRenderPass({
        label: 'demo:present',
        colorAttachments: [{ view: this.context.getCurrentTexture().createView(), loadOp: 'clear', clearValue: { r: 0, g: 0, b: 0, a: 1 }, storeOp: 'store' }],
      });
      pass.setPipeline(present.pipeline);
      pass.setBindGroup(0, present.group);
      pass.draw(3);
      pass.end();
      device.queue.submit([encoder.finish()]);
      return counters;
    });
  }

  /** The last frame's pixels, rows top down (tests compare them with WebGL2's). */
  async pixels(): Promise<{ width: number; height: number; data: Uint8Array } | null> {
    if (!this.target || this.ctx.lost) return null;
    return { width: this.target.width, height: this.target.height, data: await readTarget(this.ctx.device, this.target) };
  }

  /** Forgets everything made on the device (after a loss it is gone with it). */
  drop(): void {
    this.method?.destroy();
    this.scene?.destroy();
    this.target?.destroy();
    this.method = null;
    this.scene = null;
    this.cpuScene = null;
    this.target = null;
    this.present = null;
  }
}
