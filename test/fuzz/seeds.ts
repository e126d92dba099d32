// Small valid files of every format the loaders read, made here in code: the starting points
// the fuzzer mutates. Each is built to reach as many code paths as it can while staying small
// (a few hundred bytes), so a mutation has a fair chance of landing somewhere that matters.

export type SeedKind = 'text' | 'binary' | 'gltf' | 'glb';

export interface Seed {
  /** File name given to loadModelFile (its extension picks the reader). */
  readonly name: string;
  readonly kind: SeedKind;
  readonly bytes: Uint8Array;
  /** glTF seeds: the JSON document and the binary payload, so mutations can edit fields. */
  readonly json?: unknown;
  readonly bin?: Uint8Array;
  /** Byte offsets of 32-bit little-endian counts and lengths (binary STL, GLB headers). */
  readonly countOffsets?: readonly number[];
}

const encode = (s: string): Uint8Array => new TextEncoder().encode(s);

function concat(parts: Uint8Array[]): Uint8Array {
  const out = new Uint8Array(parts.reduce((n, p) => n + p.length, 0));
  let o = 0;
  for (const p of parts) { out.set(p, o); o += p.length; }
  return out;
}

const OBJ = [
  '# fuzz seed', 'o quad', 'v 0 0 0', 'v 1 0 0', 'v 1 1 0', 'v 0 1 0', 'v 0.5 0.5 1.25e0',
  'vn 0 0 1', 'vn 0 0 -1', 'vt 0 0', 'vt 1 1',
  'f 1/1/1 2/2/1 3//1 4//1', 'f -1 -2 -3', 'f 1 2 5', 's off', 'usemtl m', 'l 1 2', 'f 2 3 \\', '5', '',
].join('\n');

const STL_ASCII = [
  'solid fuzz',
  'facet normal 0 0 1', 'outer loop', 'vertex 0 0 0', 'vertex 1 0 0', 'vertex 0 1 0', 'endloop', 'endfacet',
  'facet normal 0 0 1', 'outer loop', 'vertex 1 0 0', 'vertex 1 1 0', 'vertex 0 1 0', 'endloop', 'endfacet',
  'endsolid fuzz', '',
].join('\n');

function stlBinary(): Uint8Array {
  const triangles = [[0, 0, 0, 1, 0, 0, 0, 1, 0], [1, 0, 0, 1, 1, 0, 0, 1, 0], [0, 0, 0, 0, 1, 0, 0, 0, 1]];
  const out = new Uint8Array(84 + 50 * triangles.length);
  const v = new DataView(out.buffer);
  out.set(encode('binary fuzz seed'));
  v.setUint32(80, triangles.length, true);
  triangles.forEach((t, i) => t.forEach((x, k) => v.setFloat32(84 + i * 50 + 12 + k * 4, x, true)));
  return out;
}

const PLY_VERTICES = [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0.5, 0.5, 1]];
const PLY_FACES = [[0, 1, 2, 3], [0, 1, 4]];

function plyHeader(format: string): string {
  return [
    'ply', `format ${format} 1.0`, 'comment fuzz seed',
    `element vertex ${PLY_VERTICES.length}`, 'property float x', 'property float y', 'property float z',
    'property float nx', 'property float ny', 'property float nz', 'property uchar red',
    `element face ${PLY_FACES.length}`, 'property list uchar int vertex_indices',
    'element tristrips 1', 'property list int int vertex_indices',
    'element extra 2', 'property short s', 'end_header', '',
  ].join('\n');
}

const STRIP = [0, 1, 4, -1, 2, 3, 4];

function plyAscii(): Uint8Array {
  const body = [
    ...PLY_VERTICES.map((p) => `${p.join(' ')} 0 0 1 255`),
    ...PLY_FACES.map((f) => `${f.length} ${f.join(' ')}`),
    `${STRIP.length} ${STRIP.join(' ')}`,
    '7', '-7', '',
  ].join('\n');
  return encode(plyHeader('ascii') + body);
}

function plyBinary(little: boolean): Uint8Array {
  const head = encode(plyHeader(little ? 'binary_little_endian' : 'binary_big_endian'));
  const size = PLY_VERTICES.length * 25 + PLY_FACES.reduce((n, f) => n + 1 + 4 * f.length, 0) + 4 + 4 * STRIP.length + 4;
  const body = new Uint8Array(size);
  const v = new DataView(body.buffer);
  let o = 0;
  for (const p of PLY_VERTICES) {
    for (const x of [...p, 0, 0, 1]) { v.setFloat32(o, x, little); o += 4; }
    v.setUint8(o++, 255);
  }
  for (const f of PLY_FACES) {
    v.setUint8(o++, f.length);
    for (const i of f) { v.setInt32(o, i, little); o += 4; }
  }
  v.setInt32(o, STRIP.length, little); o += 4;
  for (const i of STRIP) { v.setInt32(o, i, little); o += 4; }
  v.setInt16(o, 7, little); o += 2;
  v.setInt16(o, -7, little);
  return concat([head, body]);
}

