import type { FixedOrders, OrderRanks, OutsideOrders, OutsideRanks } from './orders';
import type { Vec3 } from './vec';

/** Axis-aligned bounds, inclusive. */
export interface Bounds {
  readonly min: Vec3;
  readonly max: Vec3;
}

/**
 * An indexed triangle mesh in model space. `positions` and `normals` hold 3 floats per
 * vertex; `indices` holds 3 vertex indices per triangle (counter-clockwise front faces).
 * Indices are always 32-bit on the CPU; the GPU upload narrows them to 16 bits when every
 * index fits (see `indexTypeFor`).
 */
export interface Mesh {
  readonly positions: Float32Array;
  readonly normals: Float32Array;
  readonly indices: Uint32Array;
  readonly bounds: Bounds;
}

/** Raw geometry as a loader or generator produces it, before validation. */
export interface RawGeometry {
  positions: ArrayLike<number>;
  indices?: ArrayLike<number>;
  normals?: ArrayLike<number>;
}

/**
 * The map from source units to model space: model = (source + offset) * scale.
 * Every model is centred on its bounds and scaled uniformly so its largest half-extent is 1,
 * i.e. it lies in [-1, 1]^3. The shading colours by model-space position, so this is what
 * makes colours comparable between models.
 */
export interface Normalisation {
  readonly offset: Vec3;
  readonly scale: number;
}

/** What preparing a raw geometry found and changed. */
export interface MeshReport {
  readonly sourceTriangles: number;
  readonly droppedDegenerate: number;
  readonly normalsComputed: boolean;
}

/** A named, validated, normalised model: what the scene and the methods consume. */
export interface Model {
  readonly name: string;
  /** Where it came from: 'builtin:sphere', a file name, a package name. */
  readonly source: string;
  readonly mesh: Mesh;
  readonly normalisation: Normalisation;
  readonly report: MeshReport;
  /** The 8 fixed orders with their index data, when built ahead of time (a baked file's); see `fixedOrdersFor`. */
  readonly fixedOrders?: FixedOrders;
  /** The 18 outside orders with their index data, when built ahead of time; see `outsideOrdersFor`. */
  readonly outsideOrders?: OutsideOrders;
  /**
   * The 8 fixed orders as rank tables (MeshOrders' default form, e.g. from the loading
   * worker): what `orderRanksFor` returns when there are no `fixedOrders`.
   */
  readonly orderRanks?: OrderRanks;
  /** The 18 outside orders as rank tables (from the loading worker); see `outsideRanksFor`. */
  readonly outsideRanks?: OutsideRanks;
}

export class MeshError extends Error {
  constructor(readonly where: string, message: string) {
    super(`${where}: ${message}`);
    this.name = 'MeshError';
  }
}

export function computeBounds(positions: ArrayLike<number>): Bounds {
  const min: Vec3 = [Infinity, Infinity, Infinity];
  const max: Vec3 = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < positions.length; i += 3) {
    for (let a = 0; a < 3; a++) {
      const v = positions[i + a];
      if (v < min[a]) min[a] = v;
      if (v > max[a]) max[a] = v;
    }
  }
  if (positions.length === 0) return { min: [0, 0, 0], max: [0, 0, 0] };
  return { min, max };
}

/** Twice the triangle's area (length of the edge cross product). */
export function triangleDoubleArea(p: ArrayLike<number>, a: number, b: number, c: number): number {
  const ax = p[a * 3], ay = p[a * 3 + 1], az = p[a * 3 + 2];
  const ux = p[b * 3] - ax, uy = p[b * 3 + 1] - ay, uz = p[b * 3 + 2] - az;
  const vx = p[c * 3] - ax, vy = p[c * 3 + 1] - ay, vz = p[c * 3 + 2] - az;
  const cx = uy * vz - uz * vy, cy = uz * vx - ux * vz, cz = ux * vy - uy * vx;
  return Math.sqrt(cx * cx + cy * cy + cz * cz);
}

/**
 * Area-weighted vertex normals: each triangle adds its unnormalised cross product to its
 * three vertices, so large faces dominate and a vertex shared by thin slivers is not skewed.
 */
export function computeVertexNormals(positions: ArrayLike<number>, indices: ArrayLike<number>): Float32Array {
  const n = new Float32Array(positions.length);
  const p = positions;
  for (let t = 0; t < indices.length; t += 3) {
    const a = indices[t], b = indices[t + 1], c = indices[t + 2];
    const ux = p[b * 3] - p[a * 3], uy = p[b * 3 + 1] - p[a * 3 + 1], uz = p[b * 3 + 2] - p[a * 3 + 2];
    const vx = p[c * 3] - p[a * 3], vy = p[c * 3 + 1] - p[a * 3 + 1], vz = p[c * 3 + 2] - p[a * 3 + 2];
    const cx = uy * vz - uz * vy, cy = uz * vx - ux * vz, cz = ux * vy - uy * vx;
    for (const v of [a, b, c]) {
      n[v * 3] += cx;
      n[v * 3 + 1] += cy;
      n[v * 3 + 2] += cz;
    }
  }
  normaliseVectors(n);
  return n;
}

/** Normalises 3-vectors in place; zero vectors become +Z so shading never sees NaN. */
export function normaliseVectors(v: Float32Array): void {
  for (let i = 0; i < v.length; i += 3) {
    const l = Math.hypot(v[i], v[i + 1], v[i + 2]);
    if (l > 0 && Number.isFinite(l)) {
      v[i] /= l; v[i + 1] /= l; v[i + 2] /= l;
    } else {
      v[i] = 0; v[i + 1] = 0; v[i + 2] = 1;
    }
  }
}

