// glTF 2.0, as .gltf (JSON with embedded data: URI buffers) or .glb, including
// KHR_draco_mesh_compression, read through @gltf-transform/core.
//
// Before gltf-transform sees the file we check the container ourselves: the GLB header and
// chunks, every buffer's real size, every bufferView and accessor range. gltf-transform
// trusts those numbers (a bad one becomes a RangeError from a typed-array constructor, or a
// huge allocation), and a message like "accessor 3 reads 4800 bytes past bufferView 1" is
// what a user can act on.
//
// The scene is flattened: every TRIANGLES / TRIANGLE_STRIP / TRIANGLE_FAN primitive of every
// node of the default scene is baked into one mesh with that node's world transform.
// Points and lines are skipped.
import {
  Accessor,
  GLB_BUFFER,
  type Extension,
  Logger,
  WebIO,
  type Document,
  type Node as GltfNode,
  type Primitive,
} from '@gltf-transform/core';
import { KHRONOS_EXTENSIONS } from '@gltf-transform/extensions';
import type { RawGeometry } from '../core/mesh';
import { getDracoDecoder } from './draco';
import { asLoadError, ModelLoadError } from './errors';

const GLB_MAGIC = 0x46546c67; // 'glTF'
const CHUNK_JSON = 0x4e4f534a; // 'JSON'
const CHUNK_BIN = 0x004e4942; // 'BIN\0'
const DRACO = 'KHR_draco_mesh_compression';
const MESHOPT = 'EXT_meshopt_compression';

const COMPONENT_BYTES: Record<number, number> = { 5120: 1, 5121: 1, 5122: 2, 5123: 2, 5125: 4, 5126: 4 };
const TYPE_COMPONENTS: Record<string, number> = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4, MAT2: 4, MAT3: 9, MAT4: 16 };
const MODE_TRIANGLES = 4, MODE_STRIP = 5, MODE_FAN = 6;

/** Upper bound for accessors without a bufferView (Draco, sparse-on-zeros): 1 GiB of values. */
const MAX_UNBACKED_BYTES = 1 << 30;

interface GltfJson {
  asset?: { version?: string };
  extensionsUsed?: string[];
  buffers?: { uri?: string; byteLength?: number; extensions?: { [MESHOPT]?: { fallback?: boolean } } }[];
  bufferViews?: {
    buffer?: number; byteOffset?: number; byteLength?: number; byteStride?: number;
    extensions?: { [MESHOPT]?: { buffer?: number; byteOffset?: number; byteLength?: number; byteStride?: number; count?: number } };
  }[];
  accessors?: {
    bufferView?: number; byteOffset?: number; count?: number; componentType?: number; type?: string;
    sparse?: { count?: number; indices?: { bufferView?: number; byteOffset?: number; componentType?: number }; values?: { bufferView?: number; byteOffset?: number } };
  }[];
  images?: { uri?: string }[];
}

type Resources = Record<string, Uint8Array<ArrayBuffer>>;

export function isGlb(bytes: Uint8Array): boolean {
  return bytes.length >= 4 && new DataView(bytes.buffer, bytes.byteOffset, 4).getUint32(0, true) === GLB_MAGIC;
}

/**
 * For readers of extensions built on this one (the baked format, src/io/baked): extra
 * extensions and their dependencies to register, and the document once it is flattened.
 */
export interface GltfReadHooks {
  extensions?: readonly (typeof Extension)[];
  dependencies?: Record<string, unknown>;
  onDocument?: (document: Document) => void;
}

/** Reads a .gltf (JSON) or .glb (told apart by the GLB magic, not the extension). */
export async function parseGltf(file: string, bytes: Uint8Array, hooks: GltfReadHooks = {}): Promise<RawGeometry> {
  const { json, bin } = isGlb(bytes) ? splitGlb(file, bytes) : { json: parseJson(file, bytes), bin: undefined };
  const resources = prepareResources(file, json, bin);
  checkLayout(file, json, resources);

  let document: Document;
  try {
    const io = new WebIO().setLogger(new Logger(Logger.Verbosity.ERROR)).registerExtensions([...KHRONOS_EXTENSIONS, ...(hooks.extensions ?? [])]);
    if (hooks.dependencies) io.registerDependencies(hooks.dependencies);
    // Only files that use Draco pay for loading the wasm decoder.
    if (json.extensionsUsed?.includes(DRACO)) io.registerDependencies({ 'draco3d.decoder': await getDracoDecoder() });
    document = await io.readJSON({ json: json as never, resources });
  } catch (error) {
    throw asLoadError(file, error, 'glTF');
  }
  try {
    const raw = bake(file, document);
    hooks.onDocument?.(document);
    return raw;
  } catch (error) {
    throw asLoadError(file, error, 'glTF');
  }
}

