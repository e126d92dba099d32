// One primitive's geometry made ready for the baked format: validated and normalised exactly
// as the loader does (prepareModel), optionally split (src/core/split), with its orders, and
// mapped back to the units it came in. Orders are computed in the normalised space: the same
// floats the unbaked path sorts, so a file with one untransformed primitive bakes to the very
// orders an in-memory build gives. Normalising is a translation and a positive uniform scale,
// which keeps every key order (up to float32 rounding, which the reader's check tolerates).
import { prepareModel, triangleDoubleArea, type Mesh, type Model, type RawGeometry } from '../../core/mesh';
import { buildFixedOrders, buildOutsideTriangleOrders, OCTANTS } from '../../core/orders';
import { prepareMesh, type SplitMode, type SplitReport } from '../../core/split/index';

export interface BakedPart {
  /** Positions in the units of the input (what the file stores), 3 per vertex. */
  readonly positions: Float32Array;
  /** Unit normals, 3 per vertex. */
  readonly normals: Float32Array;
  readonly indices: Uint32Array;
  /** The 8 octant orders, rank -> triangle id, order o at [o*T, (o+1)*T). */
  readonly octants: Uint32Array;
  /** The 18 outside orders likewise, or null. */
  readonly outside: Uint32Array | null;
  /** True when the vertices are the input's own (no split added any): other attributes still fit. */
  readonly sameVertices: boolean;
  /** The normalised model the orders were built on (what the loader will make of the part). */
  readonly model: Model;
  readonly split?: SplitReport;
  /** Split pieces of zero area in the stored (float32, source-unit) positions: left out, see dropFlat. */
  readonly droppedFlat: number;
}

export interface BakePartOptions {
  readonly prepare: SplitMode;
  readonly outside: boolean;
}

export function bakePart(name: string, raw: RawGeometry, options: BakePartOptions): BakedPart {
  const loaded = prepareModel(name, name, raw);
  let model: Model = loaded;
  let split: SplitReport | undefined;
  if (options.prepare !== 'none') {
    const r = prepareMesh(loaded.mesh, { mode: options.prepare });
    model = { ...loaded, mesh: r.mesh };
    split = r.report;
  }
  const stored = toSourceUnits(raw, loaded, model);
  const { mesh, dropped } = dropFlat(model.mesh, stored.positions);
  model = { ...model, mesh };
  const T = mesh.indices.length / 3;
  const first = buildFixedOrders(mesh).triangleOrder[0];
  // The 8 orders are views of one 8T buffer (see buildFixedOrders).
  const octants = new Uint32Array(first.buffer, first.byteOffset, OCTANTS * T);
  const outside = options.outside ? buildOutsideTriangleOrders(mesh) : null;
  return { ...stored, indices: mesh.indices, octants, outside, model, split, droppedFlat: dropped };
}

/**
 * The loader drops zero-area triangles (prepareModel), judged on the positions the file
 * stores. A split can make pieces that are zero-area already, or become so when their new
 * vertices are rounded to float32 in source units; such a piece draws nothing, but left in,
 * it would make the loaded mesh shorter than its orders. So the bake leaves them out before
 * building the orders: the file's triangles are exactly the ones its loader keeps.
 */
function dropFlat(mesh: Mesh, stored: Float32Array): { mesh: Mesh; dropped: number } {
  const ix = mesh.indices;
  const kept = new Uint32Array(ix.length);
  let n = 0;
  for (let t = 0; t < ix.length; t += 3) {
    const a = ix[t], b = ix[t + 1], c = ix[t + 2];
    if (a === b || b === c || a === c || triangleDoubleArea(stored, a, b, c) === 0) continue;
    kept[n++] = a; kept[n++] = b; kept[n++] = c;
  }
  if (n === ix.length) return { mesh, dropped: 0 };
  return { mesh: { ...mesh, indices: kept.slice(0, n) }, dropped: (ix.length - n) / 3 };
}

/**
 * Positions back in input units: a vertex the split left where it was keeps the input's own
 * float32 value (bit for bit, so an unsplit part round-trips exactly); a new one is mapped by
 * the inverse of model = (source + offset) * scale.
 */
function toSourceUnits(raw: RawGeometry, loaded: Model, model: Model): Pick<BakedPart, 'positions' | 'normals' | 'sameVertices'> {
  const source = Float32Array.from(raw.positions);
  const before = loaded.mesh.positions, after = model.mesh.positions;
  const { offset, scale } = model.normalisation;
  const out = new Float32Array(after.length);
  let same = after.length === before.length;
  for (let i = 0; i < after.length; i++) {
    if (i < before.length && after[i] === before[i]) out[i] = source[i];
    else {
      out[i] = after[i] / scale - offset[i % 3];
      same = false;
    }
  }
  return { positions: out, normals: model.mesh.normals, sameVertices: same };
}
