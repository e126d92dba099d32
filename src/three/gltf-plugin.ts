// octosort/three's GLTFLoader plugin: primitives of a baked file (OCTOSORT_fixed_orders,
// docs/OCTOSORT_fixed_orders/README.md, written by `octosort bake`) become octosort meshes
// with the file's orders, so no worker sorts anything. Nothing in the file is trusted: each
// stored order is checked against the geometry three loaded (src/io/baked: length, range,
// permutation, key order; the same checks as octosort's own loader), and a primitive whose
// orders fail gets a notice naming the accessor and has its orders built as for any mesh.
//
// Each glTF primitive is its own THREE.Mesh, drawn in its own (local) space by the adapter,
// so the orders are used as stored, whatever the node transforms (no merge as in
// octosort/io, which flattens a scene into one mesh).
import type { BufferAttribute, Mesh, Object3D } from 'three';
import type { GLTF, GLTFLoaderPlugin, GLTFParser } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { computeBounds, indexBytesFor, type Mesh as CoreMesh } from '../core/mesh';
import type { MeshOrders } from '../core/mesh-orders';
import { allOutsideOrdersFit, orderRanksFromTriangleOrders } from '../core/orders';
import type { MeshInput, PreparedOrders, PreparedPieces } from '../core/prepare-orders';
import { triangleCentroids } from '../core/sort/triangle-keys';
import { keyTolerance, type StoredOrder } from '../io/baked/check';
import { completeStoredOrders, type OrderList } from '../io/baked/stored';
import { repairedKeyBounds } from '../core/repaired-key-bounds';
import { checkStoredPieces, PIECE_TABLE_VERSION, type StoredPieceTable, type StoredValues } from '../io/baked/pieces';
import type { OrderBuilder } from './builder';
import { OctosortMesh, ORDER_SOURCE, type OctosortThreeOptions, type OrderSource } from './octosort-mesh';

const EXTENSION = 'OCTOSORT_fixed_orders';
const UNSIGNED_SHORT = 5123, UNSIGNED_INT = 5125, FLOAT = 5126;

export interface OctosortGLTFPluginOptions extends Omit<OctosortThreeOptions, 'prepare'> {
  /**
   * Which meshes with stored orders become octosort meshes (default: every one; e.g.
   * `(m) => m.material.transparent` for only the blended ones). Meshes without stored orders
   * are never touched: `await octosort(mesh)` them yourself.
   */
  readonly filter?: (mesh: Mesh) => boolean;
  /** Why a primitive's stored orders were not used (default console.warn). */
  readonly onNotice?: (message: string) => void;
}

/** What the plugin leaves in `gltf.userData.octosort`. */
export interface OctosortGLTFResult {
  /** One per mesh made an octosort mesh, in scene traversal order. */
  readonly meshes: OctosortMesh[];
  /** How many use the file's orders (no worker work); the others built theirs (a notice said why). */
  readonly fromFile: number;
}

/**
 * GLTFLoader plugin for baked files: `loader.register((parser) => new OctosortGLTFPlugin(parser, options))`
 * (or `loader.register(octosortGLTFPlugin(options))`). After the file loads, each mesh whose
 * primitive carries OCTOSORT_fixed_orders is drawn through octosort/three (see OctosortMesh)
 * with the file's orders, checked, on the page's thread (one pass over the triangles per
 * order, no sort); `gltf.userData.octosort` holds the OctosortMesh handles (OctosortGLTFResult).
 * The load resolves once every such mesh draws with octosort, so the first frame is sorted;
 * a primitive whose orders fail a check gets a notice naming the accessor and its orders are
 * built as octosort() builds them (in the worker) before the load resolves. A mesh octosort
 * refuses (see octosort()) stays a plain mesh, with a notice.
 * A baked file's geometry is already prepared (`octosort bake --prepare`), so `prepare` is
 * not an option here. Without this plugin GLTFLoader loads the file as plain meshes.
 * Meshes are found through GLTFLoader's `parser.associations`, which after a load holds the
 * nodes of the scene it loaded last: in a file with several scenes, only that scene's meshes
 * (usually `gltf.scene`) are made octosort meshes.
 */
