import { UsageError } from './args';
import { BAKE_USAGE, bakeCommand } from './bake';
import { BENCH_USAGE, benchCommand } from './bench';
import { QUALITY_USAGE, qualityCommand } from './quality';
import { RENDER_USAGE, renderCommand } from './render';

const USAGE = `octosort — correct, fast transparency for static meshes

Commands:
${RENDER_USAGE}

${QUALITY_USAGE}

${BENCH_USAGE}

${BAKE_USAGE}
`;

type Command = (argv: string[]) => Promise<number>;

const COMMANDS: Record<string, Command> = {
  render: renderCommand,
  quality: qualityCommand,
  bench: benchCommand,
  bake: bakeCommand,
};

/** Returns the exit code. Errors print one clear line (no stack) and exit non-zero. */
export async function main(argv: string[]): Promise<number> {
  const [name, ...rest] = argv;
  if (!name || name === '--help' || name === '-h' || name === 'help') {
    console.log(USAGE);
    return name ? 0 : 2;
  }
  const command = COMMANDS[name];
  if (!command) {
    console.error(`octosort: unknown command '${name}' (commands: ${Object.keys(COMMANDS).join(', ')})`);
    return 2;
  }
  try {
    return await command(rest);
  } catch (e) {
    const message = (e as Error).message?.split('\n')[0] ?? String(e);
    console.error(`octosort ${name}: ${message.replace(/^Error: /, '')}`);
    return e instanceof UsageError ? 2 : 1;
  }
}
