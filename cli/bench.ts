import { mkdirSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { benchMarkdown, fpsChart, ratioChart, scalingChart, timeChart } from '../bench/report';
import { DEFAULT_BENCH, DEFAULT_WEBGPU_BENCH_METHODS, type BenchConfig, type BenchReport } from '../bench/types';
import { oneOf, parseFlags, parseList, parseSize, UsageError } from './args';
import { HeadlessSession } from './headless';
import { sceneFields } from './scene-arg';
import { checkMethodId } from './method-ids';
import { parseMethodSpec } from '../src/methods/method-spec';
import { THREE_METHODS } from '../bench/three-methods';
import { benchThreeCommand } from './bench-three';

export const BENCH_USAGE = `octosort bench [--methods none,sort,wboit,mcfo,octosort,dualpeel] [--scene default|NAME|FILE]
               [--load 1,10,50] [--frames 300] [--warmup 10] [--rounds 3] [--size 1280x720]
               [--alpha 0.5] [--scaling [--scaling-scenes sphere,sphere@100k,sphere@1m]]
               [--backend webgl|webgpu|three] --out DIR
  Drives bench.html in headless Chromium; writes DIR/bench.json, DIR/bench.md and SVG charts.
  A baked FILE.glb (octosort bake) is drawn with its stored orders: each result's 'orders' is
  'baked' and its prepareMs only the upload.
  --backend webgpu measures the WebGPU methods (default none,octosort,gpusort,gpusort:batch=on,
  abuffer; gpusort:timing=on adds the sort's GPU time), ratios to WebGPU none in the same run.
  --backend three measures three.js r187 instead (bench-three.html: three:single, the unit,
  three:unsorted, three:double, three:octosort), each row with its ratio to three:single and
  its image error against peel.
  --scaling measures each method at load 1 on scenes of growing triangle count and writes
  DIR/scaling.json and DIR/scaling-wall.svg, DIR/scaling-cpu.svg.`;

interface BenchPageApi {
  run(config: BenchConfig): Promise<BenchReport>;
}

export function parseBenchFlags(argv: string[]) {
  const f = parseFlags(argv, {
    methods: { type: 'string' },
    scene: { type: 'string' },
    load: { type: 'string' },
    frames: { type: 'string' },
    warmup: { type: 'string' },
    rounds: { type: 'string' },
    size: { type: 'string' },
    alpha: { type: 'string' },
    scaling: { type: 'boolean' },
    'scaling-scenes': { type: 'string' },
    backend: { type: 'string' },
    out: { type: 'string' },
  });
  if (!f.out) throw new UsageError('bench needs --out DIR');
  const backend = oneOf('backend', String(f.backend ?? 'webgl'), ['webgl', 'webgpu', 'three'] as const);
  const int = (name: string, v: unknown, d: number, min: number) => {
    const n = v === undefined ? d : Number(v);
    if (!Number.isInteger(n) || n < min) throw new UsageError(`--${name} '${v}' must be an integer >= ${min}`);
    return n;
  };
  const [width, height] = parseSize(String(f.size ?? `${DEFAULT_BENCH.width}x${DEFAULT_BENCH.height}`));
  const defaults = backend === 'three' ? THREE_METHODS : backend === 'webgpu' ? DEFAULT_WEBGPU_BENCH_METHODS : DEFAULT_BENCH.methods;
  const methods = parseList(String(f.methods ?? defaults.join(',')));
  // Every ratio is to none (three.js rows: to three:single), in the same run.
  if (backend !== 'three' && !methods.includes('none')) methods.unshift('none');
  // In Node, before a browser starts: the ids the page's createMethod would refuse.
  if (backend !== 'three') {
    for (const label of methods) {
      let id: string;
      try {
        id = parseMethodSpec(label).id;
      } catch (e) {
        throw new UsageError((e as Error).message);
      }
      checkMethodId(id, backend);
    }
  }
  const config: BenchConfig = {
    ...(backend === 'webgpu' ? { backend } : {}),
    methods,
    // A path is read here and shipped to the page (a baked .glb brings its orders).
    ...sceneFields(String(f.scene ?? 'default')),
    loads: parseList(String(f.load ?? '1,10,50')).map((v) => int('load', v, 1, 1)),
    frames: int('frames', f.frames, DEFAULT_BENCH.frames, 1),
    warmup: int('warmup', f.warmup, DEFAULT_BENCH.warmup, 0),
    rounds: int('rounds', f.rounds, DEFAULT_BENCH.rounds, 1),
    width,
    height,
    alpha: Number(f.alpha ?? DEFAULT_BENCH.alpha),
  };
  const scalingScenes = parseList(String(f['scaling-scenes'] ?? 'sphere,sphere@100k,sphere@1m'));
  return { config, scaling: !!f.scaling, scalingScenes, out: String(f.out), backend };
}

export async function runBenchInPage(session: HeadlessSession, config: BenchConfig, log: (s: string) => void): Promise<BenchReport> {
  await session.page.exposeFunction('__benchProgress', (s: string) => log(s)).catch(() => {});
  return session.page.evaluate((c) => (window as unknown as { octosortBench: BenchPageApi }).octosortBench.run(c), config);
}

export async function benchCommand(argv: string[]): Promise<number> {
  const { config, scaling, scalingScenes, out, backend } = parseBenchFlags(argv);
  if (backend === 'three') return benchThreeCommand(config, out);
  mkdirSync(out, { recursive: true });
  const session = await HeadlessSession.start();
  const log = (s: string) => process.stderr.write(`${s}\n`);
  try {
    await session.open('/bench.html');
    if (scaling) {
      const reports: BenchReport[] = [];
      const { file: _file, ...named } = config; // the scaling scenes are built-in names
      for (const scene of scalingScenes) {
        log(`— scene ${scene}`);
        reports.push(await runBenchInPage(session, { ...named, scene, loads: [1] }, log));
      }
      writeFileSync(join(out, 'scaling.json'), JSON.stringify({ reports }, null, 2) + '\n');
      writeFileSync(join(out, 'scaling-wall.svg'), scalingChart(reports, 'wall'));
      writeFileSync(join(out, 'scaling-cpu.svg'), scalingChart(reports, 'cpu'));
      writeFileSync(join(out, 'scaling.md'), reports.map(benchMarkdown).join('\n'));
      console.log(reports.map(benchMarkdown).join('\n'));
      return 0;
    }
    const report = await runBenchInPage(session, config, log);
    writeFileSync(join(out, 'bench.json'), JSON.stringify(report, null, 2) + '\n');
    writeFileSync(join(out, 'bench.md'), benchMarkdown(report));
    writeFileSync(join(out, 'fps.svg'), fpsChart(report));
    writeFileSync(join(out, 'ratio.svg'), ratioChart(report));
    writeFileSync(join(out, 'time.svg'), timeChart(report));
    console.log(benchMarkdown(report));
    return 0;
  } finally {
    await session.close();
  }
}
