// The checked subset of a glTF document that we draw, built before gltf-transform sees it.
//
// gltf-transform trusts its input: a field of the wrong type becomes a TypeError deep inside
// it, a bad byte range a RangeError from a typed-array constructor, and a count with no data
// behind it a zero-filled allocation of whatever size the file claims. So we read the JSON
// ourselves (json-fields.ts: own properties only, fixed lists, field paths in messages), follow
// only what draws the default scene (its nodes, their meshes' triangle primitives, the
// POSITION / NORMAL / indices accessors, their bufferViews and buffers), check every reference
// and byte range against the bytes actually present, and hand gltf-transform a new document
// holding just that, renumbered. Everything else (materials, textures, images, samplers,
// animations, cameras, skins, morph targets, unused meshes and accessors) never reaches it,
// so it cannot fail there; what changes the picture is reported as a notice.
//
// Two extensions that carry geometry are followed too: EXT_meshopt_compression on the
// bufferViews we use (the compressed range checked against its real buffer, the decoded size
// against the view and against the densest the codec can be, so a few bytes cannot ask for
// gigabytes), and the baked format's OCTOSORT_fixed_orders on primitives (its order accessors
// checked like any other and carried, renumbered, for src/io/baked/read.ts). A malformed
// OCTOSORT_fixed_orders is dropped with a notice, never fatal: the orders are optional, the
// loader builds them when they are absent.
import { GLB_BUFFER } from '@gltf-transform/core';
import { formatBytes } from './budget';
import { decodeDataUri } from './data-uri';
import { readScene, type Matrix4 } from './gltf-scene';
import {
  count,
  describe,
  expectObject,
  FieldError,
  has,
  index,
  isObject,
  oneOf,
  optionalArray,
  optionalBoolean,
  optionalCount,
  optionalIndex,
  optionalString,
  own,
  quote,
  type JsonObject,
} from './json-fields';
import { PIECE_TABLE_VERSION } from './baked/pieces';

export const DRACO = 'KHR_draco_mesh_compression';
const QUANTIZATION = 'KHR_mesh_quantization';
export const MESHOPT = 'EXT_meshopt_compression';
/** Same text as src/io/baked/extension.ts (not imported: that module pulls in gltf-transform classes). */
export const FIXED_ORDERS = 'OCTOSORT_fixed_orders';

/**
 * The most a meshopt stream can expand: the attribute codec's densest case, an all-zero byte
 * channel, is 2 header bits per 256 bytes (1024x; the encoder measured 1018x on 4 MiB of
 * zeros). The index codecs expand at most 12x (a code byte per triangle) and 4x (a byte per index).
 */
const MESHOPT_MAX_EXPANSION = 1024;
const MESHOPT_MODES = ['ATTRIBUTES', 'TRIANGLES', 'INDICES'] as const;
const MESHOPT_FILTERS = ['NONE', 'OCTAHEDRAL', 'QUATERNION', 'EXPONENTIAL', 'COLOR'] as const;
/** 8 octant and 18 outside orders at most (half of each when mirrored). */
const MAX_ORDERS = 18;
/** Required extensions that change only how a mesh looks, not its triangles: safe to ignore. */
const APPEARANCE_ONLY = /^(KHR|EXT|MSFT|ADOBE|AGI|CESIUM|FB|GOOGLE|NV|OMI)_(materials?|texture|lights?|xmp|animation|techniques|image)/;

const MODE_TRIANGLES = 4, MODE_STRIP = 5, MODE_FAN = 6;
const MODES = [0, 1, 2, 3, 4, 5, 6] as const;
const COMPONENT_TYPES = [5120, 5121, 5122, 5123, 5125, 5126] as const;
const INDEX_TYPES = [5121, 5123, 5125] as const;
const TYPES = ['SCALAR', 'VEC2', 'VEC3', 'VEC4', 'MAT2', 'MAT3', 'MAT4'] as const;

function componentBytes(componentType: number): number {
  return componentType === 5120 || componentType === 5121 ? 1 : componentType === 5122 || componentType === 5123 ? 2 : 4;
}

function typeComponents(type: (typeof TYPES)[number]): number {
  switch (type) {
    case 'SCALAR': return 1;
    case 'VEC2': return 2;
    case 'VEC3': return 3;
    case 'VEC4': case 'MAT2': return 4;
    case 'MAT3': return 9;
    case 'MAT4': return 16;
  }
}

export type Resources = Record<string, Uint8Array<ArrayBuffer>>;

/** One triangle primitive we draw, with what the file declares for it. */
export interface PrimitiveRead {
  /** For messages: "mesh 'name' primitive 2" (the file's own numbering). */
  readonly label: string;
  readonly mode: number;
  /** Vertices and triangles as declared by the accessors (Draco: checked again after decoding). */
  readonly vertices: number;
  readonly triangles: number;
  readonly hasNormals: boolean;
}

