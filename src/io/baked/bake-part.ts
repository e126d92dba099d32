// One primitive's geometry made ready for the baked format: validated and normalised exactly
// as the loader does (prepareModel), optionally split (src/core/split), with its orders, and
// mapped back to the units it came in. Orders are computed in the normalised space: the same
// floats the unbaked path sorts, so a file with one untransformed primitive bakes to the very
// orders an in-memory build gives. Normalising is a translation and a positive uniform scale,
// which keeps every key order (up to float32 rounding, which the reader's check tolerates).
import { prepareModel, triangleDoubleArea, type Mesh, type Model, type RawGeometry } from '../../core/mesh';
import { buildMeshOrders } from '../../core/mesh-orders';
import { buildFixedOrders, buildOutsideTriangleOrders, OCTANTS, type OutsideRanks } from '../../core/orders';
import { prepareMesh, type SplitMode, type SplitReport } from '../../core/split/index';
import { pieceClipPlanes, PIECE_CLIP_FLOATS } from '../../core/split/piece-clip';

/**
 * A split part's piece table (extension.ts PieceTableDef), in the part's own ids: what
 * drawing it raster-neutrally needs. The unsplit mesh is the part's first vertices (a split
 * keeps every vertex it was given, in place, and only appends) with `sourceIndices`.
 */
export interface BakedPieces {
  readonly source: Uint32Array;
  readonly sourceIndices: Uint32Array;
  /** 12 floats per drawn triangle, as pieceClipPlanes makes them. */
  readonly planes: Float32Array;
}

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
  /** The orders are repaired (core/order-repair.ts), not sorted by s·centroid. */
  readonly repaired: boolean;
  /** True when the vertices are the input's own (no split added any): other attributes still fit. */
  readonly sameVertices: boolean;
  /** The normalised model the orders were built on (what the loader will make of the part). */
  readonly model: Model;
  readonly split?: SplitReport;
  /** Split pieces of zero area in the stored (float32, source-unit) positions: left out, see dropFlat. */
  readonly droppedFlat: number;
  /** The piece table of a split part (null when nothing was split). */
  readonly pieces: BakedPieces | null;
}

export interface BakePartOptions {
  readonly prepare: SplitMode;
  readonly outside: boolean;
  /** 'repaired': all orders built by order repair (buildMeshOrders' `orders`), as octosort:orders=repaired draws them. */
  readonly orders: 'key' | 'repaired';
}

export function bakePart(name: string, raw: RawGeometry, options: BakePartOptions): BakedPart {
  const loaded = prepareModel(name, name, raw);
  let model: Model = loaded;
  let split: SplitReport | undefined;
  let pieces: BakedPieces | null = null;
  if (options.prepare !== 'none') {
    const r = prepareMesh(loaded.mesh, { mode: options.prepare });
    model = { ...loaded, mesh: r.mesh };
    split = r.report;
    if (r.mesh !== loaded.mesh) {
      keepsSourceVertices(name, loaded.mesh, r.mesh);
      // The same tests the in-memory split draws with (made before any piece is left out).
      pieces = { source: r.source, sourceIndices: loaded.mesh.indices, planes: pieceClipPlanes(loaded.mesh, r.mesh, r.source, r.reference) };
    }
  }
  const stored = toSourceUnits(raw, loaded, model);
  const { mesh, dropped, kept } = dropFlat(model.mesh, stored.positions);
  model = { ...model, mesh };
  if (pieces && kept) pieces = keepPieces(pieces, kept);
  const T = mesh.indices.length / 3;
  const repaired = options.orders === 'repaired';
  // Repaired: the one build the methods use (buildMeshOrders with orders: 'repaired'), on the
  // very mesh the loader will make of the part, so the file holds the orders drawn in memory.
  // That mesh is made from the stored positions: a vertex the split added comes back from source
  // units up to an ulp off the in-memory one, and the repair breaks exact key ties (many, where
  // close layers are refined to the gap) by those bits, so the orders are built on the stored
  // positions as prepareModel normalises them, the very arithmetic of the loader.
  const asLoaded = repaired && !stored.sameVertices ? prepareModel(name, name, { positions: stored.positions, indices: mesh.indices }).mesh : mesh;
  if (asLoaded.indices.length !== mesh.indices.length) throw new Error(`${name}: the loader would drop triangles the bake kept; its repaired orders cannot be baked`);
  const built = repaired ? buildMeshOrders(asLoaded, { orders: 'repaired', outside: options.outside ? 'all' : 'off' }) : null;
  const first = (built ? built.orders : buildFixedOrders(mesh)).triangleOrder[0];
  // The 8 orders are views of one 8T buffer (see buildOrderRanks).
  const octants = new Uint32Array(first.buffer, first.byteOffset, OCTANTS * T);
  const outside = !options.outside ? null : built ? (built.outside as OutsideRanks).triangleOrder : buildOutsideTriangleOrders(mesh);
  return { ...stored, indices: mesh.indices, octants, outside, repaired, model, split, droppedFlat: dropped, pieces };
}