export class OctosortGLTFPlugin implements GLTFLoaderPlugin {
  readonly name = EXTENSION;

  constructor(private readonly parser: GLTFParser, private readonly options: OctosortGLTFPluginOptions = {}) {}

  async afterRoot(result: GLTF): Promise<void> {
    const json = this.parser.json as { meshes?: Array<{ primitives?: Array<{ extensions?: Record<string, unknown> }> }> };
    const notice = this.options.onNotice ?? ((m: string) => console.warn(m));
    const { filter, onNotice: _notice, ...adapterOptions } = this.options;
    const seen = new Set<Object3D>();
    const targets: Array<{ mesh: Mesh; def: unknown; where: string }> = [];
    for (const scene of result.scenes) {
      scene.traverse((o) => {
        if (seen.has(o) || !(o as Mesh).isMesh) return;
        seen.add(o);
        const ref = this.parser.associations.get(o);
        if (ref?.meshes === undefined || ref.primitives === undefined) return;
        const def = json.meshes?.[ref.meshes]?.primitives?.[ref.primitives]?.extensions?.[EXTENSION];
        if (def === undefined) return;
        if (filter && !filter(o as Mesh)) return;
        targets.push({ mesh: o as Mesh, def, where: `mesh ${ref.meshes} primitive ${ref.primitives}` });
      });
    }
    const meshes: OctosortMesh[] = [];
    const builds: Promise<unknown>[] = [];
    let fromFile = 0;
    for (const t of targets) {
      const stored = await this.storedOrders(t.def, t.where);
      if (typeof stored === 'string') notice(`${EXTENSION} not used for ${t.where}: ${stored}; building the orders instead`);
      const source: OrderSource | undefined = typeof stored === 'string' ? undefined : (fallback) => storedBuilder(stored, t.where, fallback, notice, () => fromFile++);
      try {
        const handle = new OctosortMesh(t.mesh, { ...adapterOptions, prepare: 'none', ...(source ? { [ORDER_SOURCE]: source } : {}) } as OctosortThreeOptions);
        meshes.push(handle);
        builds.push(handle.ready.catch((e: unknown) => notice(`${EXTENSION}: ${t.where} stays a plain mesh: ${(e as Error).message}`)));
      } catch (e) {
        // A mesh octosort cannot draw (say, a morph target) stays a plain mesh.
        notice(`${EXTENSION}: ${t.where} stays a plain mesh: ${(e as Error).message}`);
      }
    }
    await Promise.all(builds);
    const octosortResult: OctosortGLTFResult = { meshes, fromFile };
    result.userData.octosort = octosortResult;
  }

  /** The extension's accessors' values by list, or a message. */
  private async storedOrders(def: unknown, where: string): Promise<StoredLists | string> {
    if (typeof def !== 'object' || def === null || Array.isArray(def)) return `the extension of ${where} is not an object`;
    const d = def as { octants?: unknown; outside?: unknown; mirrored?: unknown; repaired?: unknown };
    if (d.mirrored !== undefined && typeof d.mirrored !== 'boolean') return `'mirrored' of ${where} is not a boolean`;
    if (d.repaired !== undefined && typeof d.repaired !== 'boolean') return `'repaired' of ${where} is not a boolean`;
    const octants = await this.list(d.octants, 'octant', where);
    if (typeof octants === 'string') return octants;
    let outside: StoredOrder[] | string | null = null;
    if (d.outside !== undefined) outside = await this.list(d.outside, 'outside', where);
    const pieces = (def as { pieces?: unknown }).pieces === undefined ? null : await this.pieceTable((def as { pieces?: unknown }).pieces, where);
    return { octants, outside, mirrored: d.mirrored === true, repaired: d.repaired === true, pieces };
  }