export interface GltfSubset {
  /** The new document for gltf-transform: only what is drawn, renumbered. */
  readonly json: JsonObject;
  readonly resources: Resources;
  readonly usesDraco: boolean;
  /** Some carried bufferView is EXT_meshopt_compression-compressed (the decoder is needed). */
  readonly usesMeshopt: boolean;
  /** Some carried primitive has a (checked) OCTOSORT_fixed_orders. */
  readonly usesFixedOrders: boolean;
  /** Bytes the meshopt decoder will allocate (each compressed view's decoded size). */
  readonly decodedBytes: number;
  /** Per mesh of `json.meshes`, in order, its primitives in order. */
  readonly meshes: readonly (readonly PrimitiveRead[])[];
  /** Instances of `json.meshes` (renumbered) with their world matrices. */
  readonly instances: readonly { readonly mesh: number; readonly matrix: Matrix4; readonly node: string }[];
  /** Primitives of drawn meshes that are points or lines or have no POSITION. */
  readonly skipped: number;
  /** Bytes gltf-transform will allocate for the accessors' arrays (each one's dense size). */
  readonly accessorBytes: number;
  /** Per accessor of `json.accessors`: its declared count and its file index (Draco results are checked against it). */
  readonly accessorCounts: readonly { readonly file: number; readonly count: number }[];
}

interface AccessorRead {
  readonly json: JsonObject;
  readonly count: number;
  readonly type: (typeof TYPES)[number];
  readonly componentType: number;
  readonly elementBytes: number;
}

interface BufferRead {
  readonly index: number;
  readonly out: number;
  readonly data: Uint8Array<ArrayBuffer>;
  readonly byteLength: number;
  /** An EXT_meshopt_compression fallback buffer without bytes: only compressed views may use it. */
  readonly fallback: boolean;
}

interface ViewRead {
  readonly index: number;
  readonly out: number;
  readonly buffer: BufferRead;
  readonly byteOffset: number;
  readonly byteLength: number;
  readonly byteStride?: number;
  /** Its bytes come from the meshopt decoder, not from `buffer` (which may hold none). */
  readonly compressed: boolean;
}

type Notice = (text: string) => void;

/**
 * Checks `root` (the parsed JSON) and returns the subset to draw. `bin` is the GLB BIN chunk,
 * `fileBytes` the size of the whole file (the bound for data that has no bytes behind it).
 * Throws FieldError for anything wrong in what we read.
 */
export function readGltfSubset(root: JsonObject, bin: Uint8Array<ArrayBuffer> | undefined, fileBytes: number, notice: Notice): GltfSubset {
  return new SubsetBuilder(root, bin, fileBytes, notice).build();
}

/** Follows the references from the scene down to the bytes, renumbering what it keeps in first-use order. */
class SubsetBuilder {
  private readonly fileMeshes: readonly unknown[];
  private readonly fileAccessors: readonly unknown[];
  private readonly fileViews: readonly unknown[];
  private readonly fileBuffers: readonly unknown[];
  private readonly extensionsUsed: string[];

  private readonly meshMap = new Map<number, number>();
  private readonly accessorMap = new Map<number, number>();
  private readonly accessorReads = new Map<number, AccessorRead>();
  private readonly viewReads = new Map<number, ViewRead>();
  private readonly bufferReads = new Map<number, BufferRead>();

  private readonly outMeshes: JsonObject[] = [];
  private readonly outAccessors: JsonObject[] = [];
  private readonly outViews: JsonObject[] = [];
  private readonly outBuffers: JsonObject[] = [];
  private readonly resources: Resources = Object.create(null) as Resources;
  private readonly meshes: PrimitiveRead[][] = [];
  private readonly accessorCounts: { file: number; count: number }[] = [];
  private skipped = 0;
  private usesDraco = false;
  private usesMeshopt = false;
  private usesFixedOrders = false;
  private decodedBytes = 0;
  private morphs = 0;
  private droppedNormals = 0;
  private accessorBytes = 0;

  constructor(private readonly root: JsonObject, private readonly bin: Uint8Array<ArrayBuffer> | undefined, private readonly fileBytes: number, private readonly notice: Notice) {
    this.extensionsUsed = strings(root, 'extensionsUsed');
    checkRequired(strings(root, 'extensionsRequired'), notice);
    noticeIgnored(root, notice);
    this.fileMeshes = optionalArray(root, 'meshes', 'meshes');
    this.fileAccessors = optionalArray(root, 'accessors', 'accessors');
    this.fileViews = optionalArray(root, 'bufferViews', 'bufferViews');
    this.fileBuffers = optionalArray(root, 'buffers', 'buffers');
  }

