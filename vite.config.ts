import { defineConfig } from 'vite';
import { resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

// The repository root (this file's folder); import.meta rather than __dirname, which Vite's
// native config loader (its planned default) does not provide.
const root = fileURLToPath(new URL('.', import.meta.url));

// The package's entry points, served from source in this repo (the examples import them by
// their published names; the consumer test bundles the same examples from the packed package).
export const PACKAGE_ENTRIES: Record<string, string> = {
  octosort: 'src/index.ts',
  'octosort/webgl': 'src/webgl/index.ts',
  'octosort/worker': 'src/worker/worker.ts',
  'octosort/io': 'src/io/index.ts',
  'octosort/three': 'src/three/index.ts',
  'octosort/webgpu': 'src/webgpu/index.ts',
};

// Pages: the demo (index.html), the benchmark (bench.html), the headless render endpoint
// (render.html) that the CLI and the browser tests drive, the three.js test page
// (three.html), the WebGPU render page (webgpu.html) and the examples.
export default defineConfig({
  root,
  resolve: {
    alias: Object.entries(PACKAGE_ENTRIES).map(([name, file]) => ({ find: new RegExp(`^${name}$`), replacement: resolve(root, file) })),
  },
  server: { host: '127.0.0.1', strictPort: false },
  worker: { format: 'es' },
  build: {
    target: 'es2022',
    rollupOptions: {
      input: {
        main: resolve(root, 'index.html'),
        render: resolve(root, 'render.html'),
        bench: resolve(root, 'bench.html'),
        'bench-three': resolve(root, 'bench-three.html'),
        'example-webgl': resolve(root, 'examples/webgl/index.html'),
        three: resolve(root, 'three.html'),
        'examples-three': resolve(root, 'examples/three/index.html'),
        'examples-three-scene': resolve(root, 'examples/three-scene/index.html'),
        webgpu: resolve(root, 'webgpu.html'),
      },
    },
  },
  assetsInclude: ['**/*.wasm'],
  // Pre-bundle every dependency up front. Without this, the first page load discovers them
  // one at a time and Vite re-optimises mid-session ("504 outdated optimize dep", a reload),
  // which would make a cold CI run flaky.
  optimizeDeps: {
    entries: ['index.html', 'render.html', 'bench.html', 'bench-three.html', 'three.html', 'webgpu.html', 'examples/*/index.html'],
    include: [
      'gl-matrix',
      'three',
      'three/examples/jsm/controls/OrbitControls.js',
      'three/examples/jsm/loaders/GLTFLoader.js',
      'lil-gui',
      'bunny',
      '@gsimone/suzanne',
      '@gltf-transform/core',
      '@gltf-transform/extensions',
      'draco3d/draco_decoder_nodejs.js',
      'robust-predicates',
    ],
  },
});
