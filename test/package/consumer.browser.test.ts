// The package as a user gets it: `npm pack`, installed from the tarball into a fresh project
// outside this repository (offline, from the npm cache), then type-checked, imported in plain
// Node, and the WebGL2 example bundled from the installed package and rendered in Chromium,
// where its image must equal the project's own `octosort` render of the same mesh and view.
// A missing export, a leftover `?raw` import, a broken declaration or an undeclared
// dependency makes one of these fail.
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, readdirSync, statSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { build, preview, type PreviewServer } from 'vite';
import { launchChromium, type LaunchedBrowser } from '../../cli/chromium';
import { PROJECT_ROOT } from '../../cli/server';
import { compareImages } from '../../src/core/metrics';
import { flipRows } from '../../src/core/image';
import { decodePixels, useRenderPage } from '../support/browser';
import { consumerProject, copyIntoProject, packLibrary, typeCheck, type Packed } from '../support/package';

const libraryManifest = JSON.parse(readFileSync(resolve(PROJECT_ROOT, 'packages/octosort/package.json'), 'utf8')) as {
  version: string;
  dependencies: Record<string, string>;
  peerDependencies: Record<string, string>;
  exports: Record<string, unknown>;
};

let packed: Packed;
let project: string;

beforeAll(async () => {
  packed = await packLibrary(mkdtempSync(join(tmpdir(), 'octosort-pack-')));
  // The example's own dependencies, at the versions this repo tests with.
  project = consumerProject(packed, ['gl-matrix', '@gltf-transform/core', '@gltf-transform/extensions', 'three', '@types/three', '@webgpu/types']);
}, 240_000);