  build(): GltfSubset {
    const scene = readScene(this.root, this.fileMeshes.length);
    if (scene.skinned > 0) this.notice(`${scene.skinned} skinned mesh instance(s) drawn in their bind pose (skins are not applied)`);
    const instances = scene.instances.map((instance) => ({ mesh: this.mesh(instance.mesh), matrix: instance.matrix, node: instance.node }));
    if (this.morphs > 0) this.notice(`morph targets of ${this.morphs} primitive(s) ignored (drawn with their base shape)`);
    if (this.droppedNormals > 0) this.notice(`NORMAL of ${this.droppedNormals} primitive(s) unusable (not VEC3 with one per vertex); normals are computed instead`);
    const used = [
      ...(this.usesDraco ? [DRACO] : []), ...(this.extensionsUsed.includes(QUANTIZATION) ? [QUANTIZATION] : []),
      ...(this.usesMeshopt ? [MESHOPT] : []), ...(this.usesFixedOrders ? [FIXED_ORDERS] : []),
    ];
    const json: JsonObject = {
      asset: { version: '2.0' },
      ...(used.length > 0 ? { extensionsUsed: used } : {}),
      buffers: this.outBuffers,
      bufferViews: this.outViews,
      accessors: this.outAccessors,
      meshes: this.outMeshes,
    };
    return {
      json, resources: this.resources, usesDraco: this.usesDraco, usesMeshopt: this.usesMeshopt,
      usesFixedOrders: this.usesFixedOrders, decodedBytes: this.decodedBytes, meshes: this.meshes, instances,
      skipped: this.skipped, accessorBytes: this.accessorBytes, accessorCounts: this.accessorCounts,
    };
  }

  private mesh(m: number): number {
    const known = this.meshMap.get(m);
    if (known !== undefined) return known;
    const path = `meshes[${m}]`;
    const mesh = expectObject(this.fileMeshes[m], path);
    const nameValue = own(mesh, 'name');
    const name = quote(typeof nameValue === 'string' && nameValue !== '' ? nameValue : String(m));
    const primitives = own(mesh, 'primitives');
    if (!Array.isArray(primitives)) throw new FieldError(`${path}.primitives`, `is ${describe(primitives)}; expected an array`);
    const outPrimitives: JsonObject[] = [];
    const reads: PrimitiveRead[] = [];
    primitives.forEach((value, p) => {
      const read = this.primitive(value, `${path}.primitives[${p}]`, `mesh ${name} primitive ${p}`, outPrimitives);
      if (read) reads.push(read);
      else this.skipped++;
    });
    this.meshMap.set(m, this.outMeshes.length);
    this.outMeshes.push({ primitives: outPrimitives });
    this.meshes.push(reads);
    return this.outMeshes.length - 1;
  }

  /** Adds a triangle primitive to `out` and describes it; undefined for one we skip. */
  private primitive(value: unknown, path: string, label: string, out: JsonObject[]): PrimitiveRead | undefined {
    const primitive = expectObject(value, path);
    const mode = own(primitive, 'mode') === undefined ? MODE_TRIANGLES : oneOf(own(primitive, 'mode'), `${path}.mode`, MODES);
    const attributes = expectObject(own(primitive, 'attributes'), `${path}.attributes`);
    if ((mode !== MODE_TRIANGLES && mode !== MODE_STRIP && mode !== MODE_FAN) || !has(attributes, 'POSITION')) return undefined;
    if (own(primitive, 'targets') !== undefined) this.morphs++;
    const draco = this.draco(primitive, path, attributes);
    if (draco) this.usesDraco = true;

    const position = index(own(attributes, 'POSITION'), `${path}.attributes.POSITION`, this.fileAccessors.length, 'accessors');
    const positionRead = this.accessorRead(position);
    if (positionRead.type !== 'VEC3') throw new FieldError(`accessors[${position}].type`, `is '${positionRead.type}'; POSITION needs 'VEC3'`);
    const attributesOut: Record<string, number> = { POSITION: this.accessor(position, draco !== undefined) };

    let hasNormals = false;
    const normal = optionalIndex(own(attributes, 'NORMAL'), `${path}.attributes.NORMAL`, this.fileAccessors.length, 'accessors');
    if (normal !== undefined) {
      const normalRead = this.accessorRead(normal);
      // A NORMAL we cannot use (wrong type or count, or a Draco primitive whose stream lacks
      // it) is dropped: prepareModel computes normals instead.
      if (normalRead.type === 'VEC3' && normalRead.count === positionRead.count && (!draco || draco.normal !== undefined)) {
        attributesOut.NORMAL = this.accessor(normal, draco !== undefined);
        hasNormals = true;
      } else {
        this.droppedNormals++;
      }
    }

    const def: Record<string, unknown> = { attributes: attributesOut, mode };
    let elements = positionRead.count;
    const indicesValue = own(primitive, 'indices');
    if (indicesValue !== undefined) {
      const indices = index(indicesValue, `${path}.indices`, this.fileAccessors.length, 'accessors');
      const read = this.accessorRead(indices);
      if (read.type !== 'SCALAR') throw new FieldError(`accessors[${indices}].type`, `is '${read.type}'; indices need 'SCALAR'`);
      oneOf(read.componentType, `accessors[${indices}].componentType`, INDEX_TYPES);
      def.indices = this.accessor(indices, draco !== undefined);
      elements = read.count;
    } else if (draco) {
      throw new FieldError(`${path}.indices`, 'is missing; a Draco-compressed primitive needs an indices accessor');
    }
    const extensions: Record<string, unknown> = {};
    if (draco) {
      const ids: Record<string, number> = { POSITION: draco.position };
      if (hasNormals && draco.normal !== undefined) ids.NORMAL = draco.normal;
      extensions[DRACO] = { bufferView: draco.view.out, attributes: ids };
    }
    const triangles = mode === MODE_TRIANGLES ? Math.floor(elements / 3) : Math.max(0, elements - 2);
    const orders = this.fixedOrders(primitive, path, label, triangles);
    if (orders) extensions[FIXED_ORDERS] = orders;
    if (Object.keys(extensions).length > 0) def.extensions = extensions;
    out.push(def);
    return { label, mode, vertices: positionRead.count, triangles, hasNormals };
  }

