import { mat4 } from 'gl-matrix';
import { weldByPosition } from '../split/bvh';
import { computeBounds } from '../mesh';
import { prepareMesh, type CutSides, type SplitMode } from '../split/index';
import { CutGeometry } from '../split/plane-cut';
import { splitPartsAtRisk, type PartSplitOptions } from '../split/parts-at-risk';
import { medianEdgeLength } from '../split/long-edges';

/** One static object of a scene as the partition takes it: model-space geometry and its placement. */
export interface SceneTreeObject {
  readonly mesh: { readonly positions: Float32Array; readonly normals: Float32Array; readonly indices: Uint32Array };
  /** Model -> world, column-major. */
  readonly modelMatrix: ArrayLike<number>;
}

/**
 * Per-vertex attribute layout of the cut geometry (CutGeometry.attributes, 6 floats): the
 * MODEL-space position (0..2) and the model-space normal (3..5) of the vertex's object. The
 * shading is a function of those (colours by model-space position), so an object drawn as
 * part of the scene looks exactly as when drawn alone; an uncut vertex keeps its own bits.
 */
export const MODEL_POSITION = 0;
export const MODEL_NORMAL = 3;
export const ATTRIBUTES = 6;

/**
 * The scene's objects merged in world space, before any cut: what a raster-neutral draw
 * rasterises (each cut triangle drawn as its source triangle here, SceneTree.source). Same
 * vertex layout as the tree's own (world and model positions, normals, object ids).
 */
export interface SceneSourceMesh {
  readonly positions: Float32Array;
  readonly modelPositions: Float32Array;
  readonly normals: Float32Array;
  readonly objectIds: Uint32Array;
  /** 3 vertex ids per source triangle: object by object, each object's triangles in its own order. */
  readonly indices: Uint32Array;
}

/**
 * The cross-part at-risk split of the whole scene (split/parts-at-risk.ts), after the
 * preprocessing: at most maxRounds rounds, no triangle split below minEdgeOfMedian x the
 * scene's median edge.
 */
export interface ScenePartSplit extends Omit<PartSplitOptions, 'minEdge'> {
  readonly minEdgeOfMedian: number;
}

export interface WorldGeometryReport {
  readonly sourceTriangles: number;
  /** Triangle pairs of different objects (or one) cut along their intersection. */
  readonly intersectingPairs: number;
  /** Triangles (after the preprocessing) bisected by the cross-part at-risk split, and its rounds (split/parts-at-risk.ts). */
  readonly partsSplit: number;
  readonly partRounds: number;
  readonly afterIntersections: number;
}

/**
 * All objects in one world-space triangle set (the space the partition's planes live in):
 * positions are model -> world in float64, rounded once to float32; the tag of a vertex is its
 * object's index. With `prepare` 'intersections' (or 'all'), triangles that cross (within an
 * object or between two: the interpenetrating parts of an assembly) are first cut along their
 * intersections, so no two triangles of one cell cross and the cell's fixed orders can order
 * them.
 */
