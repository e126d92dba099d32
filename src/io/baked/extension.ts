// The OCTOSORT_fixed_orders glTF extension as a gltf-transform extension: it reads and writes
// the JSON (two lists of accessor indices on a mesh primitive) and keeps the accessors in the
// document graph, so gltf-transform writes, compresses (EXT_meshopt_compression) and reads
// them like any other accessor. It checks nothing about the orders' contents: that is
// check.ts's job, on the geometry the orders belong to. Format: docs/OCTOSORT_fixed_orders/.
import {
  Extension,
  ExtensionProperty,
  PropertyType,
  RefList,
  type Accessor,
  type IProperty,
  type Nullable,
  type ReaderContext,
  type WriterContext,
} from '@gltf-transform/core';

import { PIECE_TABLE_VERSION } from './pieces';

export const OCTOSORT_FIXED_ORDERS = 'OCTOSORT_fixed_orders';

/**
 * gltf-transform groups accessors into bufferViews by usage: the orders get their own views
 * (no vertex-attribute or index target, since no draw call reads them as they are).
 */
const ORDER_USAGE = 'OCTOSORT_ORDER';
/**
 * The piece table's accessors likewise get views of their own (no draw call reads them as
 * they are): ids and edge tests apart, so each view holds one element size (meshopt's
 * attribute codec compresses a view by its stride).
 */
const PIECE_ID_USAGE = 'OCTOSORT_PIECE_IDS', PIECE_EDGE_USAGE = 'OCTOSORT_PIECE_EDGES';

export { PIECE_TABLE_VERSION };

/**
 * The JSON of the piece table: what drawing a split primitive raster-neutrally needs
 * (src/core/split/piece-clip.ts). Accessor indices, counts in the primitive's terms (T drawn
 * triangles, S source triangles):
 * - source: SCALAR UNSIGNED_SHORT | UNSIGNED_INT, T entries: drawn triangle t's source triangle.
 * - sourceIndices: SCALAR UNSIGNED_SHORT | UNSIGNED_INT, 3 S entries: the unsplit mesh's
 *   triangles as ids of the primitive's own vertices (the split keeps every source vertex).
 * - edges: FLOAT, 3 T entries, VEC3 (a, b, c of each piece edge; the tie flag follows from
 *   (a, b): core piece-clip-pack.ts) or VEC4 (a, b, c, tie flag: pieceClipPlanes as it is).
 */
export interface PieceTableDef {
  version: number;
  source: number;
  sourceIndices: number;
  edges: number;
}

/** The JSON of the extension on a primitive, as the specification defines it. */
export interface FixedOrdersDef {
  /** 8 accessor indices (4 when mirrored): octant o's order (o = bit mask of the positive axes). */
  octants: number[];
  /** 18 accessor indices (9 when mirrored), optional: outside order k (OUTSIDE_DIRECTIONS[k]). */
  outside?: number[];
  /** Only the first half of each list is stored; the rest are their mirrors (mirror.ts). Default false. */
  mirrored?: boolean;
  /**
   * The orders are repaired (core/order-repair.ts): sorted by keys moved from s·centroid within
   * each triangle's bound (core/repaired-key-bounds.ts), and checked against those bounds.
   * Default false: sorted by s·centroid.
   */
  repaired?: boolean;
  /** The split's piece table, for raster-neutral drawing (optional; see PieceTableDef). */
  pieces?: PieceTableDef;
}

interface IBakedOrders extends IProperty {
  octants: RefList<Accessor>;
  outside: RefList<Accessor>;
  mirrored: boolean;
  repaired: boolean;
  pieceVersion: number;
  pieceSource: Accessor;
  pieceSourceIndices: Accessor;
  pieceEdges: Accessor;
}

/** A piece table's accessors as a reader found them (or a writer sets them). */
export interface BakedPieceAccessors {
  readonly version: number;
  readonly source: Accessor;
  readonly sourceIndices: Accessor;
  readonly edges: Accessor;
}

/**
 * What the extension holds for one primitive. When the file's JSON is malformed (a
 * reference that is not an accessor), `problem` says so and the lists are empty: the reader
 * must not fail on a bad extension, it falls back to building the orders.
 */
export class BakedOrders extends ExtensionProperty<IBakedOrders> {
  static override EXTENSION_NAME = OCTOSORT_FIXED_ORDERS;
  declare extensionName: typeof OCTOSORT_FIXED_ORDERS;
  declare propertyType: 'BakedOrders';
  declare parentTypes: [PropertyType.PRIMITIVE];
  problem: string | null = null;
  /** Why the piece table is not usable (malformed JSON); the orders may still be. */
  pieceProblem: string | null = null;

  protected override init(): void {
    this.extensionName = OCTOSORT_FIXED_ORDERS;
    this.propertyType = 'BakedOrders';
    this.parentTypes = [PropertyType.PRIMITIVE];
  }

  protected override getDefaults(): Nullable<IBakedOrders> {
    return Object.assign(super.getDefaults() as IProperty, {
      octants: new RefList<Accessor>(), outside: new RefList<Accessor>(), mirrored: false, repaired: false,
      pieceVersion: PIECE_TABLE_VERSION, pieceSource: null, pieceSourceIndices: null, pieceEdges: null,
    });
  }

  getMirrored(): boolean { return this.get('mirrored'); }
  setMirrored(mirrored: boolean): this { return this.set('mirrored', mirrored); }
  /** Whether the orders are repaired (FixedOrdersDef.repaired). */
  getRepaired(): boolean { return this.get('repaired'); }
  setRepaired(repaired: boolean): this { return this.set('repaired', repaired); }

