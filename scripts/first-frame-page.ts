// The page side of scripts/measure-first-frame.ts: from file bytes to the first frame drawn
// with octosort's exact orders, through the published API only (octosort/io's loadModelFile,
// octosort's prepareOrders, octosort/webgl's OctosortDrawer), on the page's thread, as an
// app that does not use a worker would. The camera and the default scene's layout come from
// the project's core (the benchmark's first test-path frame), the shaders from the WebGL
// example. Served by Vite and imported by the driver with page.evaluate(import(...)).
import { allOutsideOrdersFit, indexBytesFor, prepareOrders, type MeshOrders, type SplitMode } from 'octosort';
import { loadModelFile, type Model } from 'octosort/io';
import { OctosortDrawer, octosortFeatures } from 'octosort/webgl';
import { mat4 } from 'gl-matrix';
import { orbitCamera, testPathOrbit } from '../src/core/camera';
import { defaultScene, MODEL_BOUNDING_RADIUS } from '../src/core/scenes/default-scene';
import { fitDistance } from '../src/core/view';
import { FRAGMENT_SHADER, linkProgram, vertexShader } from '../examples/webgl/shaders';

export interface FirstFrameJob {
  /** URLs of the files, fetched before the clock starts: 1 file, or 4 for the default scene (sphere, sponge, teapot, suzanne). */
  files: Array<{ name: string; url: string }>;
  /** What the unbaked path runs before its orders; a baked file is drawn as it is. */
  prepare: SplitMode;
  /** Whether the files are baked: their stored orders must be used (a fallback is reported). */
  baked: boolean;
  size: number;
}

export interface FirstFrameResult {
  /** Milliseconds, summed over the files; `total` from the first byte parsed to the frame read back. */
  ms: { parse: number; split: number; orders: number; upload: number; frame: number; total: number };
  triangles: number;
  /** Per file: where its orders came from ('fallback': a baked file whose orders were refused). */
  orders: Array<'baked' | 'built' | 'fallback'>;
  notices: string[];
  /** The frame, RGBA8, bottom row first, base64. */
  pixels: string;
}

interface Drawn {
  vao: WebGLVertexArrayObject;
  buffer: WebGLBuffer;
  drawer: OctosortDrawer;
  modelMatrix: mat4;
}

