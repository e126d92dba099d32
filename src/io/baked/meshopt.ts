// meshoptimizer's wasm encoder and decoder, loaded on first use: only files that use
// EXT_meshopt_compression (or a bake with --compress meshopt) pay for them. Imported by their
// own entry points, so a page that reads meshopt files loads the decoder alone (about 10 kB),
// not the whole package (simplifier, clusterizer: about 150 kB).
import type { MeshoptDecoder as Decoder } from 'meshoptimizer/decoder';
import type { MeshoptEncoder as Encoder } from 'meshoptimizer/encoder';

let decoder: Promise<typeof Decoder> | null = null;
let encoder: Promise<typeof Encoder> | null = null;

export function getMeshoptDecoder(): Promise<typeof Decoder> {
  decoder ??= import('meshoptimizer/decoder').then(async ({ MeshoptDecoder }) => {
    await MeshoptDecoder.ready;
    return MeshoptDecoder;
  });
  return decoder;
}

export function getMeshoptEncoder(): Promise<typeof Encoder> {
  encoder ??= import('meshoptimizer/encoder').then(async ({ MeshoptEncoder }) => {
    await MeshoptEncoder.ready;
    return MeshoptEncoder;
  });
  return encoder;
}