export function worldGeometry(objects: readonly SceneTreeObject[], prepare: SplitMode, cutSides: CutSides = 'both', parts: ScenePartSplit | null = null): { geometry: CutGeometry; original: SceneSourceMesh; report: WorldGeometryReport } {
  if (objects.length === 0) throw new Error('scene tree: the scene has no objects');
  let vertices = 0, triangles = 0;
  for (const o of objects) {
    if (o.mesh.normals.length !== o.mesh.positions.length) throw new RangeError('scene tree: every object needs one normal per vertex');
    vertices += o.mesh.positions.length / 3;
    triangles += o.mesh.indices.length / 3;
  }
  let world: Float32Array = new Float32Array(vertices * 3);
  let attributes: Float32Array = new Float32Array(vertices * ATTRIBUTES);
  let tags: Uint32Array = new Uint32Array(vertices);
  let indices: Uint32Array = new Uint32Array(triangles * 3);
  let v0 = 0, t0 = 0;
  objects.forEach((o, id) => {
    const m = o.modelMatrix, p = o.mesh.positions, n = o.mesh.normals;
    const nv = p.length / 3;
    for (let v = 0; v < nv; v++) {
      const x = p[v * 3], y = p[v * 3 + 1], z = p[v * 3 + 2];
      const w = (v0 + v) * 3;
      world[w] = m[0] * x + m[4] * y + m[8] * z + m[12];
      world[w + 1] = m[1] * x + m[5] * y + m[9] * z + m[13];
      world[w + 2] = m[2] * x + m[6] * y + m[10] * z + m[14];
      const a = (v0 + v) * ATTRIBUTES;
      attributes[a] = x; attributes[a + 1] = y; attributes[a + 2] = z;
      attributes[a + 3] = n[v * 3]; attributes[a + 4] = n[v * 3 + 1]; attributes[a + 5] = n[v * 3 + 2];
      tags[v0 + v] = id;
    }
    const ix = o.mesh.indices;
    for (let i = 0; i < ix.length; i++) {
      if (ix[i] >= nv) throw new RangeError(`scene tree: object ${id} refers to vertex ${ix[i]} of ${nv}`);
      indices[t0 * 3 + i] = ix[i] + v0;
    }
    v0 += nv;
    t0 += ix.length / 3;
  });

  const original = sourceMesh(world, attributes, tags, indices);
  let intersectingPairs = 0, partsSplit = 0, partRounds = 0;
  let source: Uint32Array | undefined, reference: Float64Array | undefined;
  if (prepare !== 'none') {
    const normals = new Float32Array(vertices * 3);
    for (let v = 0; v < vertices; v++) for (let i = 0; i < 3; i++) normals[v * 3 + i] = attributes[v * ATTRIBUTES + MODEL_NORMAL + i];
    // The project's preprocessing (split/index.ts) on the whole scene at once, so it sees the
    // pairs of different objects: their intersections and, in mode 'all', the long triangles
    // and close layers that a cell's centroid orders can misorder. Cut along the intersection
    // segments only: on the assembly the whole chord costs +32% triangles against +12% for
    // the segments, for an image gain on some inside views only (docs/notes/issue-15.md).
    // cutSides 'one' (raster-neutral drawing): one triangle of each pair, +6% there.
    const r = prepareMesh({ positions: world, normals, indices, bounds: computeBounds(world) }, { mode: prepare, cutAlong: 'segment', cutSides });
    intersectingPairs = r.report.intersectingPairs;
    let split = { positions: r.mesh.positions, normals: r.mesh.normals, indices: r.mesh.indices, source: r.source, reference: r.reference };
    if (parts && parts.maxRounds > 0) {
      // Per piece its part (the connected surface of its source, split/parts-at-risk.ts), then
      // the pieces of different parts that the fixed orders can misorder bisected.
      const surface = surfacesOf(world, indices);
      const objectOf = split.source.map((t) => surface[t]);
      const minEdge = parts.minEdgeOfMedian * medianEdgeLength(world, indices);
      const q = splitPartsAtRisk(split.positions, split.normals, split.indices, objectOf, { ...parts, minEdge, countRemaining: false }, split.reference);
      partsSplit = q.split;
      partRounds = q.rounds;
      if (q.indices !== split.indices) split = { positions: q.positions, normals: q.normals, indices: q.indices, source: q.origin.map((t) => split.source[t]), reference: q.ref! };
    }
    if (split.indices !== indices) {
      source = split.source;
      reference = split.reference;
      ({ world, attributes, tags, indices } = adoptIntersectionSplit(objects, vertices, tags, attributes, indices, split));
    }
  }
  const geometry = new CutGeometry(ATTRIBUTES, world, attributes, tags, weldByPosition(world), indices, source, reference, triangles);
  return { geometry, original, report: { sourceTriangles: triangles, intersectingPairs, partsSplit, partRounds, afterIntersections: indices.length / 3 } };
}

/**
 * Per triangle its connected surface: the component of the triangles sharing a corner
 * position, in the scene before any cut. A part of the cross-part split: two objects, and
 * also two separate surfaces of one object (the teapot's spout and body, which cross without
 * sharing a vertex), are what lies close without being one smooth surface.
 */