  listOctants(): Accessor[] { return this.listRefs('octants'); }
  listOutside(): Accessor[] { return this.listRefs('outside'); }
  addOctant(accessor: Accessor): this { return this.addRef('octants', accessor, { usage: ORDER_USAGE }); }
  addOutside(accessor: Accessor): this { return this.addRef('outside', accessor, { usage: ORDER_USAGE }); }

  /** The piece table, or null when the primitive has none. */
  getPieces(): BakedPieceAccessors | null {
    const source = this.getRef('pieceSource'), sourceIndices = this.getRef('pieceSourceIndices'), edges = this.getRef('pieceEdges');
    return source && sourceIndices && edges ? { version: this.get('pieceVersion'), source, sourceIndices, edges } : null;
  }
  setPieces(p: BakedPieceAccessors): this {
    this.set('pieceVersion', p.version);
    this.setRef('pieceSource', p.source, { usage: PIECE_ID_USAGE });
    this.setRef('pieceSourceIndices', p.sourceIndices, { usage: PIECE_ID_USAGE });
    return this.setRef('pieceEdges', p.edges, { usage: PIECE_EDGE_USAGE });
  }
  /** The piece table's accessors (to dispose of with it). */
  listPieceAccessors(): Accessor[] {
    const p = this.getPieces();
    return p ? [p.source, p.sourceIndices, p.edges] : [];
  }
}

export class OctosortFixedOrders extends Extension {
  static override EXTENSION_NAME = OCTOSORT_FIXED_ORDERS;
  override readonly extensionName = OCTOSORT_FIXED_ORDERS;

  createBakedOrders(): BakedOrders {
    return new BakedOrders(this.document.getGraph());
  }

  read(context: ReaderContext): this {
    const json = context.jsonDoc.json;
    (json.meshes ?? []).forEach((meshDef, m) => {
      meshDef.primitives.forEach((primDef, p) => {
        const def = primDef.extensions?.[OCTOSORT_FIXED_ORDERS] as Partial<FixedOrdersDef> | undefined;
        if (!def) return;
        const orders = this.createBakedOrders();
        const where = `mesh ${m} primitive ${p} ${OCTOSORT_FIXED_ORDERS}`;
        const refs = (name: 'octants' | 'outside', list: unknown): Accessor[] | null => {
          if (!Array.isArray(list)) { orders.problem = `${where}.${name} is not an array`; return null; }
          const out: Accessor[] = [];
          for (let i = 0; i < list.length; i++) {
            const a = context.accessors[list[i] as number];
            if (!Number.isInteger(list[i]) || !a) { orders.problem = `${where}.${name}[${i}] = ${JSON.stringify(list[i])} is not an accessor`; return null; }
            out.push(a);
          }
          return out;
        };
        const octants = refs('octants', def.octants);
        const outside = def.outside === undefined ? [] : refs('outside', def.outside);
        if (def.mirrored !== undefined && typeof def.mirrored !== 'boolean') orders.problem = `${where}.mirrored is not a boolean`;
        else orders.setMirrored(def.mirrored === true);
        if (def.repaired !== undefined && typeof def.repaired !== 'boolean') orders.problem = `${where}.repaired is not a boolean`;
        else orders.setRepaired(def.repaired === true);
        if (octants && outside) {
          octants.forEach((a) => orders.addOctant(a));
          outside.forEach((a) => orders.addOutside(a));
        }
        if (def.pieces !== undefined) readPieces(orders, def.pieces, context, `${where}.pieces`);
        context.meshes[m].listPrimitives()[p].setExtension(OCTOSORT_FIXED_ORDERS, orders);
      });
    });
    return this;
  }

  write(context: WriterContext): this {
    const json = context.jsonDoc.json;
    for (const mesh of this.document.getRoot().listMeshes()) {
      const meshDef = json.meshes?.[context.meshIndexMap.get(mesh) ?? -1];
      if (!meshDef) continue;
      mesh.listPrimitives().forEach((primitive, p) => {
        const orders = primitive.getExtension<BakedOrders>(OCTOSORT_FIXED_ORDERS);
        if (!orders) return;
        const index = (a: Accessor) => context.accessorIndexMap.get(a) as number;
        const def: FixedOrdersDef = { octants: orders.listOctants().map(index) };
        const outside = orders.listOutside();
        if (outside.length) def.outside = outside.map(index);
        if (orders.getMirrored()) def.mirrored = true;
        if (orders.getRepaired()) def.repaired = true;
        const pieces = orders.getPieces();
        if (pieces) def.pieces = { version: pieces.version, source: index(pieces.source), sourceIndices: index(pieces.sourceIndices), edges: index(pieces.edges) };
        const primDef = meshDef.primitives[p];
        primDef.extensions = { ...primDef.extensions, [OCTOSORT_FIXED_ORDERS]: def };
      });
    }
    return this;
  }
}

/** The piece table's JSON into `orders`, or its problem (the orders stay usable). */
function readPieces(orders: BakedOrders, def: unknown, context: ReaderContext, where: string): void {
  const d = def as Partial<Record<keyof PieceTableDef, unknown>> | null;
  if (typeof d !== 'object' || d === null) { orders.pieceProblem = `${where} is not an object`; return; }
  const accessor = (name: 'source' | 'sourceIndices' | 'edges'): Accessor | null => {
    const a = context.accessors[d[name] as number];
    if (!Number.isInteger(d[name]) || !a) { orders.pieceProblem = `${where}.${name} = ${JSON.stringify(d[name])} is not an accessor`; return null; }
    return a;
  };
  const source = accessor('source'), sourceIndices = accessor('sourceIndices'), edges = accessor('edges');
  if (!Number.isInteger(d.version)) { orders.pieceProblem = `${where}.version = ${JSON.stringify(d.version)} is not an integer`; return; }
  if (source && sourceIndices && edges) orders.setPieces({ version: d.version as number, source, sourceIndices, edges });
}
