// meshoptimizer's wasm encoder and decoder, loaded on first use: only files that use
// EXT_meshopt_compression (or a bake with --compress meshopt) pay for them.
import type { MeshoptDecoder as Decoder, MeshoptEncoder as Encoder } from 'meshoptimizer';

let decoder: Promise<typeof Decoder> | null = null;
let encoder: Promise<typeof Encoder> | null = null;

export function getMeshoptDecoder(): Promise<typeof Decoder> {
  decoder ??= import('meshoptimizer').then(async ({ MeshoptDecoder }) => {
    await MeshoptDecoder.ready;
    return MeshoptDecoder;
  });
  return decoder;
}

export function getMeshoptEncoder(): Promise<typeof Encoder> {
  encoder ??= import('meshoptimizer').then(async ({ MeshoptEncoder }) => {
    await MeshoptEncoder.ready;
    return MeshoptEncoder;
  });
  return encoder;
}
