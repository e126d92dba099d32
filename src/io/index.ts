/**
 * octosort/io: file loaders for OBJ, STL, PLY, glTF and GLB (with KHR_draco_mesh_compression),
 * optional. Needs the peer dependencies @gltf-transform/core and @gltf-transform/extensions
 * (glTF), and draco3d for Draco-compressed files. Every failure is a {@link ModelLoadError}
 * whose message starts with the file name.
 * @packageDocumentation
 * @module octosort/io
 */
export type { LoadOptions } from './load';
export { MAX_MODEL_FILE_BYTES, MODEL_FILE_EXTENSIONS, isModelFileName, loadModelFile, parseModelFile } from './load';
export { ModelLoadError } from './errors';
export { parseObj } from './obj';
export { parseStl } from './stl';
export { parsePly } from './ply';
export { parseGltf } from './gltf';
export type { DracoSource } from './draco';
// The baked format (docs/OCTOSORT_fixed_orders): write a GLB whose meshes carry their fixed
// orders; loadModelFile reads them back (checked, with a fallback to building them).
export type { BakeOptions, BakeReport, BakeResult, Compression } from './baked/write';
export { bakeModelFile } from './baked/write';
export { OCTOSORT_FIXED_ORDERS, OctosortFixedOrders } from './baked/extension';
export { configureDraco } from './draco';
export type { ParseOptions } from './parse-options';
export { DEFAULT_MEMORY_BUDGET } from './budget';
export type { Model, RawGeometry, Normalisation, MeshReport } from '../core/mesh';
export { prepareModel } from '../core/mesh';
