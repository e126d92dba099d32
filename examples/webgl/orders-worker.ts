// The worker that builds the orders: octosort/worker is a ready worker entry, so this file
// only exists to give the bundler a module worker to build (Vite, webpack 5 and Parcel all
// understand `new Worker(new URL('./orders-worker.ts', import.meta.url), { type: 'module' })`).
import 'octosort/worker';