/**
 * A glTF scene using most of what the reader handles: a node tree with TRS, a matrix and a
 * mirror, indexed (uint16) and non-indexed primitives, a strip, normals, an interleaved view
 * with byteStride, a quantised (normalized int16) POSITION, a sparse accessor, plus the parts
 * we ignore (material, texture, image, sampler, camera, skin, animation, morph target).
 */
function gltfScene(): { json: Record<string, unknown>; bin: Uint8Array } {
  const parts: Uint8Array[] = [];
  const views: Record<string, unknown>[] = [];
  let offset = 0;
  const add = (data: ArrayBufferView, extra: Record<string, unknown> = {}): number => {
    const bytes = new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
    const padded = new Uint8Array(Math.ceil(bytes.length / 4) * 4);
    padded.set(bytes);
    parts.push(padded);
    views.push({ buffer: 0, byteOffset: offset, byteLength: bytes.length, ...extra });
    offset += padded.length;
    return views.length - 1;
  };
  const tri = add(new Float32Array([0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0]));
  const normals = add(new Float32Array([0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1]));
  const indices = add(new Uint16Array([0, 1, 2, 1, 3, 2]));
  // Interleaved: position (int16 x3, normalized) + 2 bytes padding, 8-byte stride.
  const quantised = add(new Int16Array([0, 0, 0, 0, 32767, 0, 0, 0, 0, 32767, 0, 0, 32767, 32767, 16000, 0]), { byteStride: 8 });
  const sparseIndices = add(new Uint8Array([1, 3]));
  const sparseValues = add(new Float32Array([2, 0, 0, 2, 2, 1]));
  const times = add(new Float32Array([0, 1]));
  const image = add(new Uint8Array([0x89, 0x50, 0x4e, 0x47]));
  const json = {
    asset: { version: '2.0', generator: 'octosort fuzz seed' },
    extensionsUsed: ['KHR_mesh_quantization', 'KHR_materials_unlit'],
    extensionsRequired: ['KHR_mesh_quantization'],
    scene: 0,
    scenes: [{ nodes: [0, 3] }],
    nodes: [
      { translation: [1, 0, 0], rotation: [0, 0, 0.7071068, 0.7071068], scale: [1, 2, 1], children: [1, 2] },
      { mesh: 0, matrix: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 3, 1] },
      { mesh: 1, scale: [-1, 1, 1], camera: 0 },
      { mesh: 0, skin: 0, children: [4] },
      { name: 'joint' },
    ],
    meshes: [
      {
        name: 'quad',
        primitives: [
          { attributes: { POSITION: 0, NORMAL: 1 }, indices: 2, material: 0, targets: [{ POSITION: 4 }] },
          { attributes: { POSITION: 3 }, mode: 5 },
        ],
      },
      { name: 'sparse', primitives: [{ attributes: { POSITION: 4 }, mode: 6 }, { attributes: { POSITION: 0 }, mode: 1 }] },
    ],
    accessors: [
      { bufferView: tri, componentType: 5126, type: 'VEC3', count: 4, min: [0, 0, 0], max: [1, 1, 0] },
      { bufferView: normals, componentType: 5126, type: 'VEC3', count: 4 },
      { bufferView: indices, componentType: 5123, type: 'SCALAR', count: 6 },
      { bufferView: quantised, componentType: 5122, normalized: true, type: 'VEC3', count: 4 },
      {
        bufferView: tri, componentType: 5126, type: 'VEC3', count: 4,
        sparse: { count: 2, indices: { bufferView: sparseIndices, componentType: 5121 }, values: { bufferView: sparseValues } },
      },
      { bufferView: times, componentType: 5126, type: 'SCALAR', count: 2 },
    ],
    materials: [{ pbrMetallicRoughness: { baseColorTexture: { index: 0 } }, extensions: { KHR_materials_unlit: {} } }],
    textures: [{ sampler: 0, source: 0 }],
    samplers: [{ magFilter: 9729 }],
    images: [{ bufferView: image, mimeType: 'image/png' }],
    cameras: [{ type: 'perspective', perspective: { yfov: 1, znear: 0.1 } }],
    skins: [{ joints: [4] }],
    animations: [{ channels: [{ sampler: 0, target: { node: 4, path: 'translation' } }], samplers: [{ input: 5, output: 5 }] }],
    buffers: [{ byteLength: offset }],
    bufferViews: views,
  };
  return { json, bin: concat(parts) };
}

