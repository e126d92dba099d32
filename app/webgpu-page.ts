// Headless WebGPU render endpoint (webgpu.html), the twin of render-page.ts: tests and the
// CLI drive it through `window.octosortWebGpu` with the same RenderRequest. Rendering goes to
// an offscreen RGBA8 texture (no canvas), read back rows top to bottom. Scenes (CPU) are
// cached across requests; everything on the device is cached per device and dropped on a
// loss or restart, then rebuilt from the CPU scene.
import type { Scene } from '../src/core/scene';
import { cameraForView } from '../src/core/view';
import { WebGpuContext, webGpuUnavailableReason, type OptionalFeature } from '../src/webgpu/device';
import { createWebGpuMethod, WEBGPU_METHODS } from '../src/webgpu/registry';
import { createTarget, readTarget, renderWebGpuScene } from '../src/webgpu/render-scene';
import { WebGpuScene } from '../src/webgpu/scene';
import type { WebGpuMethod } from '../src/webgpu/types';
import { radixCheck } from './webgpu-radix-check';
import { base64ToBytes, bytesToBase64 } from './base64';
import { lastInlineScene } from './inline-scene';
import { BACKGROUNDS, type RenderRequest, type RenderResult, type SceneRequest } from './render-api';
import type { OctosortWebGpuApi, WebGpuStatus } from './webgpu-api';

let ctx: WebGpuContext | null = null;
let unavailable: string | null = webGpuUnavailableReason();
const cpuScenes = new Map<string, Promise<Scene>>();
let gpuScenes = new Map<string, WebGpuScene>();
let methods = new Map<string, WebGpuMethod>();
let target: ReturnType<typeof createTarget> | null = null;

async function context(): Promise<WebGpuContext> {
  if (!ctx) {
    if (unavailable) throw new Error(unavailable);
    ctx = await WebGpuContext.create();
  }
  if (ctx.lost) {
    dropDeviceResources();
    await ctx.restore();
  }
  return ctx;
}

/** Everything made on the device; after a loss it is gone with the device. */
function dropDeviceResources(): void {
  for (const m of methods.values()) m.destroy();
  for (const s of gpuScenes.values()) s.destroy();
  target?.destroy();
  methods = new Map();
  gpuScenes = new Map();
  target = null;
}

function sceneKey(req: SceneRequest): string {
  return `${req.file ? `file:${req.file.name}:${req.file.base64.length}` : req.scene}|${req.prepare ?? 'none'}`;
}

function cpuScene(req: SceneRequest): Promise<Scene> {
  if (req.inline) return Promise.resolve(lastInlineScene(req.inline));
  const key = sceneKey(req);
  let s = cpuScenes.get(key);
  if (!s) {
    const file = req.file ? { name: req.file.name, data: base64ToBytes(req.file.base64).buffer as ArrayBuffer } : undefined;
    s = import('../src/io/scenes').then(({ loadScene }) => loadScene(req.scene, file, { prepare: req.prepare }));
    cpuScenes.set(key, s);
    s.catch(() => cpuScenes.delete(key));
  }
  return s;
}

/** Everything a request renders with, made (and cached) on the current device. */
async function setup(req: RenderRequest) {
  const c = await context();
  const device = c.device;
  const scene = await cpuScene(req);
  const key = req.inline ? '' : sceneKey(req);
  // An inline scene is a one-off, freed after its request (render); a named one is cached.
  let cached = req.inline ? undefined : gpuScenes.get(key);
  if (!cached) {
    cached = new WebGpuScene(device, scene);
    if (!req.inline) gpuScenes.set(key, cached);
  }
  const gs = cached;
  const methodKey = `${req.method}:${JSON.stringify(req.methodOptions ?? {})}`;
  let m = methods.get(methodKey);
  if (!m) {
    m = await c.scoped(`create ${req.method}`, () => createWebGpuMethod(req.method, c, req.methodOptions));
    methods.set(methodKey, m);
  }
  const method = m;
  if (!target || target.width !== req.width || target.height !== req.height) {
    target?.destroy();
    target = createTarget(device, req.width, req.height);
  }
  const t = target;
  const cam = cameraForView(req.view, scene.radius, req.width / req.height);
  const background = BACKGROUNDS[req.background];
  const frame = { view: cam.view, projection: cam.projection, eye: cam.eye, alpha: req.alpha, shading: req.shading, background };
  gs.prepare(method);
  return { c, device, method, gs, t, cam, frame, background };
}

async function render(req: RenderRequest): Promise<RenderResult> {
  const { c, device, method, gs, t, cam, frame, background } = await setup(req);
  const counters = await c.scoped(`render ${req.method}`, () => renderWebGpuScene(device, method, frame, gs.objects, t, { load: req.load }));
  const pixels = await readTarget(device, t);
  const result: RenderResult = {
    pixels: bytesToBase64(pixels),
    info: {
      method: req.method,
      size: [req.width, req.height],
      alpha: req.alpha,
      background,
      backgroundName: req.background,
      shading: req.shading,
      view: req.view,
      eye: [...cam.eye] as [number, number, number],
      viewMatrix: Array.from(cam.view),
      projectionMatrix: Array.from(cam.projection),
      objects: gs.objects.map((o) => ({
        name: o.name,
        source: o.mesh.model.source,
        normalisation: { offset: [...o.mesh.model.normalisation.offset] as [number, number, number], scale: o.mesh.model.normalisation.scale },
        modelMatrix: Array.from(o.modelMatrix),
        triangles: o.mesh.triangleCount,
        vertices: o.mesh.vertexCount,
        indexType: 'uint32',
        orders: o.mesh.model.fixedOrders ? 'baked' : 'built',
      })),
      counters,
      renderer: `WebGPU ${c.caps.adapter}`,
      methodBytes: method.byteLength,
    },
  };
  if (req.inline) disposeInline(gs);
  return result;
}

/** Frees a one-off inline scene and what every cached method made for its meshes. */
function disposeInline(gs: WebGpuScene): void {
  for (const m of methods.values()) gs.release(m);
  gs.destroy();
}

function status(): WebGpuStatus {
  return {
    unavailable,
    caps: ctx ? { ...ctx.caps } : null,
    fallbacks: ctx ? [...ctx.fallbacks] : [],
    errors: ctx ? [...ctx.errors] : [],
    losses: ctx ? [...ctx.losses] : [],
    methods: WEBGPU_METHODS.map((m) => m.id),
  };
}

async function restart(options: { disable?: OptionalFeature[] }): Promise<WebGpuStatus> {
  dropDeviceResources();
  ctx?.destroy();
  ctx = null;
  unavailable = webGpuUnavailableReason();
  if (!unavailable) ctx = await WebGpuContext.create({ disable: options.disable });
  return status();
}

async function destroyDevice(): Promise<WebGpuStatus> {
  const c = await context();
  const lost = new Promise<void>((resolve) => c.onLost(() => resolve()));
  c.destroy();
  await lost;
  return status();
}

const api: OctosortWebGpuApi = {
  status,
  restart,
  render,
  destroyDevice,
  radixCheck: async (req) => radixCheck(await context(), req),
};
(window as unknown as { octosortWebGpu: OctosortWebGpuApi }).octosortWebGpu = api;
// Start the device now, so `status` reports the adapter; a failure is reported, not thrown.
context()
  .catch((e) => {
    unavailable = e instanceof Error ? e.message : String(e);
  })
  .finally(() => {
    document.title = 'octosort webgpu: ready';
  });
