// Writes the baked format: a GLB whose triangle primitives carry OCTOSORT_fixed_orders
// (docs/OCTOSORT_fixed_orders/README.md). A glTF input keeps its scene: nodes and their
// transforms, names, materials, several meshes, meshes shared by several nodes; each
// primitive gets its own orders in its own (local) space, which is what a renderer that
// draws it with its node's transform needs. OBJ, STL and PLY become one mesh on one node.
import { Accessor, Document, GLB_BUFFER, Logger, Primitive, WebIO, type Mesh as GltfMesh } from '@gltf-transform/core';
import { EXTMeshoptCompression, KHRONOS_EXTENSIONS } from '@gltf-transform/extensions';
import type { RawGeometry } from '../../core/mesh';
import { OCTANTS, OUTSIDE_ORDER_COUNT } from '../../core/orders';
import type { SplitMode } from '../../core/split/index';
import { decodeDataUri } from '../data-uri';
import { getDracoDecoder } from '../draco';
import { asLoadError, ModelLoadError } from '../errors';
import { parseGltf, primitiveTriangles, readGltfJson, readVec3 } from '../gltf';
import { DRACO, MESHOPT } from '../gltf-shape';
import { isObject, own, type JsonObject } from '../json-fields';
import { extensionOf, modelNameOf, parseModelFile } from '../load';
import { bakePart, type BakedPart, type BakePartOptions } from './bake-part';
import { OCTANT_SIGNS, OUTSIDE_SIGNS } from './check';
import { mirroredOrder } from './mirror';
import { triangleCentroids } from '../../core/sort/triangle-keys';
import type { Vec3 } from '../../core/vec';
import { OctosortFixedOrders, OCTOSORT_FIXED_ORDERS, PIECE_TABLE_VERSION, type BakedOrders } from './extension';
import { packPieceClipPlanes } from '../../core/split/piece-clip-pack';
import { getMeshoptDecoder, getMeshoptEncoder } from './meshopt';

export type Compression = 'none' | 'meshopt';

export interface BakeOptions {
  /** Preprocessing (split) before the orders are built. Default 'none'. */
  readonly prepare?: SplitMode;
  /** Also store the 18 outside orders. Default true. */
  readonly outside?: boolean;
  /**
   * Store half of the orders and let the reader mirror the rest (mirror.ts): about half the
   * order bytes for one key pass per order on load. Default true.
   */
  readonly mirrored?: boolean;
  readonly compress?: Compression;
  /**
   * 'key' (default): orders sorted by s·centroid. 'repaired': order repair's orders (core
   * order-repair.ts; what `octosort:orders=repaired` draws), so the reader skips the repair's
   * build time (0.4-10 ms per triangle); the file says `repaired: true` and the reader checks
   * each order against the repair's bounds. Mirrored only where the reader's mirror gives
   * exactly the stored order's pair (otherwise all orders are stored; `BakeReport.mirrored`).
   */
  readonly orders?: 'key' | 'repaired';
}

export interface BakeReport {
  readonly primitives: number;
  readonly triangles: number;
  readonly trianglesIn: number;
  /** Primitives stored with only half of their orders (BakeOptions.mirrored; repaired orders only where the mirror is exact). */
  readonly mirrored: number;
  /** Things the bake had to give up, one line each (attributes dropped by a split). */
  readonly warnings: readonly string[];
}

export interface BakeResult {
  readonly glb: Uint8Array;
  readonly report: BakeReport;
}

const TRIANGLE_MODES = new Set<number>([Primitive.Mode.TRIANGLES, Primitive.Mode.TRIANGLE_STRIP, Primitive.Mode.TRIANGLE_FAN]);

/** Bakes the model file `name` (OBJ, STL, PLY, glTF, GLB) to a baked GLB. Errors are ModelLoadErrors naming `name`. */
export async function bakeModelFile(name: string, bytes: Uint8Array, options: BakeOptions = {}): Promise<BakeResult> {
  const ext = extensionOf(name);
  let document: Document;
  let report: BakeReport;
  try {
    if (ext === '.gltf' || ext === '.glb') {
      document = await readWholeDocument(name, bytes);
      report = bakeDocument(name, document, options);
    } else {
      ({ document, report } = documentFromGeometry(name, await parseModelFile(name, bytes), options));
    }
    return { glb: await writeBakedGlb(document, options.compress ?? 'none'), report };
  } catch (error) {
    throw asLoadError(name, error, 'bake');
  }
}

