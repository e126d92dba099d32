// glTF 2.0, as .gltf (JSON with embedded data: URI buffers) or .glb, including
// KHR_draco_mesh_compression and KHR_mesh_quantization, read through @gltf-transform/core.
//
// Three stages, each refusing bad input with a message that names the field:
// 1. the container (here): the GLB header and chunks, the JSON text;
// 2. gltf-shape.ts: the JSON's shape, every reference and byte range, and a new document
//    holding only what draws the default scene, so gltf-transform never sees a field it would
//    trip on; then the memory budget, from the declared counts, before anything is allocated;
// 3. gltf-transform decodes the accessors (dequantisation, sparse, Draco), and we bake every
//    TRIANGLES / TRIANGLE_STRIP / TRIANGLE_FAN primitive of every instance into one mesh with
//    its world matrix (gltf-scene.ts). Points and lines are skipped.
// EXT_meshopt_compression views (checked in stage 2) are decoded by gltf-transform too; the
// baked format's reader (src/io/baked/read.ts) adds its extension through GltfReadHooks.
import { Accessor, Logger, WebIO, type Document, type Extension, type Primitive } from '@gltf-transform/core';
import { EXTMeshoptCompression, KHRONOS_EXTENSIONS } from '@gltf-transform/extensions';
import type { RawGeometry } from '../core/mesh';
import { checkBudget, DEFAULT_MEMORY_BUDGET, meshLoadBytes } from './budget';
import { getDracoDecoder } from './draco';
import { getMeshoptDecoder } from './baked/meshopt';
import { asLoadError, ModelLoadError } from './errors';
import { readGltfSubset, type GltfSubset } from './gltf-shape';
import { FieldError, isObject, own, type JsonObject } from './json-fields';
import type { ParseOptions } from './parse-options';

export { decodeDataUri } from './data-uri';

const GLB_MAGIC = 0x46546c67; // 'glTF'
const CHUNK_JSON = 0x4e4f534a; // 'JSON'
const CHUNK_BIN = 0x004e4942; // 'BIN\0'
const MODE_TRIANGLES = 4, MODE_STRIP = 5;

/**
 * For readers of extensions built on this one (the baked format, src/io/baked): gltf-transform
 * extensions to register for the checked subset, and the document with the subset it came from
 * (its renumbered meshes, instances and the file's accessor numbers) once the mesh is built.
 * Only what gltf-shape.ts checked and carried reaches those extensions.
 */
export interface GltfReadHooks {
  extensions?: readonly (typeof Extension)[];
  onDocument?: (document: Document, subset: GltfSubset) => void;
}

export interface GltfParseOptions extends ParseOptions {
  gltf?: GltfReadHooks;
}

export function isGlb(bytes: Uint8Array): boolean {
  return bytes.length >= 4 && new DataView(bytes.buffer, bytes.byteOffset, 4).getUint32(0, true) === GLB_MAGIC;
}

/** Reads a .gltf (JSON) or .glb (told apart by the GLB magic, not the extension). */
export async function parseGltf(file: string, bytes: Uint8Array, options: GltfParseOptions = {}): Promise<RawGeometry> {
  const { json, bin } = readGltfJson(file, bytes);
  let subset: GltfSubset;
  try {
    subset = readGltfSubset(json, bin, bytes.length, (text) => options.onNotice?.(`${file}: ${text}`));
  } catch (error) {
    if (error instanceof FieldError) throw new ModelLoadError(file, error.message, { cause: error });
    throw error;
  }
  let vertices = 0, triangles = 0;
  for (const { mesh } of subset.instances) {
    for (const p of subset.meshes[mesh]) { vertices += p.vertices; triangles += p.triangles; }
  }
  // Before gltf-transform allocates the accessors' arrays and we allocate the baked mesh.
  checkBudget(file, subset.accessorBytes + subset.decodedBytes + meshLoadBytes(vertices, triangles), options.memoryBudget ?? DEFAULT_MEMORY_BUDGET, { vertices, triangles });

  let document: Document;
  try {
    const io = new WebIO().setLogger(new Logger(Logger.Verbosity.ERROR)).registerExtensions([...KHRONOS_EXTENSIONS, EXTMeshoptCompression, ...(options.gltf?.extensions ?? [])]);
    // Only files that use Draco or meshopt pay for loading the wasm decoder.
    if (subset.usesDraco) io.registerDependencies({ 'draco3d.decoder': await getDracoDecoder() });
    if (subset.usesMeshopt) io.registerDependencies({ 'meshopt.decoder': await getMeshoptDecoder() });
    document = await io.readJSON({ json: subset.json as never, resources: subset.resources });
  } catch (error) {
    throw asLoadError(file, error, 'glTF');
  }
  checkDecodedCounts(file, document, subset);
  try {
    const raw = bake(file, document, subset, vertices, triangles);
    options.gltf?.onDocument?.(document, subset);
    return raw;
  } catch (error) {
    throw asLoadError(file, error, 'glTF');
  }
}