/** Centre on the bounds and scale the largest half-extent to 1. */
export function normalisationFor(bounds: Bounds): Normalisation {
  const offset: Vec3 = [0, 0, 0];
  let half = 0;
  for (let a = 0; a < 3; a++) {
    offset[a] = -(bounds.min[a] + bounds.max[a]) / 2;
    half = Math.max(half, (bounds.max[a] - bounds.min[a]) / 2);
  }
  return { offset, scale: half > 0 ? 1 / half : 1 };
}

export function applyNormalisation(positions: Float32Array, norm: Normalisation): void {
  const [ox, oy, oz] = norm.offset;
  for (let i = 0; i < positions.length; i += 3) {
    positions[i] = (positions[i] + ox) * norm.scale;
    positions[i + 1] = (positions[i + 1] + oy) * norm.scale;
    positions[i + 2] = (positions[i + 2] + oz) * norm.scale;
  }
}

export interface PrepareOptions {
  /** Skip centring and scaling (the mesh is already in model space). Default false. */
  keepUnits?: boolean;
}

/**
 * Validates raw geometry and turns it into a model-space `Model`:
 * - NaN/Infinity coordinates and out-of-range or non-integer indices are errors naming the
 *   first offending vertex or triangle;
 * - zero-area triangles are dropped and counted;
 * - missing (or wrongly sized, or non-finite) normals are computed;
 * - the result is centred and scaled into [-1, 1]^3 (unless `keepUnits`).
 * Vertices left unreferenced by dropped triangles are kept: they cost memory, not correctness.
 */
export function prepareModel(name: string, source: string, raw: RawGeometry, options: PrepareOptions = {}): Model {
  const where = name;
  if (raw.positions.length % 3 !== 0) {
    throw new MeshError(where, `positions length ${raw.positions.length} is not a multiple of 3`);
  }
  const vertexCount = raw.positions.length / 3;
  if (vertexCount === 0) throw new MeshError(where, 'the mesh has no vertices');
  const positions = Float32Array.from(raw.positions);
  for (let i = 0; i < positions.length; i++) {
    if (!Number.isFinite(positions[i])) {
      const axis = 'xyz'[i % 3];
      throw new MeshError(where, `vertex ${Math.floor(i / 3)} has a non-finite ${axis} coordinate (${raw.positions[i]})`);
    }
  }
  let sourceIndices: ArrayLike<number>;
  if (raw.indices) {
    sourceIndices = raw.indices;
  } else {
    if (vertexCount % 3 !== 0) throw new MeshError(where, `non-indexed mesh has ${vertexCount} vertices, not a multiple of 3`);
    const seq = new Uint32Array(vertexCount);
    for (let i = 0; i < vertexCount; i++) seq[i] = i;
    sourceIndices = seq;
  }
  if (sourceIndices.length % 3 !== 0) {
    throw new MeshError(where, `index count ${sourceIndices.length} is not a multiple of 3`);
  }
  const sourceTriangles = sourceIndices.length / 3;
  const kept = new Uint32Array(sourceIndices.length);
  let keptCount = 0;
  for (let t = 0; t < sourceTriangles; t++) {
    const a = sourceIndices[t * 3], b = sourceIndices[t * 3 + 1], c = sourceIndices[t * 3 + 2];
    for (const v of [a, b, c]) {
      if (!Number.isInteger(v) || v < 0 || v >= vertexCount) {
        throw new MeshError(where, `triangle ${t} refers to vertex ${v}, outside 0..${vertexCount - 1}`);
      }
    }
    if (a === b || b === c || a === c || triangleDoubleArea(positions, a, b, c) === 0) continue;
    kept[keptCount++] = a; kept[keptCount++] = b; kept[keptCount++] = c;
  }
  const indices = kept.slice(0, keptCount);
  if (indices.length === 0) throw new MeshError(where, `all ${sourceTriangles} triangles are degenerate (zero area)`);

  const normalisation = options.keepUnits ? { offset: [0, 0, 0] as Vec3, scale: 1 } : normalisationFor(computeBounds(positions));
  if (!options.keepUnits) applyNormalisation(positions, normalisation);

  let normals: Float32Array;
  let normalsComputed = false;
  const rn = raw.normals;
  if (rn && rn.length === positions.length && Array.prototype.every.call(rn, Number.isFinite)) {
    normals = Float32Array.from(rn);
    normaliseVectors(normals);
  } else {
    normals = computeVertexNormals(positions, indices);
    normalsComputed = true;
  }
  return {
    name,
    source,
    mesh: { positions, normals, indices, bounds: computeBounds(positions) },
    normalisation,
    report: { sourceTriangles, droppedDegenerate: sourceTriangles - indices.length / 3, normalsComputed },
  };
}

export function triangleCount(mesh: Mesh): number {
  return mesh.indices.length / 3;
}

/** 16-bit indices when every vertex index fits (< 65536), 32-bit otherwise. */
export type IndexType = 'uint16' | 'uint32';

export function indexTypeFor(vertexCount: number): IndexType {
  return vertexCount <= 65536 ? 'uint16' : 'uint32';
}

/** Bytes per index on the GPU for a mesh of `vertexCount` vertices (see indexTypeFor). */
export function indexBytesFor(vertexCount: number): 2 | 4 {
  return indexTypeFor(vertexCount) === 'uint16' ? 2 : 4;
}

/** The narrowest typed array that holds these indices for a mesh of `vertexCount` vertices. */
export function narrowIndices(indices: Uint32Array, vertexCount: number): Uint16Array | Uint32Array {
  return indexTypeFor(vertexCount) === 'uint16' ? Uint16Array.from(indices) : indices;
}