  /**
   * The primitive's OCTOSORT_fixed_orders with its order accessors carried (renumbered), or
   * undefined when it has none or it is malformed (then a notice says why). Every order must
   * be a SCALAR accessor of unsigned 16- or 32-bit ids, one per triangle, backed by bytes
   * (what baked/read.ts then checks is their content). Contents are not read here.
   */
  private fixedOrders(primitive: JsonObject, path: string, label: string, triangles: number): JsonObject | undefined {
    const extensions = own(primitive, 'extensions');
    if (!isObject(extensions) || !has(extensions, FIXED_ORDERS)) return undefined;
    const ep = `${path}.extensions.${FIXED_ORDERS}`;
    try {
      const def = expectObject(own(extensions, FIXED_ORDERS), ep);
      const mirrored = optionalBoolean(own(def, 'mirrored'), `${ep}.mirrored`);
      const repaired = optionalBoolean(own(def, 'repaired'), `${ep}.repaired`);
      const list = (key: 'octants' | 'outside'): number[] => {
        const value = own(def, key);
        if (value === undefined && key === 'outside') return [];
        if (!Array.isArray(value)) throw new FieldError(`${ep}.${key}`, `is ${describe(value)}; expected an array of accessor indices`);
        if (value.length > MAX_ORDERS) throw new FieldError(`${ep}.${key}`, `has ${value.length} entries; at most ${MAX_ORDERS}`);
        return value.map((v, i) => {
          const p = `${ep}.${key}[${i}]`;
          const a = index(v, p, this.fileAccessors.length, 'accessors');
          const read = this.accessorRead(a);
          const ap = `accessors[${a}]`;
          if (read.type !== 'SCALAR' || (read.componentType !== 5123 && read.componentType !== 5125)) {
            throw new FieldError(`${ap}.componentType`, `is ${read.componentType} (${read.type}); an order needs SCALAR UNSIGNED_SHORT (5123) or UNSIGNED_INT (5125)`);
          }
          if (read.count !== triangles) throw new FieldError(`${ap}.count`, `is ${read.count}; an order of ${label} needs one entry per triangle (${triangles})`);
          if (own(read.json, 'normalized') === true) throw new FieldError(`${ap}.normalized`, 'is true; order entries are triangle ids');
          if (own(read.json, 'sparse') !== undefined) throw new FieldError(`${ap}.sparse`, 'is present; orders must be stored whole');
          if (own(read.json, 'bufferView') === undefined) throw new FieldError(`${ap}.bufferView`, 'is missing; an order must be stored');
          return a;
        });
      };
      const octants = list('octants').map((a) => this.accessor(a, false));
      // A bad outside list costs the outside orders only (as a bad outside order does in read.ts).
      let outside: number[] = [];
      try {
        outside = list('outside').map((a) => this.accessor(a, false));
      } catch (error) {
        if (!(error instanceof FieldError)) throw error;
        this.notice(`${FIXED_ORDERS} outside orders of ${label} not used: ${error.message}; the octant orders are`);
      }
      const pieces = this.pieceTable(def, ep, label, triangles);
      this.usesFixedOrders = true;
      return { octants, ...(outside.length > 0 ? { outside } : {}), ...(mirrored ? { mirrored } : {}), ...(repaired ? { repaired } : {}), ...(pieces ? { pieces } : {}) };
    } catch (error) {
      if (!(error instanceof FieldError)) throw error;
      this.notice(`${FIXED_ORDERS} of ${label} not used: ${error.message}; the orders are built instead`);
      return undefined;
    }
  }