/**
 * The whole input document, for a bake that keeps the scene (nodes, names, materials,
 * textures). The loader's reader (gltf.ts) hands gltf-transform only the checked subset that
 * draws the mesh; so first that reader checks the geometry (every field, reference and byte
 * range of what is drawn, and the memory budget), then gltf-transform reads the whole file.
 * What the check does not cover (materials, textures, images) is the bake's own input, read
 * from the user's asset pipeline: a failure there is reported as a bake error, never drawn.
 * Buffers must be embedded (as for loading); an external image is stood in by an empty one,
 * which bakeDocument leaves out with a warning.
 */
async function readWholeDocument(name: string, bytes: Uint8Array): Promise<Document> {
  await parseGltf(name, bytes);
  const { json: checked, bin } = readGltfJson(name, bytes);
  const json = structuredClone(checked) as { [key: string]: unknown };
  const resources: Record<string, Uint8Array> = {};
  if (bin) resources[GLB_BUFFER] = bin;
  const list = (key: string): JsonObject[] => (Array.isArray(json[key]) ? (json[key] as unknown[]).filter(isObject) : []);
  list('buffers').forEach((buffer, i) => {
    const uri = own(buffer, 'uri');
    if (typeof uri !== 'string') return;
    if (!uri.startsWith('data:')) throw new ModelLoadError(name, `buffers[${i}].uri refers to the external file '${uri.slice(0, 40)}'; use a .glb or a .gltf with embedded data: URIs`);
    // gltf-transform reads a uri starting with '__' from the resources and keeps no URI for it.
    const key = `__buffer${i}`;
    resources[key] = decodeDataUri(uri);
    (buffer as { uri: string }).uri = key;
  });
  for (const image of list('images')) {
    const uri = own(image, 'uri');
    if (typeof uri === 'string' && !uri.startsWith('data:')) resources[uri] = new Uint8Array(0);
  }
  const used = Array.isArray(json.extensionsUsed) ? json.extensionsUsed : [];
  const io = new WebIO().setLogger(new Logger(Logger.Verbosity.ERROR)).registerExtensions([...KHRONOS_EXTENSIONS, EXTMeshoptCompression, OctosortFixedOrders]);
  if (used.includes(DRACO)) io.registerDependencies({ 'draco3d.decoder': await getDracoDecoder() });
  if (used.includes(MESHOPT)) io.registerDependencies({ 'meshopt.decoder': await getMeshoptDecoder() });
  return io.readJSON({ json: json as never, resources: resources as never });
}

/** A baked document of one mesh on one node from raw geometry (the OBJ, STL, PLY path; also builtin models). */
export function documentFromGeometry(name: string, raw: RawGeometry, options: BakeOptions = {}): { document: Document; report: BakeReport } {
  const document = new Document();
  const buffer = document.createBuffer();
  const part = bakePart(modelNameOf(name), raw, partOptions(options));
  const primitive = document.createPrimitive()
    .setAttribute('POSITION', document.createAccessor().setType('VEC3').setArray(plain(part.positions)).setBuffer(buffer))
    .setAttribute('NORMAL', document.createAccessor().setType('VEC3').setArray(plain(part.normals)).setBuffer(buffer))
    .setIndices(indexAccessor(document, part.indices, part.positions.length / 3));
  const mirrored = attachOrders(document, primitive, part, options.mirrored ?? true);
  const mesh = document.createMesh(modelNameOf(name)).addPrimitive(primitive);
  document.createScene().addChild(document.createNode(modelNameOf(name)).setMesh(mesh));
  const T = part.indices.length / 3;
  return { document, report: { primitives: 1, triangles: T, trianglesIn: part.model.report.sourceTriangles, mirrored: mirrored ? 1 : 0, warnings: flatWarning(part, modelNameOf(name)) } };
}

/**
 * Adds the orders to every triangle primitive of a glTF document, in place. Nodes, names,
 * materials and the scene stay; what fixed orders cannot serve is refused: skins and morph
 * targets move the triangles at run time, and animation moves nodes (which the orders would
 * survive, but a baked asset that animates is not what this format is for: say so, not guess).
 */