/** The JSON (checked to be an object with asset.version 2.x) and the GLB BIN chunk, if any. */
export function readGltfJson(file: string, bytes: Uint8Array): { json: JsonObject; bin?: Uint8Array<ArrayBuffer> } {
  return isGlb(bytes) ? splitGlb(file, bytes) : { json: parseJson(file, bytes), bin: undefined };
}

/**
 * GLB: a 12-byte header (magic, version 2, total length), a JSON chunk, then optionally a BIN
 * chunk; each chunk is (length, type, data). Lengths are checked against the bytes we have.
 */
function splitGlb(file: string, bytes: Uint8Array): { json: JsonObject; bin?: Uint8Array<ArrayBuffer> } {
  const fail = (what: string): never => { throw new ModelLoadError(file, `GLB ${what}`); };
  if (bytes.length < 20) fail(`is ${bytes.length} bytes, too short for its 12-byte header and first chunk header`);
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const version = view.getUint32(4, true);
  if (version !== 2) fail(`version is ${version}; only glTF 2.0 (GLB version 2) is supported`);
  const length = view.getUint32(8, true);
  if (length > bytes.length) fail(`header says ${length} bytes but the file has ${bytes.length} (truncated?)`);
  if (length < 20) fail(`header length ${length} is shorter than the header itself`);
  const jsonLength = view.getUint32(12, true);
  if (view.getUint32(16, true) !== CHUNK_JSON) fail('first chunk is not JSON');
  if (20 + jsonLength > length) fail(`JSON chunk declares ${jsonLength} bytes but only ${length - 20} follow`);
  const json = parseJson(file, bytes.subarray(20, 20 + jsonLength));
  // The JSON chunk is padded to 4 bytes by spec; some writers don't, so start where it ends.
  const binStart = 20 + jsonLength;
  if (binStart + 8 > length) return { json };
  const binLength = view.getUint32(binStart, true);
  if (view.getUint32(binStart + 4, true) !== CHUNK_BIN) return { json }; // unknown chunks may be skipped
  if (binStart + 8 + binLength > length) {
    fail(`BIN chunk declares ${binLength} bytes but only ${length - binStart - 8} follow`);
  }
  return { json, bin: bytes.slice(binStart + 8, binStart + 8 + binLength) };
}

function parseJson(file: string, bytes: Uint8Array): JsonObject {
  let value: unknown;
  try {
    value = JSON.parse(new TextDecoder().decode(bytes));
  } catch (error) {
    // V8 quotes the text around the error; keep the message short whatever the file holds.
    const text = error instanceof Error ? error.message : String(error);
    throw new ModelLoadError(file, `invalid glTF JSON: ${text.length > 160 ? `${text.slice(0, 160)}...` : text}`, { cause: error });
  }
  if (!isObject(value)) throw new ModelLoadError(file, 'glTF JSON is not an object');
  const asset = own(value, 'asset');
  const version = isObject(asset) ? own(asset, 'version') : undefined;
  if (typeof version !== 'string') throw new ModelLoadError(file, "glTF JSON has no 'asset.version' (is it glTF?)");
  if (!version.startsWith('2.')) throw new ModelLoadError(file, `glTF version ${version.slice(0, 20)}; only 2.x is supported`);
  return value;
}

/**
 * Draco streams carry their own counts; an accessor must describe what its stream decodes to,
 * or the file is corrupt (and the budget was checked against the wrong number).
 */
