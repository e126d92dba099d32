// The Draco decoder (a wasm module from the `draco3d` package), loaded once per page/process.
//
// The package's JS glue (draco_decoder_nodejs.js, despite its name) runs in Node, in pages
// and in workers; what differs is where it finds draco_decoder.wasm:
// - Node: beside the glue, through node:fs (__dirname), which works as the package is
//   installed;
// - browser: a page has no __dirname, and a bundler moves and renames the wasm file, so the
//   app tells us its URL (`configureDraco({ wasmUrl })`: with Vite, `import wasmUrl from
//   'draco3d/draco_decoder.wasm?url'`; this repo's pages do that in src/io/draco-vite.ts) or
//   gives a ready decoder module. We fetch the bytes ourselves and hand them over as
//   `wasmBinary`: fetching here, not inside the glue, turns a 404 into a rejected promise with
//   the URL in the message; the glue only logs its fetch failures.
// We import the decoder glue directly instead of the package's main file, which also loads
// the (larger) encoder.

/** The subset of the Emscripten module that gltf-transform's KHRDracoMeshCompression uses. */
export type DracoDecoderModule = object;

interface DecoderModuleOptions {
  wasmBinary?: ArrayBuffer;
  locateFile?: (path: string, prefix: string) => string;
}

type CreateDecoderModule = (options?: DecoderModuleOptions) => Promise<DracoDecoderModule>;

let cached: Promise<DracoDecoderModule> | undefined;

/** Where a page finds the Draco decoder: the URL of draco3d's draco_decoder.wasm, or a ready decoder module. */
export type DracoSource = { readonly wasmUrl: string } | { readonly decoder: DracoDecoderModule | Promise<DracoDecoderModule> };

let source: DracoSource | undefined;

/**
 * Tells the glTF reader where the Draco decoder is (pages and workers; Node finds it by
 * itself). Needed only for Draco-compressed files; without it such a file is refused with a
 * message saying so. Call it before loading; a later call replaces the decoder.
 */
export function configureDraco(s: DracoSource): void {
  source = s;
  cached = undefined;
}

/** The decoder module, created on first use and shared afterwards. */
export function getDracoDecoder(): Promise<DracoDecoderModule> {
  cached ??= createDecoder().catch((error: unknown) => {
    cached = undefined; // let a later call retry (e.g. after a network failure)
    throw error;
  });
  return cached;
}

/** True in Node (tests, CLI); false in pages and workers, including Electron renderers. */
export function isNodeRuntime(): boolean {
  const p = (globalThis as { process?: { versions?: { node?: string }; type?: string } }).process;
  return typeof p?.versions?.node === 'string' && p.type !== 'renderer' && typeof (globalThis as { window?: unknown }).window === 'undefined';
}

async function createDecoder(): Promise<DracoDecoderModule> {
  if (source && 'decoder' in source) return source.decoder;
  const glue = (await import('draco3d/draco_decoder_nodejs.js')) as { default?: unknown };
  const create = (typeof glue.default === 'function' ? glue.default : glue) as CreateDecoderModule;
  if (typeof create !== 'function') throw new Error('draco3d decoder module has no factory function');
  if (isNodeRuntime()) return create({});
  if (!source) {
    throw new Error("this file is Draco-compressed; call configureDraco({ wasmUrl }) from 'octosort/io' first, with the URL of draco3d/draco_decoder.wasm (Vite: import wasmUrl from 'draco3d/draco_decoder.wasm?url')");
  }
  const wasmUrl = source.wasmUrl;
  const response = await fetch(wasmUrl);
  if (!response.ok) throw new Error(`could not fetch the Draco decoder ${wasmUrl}: HTTP ${response.status}`);
  const wasmBinary = await response.arrayBuffer();
  return create({ wasmBinary, locateFile: (path) => (path.endsWith('.wasm') ? wasmUrl : path) });
}
