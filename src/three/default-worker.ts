// The adapter's own module worker (octosort/worker). In this repository the URL points at the
// worker's source, which Vite serves and builds; the package build (scripts/build-lib.ts)
// replaces this module with one whose URL is the built `./worker.js` beside `three.js` in
// dist/. Either way it is the `new Worker(new URL(..., import.meta.url))` form that Vite,
// webpack 5 and Parcel recognise and emit as a worker (with Vite's dev server, exclude
// octosort from optimizeDeps so the URL stays relative to the package's files).
export function createDefaultWorker(): Worker {
  return new Worker(new URL('../worker/worker.ts', import.meta.url), { type: 'module', name: 'octosort' });
}