function checkDecodedCounts(file: string, document: Document, subset: GltfSubset): void {
  if (!subset.usesDraco) return;
  document.getRoot().listAccessors().forEach((accessor, i) => {
    const declared = subset.accessorCounts[i];
    if (declared && accessor.getCount() !== declared.count) {
      // 0: the attribute id named in the primitive's extension is not in the Draco stream.
      const decoded = accessor.getCount() === 0 ? 'its Draco attribute is not in the stream' : `its Draco data decodes to ${accessor.getCount()}`;
      throw new ModelLoadError(file, `accessors[${declared.file}].count is ${declared.count} but ${decoded}`);
    }
  });
}

/** Merges the triangles of every instance into one indexed mesh, in the arrays sized from the declared counts. */
function bake(file: string, document: Document, subset: GltfSubset, vertexTotal: number, triangleTotal: number): RawGeometry {
  const meshes = document.getRoot().listMeshes();
  const allNormals = subset.instances.every(({ mesh }) => subset.meshes[mesh].every((p) => p.hasNormals));
  const positions = new Float32Array(vertexTotal * 3);
  const normals = allNormals ? new Float32Array(vertexTotal * 3) : undefined;
  const indices = new Uint32Array(triangleTotal * 3);
  let vertexCount = 0, indexCount = 0;
  for (const { mesh, matrix: m } of subset.instances) {
    meshes[mesh].listPrimitives().forEach((primitive, p) => {
      const read = subset.meshes[mesh][p];
      const where = read.label;
      const triangles = primitiveTriangles(primitive, read.mode, where);
      const position = primitive.getAttribute('POSITION')!;
      const count = position.getCount();
      if (vertexCount + count > vertexTotal || indexCount + triangles.length > indices.length) {
        throw new ModelLoadError(file, `${where}: decodes to more data than its accessors declare`);
      }
      const base = vertexCount;
      transformPositions(readVec3(position, `${where} POSITION`), m, positions, base);
      const normal = primitive.getAttribute('NORMAL');
      if (normals && normal) transformNormals(readVec3(normal, `${where} NORMAL`), m, normals, base);
      vertexCount += count;
      // glTF: a node whose world matrix has a negative determinant mirrors its meshes, and its
      // triangles' front faces are then clockwise. Swap two corners to keep them counter-clockwise.
      const flip = determinant3(m) < 0;
      for (let t = 0; t + 2 < triangles.length; t += 3) {
        const a = triangles[t], b = triangles[t + 1], c = triangles[t + 2];
        for (const v of [a, b, c]) {
          if (!Number.isInteger(v) || v < 0 || v >= count) {
            throw new ModelLoadError(file, `${where}: index ${v} outside its ${count} vertices`);
          }
        }
        indices[indexCount++] = base + a;
        indices[indexCount++] = base + (flip ? c : b);
        indices[indexCount++] = base + (flip ? b : c);
      }
    });
  }
  if (indexCount === 0) {
    const why = subset.skipped > 0 ? ` (${subset.skipped} primitives are points or lines, or have no POSITION)` : '';
    throw new ModelLoadError(file, `glTF has no triangles to draw${why}`);
  }
  const out: RawGeometry = { positions: positions.subarray(0, vertexCount * 3), indices: indices.subarray(0, indexCount) };
  if (normals) out.normals = normals.subarray(0, vertexCount * 3);
  return out;
}

/**
 * The primitive's triangles as vertex indices (strips and fans converted to lists); `mode` is
 * a triangle mode (4, 5 or 6). Exported for the bake, which reads primitives the same way.
 */
