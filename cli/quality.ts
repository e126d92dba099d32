import { mkdirSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import type { BackgroundName, RenderRequest } from '../app/render-api';
import type { RgbaImage } from '../src/core/image';
import { compareImages, coverageMask, errorHeatmap, hstackImages, type ImageError } from '../src/core/metrics';
import { formatViewSpec, insideViews, parseViewSpec, testPathViews, type ViewSpec } from '../src/core/view';
import { writePng } from '../src/io/png';
import { SPLIT_MODES, type SplitMode } from '../src/core/prepared-model';
import type { ShadingMode } from '../src/methods/types';
import { oneOf, parseAlpha, parseFlags, parseList, parseSize, UsageError } from './args';
import { HeadlessSession } from './headless';
import { parseMethodSpec as parseSpec, type MethodSpec } from '../src/methods/method-spec';
import { sceneFields } from './scene-arg';
import { checkMethodId } from './method-ids';
import { CpuReferenceImages } from './cpu-reference';
import { MethodRenders } from './method-renders';
import { loadScene } from '../src/io/scenes';
import { renderReference } from '../src/core/reference/render';
import type { Scene } from '../src/core/scene';
import type { Page } from 'playwright-core';
import type { RenderResult } from '../app/render-api';
import type { OctosortWebGpuApi } from '../app/webgpu-api';

function parseMethodSpec(text: string): MethodSpec {
  try {
    return parseSpec(text);
  } catch (e) {
    throw new UsageError((e as Error).message);
  }
}

export const QUALITY_USAGE = `octosort quality [--methods none,sort,wboit,mcfo,dualpeel] [--scene default|NAME|FILE]
                 [--views N|inside:N|VIEW;VIEW...] [--size WxH] [--alpha A] [--background dark|light]
                 [--shading position|lit] [--prepare none|long|intersections|all] [--truth peel]
                 [--strips K] [--cpu-check] [--backend webgl|webgpu] --out DIR
  Renders every method and the ground truth (peel) from the same views and writes
  DIR/quality.json, DIR/quality.md and image strips (truth | method | error) of the worst views.
  Methods take options as ID:KEY=VALUE/KEY=VALUE (e.g. dualpeel:passes=5); prepare=MODE per
  method overrides --prepare (e.g. sort,sort:prepare=all). The truth renders the unsplit mesh.
  octosort draws a split mesh raster-neutrally (octosort:raster=neutral, the default; =retess
  draws the re-tessellated mesh). --scene stress:KIND[:SEED] picks a seeded stress mesh
  (thin-shell, folded-sheet, crossing-planes, stacked-layers, non-manifold, cad-strips,
  scanned-noise, boxes, blobs). --views also takes a list of views (test:FRAME,
  orbit:YAW,PITCH,DISTANCE, look:EX,EY,EZ,TX,TY,TZ) separated by ';'. riskOutsideOrders=true
  per method counts the outside orders in the split's risk test (with prepare=long|all).
  --cpu-check also renders every view with the CPU reference (float64 depths, 4-bit vertex
  snapping like SwiftShader; position shading only) and counts, per method, the pixels off by
  more than 2 (8) from both peel and the CPU reference: errors that are not peel's own (peel
  merges fragments at equal float32 depth into one layer).
  --backend webgpu renders the methods with WebGPU (default none,octosort,gpusort,abuffer) and the
  truth still with WebGL2 peel in the same browser; --truth webgpu:ID puts the truth on WebGPU too
  (e.g. webgpu:abuffer), --truth webgl:ID names WebGL2 explicitly (e.g. --truth octosort to compare
  WebGPU octosort with WebGL2's). The report then adds % of covered pixels within 1/255 and, per
  method, the views whose passes and triangles equal the truth's.`;

export type QualityBackend = 'webgl' | 'webgpu';

export interface QualityOptions {
  methods: MethodSpec[];
  truth: MethodSpec;
  scene: Pick<RenderRequest, 'scene' | 'file'>;
  views: string;
  width: number;
  height: number;
  alpha: number;
  background: BackgroundName;
  shading: ShadingMode;
  strips: number;
  out: string;
  prepare: SplitMode;
  /** Cross-check every view against the CPU reference renderer (see QUALITY_USAGE). */
  cpuCheck: boolean;
  /**
   * With cpuCheck: the CPU reference images to reuse and add to. Pass one instance to runs of
   * the same scene and views that differ only in methods or truth, and each view is rendered
   * on the CPU once (the slow part of a --cpu-check run). Absent: this run's own.
   */
  cpuReferences?: CpuReferenceImages;
  /**
   * The methods' render results to reuse and add to: pass one instance to runs that differ
   * only in the truth, and each method image is rendered once. Absent: every run renders.
   */
  methodRenders?: MethodRenders;
  /** Where the methods render (default webgl). */
  backend?: QualityBackend;
  /** Where the truth renders (default webgl, whatever the methods' backend). */
  truthBackend?: QualityBackend;
}

export interface QualityRow extends ImageError {
  method: string;
  view: string;
  /** With --cpu-check: percentages of the same counted pixels. */
  cpu?: CpuCheck;
  /** Percentage of counted pixels whose largest channel error exceeds 1 (the WebGPU targets' 1/255). */
  pctOver1?: number;
  /** The work submitted, the method's and the truth's (WebGPU octosort must match WebGL2's). */
  counters?: { passes: number; triangles: number };
  truthCounters?: { passes: number; triangles: number };
}

export interface CpuCheck {
  /** Pixels where peel itself is more than 2 (8) off the CPU reference. */
  truthOver2: number;
  truthOver8: number;
  /** Pixels where the method is more than 2 off the CPU reference. */
  methodOver2: number;
  /** Pixels where the method is more than 2 (8) off both peel and the CPU reference. */
  confirmedOver2: number;
  confirmedOver8: number;
}

/** The stable file format (issue: keep these names, add fields freely). */
export interface QualityReport {
  scene: string;
  size: [number, number];
  alpha: number;
  shading: ShadingMode;
  background: BackgroundName;
  truth: string;
  views: string[];
  renderer: string;
  /** The methods' renderer where it is not the truth's (--backend webgpu). */
  methodRenderer?: string;
  backend?: QualityBackend;
  date: string;
  results: QualityRow[];
  /** Per method label: per object, the preprocessing's triangle growth and time (if any). */
  prepared: Record<string, Array<{ name: string; trianglesIn?: number; trianglesOut?: number; ms?: number; intersectingPairs?: number }>>;
  summary: Array<{
    method: string; mae: number; psnr: number; pctOver2: number; pctOver8: number; maxError: number; worstView: string; cpu?: CpuCheck;
    /** --backend webgpu: pixel-weighted % over 1/255, and the views with the truth's passes and triangles. */
    pctOver1?: number;
    sameWorkViews?: number;
  }>;
}

export function parseQualityFlags(argv: string[]): QualityOptions {
  const f = parseFlags(argv, {
    methods: { type: 'string' },
    scene: { type: 'string' },
    views: { type: 'string' },
    size: { type: 'string' },
    alpha: { type: 'string' },
    background: { type: 'string' },
    shading: { type: 'string' },
    truth: { type: 'string' },
    strips: { type: 'string' },
    prepare: { type: 'string' },
    'cpu-check': { type: 'boolean' },
    backend: { type: 'string' },
    out: { type: 'string' },
  });
  const backend = oneOf<QualityBackend>('backend', String(f.backend ?? 'webgl'), ['webgl', 'webgpu']);
  const truth = splitBackend(String(f.truth ?? 'peel'));
  if (!f.out) throw new UsageError('quality needs --out DIR');
  const [width, height] = parseSize(String(f.size ?? '512x512'));
  const views = String(f.views ?? '24');
  if (/^(inside:)?\d+$/.test(views) ? Number(views.replace('inside:', '')) < 1 : !viewList(views)) {
    throw new UsageError(`--views '${views}' is not N, inside:N or a list of views separated by ';'`);
  }
  const methods = parseList(String(f.methods ?? (backend === 'webgpu' ? 'none,octosort,gpusort,abuffer' : 'none,sort,wboit,mcfo,dualpeel'))).map(parseMethodSpec);
  const truthSpec = parseMethodSpec(truth.spec);
  // In Node, before any browser starts: a misspelt id fails at once with the page's message.
  checkMethodId(truthSpec.id, truth.backend);
  for (const m of methods) checkMethodId(m.id, backend);
  const shading = oneOf('shading', String(f.shading ?? 'position'), ['lit', 'position'] as const);
  if (f['cpu-check'] === true) checkCpuCheckShading(shading);
  return {
    methods,
    truth: truthSpec,
    backend,
    truthBackend: truth.backend,
    scene: sceneFields(String(f.scene ?? 'default')),
    views,
    width,
    height,
    alpha: parseAlpha(String(f.alpha ?? '0.5')),
    background: oneOf<BackgroundName>('background', String(f.background ?? 'dark'), ['dark', 'light']),
    shading,
    strips: Math.max(0, Number(f.strips ?? 3)),
    out: String(f.out),
    prepare: oneOf('prepare', String(f.prepare ?? 'none'), SPLIT_MODES),
    cpuCheck: f['cpu-check'] === true,
  };
}

/** `--truth [webgl:|webgpu:]SPEC`: the truth's backend is WebGL2 unless named. */
function splitBackend(text: string): { backend: QualityBackend; spec: string } {
  const m = /^(webgl|webgpu):(.+)$/.exec(text);
  return m ? { backend: m[1] as QualityBackend, spec: m[2] } : { backend: 'webgl', spec: text };
}

type Render = (req: RenderRequest) => Promise<RenderResult>;

/** `--views` as a list of view specs (VIEW;VIEW...), or null when it is N or inside:N. */
function viewList(views: string): ViewSpec[] | null {
  if (/^(inside:)?\d+$/.test(views)) return null;
  try {
    return views.split(';').map((v) => parseViewSpec(v.trim()));
  } catch (e) {
    throw new UsageError((e as Error).message);
  }
}

/**
 * The renderers a quality run needs: render.html (the session's page) for WebGL2, and
 * webgpu.html opened beside it in the same browser when a backend is WebGPU. Checks every
 * method exists and can run there, with a clear message when WebGPU has no adapter.
 */
async function qualityRenderers(o: QualityOptions, session: HeadlessSession): Promise<{ method: Render; truth: Render; close(): Promise<void> }> {
  let gpuPage: Page | null = null;
  const renderOn = (backend: QualityBackend): Render =>
    backend === 'webgpu'
      ? (req) => gpuPage!.evaluate((r) => (window as unknown as { octosortWebGpu: OctosortWebGpuApi }).octosortWebGpu.render(r), req)
      : (req) => session.render(req);
  const wanted: Array<[MethodSpec, QualityBackend]> = [[o.truth, o.truthBackend ?? 'webgl'], ...o.methods.map((m): [MethodSpec, QualityBackend] => [m, o.backend ?? 'webgl'])];
  if (wanted.some(([, b]) => b === 'webgl')) {
    const ids = await session.evaluate((api) => api.methods());
    for (const [m] of wanted.filter(([, b]) => b === 'webgl')) {
      const d = ids.find((x) => x.id === m.id);
      if (!d) throw new UsageError(`unknown method '${m.id}' (known: ${ids.map((x) => x.id).join(', ')})`);
      if (d.reason) throw new Error(`method '${m.id}' cannot run in this browser: ${d.reason}`);
    }
  }
  if (wanted.some(([, b]) => b === 'webgpu')) {
    gpuPage = await session.openExtraPage('/webgpu.html');
    const st = await gpuPage.evaluate(() => (window as unknown as { octosortWebGpu: OctosortWebGpuApi }).octosortWebGpu.status());
    if (st.unavailable) {
      await gpuPage.close();
      throw new Error(`--backend webgpu: ${st.unavailable}`);
    }
    for (const [m] of wanted.filter(([, b]) => b === 'webgpu')) {
      if (!st.methods.includes(m.id)) throw new UsageError(`unknown WebGPU method '${m.id}' (known: ${st.methods.join(', ')})`);
    }
  }
  return { method: renderOn(o.backend ?? 'webgl'), truth: renderOn(o.truthBackend ?? 'webgl'), close: async () => void (await gpuPage?.close()) };
}

/** Percentage of masked pixels whose largest channel |difference| exceeds `threshold`. */
function pctOver(a: RgbaImage, b: RgbaImage, mask: Uint8Array, threshold: number): number {
  let n = 0, over = 0;
  for (let p = 0; p < mask.length; p++) {
    if (!mask[p]) continue;
    n++;
    if (channelError(a.data, b.data, p * 4) > threshold) over++;
  }
  return n ? (100 * over) / n : 0;
}

/** The CPU reference draws position shading only. */
function checkCpuCheckShading(shading: ShadingMode): void {
  if (shading !== 'position') throw new UsageError('--cpu-check needs --shading position');
}

/** The scene as the page loads it (unsplit, like the truth), for the CPU reference. */
async function cpuScene(o: QualityOptions): Promise<Scene> {
  const f = o.scene.file;
  const file = f ? { name: f.name, data: new Uint8Array(Buffer.from(f.base64, 'base64')).buffer } : undefined;
  return loadScene(o.scene.scene, file);
}

/** Largest channel |difference| at byte offset `o`. */
function channelError(a: Uint8Array, b: Uint8Array, o: number): number {
  return Math.max(Math.abs(a[o] - b[o]), Math.abs(a[o + 1] - b[o + 1]), Math.abs(a[o + 2] - b[o + 2]));
}

function cpuCheck(truth: RgbaImage, cpu: RgbaImage, image: RgbaImage, mask: Uint8Array): CpuCheck {
  let n = 0, t2 = 0, t8 = 0, m2 = 0, c2 = 0, c8 = 0;
  for (let p = 0; p < mask.length; p++) {
    if (!mask[p]) continue;
    n++;
    const o = p * 4;
    const et = channelError(truth.data, cpu.data, o), ep = channelError(image.data, truth.data, o), ec = channelError(image.data, cpu.data, o);
    if (et > 2) t2++;
    if (et > 8) t8++;
    if (ec > 2) m2++;
    if (ep > 2 && ec > 2) c2++;
    if (ep > 8 && ec > 8) c8++;
  }
  const pct = (k: number) => (n ? (100 * k) / n : 0);
  return { truthOver2: pct(t2), truthOver8: pct(t8), methodOver2: pct(m2), confirmedOver2: pct(c2), confirmedOver8: pct(c8) };
}

function toImage(width: number, height: number, b64: string): RgbaImage {
  return { width, height, data: new Uint8Array(Buffer.from(b64, 'base64')) };
}

/** Mean of finite values; PSNR of identical images is Infinity and is averaged as such only if all are. */
function meanOf(values: number[]): number {
  const finite = values.filter(Number.isFinite);
  if (finite.length === 0) return values.length ? values[0] : 0;
  return finite.reduce((a, b) => a + b, 0) / finite.length;
}

export async function runQuality(o: QualityOptions, session: HeadlessSession, log: (s: string) => void = () => {}): Promise<QualityReport> {
  const renderers = await qualityRenderers(o, session);
  try {
    return await measureQuality(o, session, renderers, log);
  } finally {
    await renderers.close();
  }
}

async function measureQuality(o: QualityOptions, session: HeadlessSession, renderers: { method: Render; truth: Render }, log: (s: string) => void): Promise<QualityReport> {
  const webgpu = o.backend === 'webgpu' || o.truthBackend === 'webgpu';
  const desc = await session.describeScene(o.scene);
  const n = Number(o.views.replace('inside:', ''));
  const views: ViewSpec[] = viewList(o.views) ?? (o.views.startsWith('inside:')
    ? insideViews({ objects: desc.objects.map((x) => ({ modelMatrix: new Float32Array(x.modelMatrix) })) }, n)
    : testPathViews(n));
  const base = { ...o.scene, width: o.width, height: o.height, alpha: o.alpha, background: o.background, shading: o.shading };
  const bg = o.background === 'dark' ? ([0, 0, 0] as const) : ([255, 255, 255] as const);
  const results: QualityRow[] = [];
  const worst = new Map<string, { row: QualityRow; truth: RgbaImage; image: RgbaImage }>();
  let renderer = '';
  let methodRenderer = '';
  const splits = new Map<string, QualityReport['prepared'][string]>();
  // Checked here, not only in parseQualityFlags, for callers that build QualityOptions themselves.
  if (o.cpuCheck) checkCpuCheckShading(o.shading);
  const references = o.cpuCheck ? o.cpuReferences ?? new CpuReferenceImages() : null;
  const scene = references ? await references.scene(o.scene, () => cpuScene(o)) : null;
  for (const [vi, view] of views.entries()) {
    const truthResult = await renderers.truth({ ...base, method: o.truth.id, methodOptions: o.truth.options, prepare: o.truth.prepare, riskOutsideOrders: o.truth.riskOutsideOrders, view });
    renderer = truthResult.info.renderer;
    const truth = toImage(o.width, o.height, truthResult.pixels);
    // SwiftShader snaps window coordinates to 1/16 pixel (SUBPIXEL_BITS 4): so does the reference.
    const refView = { view: truthResult.info.viewMatrix, projection: truthResult.info.projectionMatrix, width: o.width, height: o.height, alpha: o.alpha, background: bg };
    const cpu = scene && references && references.image(o.scene, refView, () => renderReference({
      objects: scene.objects, view: truthResult.info.viewMatrix, projection: truthResult.info.projectionMatrix,
      width: o.width, height: o.height, alpha: o.alpha, background: [bg[0] / 255, bg[1] / 255, bg[2] / 255], subpixelBits: 4,
    }));
    const images: RgbaImage[] = [];
    const work: Array<{ passes: number; triangles: number }> = [];
    for (const m of o.methods) {
      const req: RenderRequest = { ...base, method: m.id, methodOptions: m.options, prepare: m.prepare ?? o.prepare, riskOutsideOrders: m.riskOutsideOrders, view };
      const r = await (o.methodRenders ? o.methodRenders.get(o.backend ?? 'webgl', req, renderers.method) : renderers.method(req));
      if (vi === 0) splits.set(m.label, r.info.objects.map((x) => ({ name: x.name, ...x.split })));
      images.push(toImage(o.width, o.height, r.pixels));
      work.push({ passes: r.info.counters.passes, triangles: r.info.counters.triangles });
      methodRenderer = r.info.renderer;
    }
    const truthWork = { passes: truthResult.info.counters.passes, triangles: truthResult.info.counters.triangles };
    // Count the pixels any method (or the truth) covers, so empty screen doesn't dilute errors.
    const mask = coverageMask([truth, ...images], bg);
    for (const [mi, m] of o.methods.entries()) {
      const row: QualityRow = { method: m.label, view: formatViewSpec(view), ...compareImages(truth, images[mi], mask) };
      if (cpu) row.cpu = cpuCheck(truth, cpu, images[mi], mask);
      if (webgpu) Object.assign(row, { pctOver1: pctOver(truth, images[mi], mask, 1), counters: work[mi], truthCounters: truthWork });
      results.push(row);
      const w = worst.get(m.label);
      if (!w || row.mae > w.row.mae) worst.set(m.label, { row, truth, image: images[mi] });
    }
    log(`view ${vi + 1}/${views.length} ${formatViewSpec(view)}`);
  }
  const summary = o.methods.map((m) => {
    const rows = results.filter((r) => r.method === m.label);
    const pixels = rows.reduce((s, r) => s + r.pixels, 0) || 1;
    // Pixel-weighted means, so a view that shows more of the scene counts for more.
    const weighted = (k: 'mae' | 'pctOver2' | 'pctOver8') => rows.reduce((s, r) => s + r[k] * r.pixels, 0) / pixels;
    const cpuWeighted = (k: keyof CpuCheck) => rows.reduce((s, r) => s + (r.cpu?.[k] ?? 0) * r.pixels, 0) / pixels;
    const cpu: CpuCheck | undefined = rows.some((r) => r.cpu) ? {
      truthOver2: cpuWeighted('truthOver2'), truthOver8: cpuWeighted('truthOver8'), methodOver2: cpuWeighted('methodOver2'),
      confirmedOver2: cpuWeighted('confirmedOver2'), confirmedOver8: cpuWeighted('confirmedOver8'),
    } : undefined;
    return {
      method: m.label,
      mae: weighted('mae'),
      psnr: meanOf(rows.map((r) => r.psnr)),
      pctOver2: weighted('pctOver2'),
      pctOver8: weighted('pctOver8'),
      maxError: Math.max(0, ...rows.map((r) => r.maxError)),
      worstView: worst.get(m.label)?.row.view ?? '',
      ...(cpu ? { cpu } : {}),
      ...(webgpu ? {
        pctOver1: rows.reduce((s, r) => s + (r.pctOver1 ?? 0) * r.pixels, 0) / pixels,
        sameWorkViews: rows.filter((r) => r.counters && r.truthCounters && r.counters.passes === r.truthCounters.passes && r.counters.triangles === r.truthCounters.triangles).length,
      } : {}),
    };
  });
  mkdirSync(o.out, { recursive: true });
  if (o.strips > 0) {
    for (const [label, w] of worst) {
      writePng(join(o.out, `strip-${label.replace(/[^a-z0-9=_-]+/gi, '_')}.png`), hstackImages([w.truth, w.image, errorHeatmap(w.truth, w.image)]));
    }
  }
  return {
    scene: desc.name === 'inline' ? 'inline' : o.scene.scene,
    size: [o.width, o.height],
    alpha: o.alpha,
    shading: o.shading,
    background: o.background,
    truth: o.truthBackend === 'webgpu' || o.backend === 'webgpu' ? `${o.truthBackend ?? 'webgl'}:${o.truth.label}` : o.truth.label,
    views: views.map(formatViewSpec),
    renderer,
    ...(methodRenderer && methodRenderer !== renderer ? { methodRenderer } : {}),
    ...(o.backend === 'webgpu' ? { backend: o.backend } : {}),
    date: new Date().toISOString(),
    results,
    prepared: Object.fromEntries(splits),
    summary,
  };
}

const fmt = (v: number, d = 3) => (Number.isFinite(v) ? v.toFixed(d) : v > 0 ? '∞' : '-∞');

export function qualityMarkdown(r: QualityReport): string {
  const lines = [
    `# Image quality: ${r.scene}, ${r.size[0]}x${r.size[1]}, alpha ${r.alpha}, ${r.shading} shading`,
    '',
    `Ground truth: \`${r.truth}\`. ${r.views.length} views (${r.views[0]} …). Renderer: ${r.renderer}${r.methodRenderer ? ` (methods: ${r.methodRenderer})` : ''}. ${r.date}.`,
    'Errors on the 0-255 scale over the pixels any method covers; "> 2" and "> 8" are the percentages of',
    'pixels whose largest channel error exceeds 2/255 and 8/255.',
    '',
    '| method | MAE | PSNR (dB) | % px > 2 | % px > 8 | max | worst view |',
    '|---|---:|---:|---:|---:|---:|---|',
    ...r.summary.map((s) => `| ${s.method} | ${fmt(s.mae)} | ${fmt(s.psnr, 1)} | ${fmt(s.pctOver2)} | ${fmt(s.pctOver8)} | ${s.maxError} | ${s.worstView} |`),
    '',
  ];
  if (r.summary.some((s) => s.pctOver1 !== undefined)) {
    lines.push(
      `Backends: methods on ${r.backend ?? 'webgl'}, truth \`${r.truth}\`. "within 1/255" = % of covered pixels whose largest`,
      'channel error is at most 1; "same work" = views whose passes and triangles equal the truth\'s.',
      '',
      '| method | % covered px within 1/255 | same work (views) |',
      '|---|---:|---:|',
      ...r.summary.map((s) => `| ${s.method} | ${fmt(100 - (s.pctOver1 ?? 0), 3)} | ${s.sameWorkViews ?? 0}/${r.views.length} |`),
      '',
    );
  }
  if (r.summary.some((s) => s.cpu)) {
    lines.push(
      'CPU cross-check (--cpu-check): "peel off" = pixels where peel itself is more than 2 (8) off the CPU',
      'reference; "confirmed" = pixels where the method is more than 2 (8) off both peel and the CPU reference.',
      '',
      '| method | % peel off > 2 | % peel off > 8 | % method off cpu > 2 | % confirmed > 2 | % confirmed > 8 |',
      '|---|---:|---:|---:|---:|---:|',
      ...r.summary.filter((s) => s.cpu).map((s) => {
        const c = s.cpu as CpuCheck;
        return `| ${s.method} | ${fmt(c.truthOver2, 4)} | ${fmt(c.truthOver8, 4)} | ${fmt(c.methodOver2, 4)} | ${fmt(c.confirmedOver2, 4)} | ${fmt(c.confirmedOver8, 4)} |`;
      }),
      '',
    );
  }
  return lines.join('\n');
}

export async function qualityCommand(argv: string[]): Promise<number> {
  const o = parseQualityFlags(argv);
  const session = await HeadlessSession.start();
  try {
    await session.openRenderPage();
    const report = await runQuality(o, session, (s) => process.stderr.write(`\r${s}   `));
    process.stderr.write('\n');
    writeFileSync(join(o.out, 'quality.json'), JSON.stringify(report, null, 2) + '\n');
    writeFileSync(join(o.out, 'quality.md'), qualityMarkdown(report));
    console.log(qualityMarkdown(report));
    return 0;
  } finally {
    await session.close();
  }
}