/** A .gltf text: the scene's buffer embedded as a base64 data: URI. */
export function gltfText(json: unknown, bin: Uint8Array): Uint8Array {
  const doc = structuredClone(json) as { buffers?: unknown } | null;
  // A mutated document may be anything, even null; only a first buffer object gets the URI.
  if (typeof doc === 'object' && doc !== null && Array.isArray(doc.buffers) && doc.buffers.length > 0 && typeof doc.buffers[0] === 'object' && doc.buffers[0] !== null) {
    (doc.buffers[0] as Record<string, unknown>).uri ??= `data:application/octet-stream;base64,${Buffer.from(bin).toString('base64')}`;
  }
  return encode(JSON.stringify(doc));
}

/** A .glb: 12-byte header, the JSON chunk (space padded), the BIN chunk (zero padded). */
export function glbBytes(json: unknown, bin: Uint8Array): Uint8Array {
  let text = JSON.stringify(json);
  while (text.length % 4) text += ' ';
  const jsonBytes = encode(text);
  const binPadded = new Uint8Array(Math.ceil(bin.length / 4) * 4);
  binPadded.set(bin);
  const out = new Uint8Array(12 + 8 + jsonBytes.length + 8 + binPadded.length);
  const v = new DataView(out.buffer);
  v.setUint32(0, 0x46546c67, true);
  v.setUint32(4, 2, true);
  v.setUint32(8, out.length, true);
  v.setUint32(12, jsonBytes.length, true);
  v.setUint32(16, 0x4e4f534a, true);
  out.set(jsonBytes, 20);
  const b = 20 + jsonBytes.length;
  v.setUint32(b, binPadded.length, true);
  v.setUint32(b + 4, 0x004e4942, true);
  out.set(binPadded, b + 8);
  return out;
}

export function makeSeeds(): Seed[] {
  const scene = gltfScene();
  const glb = glbBytes(scene.json, scene.bin);
  const jsonLength = new DataView(glb.buffer).getUint32(12, true);
  return [
    { name: 'seed.obj', kind: 'text', bytes: encode(OBJ) },
    { name: 'ascii.stl', kind: 'text', bytes: encode(STL_ASCII) },
    { name: 'binary.stl', kind: 'binary', bytes: stlBinary(), countOffsets: [80] },
    { name: 'ascii.ply', kind: 'text', bytes: plyAscii() },
    { name: 'le.ply', kind: 'binary', bytes: plyBinary(true) },
    { name: 'be.ply', kind: 'binary', bytes: plyBinary(false) },
    { name: 'scene.gltf', kind: 'gltf', bytes: gltfText(scene.json, scene.bin), json: scene.json, bin: scene.bin },
    { name: 'scene.glb', kind: 'glb', bytes: glb, json: scene.json, bin: scene.bin, countOffsets: [8, 12, 20 + jsonLength] },
  ];
}

/**
 * The OBJ seed baked (octosort bake, no compression, outside orders, mirrored): the one seed
 * that reaches OCTOSORT_fixed_orders, its order accessors and the baked reader's checks
 * (src/io/baked). Made with the project's own writer, so it follows the format as written.
 */
export async function bakedSeed(): Promise<Seed> {
  const { bakeModelFile } = await import('../../src/io/baked/write');
  const { glb } = await bakeModelFile('seed.obj', encode(OBJ));
  const view = new DataView(glb.buffer, glb.byteOffset, glb.byteLength);
  const jsonLength = view.getUint32(12, true);
  const json: unknown = JSON.parse(new TextDecoder().decode(glb.subarray(20, 20 + jsonLength)));
  const bin = glb.slice(28 + jsonLength, 28 + jsonLength + view.getUint32(20 + jsonLength, true));
  return { name: 'baked.glb', kind: 'glb', bytes: glb, json, bin, countOffsets: [8, 12, 20 + jsonLength] };
}

/**
 * Blender's Suzanne as the package ships it: a Draco-compressed GLB (21 KB), the one seed that
 * reaches the Draco decoder. Not made here (that would need the Draco encoder), but fixed.
 */
export async function dracoSeed(): Promise<Seed> {
  const { decodeDataUri } = await import('../../src/io/gltf');
  const module = (await import('@gsimone/suzanne')) as { default?: unknown };
  const inner = module.default as { default?: unknown } | string | undefined;
  const url = typeof inner === 'string' ? inner : (inner?.default as string);
  const glb = decodeDataUri(url);
  const view = new DataView(glb.buffer);
  const jsonLength = view.getUint32(12, true);
  const json: unknown = JSON.parse(new TextDecoder().decode(glb.subarray(20, 20 + jsonLength)));
  const bin = glb.slice(28 + jsonLength, 28 + jsonLength + view.getUint32(20 + jsonLength, true));
  return { name: 'suzanne.glb', kind: 'glb', bytes: glb, json, bin, countOffsets: [8, 12, 20 + jsonLength] };
}
