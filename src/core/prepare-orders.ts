import { buildMeshOrders, type BuildMeshOrdersOptions, type MeshOrders } from './mesh-orders';
import { computeBounds, computeVertexNormals, type Mesh } from './mesh';
import { prepareMesh, type SplitMode, type SplitReport } from './split/index';
import type { PieceOrderKeys } from './split/piece-keys';

/** A mesh as an app has it: 3 floats per vertex, 3 indices per triangle; normals optional. */
export interface MeshInput {
  readonly positions: Float32Array;
  readonly indices: Uint32Array;
  /** Vertex normals (3 floats per vertex); computed (area-weighted) when absent and the mesh is split. */
  readonly normals?: Float32Array;
}

export interface PrepareOrdersOptions extends BuildMeshOrdersOptions {
  /**
   * Preprocessing before the orders (src/core/split): 'none' (default) keeps the mesh as it
   * is; 'long' splits long triangles, 'intersections' cuts intersecting ones, 'all' does both
   * and splits coarse triangles close to another layer. Any split changes the vertices and
   * triangles, so the app must draw the returned mesh.
   */
  readonly prepare?: SplitMode;
  /**
   * With a split: the keys the orders sort the pieces by (PrepareMeshOptions.pieceKeys): 'own'
   * (default) or 'chosen' (per source and order its own pieces' keys or the source's, by sampled
   * visibility, split/piece-keys.ts). The orders returned are built with them, and
   * `pieces.keys` holds them.
   */
  readonly pieceKeys?: 'own' | 'chosen';
  /** Progress, 0..1 per stage ('prepare' then 'orders'). */
  readonly onProgress?: (stage: 'prepare' | 'orders', fraction: number) => void;
}

export interface PreparedOrders {
  /** The mesh to draw: the input's own arrays when nothing was split. */
  readonly positions: Float32Array;
  readonly normals: Float32Array | null;
  readonly indices: Uint32Array;
  /** For each triangle drawn, the input triangle it came from (null when nothing was split). */
  readonly sourceTriangles: Uint32Array | null;
  /**
   * What drawing the split raster-neutrally needs beside `sourceTriangles` (null when nothing
   * was split): the unsplit mesh (the input's own arrays, with the normals the split used) and
   * each drawn triangle's 3 corners in its source triangle's reference coordinates (6 float64
   * per triangle, PreparedMesh.reference). With them `rasterNeutralGeometry` (octosort) draws
   * each piece as its source triangle, so coverage stays the unsplit mesh's exactly.
   */
  readonly pieces: PreparedPieces | null;
  readonly orders: MeshOrders;
  /** What the preprocessing did (null for 'none'). */
  readonly split: SplitReport | null;
}

/**
 * The unsplit mesh and the corner reference coordinates of a split (PreparedOrders.pieces);
 * or, where the split was read from a baked file (octosort/three's GLTFLoader plugin), the
 * fragment tests made from them (`planes`, pieceClipPlanes' layout) instead of `reference`.
 */
export interface PreparedPieces {
  readonly original: { readonly positions: Float32Array; readonly normals: Float32Array; readonly indices: Uint32Array };
  readonly reference?: Float64Array;
  readonly planes?: Float32Array;
  /** With pieceKeys 'chosen': the pieces' keys the orders were built with (PreparedMesh.keys). */
  readonly keys?: PieceOrderKeys;
}

/**
 * Preprocessing (optional) and the orders in one call: what octosort/worker runs off the
 * main thread, and what an app without workers (or Node, or a build step) calls directly.
 */
export function prepareOrders(input: MeshInput, options: PrepareOrdersOptions = {}): PreparedOrders {
  const mode = options.prepare ?? 'none';
  const progress = options.onProgress ?? (() => {});
  const T = input.indices.length / 3;
  if (!Number.isInteger(T) || input.positions.length % 3 !== 0) {
    throw new RangeError(`octosort: positions (${input.positions.length}) and indices (${input.indices.length}) must hold 3 values per vertex and per triangle`);
  }
  const V = input.positions.length / 3;
  for (let i = 0; i < input.indices.length; i++) {
    if (input.indices[i] >= V) throw new RangeError(`octosort: index ${input.indices[i]} at ${i} is out of range for ${V} vertices`);
  }
  for (let i = 0; i < input.positions.length; i++) {
    if (!Number.isFinite(input.positions[i])) throw new RangeError(`octosort: position value ${input.positions[i]} at ${i} (vertex ${Math.floor(i / 3)}) is not finite`);
  }
  let positions = input.positions, indices = input.indices, normals = input.normals ?? null;
  let sourceTriangles: Uint32Array | null = null, split: SplitReport | null = null, pieces: PreparedPieces | null = null;
  if (mode !== 'none') {
    progress('prepare', 0);
    const mesh: Mesh = { positions, indices, normals: normals ?? computeVertexNormals(positions, indices), bounds: computeBounds(positions) };
    const prepared = prepareMesh(mesh, { mode, ...(options.pieceKeys ? { pieceKeys: options.pieceKeys } : {}) });
    positions = prepared.mesh.positions;
    indices = prepared.mesh.indices;
    normals = prepared.mesh.normals;
    split = prepared.report;
    sourceTriangles = prepared.mesh === mesh ? null : prepared.source;
    if (prepared.mesh !== mesh) pieces = { original: { positions: mesh.positions, normals: mesh.normals, indices: mesh.indices }, reference: prepared.reference, ...(prepared.keys ? { keys: prepared.keys } : {}) };
    progress('prepare', 1);
  }
  progress('orders', 0);
  // Chosen piece keys: the split mesh's triangle t is piece t, so its orders are the pieces'
  // (pieceMeshOrders draws them as they are), built with the keys (orders 'key' only).
  const keys = pieces?.keys && (options.orders ?? 'key') === 'key' ? { octantKeys: pieces.keys.octant, outsideKeys: pieces.keys.outside } : {};
  const { pieceKeys: _k, prepare: _p, onProgress: _o, ...build } = options;
  const orders = buildMeshOrders({ positions, indices }, { ...build, ...keys });
  progress('orders', 1);
  return { positions, normals, indices, sourceTriangles, pieces, orders, split };
}