/**
 * GLB: a 12-byte header (magic, version 2, total length), a JSON chunk, then optionally a BIN
 * chunk; each chunk is (length, type, data). Lengths are checked against the bytes we have.
 */
function splitGlb(file: string, bytes: Uint8Array): { json: GltfJson; bin?: Uint8Array<ArrayBuffer> } {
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

function parseJson(file: string, bytes: Uint8Array): GltfJson {
  let value: unknown;
  try {
    value = JSON.parse(new TextDecoder().decode(bytes));
  } catch (error) {
    throw asLoadError(file, error, 'invalid glTF JSON');
  }
  if (typeof value !== 'object' || value === null || Array.isArray(value)) {
    throw new ModelLoadError(file, 'glTF JSON is not an object');
  }
  const json = value as GltfJson;
  const version = json.asset?.version;
  if (typeof version !== 'string') throw new ModelLoadError(file, "glTF JSON has no 'asset.version' (is it glTF?)");
  if (!version.startsWith('2.')) throw new ModelLoadError(file, `glTF version ${version}; only 2.x is supported`);
  return json;
}

/**
 * The buffers' bytes, keyed as gltf-transform looks them up: the GLB BIN chunk under
 * GLB_BUFFER, data: URIs decoded here (so their real size is known) under '__buffer<i>'.
 * A single dropped file cannot bring its neighbours, so external URIs are an error for
 * buffers; external images are replaced by empty ones, since we draw no textures.
 */
function prepareResources(file: string, json: GltfJson, bin: Uint8Array<ArrayBuffer> | undefined): Resources {
  const resources: Resources = {};
  if (bin) resources[GLB_BUFFER] = bin;
  (json.buffers ?? []).forEach((buffer, i) => {
    if (buffer.uri === undefined) {
      if (!bin) throw new ModelLoadError(file, `buffer ${i} has no uri and there is no GLB BIN chunk`);
      return;
    }
    if (!buffer.uri.startsWith('data:')) {
      throw new ModelLoadError(file, `buffer ${i} refers to the external file '${buffer.uri}'; use a .glb or a .gltf with embedded data: URIs`);
    }
    const key = `__buffer${i}`;
    try {
      resources[key] = decodeDataUri(buffer.uri);
    } catch (error) {
      throw asLoadError(file, error, `buffer ${i}`);
    }
    buffer.uri = key;
  });
  for (const image of json.images ?? []) {
    if (image.uri !== undefined && !image.uri.startsWith('data:')) resources[image.uri] = new Uint8Array(0);
  }
  return resources;
}

/** The bytes of a base64 `data:` URI (the only encoding glTF writers use for buffers). */
export function decodeDataUri(uri: string): Uint8Array<ArrayBuffer> {
  const comma = uri.indexOf(',');
  if (!uri.startsWith('data:') || comma < 0) throw new Error('not a data: URI');
  if (!/;base64$/i.test(uri.slice(0, comma))) throw new Error('only base64 data: URIs are supported');
  let text: string;
  try {
    text = atob(uri.slice(comma + 1));
  } catch {
    throw new Error('data: URI is not valid base64');
  }
  const out = new Uint8Array(text.length);
  for (let i = 0; i < text.length; i++) out[i] = text.charCodeAt(i);
  return out;
}

function checkLayout(file: string, json: GltfJson, resources: Resources): void {
  const fail = (what: string): never => { throw new ModelLoadError(file, what); };
  const isCount = (n: unknown): n is number => typeof n === 'number' && Number.isSafeInteger(n) && n >= 0;
  const buffers = json.buffers ?? [];
  const held = buffers.map((b, i) => {
    const data = resources[b.uri ?? GLB_BUFFER];
    if (!isCount(b.byteLength)) fail(`buffer ${i} has no valid byteLength`);
    // EXT_meshopt_compression: a fallback buffer holds no bytes; decoding fills its views.
    if (b.extensions?.[MESHOPT]?.fallback === true && b.uri === undefined) return b.byteLength as number;
    if (data.length < (b.byteLength as number)) fail(`buffer ${i} declares ${b.byteLength} bytes but holds ${data.length}`);
    return data.length;
  });
  const views = json.bufferViews ?? [];
  views.forEach((v, i) => {
    if (!isCount(v.buffer) || v.buffer >= buffers.length) fail(`bufferView ${i} refers to missing buffer ${v.buffer}`);
    const offset = v.byteOffset ?? 0;
    if (!isCount(offset) || !isCount(v.byteLength)) fail(`bufferView ${i} has an invalid byteOffset or byteLength`);
    const end = offset + (v.byteLength as number);
    if (end > held[v.buffer as number]) {
      fail(`bufferView ${i} ends at byte ${end} but buffer ${v.buffer} holds ${held[v.buffer as number]}`);
    }
    const m = v.extensions?.[MESHOPT];
    if (m) {
      // The compressed bytes must lie in a real buffer, and decode to exactly the view.
      if (!isCount(m.buffer) || m.buffer >= buffers.length || !isCount(m.byteLength) || !isCount(m.byteOffset ?? 0)) fail(`bufferView ${i} ${MESHOPT} has an invalid buffer range`);
      if ((m.byteOffset ?? 0) + (m.byteLength as number) > resources[buffers[m.buffer as number].uri ?? GLB_BUFFER].length) fail(`bufferView ${i} ${MESHOPT} reads past the end of buffer ${m.buffer}`);
      if (!isCount(m.count) || !isCount(m.byteStride) || m.count * m.byteStride !== v.byteLength) fail(`bufferView ${i} ${MESHOPT} decodes to count x byteStride bytes, not its byteLength ${v.byteLength}`);
    }
  });
  const inView = (what: string, viewIndex: unknown, offset: unknown, count: number, elementBytes: number, stride?: number) => {
    if (!isCount(viewIndex) || viewIndex >= views.length) fail(`${what} refers to missing bufferView ${String(viewIndex)}`);
    const start = offset ?? 0;
    if (!isCount(start)) fail(`${what} has an invalid byteOffset`);
    if (count === 0) return;
    const view = views[viewIndex as number];
    const step = stride ?? view.byteStride ?? elementBytes;
    const end = (start as number) + step * (count - 1) + elementBytes;
    if (end > (view.byteLength as number)) {
      fail(`${what} reads ${end - (view.byteLength as number)} bytes past the end of bufferView ${viewIndex}`);
    }
  };
  (json.accessors ?? []).forEach((a, i) => {
    const componentBytes = COMPONENT_BYTES[a.componentType ?? -1];
    const components = TYPE_COMPONENTS[a.type ?? ''];
    if (!componentBytes || !components) fail(`accessor ${i} has an invalid componentType or type`);
    if (!isCount(a.count)) fail(`accessor ${i} has an invalid count`);
    const count = a.count as number;
    const elementBytes = componentBytes * components;
    if (a.bufferView !== undefined) inView(`accessor ${i}`, a.bufferView, a.byteOffset, count, elementBytes);
    else if (count * elementBytes > MAX_UNBACKED_BYTES) fail(`accessor ${i} declares ${count} elements with no data behind them`);
    if (a.sparse) {
      const s = a.sparse;
      if (!isCount(s.count) || s.count > count) fail(`accessor ${i} has an invalid sparse count`);
      const indexBytes = COMPONENT_BYTES[s.indices?.componentType ?? -1];
      if (!indexBytes) fail(`accessor ${i} has an invalid sparse index type`);
      inView(`accessor ${i} sparse indices`, s.indices?.bufferView, s.indices?.byteOffset, s.count as number, indexBytes, indexBytes);
      inView(`accessor ${i} sparse values`, s.values?.bufferView, s.values?.byteOffset, s.count as number, elementBytes, elementBytes);
    }
  });
}

/** Merges the triangles of the default scene (or, without scenes, of every mesh) into one soup of indexed parts. */
function bake(file: string, document: Document): RawGeometry {
  const root = document.getRoot();
  const scene = root.getDefaultScene() ?? root.listScenes()[0];
  const instances: { node: GltfNode | null; mesh: NonNullable<ReturnType<GltfNode['getMesh']>> }[] = [];
  if (scene) {
    scene.traverse((node) => {
      const mesh = node.getMesh();
      if (mesh) instances.push({ node, mesh });
    });
  } else {
    // A file may hold meshes without instantiating them (a mesh library); show them untransformed.
    for (const mesh of root.listMeshes()) instances.push({ node: null, mesh });
  }

  const positions: number[] = [];
  const normals: number[] = [];
  const indices: number[] = [];
  let allNormals = true;
  let skipped = 0;
  for (const { node, mesh } of instances) {
    const m = node ? node.getWorldMatrix() : [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1];
    mesh.listPrimitives().forEach((primitive, p) => {
      const where = `mesh '${mesh.getName() || root.listMeshes().indexOf(mesh)}' primitive ${p}`;
      const triangles = primitiveTriangles(primitive, where);
      const position = primitive.getAttribute('POSITION');
      if (!triangles || !position) { skipped++; return; }
      const base = positions.length / 3;
      const src = readVec3(position, `${where} POSITION`);
      const normal = primitive.getAttribute('NORMAL');
      const nsrc = normal && normal.getCount() === position.getCount() ? readVec3(normal, `${where} NORMAL`) : null;
      if (!nsrc) allNormals = false;
      appendTransformed(src, nsrc, m, positions, normals);
      // glTF: a node whose world matrix has a negative determinant mirrors its meshes, and its
      // triangles' front faces are then clockwise. Swap two corners to keep them counter-clockwise.
      const flip = determinant3(m) < 0;
      const count = position.getCount();
      for (let t = 0; t < triangles.length; t += 3) {
        const a = triangles[t], b = triangles[t + 1], c = triangles[t + 2];
        for (const v of [a, b, c]) {
          if (!Number.isInteger(v) || v < 0 || v >= count) {
            throw new ModelLoadError(file, `${where}: index ${v} outside its ${count} vertices`);
          }
        }
        if (flip) indices.push(base + a, base + c, base + b);
        else indices.push(base + a, base + b, base + c);
      }
    });
  }
  if (indices.length === 0) {
    const why = skipped > 0 ? ` (${skipped} primitives are points or lines, or have no POSITION)` : '';
    throw new ModelLoadError(file, `glTF has no triangles to draw${why}`);
  }
  const out: RawGeometry = { positions: Float32Array.from(positions), indices: Uint32Array.from(indices) };
  if (allNormals) out.normals = Float32Array.from(normals);
  return out;
}

/** The primitive's triangles as vertex indices (strips and fans converted), or null to skip it. */
export function primitiveTriangles(primitive: Primitive, where: string): ArrayLike<number> | null {
  const mode = primitive.getMode();
  if (mode !== MODE_TRIANGLES && mode !== MODE_STRIP && mode !== MODE_FAN) return null;
  const position = primitive.getAttribute('POSITION');
  if (!position) return null;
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

/**
 * Positions by the column-major world matrix m; normals by the cofactor matrix of its 3x3
 * part, which is det * inverse-transpose: the same direction as the inverse-transpose up to
 * the sign of det (corrected here), without dividing by a determinant that may be tiny.
 * Lengths are normalised later by prepareModel.
 */
function appendTransformed(p: ArrayLike<number>, n: ArrayLike<number> | null, m: ArrayLike<number>, outP: number[], outN: number[]): void {
  for (let i = 0; i < p.length; i += 3) {
    const x = p[i], y = p[i + 1], z = p[i + 2];
    outP.push(
      m[0] * x + m[4] * y + m[8] * z + m[12],
      m[1] * x + m[5] * y + m[9] * z + m[13],
      m[2] * x + m[6] * y + m[10] * z + m[14],
    );
  }
  if (!n) return;
  // a(row, col) = m[col * 4 + row]
  const a00 = m[0], a10 = m[1], a20 = m[2], a01 = m[4], a11 = m[5], a21 = m[6], a02 = m[8], a12 = m[9], a22 = m[10];
  const c00 = a11 * a22 - a12 * a21, c01 = a12 * a20 - a10 * a22, c02 = a10 * a21 - a11 * a20;
  const c10 = a02 * a21 - a01 * a22, c11 = a00 * a22 - a02 * a20, c12 = a01 * a20 - a00 * a21;
  const c20 = a01 * a12 - a02 * a11, c21 = a02 * a10 - a00 * a12, c22 = a00 * a11 - a01 * a10;
  const s = determinant3(m) < 0 ? -1 : 1;
  for (let i = 0; i < n.length; i += 3) {
    const x = n[i], y = n[i + 1], z = n[i + 2];
    outN.push(
      s * (c00 * x + c01 * y + c02 * z),
      s * (c10 * x + c11 * y + c12 * z),
      s * (c20 * x + c21 * y + c22 * z),
    );
  }
}

function determinant3(m: ArrayLike<number>): number {
  return m[0] * (m[5] * m[10] - m[9] * m[6]) - m[4] * (m[1] * m[10] - m[9] * m[2]) + m[8] * (m[1] * m[6] - m[5] * m[2]);
}