  /** The piece table's accessors' values (shapes checked as octosort/io's reader does), or a message. */
  private async pieceTable(value: unknown, where: string): Promise<StoredPieceTable | string> {
    if (typeof value !== 'object' || value === null) return `'pieces' of ${where} is not an object`;
    const d = value as Record<string, unknown>;
    if (d.version !== PIECE_TABLE_VERSION) return `'pieces' of ${where} has version ${JSON.stringify(d.version)}, not ${PIECE_TABLE_VERSION}, the one this reader knows`;
    const accessors = (this.parser.json as { accessors?: Array<Record<string, unknown>> }).accessors ?? [];
    const read = async (key: 'source' | 'sourceIndices' | 'edges'): Promise<StoredValues | string> => {
      const index = d[key];
      const name = `accessor ${String(index)} (pieces.${key})`;
      const a = Number.isInteger(index) && (index as number) >= 0 ? accessors[index as number] : undefined;
      if (!a) return `${name} of ${where} is not an accessor of the file`;
      const ids = a.type === 'SCALAR' && (a.componentType === UNSIGNED_SHORT || a.componentType === UNSIGNED_INT);
      const edges = (a.type === 'VEC3' || a.type === 'VEC4') && a.componentType === FLOAT;
      if ((key === 'edges' ? !edges : !ids) || a.normalized === true) return `${name} is not ${key === 'edges' ? 'a VEC3 or VEC4 FLOAT' : 'a SCALAR UNSIGNED_SHORT or UNSIGNED_INT'} accessor`;
      if (a.sparse !== undefined || a.bufferView === undefined) return `${name} is sparse or has no bufferView (the piece table must be stored whole)`;
      try {
        const attribute = (await this.parser.getDependency('accessor', index as number)) as BufferAttribute;
        return { name, values: attribute.array as ArrayLike<number>, components: attribute.itemSize };
      } catch (e) {
        return `${name} cannot be read (${(e as Error).message})`;
      }
    };
    const source = await read('source'), sourceIndices = await read('sourceIndices'), edges = await read('edges');
    for (const r of [source, sourceIndices, edges]) if (typeof r === 'string') return r;
    return { source: source as StoredValues, sourceIndices: sourceIndices as StoredValues, edges: edges as StoredValues };
  }

  private async list(value: unknown, what: 'octant' | 'outside', where: string): Promise<StoredOrder[] | string> {
    if (!Array.isArray(value) || value.length > 18) return `'${what === 'octant' ? 'octants' : 'outside'}' of ${where} is not a list of at most 18 accessor indices`;
    const accessors = (this.parser.json as { accessors?: Array<Record<string, unknown>> }).accessors ?? [];
    const out: StoredOrder[] = [];
    for (let i = 0; i < value.length; i++) {
      const index = value[i];
      const name = `accessor ${String(index)} (${what} ${i})`;
      const a = Number.isInteger(index) && index >= 0 ? accessors[index as number] : undefined;
      if (!a) return `${name} of ${where} is not an accessor of the file`;
      if (a.type !== 'SCALAR' || (a.componentType !== UNSIGNED_SHORT && a.componentType !== UNSIGNED_INT) || a.normalized === true) return `${name} is not a SCALAR accessor of UNSIGNED_SHORT or UNSIGNED_INT`;
      if (a.sparse !== undefined) return `${name} is sparse (orders must be stored whole)`;
      if (a.bufferView === undefined) return `${name} has no bufferView`;
      let attribute: BufferAttribute;
      try {
        attribute = (await this.parser.getDependency('accessor', index as number)) as BufferAttribute;
      } catch (e) {
        return `${name} cannot be read (${(e as Error).message})`;
      }
      out.push({ name, values: attribute.array as Uint16Array | Uint32Array });
    }
    return out;
  }
}

/** `loader.register(octosortGLTFPlugin(options))`: the plugin for every parse of that loader. */
export function octosortGLTFPlugin(options: OctosortGLTFPluginOptions = {}): (parser: GLTFParser) => OctosortGLTFPlugin {
  return (parser) => new OctosortGLTFPlugin(parser, options);
}