describe('the packed tarball', () => {
  it('holds only the built library, README, LICENSE and CHANGELOG; no file over 1 MB', () => {
    const paths = packed.files.map((f) => f.path);
    for (const p of paths) expect(p, p).toMatch(/^(dist\/.+\.(js|js\.map|d\.ts)|README\.md|LICENSE|CHANGELOG\.md|package\.json)$/);
    expect(paths.some((p) => /(^|\/)(test|tests|docs|app|bench|cli|examples|src)\//.test(p) && !p.startsWith('dist/'))).toBe(false);
    expect(paths.filter((p) => /results|\.png$|\.obj$|\.glb$/.test(p))).toEqual([]);
    for (const f of packed.files) expect(f.size, f.path).toBeLessThanOrEqual(1 << 20);
    for (const entry of ['dist/index.js', 'dist/webgl.js', 'dist/worker.js', 'dist/io.js', 'dist/three.js', 'dist/types/three/index.d.ts', 'dist/webgpu.js', 'dist/types/webgpu/index.d.ts', 'dist/types/index.d.ts', 'dist/types/webgl/index.d.ts', 'dist/types/io/index.d.ts', 'dist/types/worker/worker.d.ts', 'README.md', 'LICENSE', 'CHANGELOG.md']) {
      expect(paths, entry).toContain(entry);
    }
  });

  it('has no bundler-only import left (?raw, ?url) and imports only declared packages', () => {
    const dist = join(project, 'node_modules/octosort/dist');
    const declared = new Set([...Object.keys(libraryManifest.dependencies), ...Object.keys(libraryManifest.peerDependencies)]);
    const files = readdirSync(dist, { recursive: true, encoding: 'utf8' }).filter((f) => f.endsWith('.js'));
    expect(files.length).toBeGreaterThan(4);
    for (const f of files) {
      const code = readFileSync(join(dist, f), 'utf8');
      // esbuild writes each static import on a line of its own; dynamic ones are import("x").
      const statics = [...code.matchAll(/^\s*(?:import|export)\b[^;"']*?(?:\bfrom\s*)?["']([^"']+)["']/gm)].map((m) => m[1]);
      const dynamics = [...code.matchAll(/\bimport\(\s*["']([^"']+)["']\s*\)/g)].map((m) => m[1]);
      const specifiers = [...statics, ...dynamics];
      for (const s of specifiers) {
        expect(s, `${f} imports ${s}`).not.toMatch(/\?/);
        if (s.startsWith('.')) continue;
        const name = s.startsWith('@') ? s.split('/').slice(0, 2).join('/') : s.split('/')[0];
        expect(declared.has(name), `${f} imports undeclared package ${s}`).toBe(true);
      }
    }
  });

  it('keeps the core entry free of loaders, Draco and demo code (only what it imports, transitively)', () => {
    const dist = join(project, 'node_modules/octosort/dist');
    const closure = (file: string, seen = new Set<string>()): Set<string> => {
      if (seen.has(file)) return seen;
      seen.add(file);
      const code = readFileSync(file, 'utf8');
      for (const m of code.matchAll(/^\s*(?:import|export)\b[^;"']*?(?:\bfrom\s*)?["'](\.[^"']+)["']/gm)) closure(resolve(file, '..', m[1]), seen);
      return seen;
    };
    const core = [...closure(join(dist, 'index.js'))].map((f) => readFileSync(f, 'utf8')).join('\n');
    for (const marker of ['@gltf-transform', 'draco3d', 'ModelLoadError', 'lil-gui', 'BUILTIN_MODELS', 'getContext(', 'WebGL2RenderingContext', 'from "three"']) {
      expect(core.includes(marker), marker).toBe(false);
    }
    const webgl = [...closure(join(dist, 'webgl.js'))].map((f) => readFileSync(f, 'utf8')).join('\n');
    expect(webgl.includes('@gltf-transform')).toBe(false);
  });

  it('keeps the dependencies of a user\'s app to what the library needs at run time', () => {
    expect(Object.keys(libraryManifest.dependencies).sort()).toEqual(['gl-matrix', 'robust-predicates']);
    expect(Object.keys(libraryManifest.peerDependencies).sort()).toEqual(['@gltf-transform/core', '@gltf-transform/extensions', 'draco3d', 'meshoptimizer', 'three']);
    for (const tool of ['vite', 'playwright-core', 'pngjs', 'tsx', 'lil-gui', 'vitest', 'typescript']) {
      expect(statSafe(join(project, 'node_modules', tool)), `${tool} installed into the consumer`).toBe(false);
    }
    const rootManifest = JSON.parse(readFileSync(resolve(PROJECT_ROOT, 'package.json'), 'utf8')) as { version: string; devDependencies: Record<string, string> };
    // The repo runs the library from source with the same versions it declares.
    for (const [name, range] of Object.entries({ ...libraryManifest.dependencies, ...libraryManifest.peerDependencies })) {
      expect(rootManifest.devDependencies[name], name).toBe(range);
    }
    expect(rootManifest.version).toBe(libraryManifest.version);
  });
});

describe('the installed package', () => {
  it('type-checks a program that uses every entry point against the shipped declarations', () => {
    writeFileSync(join(project, 'tsconfig.json'), JSON.stringify({
      // skipLibCheck: three's own declarations take a minute to check on two cores. Ours are still
      // what every use below resolves against, and the @ts-expect-error lines prove they are
      // real types (an entry point whose types decayed to `any` leaves a directive unused: an error).
      compilerOptions: { target: 'ES2022', module: 'ESNext', moduleResolution: 'Bundler', strict: true, noEmit: true, lib: ['ES2022', 'DOM', 'DOM.Iterable'], types: [], skipLibCheck: true },
      include: ['uses-everything.ts'],
    }));
    writeFileSync(join(project, 'uses-everything.ts'), USES_EVERYTHING);
    expect(() => typeCheck(project)).not.toThrow();
  });

  it('runs in plain Node: builds the orders of a small mesh and loads an OBJ', () => {
    const out = execFileSync(process.execPath, ['--input-type=module', '-e', NODE_SCRIPT], { cwd: project, encoding: 'utf8' });
    const r = JSON.parse(out) as { version: string; triangles: number; indices: number; layout: number; rankForm: boolean; firstOfOrder7: number; firstOfOrder0: number; outside: number; objTriangles: number; webgl: string[]; three: string[]; webgpu: string[] };
    expect(r.version).toBe(libraryManifest.version);
    expect(r.triangles).toBe(2);
    expect(r.indices).toBe(8 * 3 * 2);
    // Rank tables by default; the index data of all 26 orders comes from orderIndexData.
    expect(r.rankForm).toBe(true);
    expect(r.layout).toBe(26 * 3 * 2);
    // Farthest first along s = (+,+,+): the triangle at z = 1 leads order 7, the one at z = 0 order 0.
    expect(r.firstOfOrder7).toBe(1);
    expect(r.firstOfOrder0).toBe(0);
    expect(r.outside).toBe(18 * 3 * 2);
    expect(r.objTriangles).toBe(2);
    expect(r.webgl).toEqual(expect.arrayContaining(['OctosortDrawer', 'octosortFeatures', 'OCTOSORT_VERTEX_CHUNK', 'OCTOSORT_FRAGMENT_CHUNK']));
    expect(r.three).toEqual(expect.arrayContaining(['octosort', 'OctosortMesh', 'OctosortThreeError']));
    expect(r.webgpu).toEqual(expect.arrayContaining(['WebGpuContext', 'createWebGpuMethod', 'renderWebGpuScene']));
  });
});

describe('examples/webgl bundled from the installed package', () => {
  const page = useRenderPage();
  let server: PreviewServer;
  let browser: LaunchedBrowser;

  beforeAll(async () => {
    const exampleDir = copyIntoProject(project, 'examples/webgl', 'example');
    await build({ root: exampleDir, configFile: false, logLevel: 'error', build: { outDir: join(exampleDir, 'dist'), emptyOutDir: true, target: 'es2022' }, worker: { format: 'es' } });
    server = await preview({ root: exampleDir, configFile: false, logLevel: 'error', build: { outDir: join(exampleDir, 'dist') }, preview: { port: 0, host: '127.0.0.1', strictPort: false } });
    browser = await launchChromium();
  }, 240_000);

  afterAll(async () => {
    await browser?.close();
    await new Promise<void>((done) => server?.httpServer.close(() => done()));
  });

  const teapot = readFileSync(resolve(PROJECT_ROOT, 'examples/webgl/teapot.obj'));
  const views = [
    { name: 'outside', view: { kind: 'orbit', yaw: 35, pitch: 20, distance: 2.6 } },
    { name: 'inside', view: { kind: 'look', eye: [0.1, 0.05, 0.2], target: [1, 0.3, -0.4] } },
  ] as const;

  for (const { name, view } of views) {
    it(`renders the project's own octosort image of the same mesh and view (${name})`, async () => {
      const width = 640, height = 480;
      const own = await page.session().render({
        method: 'octosort', scene: 'teapot.obj', file: { name: 'teapot.obj', base64: teapot.toString('base64') },
        view: view as never, width, height, alpha: 0.5, background: 'dark', shading: 'position',
      });
      expect(own.info.objects[0].modelMatrix).toEqual([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]);
      const address = server.httpServer.address();
      if (!address || typeof address === 'string') throw new Error('preview server has no address');
      const tab = await browser.browser.newPage();
      const errors: string[] = [];
      tab.on('pageerror', (e) => errors.push(String(e)));
      // The preview server has no favicon; every other failed load is an error.
      tab.on('console', (m) => m.type() === 'error' && !/favicon/.test(m.location().url) && errors.push(`${m.text()} ${m.location().url}`));
      const hash = `#view=${own.info.viewMatrix.join(',')}&projection=${own.info.projectionMatrix.join(',')}`;
      await tab.goto(`http://127.0.0.1:${address.port}/?alpha=0.5${hash}`);
      await tab.waitForFunction(() => /ready|error/.test(document.title), null, { timeout: 120_000 });
      expect(await tab.title(), await tab.textContent('#status') ?? '').toBe('octosort webgl example: ready');
      const pixels = await tab.evaluate(() => {
        const { gl, draw } = (window as unknown as { octosortExample: { gl: WebGL2RenderingContext; draw(): void } }).octosortExample;
        draw();
        const out = new Uint8Array(gl.drawingBufferWidth * gl.drawingBufferHeight * 4);
        gl.readPixels(0, 0, gl.drawingBufferWidth, gl.drawingBufferHeight, gl.RGBA, gl.UNSIGNED_BYTE, out);
        return { data: Array.from(out), error: gl.getError(), status: document.querySelector('#status')?.textContent ?? '' };
      });
      await tab.close();
      expect(errors).toEqual([]);
      expect(pixels.error).toBe(0);
      const example = { width, height, data: Uint8Array.from(pixels.data) };
      flipRows(example.data, width, height);
      const ours = { width, height, data: decodePixels(own.pixels) };
      let covered = 0;
      for (let i = 0; i < ours.data.length; i += 4) if (ours.data[i] || ours.data[i + 1] || ours.data[i + 2]) covered++;
      expect(covered).toBeGreaterThan(10_000);
      const e = compareImages(ours, example);
      // Within 1/255 on at least 99.9% of pixels: pctOver2 counts > 2/255, so count > 1/255 here.
      let over1 = 0;
      for (let i = 0; i < ours.data.length; i += 4) {
        const d = Math.max(Math.abs(ours.data[i] - example.data[i]), Math.abs(ours.data[i + 1] - example.data[i + 1]), Math.abs(ours.data[i + 2] - example.data[i + 2]));
        if (d > 1) over1++;
      }
      console.log(`${name}: example vs project octosort: ${over1} px over 1/255 of ${width * height} (${covered} covered), MAE ${e.mae.toFixed(4)}; ${pixels.status}`);
      expect(over1 / (width * height)).toBeLessThanOrEqual(0.001);
      if (name === 'inside') expect(pixels.status).toMatch(/clipped/);
    });
  }
});

function statSafe(p: string): boolean {
  try {
    statSync(p);
    return true;
  } catch {
    return false;
  }
}

/** Uses every entry point's main exports with their real types. */
const USES_EVERYTHING = `
import { buildMeshOrders, prepareOrders, planOctosort, ObjectView, OctosortWorker, renderReference, compareImages, ALL_CULLING, VERSION, type MeshOrders, type PreparedOrders } from 'octosort';
import { OctosortDrawer, octosortFeatures, OCTOSORT_VERTEX_CHUNK, OCTOSORT_FRAGMENT_CHUNK, OCTOSORT_UNIFORMS, type DrawView } from 'octosort/webgl';
import { loadModelFile, ModelLoadError, configureDraco, type Model } from 'octosort/io';
import 'octosort/worker';
import { octosort, OctosortMesh, OctosortThreeError } from 'octosort/three';
import { BufferAttribute, BufferGeometry, Mesh, MeshStandardMaterial } from 'three';
import { WebGpuContext, WebGpuError, createWebGpuMethod, createTarget } from 'octosort/webgpu';

const positions = new Float32Array([0, 0, 0, 1, 0, 0, 0, 1, 0]);
const indices = new Uint32Array([0, 1, 2]);
const orders: MeshOrders = buildMeshOrders({ positions, indices }, { outside: 'off' });
const prepared: PreparedOrders = prepareOrders({ positions, indices }, { prepare: 'all' });
const view = new ObjectView().update(new Float32Array(16), new Float32Array(16), new Float32Array(16));
const plan = planOctosort({ bounds: orders.bounds, cameraModel: view.cameraModel, mvp: view.mvp, orders: orders.orders, options: ALL_CULLING });
const count: number = plan.passes.length + prepared.orders.triangleCount + VERSION.length;
export async function app(gl: WebGL2RenderingContext, worker: Worker): Promise<number> {
  const built = await new OctosortWorker(worker).build({ positions, indices }, { prepare: 'none', onProgress: (stage, f) => console.log(stage, f) });
  const drawer = new OctosortDrawer(gl, built.orders, { clip: 'auto', multiDraw: 'auto' });
  const dv: DrawView = { modelMatrix: new Float32Array(16), viewMatrix: new Float32Array(16), projectionMatrix: new Float32Array(16), viewport: [0, 0, 1, 1] };
  const p = drawer.plan(dv);
  const calls: number = drawer.draw(p);
  const source: string = octosortFeatures(gl).vertexPrelude + OCTOSORT_VERTEX_CHUNK + OCTOSORT_FRAGMENT_CHUNK + OCTOSORT_UNIFORMS.windowToRay;
  configureDraco({ wasmUrl: '/draco_decoder.wasm' });
  let model: Model | null = null;
  try { model = await loadModelFile('a.obj', new Uint8Array(0)); } catch (e) { if (!(e instanceof ModelLoadError)) throw e; }
  const image = renderReference({ objects: [], view: new Float32Array(16), projection: new Float32Array(16), width: 1, height: 1, alpha: 1, background: [0, 0, 0] });
  return calls + source.length + count + (model ? 1 : 0) + compareImages(image, image).mae;
}
export function misuses(gl: WebGL2RenderingContext): void {
  // @ts-expect-error: positions must be a Float32Array
  buildMeshOrders({ positions: [0, 1, 2], indices });
  // @ts-expect-error: a drawer needs MeshOrders
  new OctosortDrawer(gl, 42);
  // @ts-expect-error: a file's bytes, not a number
  void loadModelFile('a.obj', 7);
  // @ts-expect-error: a three.js Mesh
  void octosort('mesh');
  // @ts-expect-error: a method id is a string
  void createWebGpuMethod(42, null);
}
export async function withWebGpu(): Promise<string> {
  try {
    const ctx = await WebGpuContext.create();
    const method = createWebGpuMethod('octosort', ctx);
    const target = createTarget(ctx.device, 4, 4);
    return method.id + target.width;
  } catch (e) {
    if (e instanceof WebGpuError) return e.message;
    throw e;
  }
}
export async function withThree(): Promise<boolean> {
  const geometry = new BufferGeometry().setAttribute('position', new BufferAttribute(positions, 3)).setIndex(new BufferAttribute(indices, 1));
  const mesh = new Mesh(geometry, new MeshStandardMaterial({ transparent: true, opacity: 0.5 }));
  try {
    const sorted: OctosortMesh = await octosort(mesh, { prepare: 'none', worker: false });
    sorted.dispose();
    return true;
  } catch (e) {
    return e instanceof OctosortThreeError;
  }
}
`;

/** Plain Node, ES modules, no bundler: the core, the loaders and the WebGL2 module's exports. */
const NODE_SCRIPT = `
import { buildMeshOrders, orderIndexData, VERSION } from 'octosort';
import { loadModelFile } from 'octosort/io';
import * as webgl from 'octosort/webgl';
import * as three from 'octosort/three';
import * as webgpu from 'octosort/webgpu';
// Two triangles facing +z, one at z = 0 and one at z = 1.
const positions = new Float32Array([0,0,0, 1,0,0, 0,1,0, 0,0,1, 1,0,1, 0,1,1]);
const indices = new Uint32Array([0,1,2, 3,4,5]);
const m = buildMeshOrders({ positions, indices }, { outside: 'all' });
const e = buildMeshOrders({ positions, indices }, { outside: 'all', indexData: 'expanded' });
const obj = await loadModelFile('two.obj', new TextEncoder().encode('v 0 0 0\\nv 1 0 0\\nv 0 1 0\\nv 0 0 1\\nf 1 2 3\\nf 1 3 4\\n'));
console.log(JSON.stringify({ version: VERSION, triangles: m.triangleCount, indices: e.orders.indices.length, layout: orderIndexData(m).length, rankForm: m.orders.indices === undefined && m.triangles === indices,
  firstOfOrder7: m.orders.triangleOrder[7][0], firstOfOrder0: m.orders.triangleOrder[0][0], outside: e.outside.indices.length,
  objTriangles: obj.mesh.indices.length / 3, webgl: Object.keys(webgl), three: Object.keys(three), webgpu: Object.keys(webgpu) }));
`;
