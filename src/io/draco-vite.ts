// This repository's pages and workers are built by Vite, which gives the decoder's wasm file a
// URL: configure the glTF reader with it (a user's app does the same with its own bundler).
// Imported for its effect by src/io/scenes.ts, which the pages, the workers and the CLI use.
// In Node (the CLI, tests) the decoder finds its wasm by itself, and Node cannot import a
// `?url` module, so the import is dynamic and only made in pages and workers.
import { configureDraco, isNodeRuntime } from './draco';

if (!isNodeRuntime()) configureDraco({ wasmUrl: import('draco3d/draco_decoder.wasm?url').then((m: { default: string }) => m.default) });