  /**
   * The extension's piece table (baked/extension.ts PieceTableDef) with its accessors carried,
   * or undefined when there is none, its version is not this reader's, or it is malformed (a
   * notice says why; the orders stay, the split mesh is then drawn re-tessellated). Shapes
   * only: baked/pieces.ts checks the contents.
   */
  private pieceTable(def: JsonObject, ep: string, label: string, triangles: number): JsonObject | undefined {
    const value = own(def, 'pieces');
    if (value === undefined) return undefined;
    const pp = `${ep}.pieces`;
    try {
      const table = expectObject(value, pp);
      const version = own(table, 'version');
      if (version !== PIECE_TABLE_VERSION) {
        this.notice(`${FIXED_ORDERS} piece table of ${label} not used: version ${describe(version)} is not ${PIECE_TABLE_VERSION}, the one this reader knows; the split mesh is drawn re-tessellated`);
        return undefined;
      }
      const accessor = (key: 'source' | 'sourceIndices' | 'edges'): number => {
        const a = index(own(table, key), `${pp}.${key}`, this.fileAccessors.length, 'accessors');
        const read = this.accessorRead(a);
        const ap = `accessors[${a}]`;
        if (key === 'edges') {
          if (read.componentType !== 5126 || (read.type !== 'VEC3' && read.type !== 'VEC4')) throw new FieldError(`${ap}.type`, `is ${read.componentType} (${read.type}); piece edges need VEC3 or VEC4 FLOAT (5126)`);
          if (read.count !== 3 * triangles) throw new FieldError(`${ap}.count`, `is ${read.count}; the piece edges of ${label} need 3 per triangle (${3 * triangles})`);
        } else {
          if (read.type !== 'SCALAR' || (read.componentType !== 5123 && read.componentType !== 5125)) throw new FieldError(`${ap}.componentType`, `is ${read.componentType} (${read.type}); ${key} needs SCALAR UNSIGNED_SHORT (5123) or UNSIGNED_INT (5125)`);
          if (key === 'source' && read.count !== triangles) throw new FieldError(`${ap}.count`, `is ${read.count}; the piece sources of ${label} need one per triangle (${triangles})`);
          if (key === 'sourceIndices' && (read.count % 3 !== 0 || read.count === 0)) throw new FieldError(`${ap}.count`, `is ${read.count}; source triangles need 3 indices each`);
        }
        if (own(read.json, 'normalized') === true) throw new FieldError(`${ap}.normalized`, 'is true; piece data is stored as it is');
        if (own(read.json, 'sparse') !== undefined) throw new FieldError(`${ap}.sparse`, 'is present; the piece table must be stored whole');
        if (own(read.json, 'bufferView') === undefined) throw new FieldError(`${ap}.bufferView`, 'is missing; the piece table must be stored');
        return a;
      };
      const source = accessor('source'), sourceIndices = accessor('sourceIndices'), edges = accessor('edges');
      return { version, source: this.accessor(source, false), sourceIndices: this.accessor(sourceIndices, false), edges: this.accessor(edges, false) };
    } catch (error) {
      if (!(error instanceof FieldError)) throw error;
      this.notice(`${FIXED_ORDERS} piece table of ${label} not used: ${error.message}; the split mesh is drawn re-tessellated`);
      return undefined;
    }
  }

  /** The primitive's KHR_draco_mesh_compression, checked, or undefined when it has none. */
  private draco(primitive: JsonObject, path: string, attributes: JsonObject): { view: ViewRead; position: number; normal?: number } | undefined {
    const extensions = own(primitive, 'extensions');
    if (!isObject(extensions) || !has(extensions, DRACO)) return undefined;
    const dp = `${path}.extensions.${DRACO}`;
    const draco = expectObject(own(extensions, DRACO), dp);
    const view = this.view(own(draco, 'bufferView'), `${dp}.bufferView`);
    const ids = expectObject(own(draco, 'attributes'), `${dp}.attributes`);
    const position = count(own(ids, 'POSITION'), `${dp}.attributes.POSITION`);
    const normal = has(attributes, 'NORMAL') && own(ids, 'NORMAL') !== undefined ? count(own(ids, 'NORMAL'), `${dp}.attributes.NORMAL`) : undefined;
    return { view, position, normal };
  }

  private accessorRead(a: number): AccessorRead {
    let read = this.accessorReads.get(a);
    if (!read) {
      const path = `accessors[${a}]`;
      const json = expectObject(this.fileAccessors[a], path);
      const componentType = oneOf(own(json, 'componentType'), `${path}.componentType`, COMPONENT_TYPES);
      const type = oneOf(own(json, 'type'), `${path}.type`, TYPES);
      const n = count(own(json, 'count'), `${path}.count`);
      read = { json, count: n, type, componentType, elementBytes: componentBytes(componentType) * typeComponents(type) };
      this.accessorReads.set(a, read);
    }
    return read;
  }

