// A raw WebGL2 app that draws its own mesh with its own shader, exactly ordered by octosort.
// It imports only the published entry points (octosort, octosort/webgl, octosort/io,
// octosort/worker through orders-worker.ts).
import { OctosortWorker } from 'octosort';
import { loadModelFile } from 'octosort/io';
import { OctosortDrawer, octosortFeatures } from 'octosort/webgl';
import { mat4 } from 'gl-matrix';
import { OrbitCamera } from './camera';
import { FRAGMENT_SHADER, linkProgram, vertexShader } from './shaders';

const canvas = document.querySelector('canvas')!;
const status = document.querySelector('#status')!;
const params = new URLSearchParams(location.search);
const alpha = Number(params.get('alpha') ?? 0.5);
const modelUrl = params.get('model') ?? new URL('./teapot.obj', import.meta.url).href;

async function start(): Promise<void> {
  const gl = canvas.getContext('webgl2', { antialias: false, alpha: false });
  if (!gl) throw new Error('WebGL2 is not available in this browser');

  // 1. The app's shaders, with octosort's chunks (the prelude enables the extensions it uses).
  const program = linkProgram(gl, vertexShader(octosortFeatures(gl).vertexPrelude), FRAGMENT_SHADER);

  // 2. Load a mesh (any OBJ, STL, PLY, glTF or GLB) and build its orders off the main thread.
  const file = (params.get('model') ?? 'teapot.obj').split('/').pop()!;
  const model = await loadModelFile(file, await (await fetch(modelUrl)).arrayBuffer());
  const worker = new OctosortWorker(new Worker(new URL('./orders-worker.ts', import.meta.url), { type: 'module' }));
  const built = await worker.build(model.mesh, { onProgress: (stage, f) => (status.textContent = `${stage} ${Math.round(f * 100)}%`) });

  // 3. Upload the mesh as the app always would; octosort brings its own index buffer.
  const vao = gl.createVertexArray();
  gl.bindVertexArray(vao);
  gl.bindBuffer(gl.ARRAY_BUFFER, gl.createBuffer());
  gl.bufferData(gl.ARRAY_BUFFER, built.positions, gl.STATIC_DRAW);
  gl.enableVertexAttribArray(0);
  gl.vertexAttribPointer(0, 3, gl.FLOAT, false, 0, 0);
  gl.bindVertexArray(null);
  const drawer = new OctosortDrawer(gl, built.orders);

  // 4. Each frame: premultiplied "over" blending, no depth test, the app's program and
  //    vertex array bound, then one call plans and draws.
  const camera = new OrbitCamera(canvas, () => requestAnimationFrame(draw));
  const modelMatrix = mat4.create();
  const modelView = mat4.create();
  function draw(): void {
    camera.update(canvas.width / canvas.height);
    gl!.viewport(0, 0, canvas.width, canvas.height);
    gl!.clearColor(0, 0, 0, 1);
    gl!.clear(gl!.COLOR_BUFFER_BIT);
    gl!.enable(gl!.BLEND);
    gl!.blendFunc(gl!.ONE, gl!.ONE_MINUS_SRC_ALPHA);
    gl!.useProgram(program);
    gl!.bindVertexArray(vao);
    gl!.uniformMatrix4fv(gl!.getUniformLocation(program, 'uModelView'), false, mat4.multiply(modelView, camera.view, modelMatrix));
    gl!.uniformMatrix4fv(gl!.getUniformLocation(program, 'uProjection'), false, camera.projection);
    gl!.uniform1f(gl!.getUniformLocation(program, 'uAlpha'), alpha);
    const plan = drawer.planAndDraw({ modelMatrix, viewMatrix: camera.view, projectionMatrix: camera.projection, viewport: [0, 0, canvas.width, canvas.height] });
    status.textContent = `${model.name}: ${built.orders.triangleCount} triangles, ${plan.passes.passes.length} pass(es), ${plan.clipped ? 'clipped' : 'one plain draw'}`;
  }
  draw();
  // For tests and the console: redraw and read in the same task, while the frame is still there.
  Object.assign(window, { octosortExample: { gl, draw } });
  document.title = 'octosort webgl example: ready';
}

start().catch((error: unknown) => {
  status.textContent = `error: ${error instanceof Error ? error.message : String(error)}`;
  document.title = 'octosort webgl example: error';
});