export function bakeDocument(name: string, document: Document, options: BakeOptions = {}): BakeReport {
  const root = document.getRoot();
  const refuse = (what: string) => { throw new ModelLoadError(name, `cannot bake ${what}: fixed triangle orders need a static mesh (remove it first)`); };
  if (root.listSkins().length) refuse(`${root.listSkins().length} skin(s)`);
  if (root.listAnimations().length) refuse(`${root.listAnimations().length} animation(s)`);
  for (const mesh of root.listMeshes()) {
    if (mesh.listPrimitives().some((p) => p.listTargets().length > 0)) refuse(`morph targets (mesh '${mesh.getName()}')`);
  }
  // Compression extensions of the input are decoded on read; the output is written plain or
  // with meshopt, never re-encoded with an encoder we do not ship.
  for (const ext of root.listExtensionsUsed()) {
    if (ext.extensionName === 'KHR_draco_mesh_compression' || ext.extensionName === 'EXT_meshopt_compression') ext.dispose();
  }
  const warnings: string[] = [];
  // The reader (gltf.ts) stands in an empty image for each external one, since one dropped
  // file cannot bring its neighbours; written out, it would be a broken image.
  for (const texture of root.listTextures()) {
    const image = texture.getImage();
    if (!image || image.byteLength === 0) {
      warnings.push(`texture '${texture.getName() || texture.getURI()}' refers to an external image that was not read; left out (use a .glb or embedded images)`);
      texture.dispose();
    }
  }
  let primitives = 0, triangles = 0, trianglesIn = 0, mirrored = 0;
  root.listMeshes().forEach((mesh, m) => {
    mesh.listPrimitives().forEach((primitive, p) => {
      const where = `mesh '${mesh.getName() || m}' primitive ${p}`;
      const position = primitive.getAttribute('POSITION');
      const tris = TRIANGLE_MODES.has(primitive.getMode()) && position ? primitiveTriangles(primitive, primitive.getMode(), where) : null;
      if (!tris || !position) return; // points and lines stay as they are
      const normal = primitive.getAttribute('NORMAL');
      const raw: RawGeometry = {
        positions: readVec3(position, `${where} POSITION`),
        indices: tris,
        normals: normal && normal.getCount() === position.getCount() ? readVec3(normal, `${where} NORMAL`) : undefined,
      };
      const part = bakePart(`${name} ${where}`, raw, partOptions(options));
      dropOldOrders(document, primitive);
      replaceGeometry(document, mesh, primitive, part, warnings, where);
      if (attachOrders(document, primitive, part, options.mirrored ?? true)) mirrored++;
      warnings.push(...flatWarning(part, where));
      primitives++;
      triangles += part.indices.length / 3;
      trianglesIn += part.model.report.sourceTriangles;
    });
  });
  if (primitives === 0) throw new ModelLoadError(name, 'has no triangle primitives to bake');
  onOneBuffer(document);
  return { primitives, triangles, trianglesIn, mirrored, warnings };
}

function flatWarning(part: BakedPart, where: string): string[] {
  return part.droppedFlat ? [`${where}: left out ${part.droppedFlat} zero-area piece(s) of the split (they draw nothing, and the loader would drop them)`] : [];
}

function partOptions(options: BakeOptions): BakePartOptions {
  const orders = options.orders ?? 'key';
  if (orders !== 'key' && orders !== 'repaired') throw new RangeError(`bake: orders '${String(orders)}' is not 'key' or 'repaired'`);
  return { prepare: options.prepare ?? 'none', outside: options.outside ?? true, orders };
}

/**
 * The part's triangles become the primitive's (indexed TRIANGLES). When no vertex moved or
 * was added, every attribute still fits and is kept (POSITION bit for bit); a split made new
 * vertices, for which we know positions and normals only: the other attributes (texture
 * coordinates, colours, tangents) are dropped, with a warning.
 */
function replaceGeometry(document: Document, _mesh: GltfMesh, primitive: Primitive, part: BakedPart, warnings: string[], where: string): void {
  const buffer = document.getRoot().listBuffers()[0] ?? document.createBuffer();
  const old = new Set<Accessor>(primitive.listAttributes());
  const oldIndices = primitive.getIndices();
  if (oldIndices) old.add(oldIndices);
  const vertexCount = part.positions.length / 3;
  if (!part.sameVertices) {
    const dropped = primitive.listSemantics().filter((s) => s !== 'POSITION' && s !== 'NORMAL');
    for (const s of dropped) primitive.setAttribute(s, null);
    if (dropped.length) warnings.push(`${where}: the split added vertices; dropped ${dropped.join(', ')} (only positions and normals are interpolated)`);
    primitive.setAttribute('POSITION', document.createAccessor().setType('VEC3').setArray(plain(part.positions)).setBuffer(buffer));
    primitive.setAttribute('NORMAL', document.createAccessor().setType('VEC3').setArray(plain(part.normals)).setBuffer(buffer));
  } else if (!primitive.getAttribute('NORMAL') || primitive.getAttribute('NORMAL')?.getCount() !== vertexCount) {
    primitive.setAttribute('NORMAL', document.createAccessor().setType('VEC3').setArray(plain(part.normals)).setBuffer(buffer));
  }
  primitive.setMode(Primitive.Mode.TRIANGLES).setIndices(indexAccessor(document, part.indices, vertexCount));
  for (const a of old) if (a.listParents().every((p) => p === document.getRoot())) a.dispose();
}

