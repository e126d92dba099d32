import { defineConfig } from 'vite';
import { resolve } from 'node:path';

// Pages: the demo (index.html), the benchmark (bench.html) and the headless render
// endpoint (render.html) that the CLI and the browser tests drive, and its WebGPU twin
// (webgpu.html).
export default defineConfig({
  root: __dirname,
  server: { host: '127.0.0.1', strictPort: false },
  worker: { format: 'es' },
  build: {
    target: 'es2022',
    rollupOptions: {
      input: {
        main: resolve(__dirname, 'index.html'),
        render: resolve(__dirname, 'render.html'),
        bench: resolve(__dirname, 'bench.html'),
        webgpu: resolve(__dirname, 'webgpu.html'),
      },
    },
  },
  assetsInclude: ['**/*.wasm'],
  // Pre-bundle every dependency up front. Without this, the first page load discovers them
  // one at a time and Vite re-optimises mid-session ("504 outdated optimize dep", a reload),
  // which would make a cold CI run flaky.
  optimizeDeps: {
    entries: ['index.html', 'render.html', 'bench.html', 'webgpu.html'],
    include: [
      'gl-matrix',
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