function surfacesOf(world: Float32Array, indices: Uint32Array): Uint32Array {
  const canon = weldByPosition(world);
  const parent = new Int32Array(canon.length).map((_, i) => i);
  const find = (x: number): number => {
    while (parent[x] !== x) { parent[x] = parent[parent[x]]; x = parent[x]; }
    return x;
  };
  for (let t = 0; t < indices.length / 3; t++) {
    const a = find(canon[indices[t * 3]]);
    for (let k = 1; k < 3; k++) {
      const b = find(canon[indices[t * 3 + k]]);
      if (a !== b) parent[b] = a;
    }
  }
  const out = new Uint32Array(indices.length / 3);
  for (let t = 0; t < out.length; t++) out[t] = find(canon[indices[t * 3]]);
  return out;
}

function sourceMesh(world: Float32Array, attributes: Float32Array, tags: Uint32Array, indices: Uint32Array): SceneSourceMesh {
  const n = tags.length;
  const modelPositions = new Float32Array(n * 3), normals = new Float32Array(n * 3);
  for (let v = 0; v < n; v++) {
    for (let i = 0; i < 3; i++) {
      modelPositions[v * 3 + i] = attributes[v * ATTRIBUTES + MODEL_POSITION + i];
      normals[v * 3 + i] = attributes[v * ATTRIBUTES + MODEL_NORMAL + i];
    }
  }
  return { positions: Float32Array.from(world), modelPositions, normals, objectIds: Uint32Array.from(tags), indices: Uint32Array.from(indices) };
}

/**
 * The intersection split's output with this file's attributes: its new vertices (on a cut)
 * belong to the object of the triangle they were made for, get their model-space position
 * from the world one through that object's inverse placement (float64), and a new vertex the
 * split's weld shared between two objects (same position and normal bits) is duplicated, one
 * per object, so that every vertex has one object.
 */
function adoptIntersectionSplit(
  objects: readonly SceneTreeObject[], oldVertices: number, oldTags: Uint32Array, oldAttributes: Float32Array, oldIndices: Uint32Array,
  r: { positions: Float32Array; normals: Float32Array; indices: Uint32Array; source: Uint32Array },
): { world: Float32Array; attributes: Float32Array; tags: Uint32Array; indices: Uint32Array } {
  const inverse = objects.map((o) => {
    const inv = mat4.invert(new Float64Array(16) as unknown as mat4, Float64Array.from(o.modelMatrix) as unknown as mat4);
    if (!inv) throw new Error('scene tree: an object has a singular model matrix');
    return inv as unknown as Float64Array;
  });
  const triangleObject = (t: number): number => oldTags[oldIndices[t * 3]];
  const fresh = new Map<number, number>();
  const newWorld: number[] = [], newAttr: number[] = [], newTags: number[] = [];
  const indices = new Uint32Array(r.indices.length);
  const objectCount = objects.length;
  for (let t = 0; t < r.indices.length / 3; t++) {
    const id = triangleObject(r.source[t]);
    for (let k = 0; k < 3; k++) {
      const v = r.indices[t * 3 + k];
      if (v < oldVertices) { indices[t * 3 + k] = v; continue; }
      const key = v * objectCount + id;
      let w = fresh.get(key);
      if (w === undefined) {
        w = oldVertices + newTags.length;
        fresh.set(key, w);
        const x = r.positions[v * 3], y = r.positions[v * 3 + 1], z = r.positions[v * 3 + 2];
        const m = inverse[id];
        newWorld.push(x, y, z);
        newAttr.push(
          m[0] * x + m[4] * y + m[8] * z + m[12], m[1] * x + m[5] * y + m[9] * z + m[13], m[2] * x + m[6] * y + m[10] * z + m[14],
          r.normals[v * 3], r.normals[v * 3 + 1], r.normals[v * 3 + 2],
        );
        newTags.push(id);
      }
      indices[t * 3 + k] = w;
    }
  }
  const n = oldVertices + newTags.length;
  const world = new Float32Array(n * 3);
  world.set(r.positions.subarray(0, oldVertices * 3));
  world.set(newWorld, oldVertices * 3);
  const attributes = new Float32Array(n * ATTRIBUTES);
  attributes.set(oldAttributes.subarray(0, oldVertices * ATTRIBUTES));
  attributes.set(newAttr, oldVertices * ATTRIBUTES);
  const tags = new Uint32Array(n);
  tags.set(oldTags.subarray(0, oldVertices));
  tags.set(newTags, oldVertices);
  return { world, attributes, tags, indices };
}
