import { mkdirSync, writeFileSync } from 'node:fs';
import { dirname, extname } from 'node:path';
import type { BackgroundName, RenderRequest } from '../app/render-api';
import { SPLIT_MODES } from '../src/core/prepared-model';
import { parseViewSpec } from '../src/core/view';
import { writePng } from '../src/io/png';
import { oneOf, parseAlpha, parseFlags, parseSize, UsageError } from './args';
import { HeadlessSession } from './headless';
import { parseMethodSpec, parseOptionValue } from '../src/methods/method-spec';
import { sceneFields } from './scene-arg';
import { checkMethodId } from './method-ids';

export const RENDER_USAGE = `octosort render [--method ID] [--scene default|NAME|FILE] [--view test:FRAME|orbit:YAW,PITCH,DIST]
                [--size WxH] [--alpha A] [--background dark|light] [--shading lit|position]
                [--load N] [--prepare none|long|intersections|all] [--option KEY=VALUE ...]
                [--backend webgl|webgpu] --out FILE.png
  Renders one frame headlessly and writes FILE.png plus FILE.json (matrices, objects, counters).
  --backend webgpu renders with the WebGPU methods (none, octosort, gpusort, abuffer).`;

export function methodOptions(values: string[]): Record<string, string | number | boolean> {
  const out: Record<string, string | number | boolean> = {};
  for (const kv of values) {
    const i = kv.indexOf('=');
    if (i <= 0) throw new UsageError(`--option '${kv}' is not KEY=VALUE`);
    out[kv.slice(0, i)] = parseOptionValue(kv.slice(i + 1));
  }
  return out;
}

export function renderRequestFromFlags(f: Record<string, unknown>): RenderRequest {
  const [width, height] = parseSize(String(f.size ?? '512x512'));
  // `--method octosort:scope=scene` as the benchmark takes it; --option adds to (and overrides) its options.
  const spec = parseMethodSpec(String(f.method ?? 'none'));
  return {
    method: spec.id,
    ...sceneFields(String(f.scene ?? 'default')),
    view: (() => {
      try {
        return parseViewSpec(String(f.view ?? 'test:0'));
      } catch (e) {
        throw new UsageError(`--view: ${(e as Error).message}`);
      }
    })(),
    width,
    height,
    alpha: parseAlpha(String(f.alpha ?? '0.5')),
    background: oneOf<BackgroundName>('background', String(f.background ?? 'dark'), ['dark', 'light']),
    shading: oneOf('shading', String(f.shading ?? 'lit'), ['lit', 'position'] as const),
    load: f.load === undefined ? 1 : Math.max(1, Number(f.load)),
    methodOptions: { ...spec.options, ...methodOptions((f.option as string[] | undefined) ?? []) },
    prepare: oneOf('prepare', String(f.prepare ?? spec.prepare ?? 'none'), SPLIT_MODES),
  };
}

/**
 * Every check the render command can make in Node (flags, method id, view, scene file, size),
 * so a bad argument fails in milliseconds with its one-line message, before a dev server and
 * Chromium start.
 */
export function parseRenderFlags(argv: string[]): { backend: 'webgl' | 'webgpu'; out: string; req: RenderRequest } {
  const f = parseFlags(argv, {
    method: { type: 'string' },
    scene: { type: 'string' },
    view: { type: 'string' },
    size: { type: 'string' },
    alpha: { type: 'string' },
    background: { type: 'string' },
    shading: { type: 'string' },
    load: { type: 'string' },
    option: { type: 'string', multiple: true },
    prepare: { type: 'string' },
    backend: { type: 'string' },
    out: { type: 'string' },
  });
  const backend = oneOf('backend', String(f.backend ?? 'webgl'), ['webgl', 'webgpu'] as const);
  if (!f.out) throw new UsageError('render needs --out FILE.png');
  const out = String(f.out);
  if (extname(out).toLowerCase() !== '.png') throw new UsageError(`--out ${out}: must end in .png`);
  const req = renderRequestFromFlags(f);
  checkMethodId(req.method, backend);
  return { backend, out, req };
}

export async function renderCommand(argv: string[]): Promise<number> {
  const { backend, out, req } = parseRenderFlags(argv);
  const session = await HeadlessSession.start();
  try {
    let result;
    if (backend === 'webgpu') {
      await session.openWebGpuPage();
      const st = await session.webGpuStatus();
      if (st.unavailable) throw new Error(st.unavailable);
      if (!st.methods.includes(req.method)) throw new UsageError(`unknown WebGPU method '${req.method}' (known: ${st.methods.join(', ')})`);
      result = await session.renderWebGpu(req);
    } else {
      await session.openRenderPage();
      const ids = await session.evaluate((api) => api.methods().map((m) => m.id));
      if (!ids.includes(req.method)) throw new UsageError(`unknown method '${req.method}' (known: ${ids.join(', ')})`);
      result = await session.render(req);
    }
    const pixels = new Uint8Array(Buffer.from(result.pixels, 'base64'));
    mkdirSync(dirname(out), { recursive: true });
    writePng(out, { width: req.width, height: req.height, data: pixels });
    const jsonPath = out.replace(/\.png$/i, '.json');
    writeFileSync(jsonPath, JSON.stringify(result.info, null, 2) + '\n');
    console.log(`wrote ${out} and ${jsonPath} (${result.info.counters.triangles} triangles, ${result.info.counters.drawCalls} draw calls)`);
    return 0;
  } finally {
    await session.close();
  }
}