/** A re-baked file's previous orders: removed with their accessors, so none are left behind unused. */
function dropOldOrders(document: Document, primitive: Primitive): void {
  const old = primitive.getExtension<BakedOrders>(OCTOSORT_FIXED_ORDERS);
  if (!old) return;
  const accessors = [...old.listOctants(), ...old.listOutside(), ...old.listPieceAccessors()];
  primitive.setExtension(OCTOSORT_FIXED_ORDERS, null);
  old.dispose();
  for (const a of accessors) if (a.listParents().every((p) => p === document.getRoot())) a.dispose();
}

function indexAccessor(document: Document, indices: Uint32Array, vertexCount: number): Accessor {
  const array = vertexCount <= 65536 ? Uint16Array.from(indices) : plain(indices);
  return document.createAccessor().setType('SCALAR').setArray(array).setBuffer(document.getRoot().listBuffers()[0]);
}

/**
 * The orders as SCALAR accessors of the narrowest unsigned type that holds a triangle id;
 * mirrored, only octants 0..3 and outside orders 0..8 (the others are their mirrors).
 * Returns whether the orders were stored mirrored: key orders always when asked; repaired
 * ones only when the reader's mirror (mirror.ts: reversal, runs of equal s·centroid keys kept
 * in id order) is exactly each pair's other order (mirrorIsExact). Ties of the repaired keys
 * are not those of s·centroid where a key moved, and the keys themselves are not stored.
 */
function attachOrders(document: Document, primitive: Primitive, part: BakedPart, wantMirrored: boolean): boolean {
  const mirrored = wantMirrored && (!part.repaired || mirrorIsExact(part));
  const ext = document.createExtension(OctosortFixedOrders);
  const buffer = document.getRoot().listBuffers()[0];
  const T = part.indices.length / 3;
  const accessor = (all: Uint32Array, i: number, name: string) => {
    const values = all.subarray(i * T, (i + 1) * T);
    return document.createAccessor(name).setType('SCALAR').setBuffer(buffer)
      .setArray(T <= 65536 ? Uint16Array.from(values) : plain(values.slice()));
  };
  const orders = ext.createBakedOrders().setMirrored(mirrored);
  const octants = mirrored ? OCTANTS / 2 : OCTANTS, outside = mirrored ? OUTSIDE_ORDER_COUNT / 2 : OUTSIDE_ORDER_COUNT;
  for (let o = 0; o < octants; o++) orders.addOctant(accessor(part.octants, o, `octosort octant ${o}`));
  if (part.outside) for (let k = 0; k < outside; k++) orders.addOutside(accessor(part.outside, k, `octosort outside ${k}`));
  if (part.pieces) orders.setPieces(pieceAccessors(document, part));
  if (part.repaired) orders.setRepaired(true);
  primitive.setExtension(OCTOSORT_FIXED_ORDERS, orders);
  return mirrored;
}

/** Whether mirroring each first-half order (as the reader will, on the same mesh) gives exactly its pair. */
function mirrorIsExact(part: BakedPart): boolean {
  const mesh = part.model.mesh, T = mesh.indices.length / 3;
  const centroids = triangleCentroids(mesh);
  const same = (all: Uint32Array, n: number, signs: readonly Vec3[]) => {
    for (let i = 0; i < n / 2; i++) {
      const m = mirroredOrder(all.subarray(i * T, (i + 1) * T), centroids, signs[i]);
      const other = all.subarray((n - 1 - i) * T, (n - i) * T);
      for (let r = 0; r < T; r++) if (m[r] !== other[r]) return false;
    }
    return true;
  };
  return same(part.octants, OCTANTS, OCTANT_SIGNS) && (!part.outside || same(part.outside, OUTSIDE_ORDER_COUNT, OUTSIDE_SIGNS));
}

