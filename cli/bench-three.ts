// `octosort bench --backend three`: the three.js rows (bench/three-harness.ts) through
// bench-three.html in headless Chromium. Writes DIR/bench.json (the BenchReport shape, with
// ratioToUnit and imageError on each row) and DIR/bench.md.
import { mkdirSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import type { ThreeBenchPageApi } from '../bench/three-bench-page';
import type { ThreeBenchOptions } from '../bench/three-harness';
import { threeBenchMarkdown } from '../bench/three-report';
import type { BenchConfig, BenchReport } from '../bench/types';
import type { HeadlessSession } from './headless';
import { sceneFields } from './scene-arg';

/** Runs the three.js benchmark in an open session; `config.file` or `config.scene` (a path) may name a model file. */
export async function runThreeBenchInPage(session: HeadlessSession, config: BenchConfig, log: (s: string) => void, options: ThreeBenchOptions = {}): Promise<BenchReport> {
  // The CLI has already read a file (config.file); a caller may still pass a path as the scene.
  const { scene, file } = config.file ? { scene: config.scene, file: config.file } : sceneFields(config.scene);
  await session.open('/bench-three.html');
  await session.page.exposeFunction('__benchProgress', (s: string) => log(s)).catch(() => {});
  return session.page.evaluate(
    ([c, f, o]) => (window as unknown as { octosortThreeBench: ThreeBenchPageApi }).octosortThreeBench.run(c, f, o),
    [{ ...config, scene }, file ?? null, options] as const,
  );
}

export async function benchThreeCommand(config: BenchConfig, out: string): Promise<number> {
  mkdirSync(out, { recursive: true });
  const { HeadlessSession } = await import('./headless');
  const session = await HeadlessSession.start();
  try {
    const report = await runThreeBenchInPage(session, config, (s) => process.stderr.write(`${s}\n`));
    writeFileSync(join(out, 'bench.json'), JSON.stringify(report, null, 2) + '\n');
    writeFileSync(join(out, 'bench.md'), threeBenchMarkdown(report));
    console.log(threeBenchMarkdown(report));
    return 0;
  } finally {
    await session.close();
  }
}