export async function measureFirstFrame(job: FirstFrameJob): Promise<FirstFrameResult> {
  const files = await Promise.all(job.files.map(async (f) => ({ name: f.name, bytes: await (await fetch(f.url)).arrayBuffer() })));
  // The app's side, ready before the file arrives: a context and its program.
  const canvas = document.createElement('canvas');
  canvas.width = canvas.height = job.size;
  const gl = canvas.getContext('webgl2', { antialias: false, alpha: false, preserveDrawingBuffer: true })!;
  const program = linkProgram(gl, vertexShader(octosortFeatures(gl).vertexPrelude), FRAGMENT_SHADER);
  const ms = { parse: 0, split: 0, orders: 0, upload: 0, frame: 0, total: 0 };
  const orders: FirstFrameResult['orders'] = [];
  const notices: string[] = [];
  const drawn: Drawn[] = [];
  const models: Model[] = [];
  let triangles = 0;

  const start = performance.now();
  for (const f of files) {
    let t = performance.now();
    const lap = () => { const n = performance.now(); const d = n - t; t = n; return d; };
    const model = await loadModelFile(f.name, f.bytes, { onNotice: (m) => notices.push(m) });
    ms.parse += lap();
    let positions = model.mesh.positions;
    let meshOrders: MeshOrders;
    const T = model.mesh.indices.length / 3;
    const V = positions.length / 3;
    if (model.fixedOrders) {
      // The outside orders as octosort/worker's 'auto' would have built them: same GPU data both ways.
      const outside = model.outsideOrders && allOutsideOrdersFit(T, indexBytesFor(V)) ? { outside: model.outsideOrders } : {};
      meshOrders = { vertexCount: V, triangleCount: T, bounds: model.mesh.bounds, orders: model.fixedOrders, ...outside };
      orders.push('baked');
    } else {
      let split = 0, built = 0;
      const r = prepareOrders(model.mesh, {
        prepare: job.baked ? 'none' : job.prepare,
        outside: 'auto',
        onProgress: (stage, fraction) => {
          const n = performance.now();
          if (stage === 'prepare' && fraction === 1) split = n - t;
          if (stage === 'orders' && fraction === 0) t = n;
          if (stage === 'orders' && fraction === 1) built = n - t;
        },
      });
      lap();
      ms.split += split;
      ms.orders += built;
      positions = r.positions;
      meshOrders = r.orders;
      orders.push(job.baked ? 'fallback' : 'built');
    }
    triangles += meshOrders.triangleCount;
    const vao = gl.createVertexArray()!;
    gl.bindVertexArray(vao);
    const buffer = gl.createBuffer()!;
    gl.bindBuffer(gl.ARRAY_BUFFER, buffer);
    gl.bufferData(gl.ARRAY_BUFFER, positions, gl.STATIC_DRAW);
    gl.enableVertexAttribArray(0);
    gl.vertexAttribPointer(0, 3, gl.FLOAT, false, 0, 0);
    gl.bindVertexArray(null);
    drawn.push({ vao, buffer, drawer: new OctosortDrawer(gl, meshOrders), modelMatrix: mat4.create() });
    models.push(model);
    ms.upload += lap();
  }

  const t = performance.now();
  let radius = MODEL_BOUNDING_RADIUS;
  if (models.length === 4) {
    const scene = defaultScene({ sphere: models[0], sponge: models[1], teapot: models[2], suzanne: models[3] });
    scene.objects.forEach((o, i) => mat4.copy(drawn[i].modelMatrix, o.modelMatrix));
    radius = scene.radius;
  }
  const cam = orbitCamera(testPathOrbit(0, fitDistance(radius)), 1, radius);
  gl.viewport(0, 0, job.size, job.size);
  gl.clearColor(0, 0, 0, 1);
  gl.clear(gl.COLOR_BUFFER_BIT);
  gl.enable(gl.BLEND);
  gl.blendFunc(gl.ONE, gl.ONE_MINUS_SRC_ALPHA);
  gl.useProgram(program);
  const modelView = mat4.create();
  for (const d of drawn) {
    gl.bindVertexArray(d.vao);
    gl.uniformMatrix4fv(gl.getUniformLocation(program, 'uModelView'), false, mat4.multiply(modelView, cam.view, d.modelMatrix));
    gl.uniformMatrix4fv(gl.getUniformLocation(program, 'uProjection'), false, cam.projection);
    gl.uniform1f(gl.getUniformLocation(program, 'uAlpha'), 0.5);
    d.drawer.planAndDraw({ modelMatrix: d.modelMatrix, viewMatrix: cam.view, projectionMatrix: cam.projection, viewport: [0, 0, job.size, job.size] });
  }
  // The read-back waits for the GPU: the frame is on screen-equivalent when it returns.
  const pixels = new Uint8Array(job.size * job.size * 4);
  gl.readPixels(0, 0, job.size, job.size, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
  const end = performance.now();
  ms.frame = end - t;
  ms.total = end - start;
  const error = gl.getError();
  if (error !== gl.NO_ERROR) throw new Error(`GL error 0x${error.toString(16)}`);

  for (const d of drawn) {
    d.drawer.dispose();
    gl.deleteBuffer(d.buffer);
    gl.deleteVertexArray(d.vao);
  }
  gl.getExtension('WEBGL_lose_context')?.loseContext();
  let binary = '';
  for (let i = 0; i < pixels.length; i += 0x8000) binary += String.fromCharCode(...pixels.subarray(i, i + 0x8000));
  return { ms, triangles, orders, notices, pixels: btoa(binary) };
}
