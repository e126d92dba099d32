// Builds the npm package in packages/octosort: ES modules bundled per entry point with shared
// chunks (esbuild), GLSL inlined as strings (the `?raw` imports Vite serves in this repo are
// resolved here, so no bundler-only import is left), source maps with their sources, and the
// declarations from tsc (tsconfig.lib.json). Dependencies and peer dependencies stay external:
// the user's bundler resolves them once for the whole app.
import { build, type Plugin } from 'esbuild';
import { execFileSync } from 'node:child_process';
import { copyFileSync, readFileSync, readdirSync, rmSync } from 'node:fs';
import { dirname, relative, resolve, sep } from 'node:path';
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
  three: 'src/three/index.ts',
  webgpu: 'src/webgpu/index.ts',
  // Not an export: the worker that octosort/webgpu's resident outside-order slots start.
  'outside-order-worker': 'src/methods/outside-order-worker.ts',
};

/** Worker scripts by source file -> the built entry that a `new URL(..., import.meta.url)` must point at. */
const WORKERS: Record<string, string> = {
  'src/worker/worker.ts': 'worker',
  'src/methods/outside-order-worker.ts': 'outside-order-worker',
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
    // `new Worker(new URL('../x/worker.ts', import.meta.url))` as Vite serves it here -> the
    // built worker beside the entry file (the modules that start workers are reachable from one
    // entry each, so esbuild keeps them in that entry's file, next to the workers; checked
    // after the build: no chunk may hold such a URL).
    b.onLoad({ filter: /\.ts$/ }, (args) => {
      const code = readFileSync(args.path, 'utf8');
      if (!code.includes('import.meta.url')) return undefined;
      // Code lines only: doc comments show the pattern as usage examples.
      const out = code
        .split('\n')
        .map((line) => /^\s*(\/\/|\*|\/\*)/.test(line) ? line : line.replace(/new URL\((['"])([^'"]+)\1,\s*import\.meta\.url\)/g, (_whole, _q: string, rel: string) => {
          const target = relative(root, resolve(dirname(args.path), rel)).split(sep).join('/');
          const built = WORKERS[target];
          if (!built) throw new Error(`${relative(root, args.path)}: new URL('${rel}', import.meta.url) names no worker entry of the package`);
          return `new URL('./${built}.js', import.meta.url)`;
        }))
        .join('\n');
      return { contents: out, loader: 'ts' };
    });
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
  for (const chunk of readdirSync(resolve(dist, 'chunks')).filter((f) => f.endsWith('.js'))) {
    if (readFileSync(resolve(dist, 'chunks', chunk), 'utf8').includes('import.meta.url')) throw new Error(`dist/chunks/${chunk} holds an import.meta.url: a worker URL would point at the wrong folder`);
  }
  execFileSync(process.execPath, [resolve(root, 'node_modules/typescript/bin/tsc'), '-p', resolve(root, 'tsconfig.lib.json')], { stdio: 'inherit' });
  for (const file of ['README.md', 'LICENSE']) copyFileSync(resolve(root, file), resolve(pkgDir, file));
}

if (process.argv[1] && resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  await buildLibrary();
  console.log(`built ${Object.keys(ENTRIES).length} entry points into ${dist}`);
}