  /** Adds accessor `a` to the subset; `dracoBacked`: its data comes from a Draco stream, not a bufferView. */
  private accessor(a: number, dracoBacked: boolean): number {
    const known = this.accessorMap.get(a);
    if (known !== undefined) return known;
    const read = this.accessorRead(a);
    const path = `accessors[${a}]`;
    const out: Record<string, unknown> = {
      componentType: read.componentType, type: read.type, count: read.count,
      normalized: optionalBoolean(own(read.json, 'normalized'), `${path}.normalized`),
    };
    if (!dracoBacked) {
      const bufferView = own(read.json, 'bufferView');
      if (bufferView !== undefined) {
        const view = this.view(bufferView, `${path}.bufferView`);
        const byteOffset = optionalCount(own(read.json, 'byteOffset'), `${path}.byteOffset`, 0);
        checkRange(`${path}.count`, read.count, byteOffset, read.elementBytes, view.byteStride ?? read.elementBytes, view);
        out.bufferView = view.out;
        out.byteOffset = byteOffset;
      } else if (read.count * read.elementBytes > this.fileBytes) {
        // No bufferView: gltf-transform allocates `count` zero-filled elements. Data that is
        // not in the file may not be bigger than the file.
        throw new FieldError(`${path}.count`, `is ${read.count} with no bufferView: ${formatBytes(read.count * read.elementBytes)} of zeros, more than the whole file (${formatBytes(this.fileBytes)})`);
      }
      const sparse = own(read.json, 'sparse');
      if (sparse !== undefined) out.sparse = this.sparse(sparse, `${path}.sparse`, read);
    }
    this.accessorBytes += read.count * read.elementBytes;
    this.accessorMap.set(a, this.outAccessors.length);
    this.outAccessors.push(out);
    this.accessorCounts.push({ file: a, count: read.count });
    return this.outAccessors.length - 1;
  }

  /** Sparse substitutions: tightly packed index and value arrays, every index inside the accessor. */
  private sparse(value: unknown, path: string, accessor: AccessorRead): JsonObject {
    const sparse = expectObject(value, path);
    const n = count(own(sparse, 'count'), `${path}.count`, 1);
    if (n > accessor.count) throw new FieldError(`${path}.count`, `is ${n}, more than the accessor's ${accessor.count} elements`);
    const indices = expectObject(own(sparse, 'indices'), `${path}.indices`);
    const values = expectObject(own(sparse, 'values'), `${path}.values`);
    const indexType = oneOf(own(indices, 'componentType'), `${path}.indices.componentType`, INDEX_TYPES);
    const indexBytes = componentBytes(indexType);
    const part = (json: JsonObject, p: string, elementBytes: number) => {
      const view = this.view(own(json, 'bufferView'), `${p}.bufferView`);
      if (view.byteStride !== undefined) throw new FieldError(`${p}.bufferView`, `is ${view.index}, a bufferView with a byteStride; sparse data must be tightly packed`);
      // The indices are checked below from the raw bytes, which a compressed view does not hold.
      if (view.compressed) throw new FieldError(`${p}.bufferView`, `is ${view.index}, an ${MESHOPT} view; sparse data must be stored uncompressed`);
      const byteOffset = optionalCount(own(json, 'byteOffset'), `${p}.byteOffset`, 0);
      checkRange(`${path}.count`, n, byteOffset, elementBytes, elementBytes, view);
      return { view, byteOffset };
    };
    const ix = part(indices, `${path}.indices`, indexBytes);
    const vx = part(values, `${path}.values`, accessor.elementBytes);
    // gltf-transform writes each value at its index without a bounds check, so an index past
    // the end would be dropped silently: check them here.
    const data = ix.view.buffer.data;
    const dv = new DataView(data.buffer, data.byteOffset, data.byteLength);
    const start = ix.view.byteOffset + ix.byteOffset;
    for (let i = 0; i < n; i++) {
      const o = start + i * indexBytes;
      const at = indexBytes === 1 ? dv.getUint8(o) : indexBytes === 2 ? dv.getUint16(o, true) : dv.getUint32(o, true);
      if (at >= accessor.count) throw new FieldError(`${path}.indices`, `entry ${i} is ${at}, outside the accessor's ${accessor.count} elements`);
    }
    // byteOffsets are written out explicitly: gltf-transform fills a missing one from the accessor's own.
    return {
      count: n,
      indices: { bufferView: ix.view.out, byteOffset: ix.byteOffset, componentType: indexType },
      values: { bufferView: vx.view.out, byteOffset: vx.byteOffset },
    };
  }