interface StoredLists {
  readonly octants: readonly StoredOrder[];
  /** null: the file has none; a message: its list is unusable (the octant orders still are). */
  readonly outside: readonly StoredOrder[] | string | null;
  readonly mirrored: boolean;
  /** The orders are repaired: checked within core/repaired-key-bounds.ts's bounds. */
  readonly repaired: boolean;
  /** null: the file has none; a message: unusable (the mesh is then drawn as stored). */
  readonly pieces: StoredPieceTable | string | null;
}

/**
 * The adapter's builder for a mesh with stored orders: the checks on the geometry the
 * adapter read (three's attributes, as it draws them), then the orders' index data and range
 * data (fixedOrdersFromTriangleOrders: one pass, no sort). Any failure: a notice and `fallback`.
 */
function storedBuilder(stored: StoredLists, where: string, fallback: OrderBuilder, notice: (m: string) => void, used: () => void): OrderBuilder {
  return async (input, settings) => {
    const T = input.indices.length / 3;
    const bounds = computeBounds(input.positions);
    const mesh: CoreMesh = { positions: input.positions, indices: input.indices, normals: input.normals ?? new Float32Array(0), bounds };
    const centroids = triangleCentroids(mesh);
    const tolerance = keyTolerance(mesh);
    const keyBounds = stored.repaired ? repairedKeyBounds(mesh, centroids, tolerance) : undefined;
    const complete = (list: OrderList, orders: readonly StoredOrder[]) => completeStoredOrders(mesh, list, orders, stored.mirrored, tolerance, centroids, where, keyBounds);
    const octants = complete('octants', stored.octants);
    if (typeof octants === 'string') {
      notice(`${EXTENSION} not used for ${where}: ${octants}; building the orders instead`);
      return fallback(input, settings);
    }
    const V = input.positions.length / 3;
    let outside: MeshOrders['outside'];
    const wanted = settings.outside === 'all' || (settings.outside === 'auto' && allOutsideOrdersFit(T, indexBytesFor(V)));
    if (wanted && stored.outside !== null) {
      const o = typeof stored.outside === 'string' ? stored.outside : complete('outside', stored.outside);
      if (typeof o === 'string') notice(`${EXTENSION} outside orders not used for ${where}: ${o}; the octant orders are (a camera outside the box draws clipped passes)`);
      else outside = { triangleCount: T, triangleOrder: o };
    }
    // Rank tables (no index data): the adapter gathers the index buffer from `triangles`, or
    // over its piece stream when it draws the file's split raster-neutrally.
    const orders: MeshOrders = { vertexCount: V, triangleCount: T, bounds, orders: orderRanksFromTriangleOrders(mesh, octants), triangles: input.indices, ...(outside ? { outside } : {}) };
    used();
    const pieces = storedPieces(stored.pieces, input, where, notice);
    const prepared: PreparedOrders = {
      positions: input.positions, normals: input.normals ?? null, indices: input.indices,
      sourceTriangles: pieces?.source ?? null, pieces: pieces?.pieces ?? null, orders, split: null,
    };
    return prepared;
  };
}

/**
 * The file's piece table checked against the geometry three loaded (octosort/io's check), as
 * the adapter takes a split: each drawn triangle's source and the unsplit mesh (three's
 * vertices with the table's source triangles), with the stored fragment tests. null, with a
 * notice, when the table is unusable: the mesh is then drawn as stored (re-tessellated).
 */
function storedPieces(table: StoredPieceTable | string | null, input: MeshInput, where: string, notice: (m: string) => void): { source: Uint32Array; pieces: PreparedPieces } | null {
  if (table === null) return null;
  const checked = typeof table === 'string' ? table : checkStoredPieces(input.positions, input.indices, table);
  if (typeof checked === 'string') {
    notice(`${EXTENSION} piece table not used for ${where}: ${checked}; the split mesh is drawn re-tessellated`);
    return null;
  }
  const normals = input.normals ?? new Float32Array(input.positions.length);
  return { source: checked.source, pieces: { original: { positions: input.positions, normals, indices: checked.sourceIndices }, planes: checked.planes } };
}
