// This repository's pages and workers are built by Vite, which gives the decoder's wasm file a
// URL: configure the glTF reader with it (a user's app does the same with its own bundler).
// Imported for its effect by the modules that load Draco files here (src/io/suzanne.ts).
import wasmUrl from 'draco3d/draco_decoder.wasm?url';
import { configureDraco, isNodeRuntime } from './draco';

if (!isNodeRuntime()) configureDraco({ wasmUrl });