  private view(value: unknown, path: string): ViewRead {
    const v = index(value, path, this.fileViews.length, 'bufferViews');
    const known = this.viewReads.get(v);
    if (known) return known;
    const vp = `bufferViews[${v}]`;
    const json = expectObject(this.fileViews[v], vp);
    const viewExtensions = own(json, 'extensions');
    const meshoptValue = isObject(viewExtensions) ? own(viewExtensions, MESHOPT) : undefined;
    const buffer = this.buffer(own(json, 'buffer'), `${vp}.buffer`);
    if (buffer.fallback && meshoptValue === undefined) {
      throw new FieldError(`${vp}.buffer`, `is ${buffer.index}, an ${MESHOPT} fallback buffer with no bytes, but the view is not compressed`);
    }
    const byteOffset = optionalCount(own(json, 'byteOffset'), `${vp}.byteOffset`, 0);
    const byteLength = count(own(json, 'byteLength'), `${vp}.byteLength`, 1);
    if (byteOffset + byteLength > buffer.byteLength) {
      throw new FieldError(`${vp}.byteLength`, `is ${byteLength}: from byteOffset ${byteOffset} it ends at byte ${byteOffset + byteLength}, but the buffer holds ${buffer.byteLength}`);
    }
    const strideValue = own(json, 'byteStride');
    let byteStride: number | undefined;
    if (strideValue !== undefined) {
      byteStride = count(strideValue, `${vp}.byteStride`, 4);
      if (byteStride > 252 || byteStride % 4 !== 0) throw new FieldError(`${vp}.byteStride`, `is ${byteStride}; expected a multiple of 4 from 4 to 252`);
    }
    const meshopt = meshoptValue === undefined ? undefined : this.meshopt(meshoptValue, `${vp}.extensions.${MESHOPT}`, byteLength);
    const read: ViewRead = { index: v, out: this.outViews.length, buffer, byteOffset, byteLength, byteStride, compressed: meshopt !== undefined };
    this.outViews.push({
      buffer: buffer.out, byteOffset, byteLength, ...(byteStride !== undefined ? { byteStride } : {}),
      ...(meshopt ? { extensions: { [MESHOPT]: meshopt } } : {}),
    });
    this.viewReads.set(v, read);
    return read;
  }

  /**
   * A view's EXT_meshopt_compression: the compressed range inside a buffer that has bytes, the
   * decoded size (count x byteStride) equal to the view's byteLength and within what the codec
   * can produce from that many bytes. The JSON for the new document, renumbered.
   */
  private meshopt(value: unknown, path: string, viewLength: number): JsonObject {
    const m = expectObject(value, path);
    const source = this.buffer(own(m, 'buffer'), `${path}.buffer`);
    if (source.fallback) throw new FieldError(`${path}.buffer`, `is ${source.index}, a fallback buffer with no bytes`);
    const byteOffset = optionalCount(own(m, 'byteOffset'), `${path}.byteOffset`, 0);
    const byteLength = count(own(m, 'byteLength'), `${path}.byteLength`, 1);
    if (byteOffset + byteLength > source.byteLength) {
      throw new FieldError(`${path}.byteLength`, `is ${byteLength}: from byteOffset ${byteOffset} it ends at byte ${byteOffset + byteLength}, but buffers[${source.index}] holds ${source.byteLength}`);
    }
    const mode = oneOf(own(m, 'mode'), `${path}.mode`, MESHOPT_MODES);
    const filter = own(m, 'filter') === undefined ? undefined : oneOf(own(m, 'filter'), `${path}.filter`, MESHOPT_FILTERS);
    const n = count(own(m, 'count'), `${path}.count`, 1);
    const stride = count(own(m, 'byteStride'), `${path}.byteStride`, 1);
    const strideOk = mode === 'ATTRIBUTES' ? stride % 4 === 0 && stride <= 256 : stride === 2 || stride === 4;
    if (!strideOk) throw new FieldError(`${path}.byteStride`, `is ${stride}; mode ${mode} needs ${mode === 'ATTRIBUTES' ? 'a multiple of 4 up to 256' : '2 or 4'}`);
    if (mode === 'TRIANGLES' && n % 3 !== 0) throw new FieldError(`${path}.count`, `is ${n}; mode TRIANGLES needs a multiple of 3`);
    if (n * stride !== viewLength) throw new FieldError(`${path}.count`, `is ${n}: ${n} x byteStride ${stride} is not the view's byteLength ${viewLength}`);
    if (n * stride > MESHOPT_MAX_EXPANSION * byteLength) {
      throw new FieldError(`${path}.byteLength`, `is ${byteLength}, too few bytes to decode to ${formatBytes(n * stride)} (at most ${MESHOPT_MAX_EXPANSION}x)`);
    }
    this.usesMeshopt = true;
    this.decodedBytes += n * stride;
    return { buffer: source.out, byteOffset, byteLength, byteStride: stride, count: n, mode, ...(filter !== undefined ? { filter } : {}) };
  }

