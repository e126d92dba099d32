// Headless render endpoint: the CLI (`octosort render`, `quality`) and the browser tests
// drive this page through `window.octosort`. One context, one canvas resized per request;
// scenes and methods are built once and reused across requests.
import { flipRows } from '../src/core/image';
import type { PreparedModel } from '../src/core/prepared-model';
import { cameraForView } from '../src/core/view';
import { GlContext } from '../src/gl/context';
import { GpuScene } from '../src/methods/gpu-scene';
import { piecesOf } from '../src/methods/piece-mesh';
import { availability, createMethod } from '../src/methods/registry';
import '../src/methods/all';
import { renderScene } from '../src/methods/render-scene';
import type { TransparencyMethod } from '../src/methods/types';
import { BACKGROUNDS, type ObjectInfo, type OctosortPageApi, type RenderRequest, type RenderResult, type SceneDescription, type SceneRequest } from './render-api';
import { base64ToBytes, bytesToBase64 } from './base64';
import { lastInlineScene } from './inline-scene';

const canvas = document.createElement('canvas');
canvas.width = 1;
canvas.height = 1;
document.body.appendChild(canvas);
const ctx = new GlContext(canvas, { preserveDrawingBuffer: true });

const scenes = new Map<string, Promise<GpuScene>>();
const methods = new Map<string, TransparencyMethod>();

function gpuScene(req: SceneRequest): Promise<GpuScene> {
  if (req.inline) return Promise.resolve(new GpuScene(ctx, lastInlineScene(req.inline)));
  const key = `${req.file ? `file:${req.file.name}:${req.file.base64.length}` : req.scene}|${req.prepare ?? 'none'}|${req.riskOutsideOrders ?? ''}`;
  let s = scenes.get(key);
  if (!s) {
    const file = req.file ? { name: req.file.name, data: base64ToBytes(req.file.base64).buffer as ArrayBuffer } : undefined;
    // Loaded on first use: the loaders (and the Draco decoder) stay out of the page's
    // start-up for callers that only render inline geometry.
    s = import('../src/io/scenes')
      .then(({ loadScene }) => loadScene(req.scene, file, { prepare: req.prepare, riskOutsideOrders: req.riskOutsideOrders }))
      .then((scene) => new GpuScene(ctx, scene));
    scenes.set(key, s);
    s.catch(() => scenes.delete(key));
  }
  return s;
}

function method(req: RenderRequest): TransparencyMethod {
  const key = `${req.method}:${JSON.stringify(req.methodOptions ?? {})}`;
  let m = methods.get(key);
  if (!m) {
    m = createMethod(req.method, ctx, req.methodOptions);
    methods.set(key, m);
  }
  return m;
}

async function render(req: RenderRequest): Promise<RenderResult> {
  const gs = await gpuScene(req);
  const m = method(req);
  gs.prepare(m);
  if (canvas.width !== req.width || canvas.height !== req.height) {
    canvas.width = req.width;
    canvas.height = req.height;
  }
  m.resize(req.width, req.height);
  const cam = cameraForView(req.view, gs.scene.radius, req.width / req.height);
  const background = BACKGROUNDS[req.background];
  const frame = { view: cam.view, projection: cam.projection, eye: cam.eye, alpha: req.alpha, shading: req.shading, background };
  const gl = ctx.gl;
  const counters = renderScene(ctx, m, frame, gs.objects, { framebuffer: null, width: req.width, height: req.height }, { load: req.load });
  const pixels = new Uint8Array(req.width * req.height * 4);
  gl.bindFramebuffer(gl.FRAMEBUFFER, null);
  gl.readPixels(0, 0, req.width, req.height, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
  ctx.checkError(`render ${req.method}`);
  flipRows(pixels, req.width, req.height);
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
        indexType: o.mesh.indexType === gl.UNSIGNED_SHORT ? 'uint16' : 'uint32',
        orders: o.mesh.model.fixedOrders ? 'baked' : 'built',
        pieces: piecesOf(o.mesh.model) !== null,
        ...splitInfo(o.mesh.model as PreparedModel, req.prepare),
      })),
      counters,
      renderer: ctx.caps.renderer,
      methodBytes: 0,
    },
  };
  // Inline scenes are one-offs: free them now rather than caching them, and what every
  // cached method made for their meshes (else each inline request would leak its buffers).
  if (req.inline) disposeInline(gs);
  result.info.methodBytes = m.byteLength;
  return result;
}

function splitInfo(model: PreparedModel, mode: RenderRequest['prepare']): Pick<ObjectInfo, 'split'> {
  const r = model.split;
  if (!r || !mode) return {};
  return {
    split: {
      mode,
      trianglesIn: r.trianglesIn,
      trianglesOut: r.trianglesOut,
      ms: r.ms,
      intersectingPairs: r.intersectingPairs,
      coplanarPairs: r.coplanarPairs,
      longSplit: r.longSplit,
    },
  };
}

function loseAndRestoreContext(): Promise<void> {
  const ext = ctx.ext.loseContext;
  if (!ext) return Promise.reject(new Error('WEBGL_lose_context is not available'));
  return new Promise((resolve) => {
    canvas.addEventListener('webglcontextlost', () => setTimeout(() => ext.restoreContext(), 10), { once: true });
    // The context's own restore listener runs first (it was added first), so by the time
    // this one fires every resource has been rebuilt.
    canvas.addEventListener('webglcontextrestored', () => resolve(), { once: true });
    ext.loseContext();
  });
}

function disposeInline(gs: GpuScene): void {
  for (const m of methods.values()) gs.release(m);
  gs.dispose();
}

async function describeScene(req: SceneRequest): Promise<SceneDescription> {
  const gs = await gpuScene(req);
  const d = {
    name: gs.scene.name,
    radius: gs.scene.radius,
    triangles: gs.triangleCount,
    objects: gs.objects.map((o) => ({ name: o.name, modelMatrix: Array.from(o.modelMatrix), triangles: o.mesh.triangleCount })),
  };
  if (req.inline) disposeInline(gs);
  return d;
}

const api: OctosortPageApi = {
  render,
  describeScene,
  capabilities: () => ({ ...ctx.caps }),
  methods: () => availability(ctx.caps),
  loseAndRestoreContext,
};
(window as unknown as { octosort: OctosortPageApi }).octosort = api;
document.title = 'octosort render: ready';