export function primitiveTriangles(primitive: Primitive, mode: number, where: string): ArrayLike<number> {
  const position = primitive.getAttribute('POSITION')!;
  const accessor = primitive.getIndices();
  const order = accessor ? accessor.getArray() : null;
  if (accessor && !order) throw new Error(`${where}: indices accessor has no data`);
  const n = order ? order.length : position.getCount();
  const at = (i: number) => (order ? order[i] : i);
  if (mode === MODE_TRIANGLES) {
    // A trailing partial triangle is ignored (as GPUs do), so it cannot shift the next primitive.
    if (order) return order.length % 3 === 0 ? order : order.subarray(0, order.length - (order.length % 3));
    const seq = new Uint32Array(n - (n % 3));
    for (let i = 0; i < seq.length; i++) seq[i] = i;
    return seq;
  }
  const out = new Uint32Array(Math.max(0, n - 2) * 3);
  for (let i = 0; i + 2 < n; i++) {
    // glTF 2.0 spec, section 3.7.2.1: strip triangle i is (v[i], v[i+1+i%2], v[i+2-i%2]) and
    // fan triangle i is (v[i+1], v[i+2], v[0]); both keep the primitive's winding.
    if (mode === MODE_STRIP) {
      out[i * 3] = at(i); out[i * 3 + 1] = at(i + 1 + (i % 2)); out[i * 3 + 2] = at(i + 2 - (i % 2));
    } else {
      out[i * 3] = at(i + 1); out[i * 3 + 1] = at(i + 2); out[i * 3 + 2] = at(0);
    }
  }
  return out;
}

/** 3 floats per element, dequantised (KHR_mesh_quantization stores int8/int16, normalised or not). */
export function readVec3(accessor: Accessor, where: string): ArrayLike<number> {
  if (accessor.getElementSize() !== 3) throw new Error(`${where} is ${accessor.getType()}, expected VEC3`);
  const array = accessor.getArray();
  if (!array) throw new Error(`${where} has no data`);
  if (accessor.getComponentType() === Accessor.ComponentType.FLOAT) return array;
  const out = new Float32Array(accessor.getCount() * 3);
  const element: number[] = [];
  for (let i = 0; i < accessor.getCount(); i++) {
    accessor.getElement(i, element); // applies the normalisation of normalized integer types
    out[i * 3] = element[0]; out[i * 3 + 1] = element[1]; out[i * 3 + 2] = element[2];
  }
  return out;
}

/** Positions by the column-major world matrix m, written from vertex `base` on. */
function transformPositions(p: ArrayLike<number>, m: ArrayLike<number>, out: Float32Array, base: number): void {
  for (let i = 0, o = base * 3; i + 2 < p.length; i += 3, o += 3) {
    const x = p[i], y = p[i + 1], z = p[i + 2];
    out[o] = m[0] * x + m[4] * y + m[8] * z + m[12];
    out[o + 1] = m[1] * x + m[5] * y + m[9] * z + m[13];
    out[o + 2] = m[2] * x + m[6] * y + m[10] * z + m[14];
  }
}

/**
 * Normals by the cofactor matrix of m's 3x3 part, which is det * inverse-transpose: the same
 * direction as the inverse-transpose up to the sign of det (corrected here), without dividing
 * by a determinant that may be tiny. Lengths are normalised later by prepareModel.
 */
function transformNormals(n: ArrayLike<number>, m: ArrayLike<number>, out: Float32Array, base: number): void {
  // a(row, col) = m[col * 4 + row]
  const a00 = m[0], a10 = m[1], a20 = m[2], a01 = m[4], a11 = m[5], a21 = m[6], a02 = m[8], a12 = m[9], a22 = m[10];
  const c00 = a11 * a22 - a12 * a21, c01 = a12 * a20 - a10 * a22, c02 = a10 * a21 - a11 * a20;
  const c10 = a02 * a21 - a01 * a22, c11 = a00 * a22 - a02 * a20, c12 = a01 * a20 - a00 * a21;
  const c20 = a01 * a12 - a02 * a11, c21 = a02 * a10 - a00 * a12, c22 = a00 * a11 - a01 * a10;
  const s = determinant3(m) < 0 ? -1 : 1;
  for (let i = 0, o = base * 3; i + 2 < n.length; i += 3, o += 3) {
    const x = n[i], y = n[i + 1], z = n[i + 2];
    out[o] = s * (c00 * x + c01 * y + c02 * z);
    out[o + 1] = s * (c10 * x + c11 * y + c12 * z);
    out[o + 2] = s * (c20 * x + c21 * y + c22 * z);
  }
}

/** The determinant of the 3x3 part of a column-major 4x4 matrix (negative: the matrix mirrors). */
export function determinant3(m: ArrayLike<number>): number {
  return m[0] * (m[5] * m[10] - m[9] * m[6]) - m[4] * (m[1] * m[10] - m[9] * m[2]) + m[8] * (m[1] * m[6] - m[5] * m[2]);
}