  /**
   * Buffer `value` with its bytes: the GLB BIN chunk or its decoded data: URI, checked against
   * its byteLength. A dropped file cannot bring its neighbours, so an external URI is an error.
   */
  private buffer(value: unknown, path: string): BufferRead {
    const b = index(value, path, this.fileBuffers.length, 'buffers');
    const known = this.bufferReads.get(b);
    if (known) return known;
    const bp = `buffers[${b}]`;
    const json = expectObject(this.fileBuffers[b], bp);
    const byteLength = count(own(json, 'byteLength'), `${bp}.byteLength`, 1);
    const uri = optionalString(own(json, 'uri'), `${bp}.uri`);
    const extensions = own(json, 'extensions');
    const meshopt = isObject(extensions) ? own(extensions, MESHOPT) : undefined;
    if (uri === undefined && isObject(meshopt) && own(meshopt, 'fallback') === true) {
      // No bytes: the decoder fills the views that use it (view() lets no other view use it).
      const read: BufferRead = { index: b, out: this.outBuffers.length, data: new Uint8Array(0), byteLength, fallback: true };
      this.outBuffers.push({ byteLength, extensions: { [MESHOPT]: { fallback: true } } });
      this.bufferReads.set(b, read);
      return read;
    }
    let data: Uint8Array<ArrayBuffer>;
    let key: string | undefined;
    if (uri === undefined) {
      if (!this.bin) throw new FieldError(`${bp}.uri`, 'is missing and there is no GLB BIN chunk');
      data = this.bin;
    } else if (!uri.startsWith('data:')) {
      throw new FieldError(`${bp}.uri`, `refers to the external file ${quote(uri)}; use a .glb or a .gltf with embedded data: URIs`);
    } else {
      try {
        data = decodeDataUri(uri);
      } catch (error) {
        throw new FieldError(`${bp}.uri`, `is not a usable data: URI (${(error as Error).message})`);
      }
      key = `__buffer${this.outBuffers.length}`;
      this.resources[key] = data;
    }
    if (data.length < byteLength) throw new FieldError(`${bp}.byteLength`, `is ${byteLength} but the buffer holds ${data.length} bytes`);
    if (uri === undefined) this.resources[GLB_BUFFER] = data;
    const read: BufferRead = { index: b, out: this.outBuffers.length, data, byteLength, fallback: false };
    this.outBuffers.push(key === undefined ? { byteLength } : { byteLength, uri: key });
    this.bufferReads.set(b, read);
    return read;
  }
}

/** An optional array of strings (extensionsUsed, extensionsRequired). */
function strings(root: JsonObject, key: string): string[] {
  return optionalArray(root, key, key).map((value, i) => {
    if (typeof value !== 'string') throw new FieldError(`${key}[${i}]`, `is ${describe(value)}; expected an extension name`);
    return value;
  });
}

/**
 * A required extension we cannot honour would change the triangles (compressed or instanced
 * geometry) and is refused; one that only changes materials, textures or lights is ignored.
 */
function checkRequired(required: readonly string[], notice: Notice): void {
  const ignored: string[] = [];
  for (const name of required) {
    if (name === DRACO || name === QUANTIZATION || name === MESHOPT) continue;
    if (APPEARANCE_ONLY.test(name)) { ignored.push(name); continue; }
    throw new FieldError('extensionsRequired', `lists ${quote(name)}, which this reader does not support (supported: ${DRACO}, ${QUANTIZATION}, ${MESHOPT})`);
  }
  if (ignored.length > 0) {
    notice(`required extension(s) ${ignored.slice(0, 4).map((n) => quote(n)).join(', ')}${ignored.length > 4 ? ', ...' : ''} ignored: they change appearance only`);
  }
}

function noticeIgnored(root: JsonObject, notice: Notice): void {
  const parts: string[] = [];
  for (const key of ['animations', 'cameras', 'skins']) {
    if (!has(root, key)) continue;
    const value = own(root, key);
    const n = Array.isArray(value) ? value.length : 1;
    if (n > 0) parts.push(`${n} ${n === 1 ? key.slice(0, -1) : key}`);
  }
  if (parts.length > 0) notice(`${parts.join(', ')} ignored (the mesh is drawn at rest)`);
}

/**
 * `n` elements of `elementBytes`, `stride` apart from `byteOffset`, must end inside the view.
 * The arithmetic stays exact: every term is a safe integer.
 */
function checkRange(path: string, n: number, byteOffset: number, elementBytes: number, stride: number, view: ViewRead): void {
  if (n === 0) return;
  const end = byteOffset + stride * (n - 1) + elementBytes;
  if (end > view.byteLength) {
    throw new FieldError(path, `is ${n}: read from byteOffset ${byteOffset} it runs ${end - view.byteLength} bytes past the end of bufferViews[${view.index}] (${view.byteLength} bytes)`);
  }
}
