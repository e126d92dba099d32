import { UsageError } from './args';

type Command = (argv: string[]) => Promise<number>;

// Each command's module is imported only when that command (or the help) runs: `bake` pulls
// in gltf-transform and the order builder, `render` does not need them, and an argument
// error should end before the process has loaded what the other commands use.
const COMMANDS: Record<string, () => Promise<{ usage: string; run: Command }>> = {
  render: async () => { const m = await import('./render'); return { usage: m.RENDER_USAGE, run: m.renderCommand }; },
  quality: async () => { const m = await import('./quality'); return { usage: m.QUALITY_USAGE, run: m.qualityCommand }; },
  bench: async () => { const m = await import('./bench'); return { usage: m.BENCH_USAGE, run: m.benchCommand }; },
  bake: async () => { const m = await import('./bake'); return { usage: m.BAKE_USAGE, run: m.bakeCommand }; },
};

async function usage(): Promise<string> {
  const usages = await Promise.all(Object.values(COMMANDS).map(async (load) => (await load()).usage));
  return `octosort — correct, fast transparency for static meshes

Commands:
${usages.join('\n\n')}
`;
}

/** Returns the exit code. Errors print one clear line (no stack) and exit non-zero. */
export async function main(argv: string[]): Promise<number> {
  const [name, ...rest] = argv;
  if (!name || name === '--help' || name === '-h' || name === 'help') {
    console.log(await usage());
    return name ? 0 : 2;
  }
  const load = COMMANDS[name];
  if (!load) {
    console.error(`octosort: unknown command '${name}' (commands: ${Object.keys(COMMANDS).join(', ')})`);
    return 2;
  }
  try {
    return await (await load()).run(rest);
  } catch (e) {
    const message = (e as Error).message?.split('\n')[0] ?? String(e);
    console.error(`octosort ${name}: ${message.replace(/^Error: /, '')}`);
    return e instanceof UsageError ? 2 : 1;
  }
}
