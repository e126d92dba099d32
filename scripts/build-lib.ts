// Builds the npm package in packages/octosort: ES modules bundled per entry point with shared
// chunks (esbuild), GLSL inlined as strings (the `?raw` imports Vite serves in this repo are
// resolved here, so no bundler-only import is left), source maps with their sources, and the
// declarations from tsc (tsconfig.lib.json). Dependencies and peer dependencies stay external:
// the user's bundler resolves them once for the whole app.
import { build, type Plugin } from 'esbuild';
import { execFileSync } from 'node:child_process';
import { copyFileSync, readFileSync, rmSync } from 'node:fs';
import { dirname, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = resolve(dirname(fileURLToPath(import.meta.url)), '..');
const pkgDir = resolve(root, 'packages/octosort');
const dist = resolve(pkgDir, 'dist');

/** Output name (dist/NAME.js) -> source entry; the package.json "exports" map points at these. */
export const ENTRIES: Record<string, string> = {
  index: 'src/index.ts',
  webgl: 'src/webgl/index.ts',
  worker: 'src/worker/worker.ts',
  io: 'src/io/index.ts',
};

const manifest = JSON.parse(readFileSync(resolve(pkgDir, 'package.json'), 'utf8')) as {
  dependencies?: Record<string, string>;
  peerDependencies?: Record<string, string>;
};
const externals = [...Object.keys(manifest.dependencies ?? {}), ...Object.keys(manifest.peerDependencies ?? {})];

/** `import text from './x.glsl?raw'` -> the file's text as a string constant. */
const rawText: Plugin = {
  name: 'raw-text',
  setup(b) {
    b.onResolve({ filter: /\?raw$/ }, (args) => ({ path: resolve(args.resolveDir, args.path.slice(0, -'?raw'.length)), namespace: 'raw-text' }));
    b.onLoad({ filter: /.*/, namespace: 'raw-text' }, (args) => ({ contents: readFileSync(args.path, 'utf8'), loader: 'text' }));
    // Anything else with a query is a bundler-specific import that must not reach the package.
    b.onResolve({ filter: /\?/ }, (args) => ({ errors: [{ text: `bundler-only import '${args.path}' in ${args.importer}: not allowed in the library` }] }));
  },
};

export async function buildLibrary(): Promise<void> {
  rmSync(dist, { recursive: true, force: true });
  await build({
    absWorkingDir: root,
    entryPoints: Object.fromEntries(Object.entries(ENTRIES).map(([name, src]) => [name, resolve(root, src)])),
    outdir: dist,
    bundle: true,
    splitting: true,
    format: 'esm',
    platform: 'neutral',
    target: 'es2022',
    sourcemap: true,
    sourcesContent: true,
    chunkNames: 'chunks/[name]-[hash]',
    external: externals.flatMap((name) => [name, `${name}/*`]),
    plugins: [rawText],
    logLevel: 'warning',
    legalComments: 'none',
  });
  execFileSync(process.execPath, [resolve(root, 'node_modules/typescript/bin/tsc'), '-p', resolve(root, 'tsconfig.lib.json')], { stdio: 'inherit' });
  for (const file of ['README.md', 'LICENSE']) copyFileSync(resolve(root, file), resolve(pkgDir, file));
}

if (process.argv[1] && resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  await buildLibrary();
  console.log(`built ${Object.keys(ENTRIES).length} entry points into ${dist}`);
}