/**
 * The split's piece table (extension.ts PieceTableDef) as accessors: ids in the narrowest
 * unsigned type, the edge tests packed to 9 floats per piece (36 B) where the tie flags follow
 * from the lines (core piece-clip-pack.ts: always, for the lines pieceClipPlanes makes, short
 * of reference coordinates closer than float32's smallest normal), else the 12 floats.
 * Why the tests and not the corners' reference coordinates they are made from: those are
 * float64 (6 per piece, 48 B, and glTF has no float64 accessor), and a reader would have to
 * redo the topology pass to make the tests; float32 coordinates would change the lines' bits,
 * and the tests' bits are what makes each fragment belong to exactly one piece.
 */
function pieceAccessors(document: Document, part: BakedPart) {
  const p = part.pieces!;
  const buffer = document.getRoot().listBuffers()[0];
  const ids = (values: Uint32Array, limit: number) => (limit <= 65536 ? Uint16Array.from(values) : plain(values.slice()));
  const packed = packPieceClipPlanes(p.planes);
  return {
    version: PIECE_TABLE_VERSION,
    source: document.createAccessor('octosort piece sources').setType('SCALAR').setBuffer(buffer).setArray(ids(p.source, p.sourceIndices.length / 3)),
    sourceIndices: document.createAccessor('octosort source triangles').setType('SCALAR').setBuffer(buffer).setArray(ids(p.sourceIndices, part.positions.length / 3)),
    edges: document.createAccessor('octosort piece edges').setType(packed ? 'VEC3' : 'VEC4').setBuffer(buffer).setArray(plain(packed ?? p.planes.slice())),
  };
}

/** GLB holds one buffer: a .gltf input with several data: URI buffers is merged into the first. */
function onOneBuffer(document: Document): void {
  const [first, ...rest] = document.getRoot().listBuffers();
  if (!first) return;
  first.setURI('');
  for (const b of rest) {
    for (const parent of b.listParents()) if (parent instanceof Accessor) parent.setBuffer(first);
    b.dispose();
  }
}

/**
 * The GLB bytes. With meshopt, every accessor (geometry and orders) goes through
 * EXT_meshopt_compression's lossless codecs (no quantisation, no filters: the orders are
 * integers that must come back exactly, and positions stay float32), and that extension is
 * required, as it is for any meshopt file; OCTOSORT_fixed_orders itself is never required.
 */
export async function writeBakedGlb(document: Document, compress: Compression): Promise<Uint8Array> {
  const io = new WebIO().registerExtensions([...KHRONOS_EXTENSIONS, OctosortFixedOrders, EXTMeshoptCompression]);
  if (compress === 'meshopt') {
    widenOrders(document);
    io.registerDependencies({ 'meshopt.encoder': await getMeshoptEncoder() });
    document.createExtension(EXTMeshoptCompression).setRequired(true)
      .setEncoderOptions({ method: EXTMeshoptCompression.EncoderMethod.QUANTIZE });
  }
  return io.writeBinary(document);
}

/**
 * meshopt's attribute codec needs 4-byte elements; gltf-transform pads 2-byte ones in the
 * compressed data, but a bufferView that no vertex attribute reads may have no byteStride,
 * so readers would then see the padding as values. Orders are therefore written as
 * UNSIGNED_INT under meshopt (the zero high bytes cost almost nothing once compressed); so
 * are the piece table's ids.
 */
function widenOrders(document: Document): void {
  for (const mesh of document.getRoot().listMeshes()) {
    for (const primitive of mesh.listPrimitives()) {
      const orders = primitive.getExtension<BakedOrders>(OCTOSORT_FIXED_ORDERS);
      if (!orders) continue;
      for (const a of [...orders.listOctants(), ...orders.listOutside(), ...orders.listPieceAccessors()]) {
        const values = a.getArray();
        if (values instanceof Uint16Array) a.setArray(Uint32Array.from(values));
      }
    }
  }
}

/** gltf-transform takes arrays on plain ArrayBuffers; the core's arrays never sit on a SharedArrayBuffer. */
function plain(a: Float32Array): Float32Array<ArrayBuffer>;
function plain(a: Uint32Array): Uint32Array<ArrayBuffer>;
function plain(a: Float32Array | Uint32Array): Float32Array<ArrayBuffer> | Uint32Array<ArrayBuffer> {
  return a as Float32Array<ArrayBuffer> | Uint32Array<ArrayBuffer>;
}