/**
 * The piece table refers to the source's vertices by their ids in the split mesh; that holds
 * because the split appends vertices and keeps the given ones (positions and normals) in
 * place. Checked, not assumed: a split that broke it would bake a wrong table.
 */
function keepsSourceVertices(name: string, before: Mesh, after: Mesh): void {
  const n = before.positions.length;
  for (let i = 0; i < n; i++) {
    if (after.positions[i] !== before.positions[i] || after.normals[i] !== before.normals[i]) {
      throw new Error(`${name}: the split moved source vertex ${Math.floor(i / 3)}; its piece table cannot be baked`);
    }
  }
}

/** The piece table of the triangles dropFlat kept (`kept`: their ids in the split). */
function keepPieces(p: BakedPieces, kept: Uint32Array): BakedPieces {
  const source = new Uint32Array(kept.length), planes = new Float32Array(kept.length * PIECE_CLIP_FLOATS);
  kept.forEach((t, i) => {
    source[i] = p.source[t];
    planes.set(p.planes.subarray(t * PIECE_CLIP_FLOATS, (t + 1) * PIECE_CLIP_FLOATS), i * PIECE_CLIP_FLOATS);
  });
  return { ...p, source, planes };
}

/**
 * The loader drops zero-area triangles (prepareModel), judged on the positions the file
 * stores. A split can make pieces that are zero-area already, or become so when their new
 * vertices are rounded to float32 in source units; such a piece draws nothing, but left in,
 * it would make the loaded mesh shorter than its orders. So the bake leaves them out before
 * building the orders: the file's triangles are exactly the ones its loader keeps.
 * With a piece table, such a piece's part of its source (thinner than float32 resolution of
 * the stored positions, but not always empty in the float64 reference coordinates its tests
 * come from) is then kept by no piece: a fragment centre landing exactly in it would be lost.
 */
function dropFlat(mesh: Mesh, stored: Float32Array): { mesh: Mesh; dropped: number; kept: Uint32Array | null } {
  const ix = mesh.indices;
  const out = new Uint32Array(ix.length), kept = new Uint32Array(ix.length / 3);
  let n = 0;
  for (let t = 0; t < ix.length; t += 3) {
    const a = ix[t], b = ix[t + 1], c = ix[t + 2];
    if (a === b || b === c || a === c || triangleDoubleArea(stored, a, b, c) === 0) continue;
    kept[n / 3] = t / 3;
    out[n++] = a; out[n++] = b; out[n++] = c;
  }
  if (n === ix.length) return { mesh, dropped: 0, kept: null };
  return { mesh: { ...mesh, indices: out.slice(0, n) }, dropped: (ix.length - n) / 3, kept: kept.slice(0, n / 3) };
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
