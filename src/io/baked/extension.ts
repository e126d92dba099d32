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

export const OCTOSORT_FIXED_ORDERS = 'OCTOSORT_fixed_orders';

/**
 * gltf-transform groups accessors into bufferViews by usage: the orders get their own views
 * (no vertex-attribute or index target, since no draw call reads them as they are).
 */
const ORDER_USAGE = 'OCTOSORT_ORDER';

/** The JSON of the extension on a primitive, as the specification defines it. */
export interface FixedOrdersDef {
  /** 8 accessor indices (4 when mirrored): octant o's order (o = bit mask of the positive axes). */
  octants: number[];
  /** 18 accessor indices (9 when mirrored), optional: outside order k (OUTSIDE_DIRECTIONS[k]). */
  outside?: number[];
  /** Only the first half of each list is stored; the rest are their mirrors (mirror.ts). Default false. */
  mirrored?: boolean;
}

interface IBakedOrders extends IProperty {
  octants: RefList<Accessor>;
  outside: RefList<Accessor>;
  mirrored: boolean;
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

  protected override init(): void {
    this.extensionName = OCTOSORT_FIXED_ORDERS;
    this.propertyType = 'BakedOrders';
    this.parentTypes = [PropertyType.PRIMITIVE];
  }

  protected override getDefaults(): Nullable<IBakedOrders> {
    return Object.assign(super.getDefaults() as IProperty, { octants: new RefList<Accessor>(), outside: new RefList<Accessor>(), mirrored: false });
  }

  getMirrored(): boolean { return this.get('mirrored'); }
  setMirrored(mirrored: boolean): this { return this.set('mirrored', mirrored); }

  listOctants(): Accessor[] { return this.listRefs('octants'); }
  listOutside(): Accessor[] { return this.listRefs('outside'); }
  addOctant(accessor: Accessor): this { return this.addRef('octants', accessor, { usage: ORDER_USAGE }); }
  addOutside(accessor: Accessor): this { return this.addRef('outside', accessor, { usage: ORDER_USAGE }); }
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
        if (octants && outside) {
          octants.forEach((a) => orders.addOctant(a));
          outside.forEach((a) => orders.addOutside(a));
        }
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
        const primDef = meshDef.primitives[p];
        primDef.extensions = { ...primDef.extensions, [OCTOSORT_FIXED_ORDERS]: def };
      });
    }
    return this;
  }
}
