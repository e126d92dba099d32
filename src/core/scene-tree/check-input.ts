import { OUTSIDE_ORDER_COUNT, OCTANTS } from '../orders';
import type { SceneTreeObject } from './world-geometry';

/** Bad input to a scene build (non-finite numbers, too many objects, over the memory budget): the message says which and why. */
export class SceneTreeInputError extends RangeError {
  constructor(message: string) {
    super(message);
    this.name = 'SceneTreeInputError';
  }
}

/**
 * Objects one scope=scene partition may hold, on every backend: each object's model-view is a
 * mat4 of the vertex stage's uniforms (WebGL2: 4 of the 256 vectors it guarantees, the rest is
 * shade.glsl's and octosort's; WebGPU: one uniform array of the same size, so a scene that
 * draws on one backend draws on the other).
 */
export const MAX_SCENE_OBJECTS = 48;

export interface SceneInputLimits {
  /** Refuse more objects than this (a renderer's per-object uniform arrays bound it; scope=scene's is 48). */
  readonly maxObjects?: number;
  /** Refuse a build whose estimated peak (sceneTreeBuildBytes) exceeds this many bytes. */
  readonly memoryBudget?: number;
}

/**
 * Allowance for the triangles the cuts add (intersections + planes): measured 1.08-1.29x on
 * the built-in scenes (docs/notes/issue-15.md), so 1.5x leaves room for worse ones.
 */
const CUT_GROWTH_ALLOWANCE = 1.5;

/**
 * Estimated peak CPU bytes of buildSceneTree for a scene of this size. Per vertex: world
 * position (12 B), model position and normal (24 B), object tag (4 B), weld and split tables
 * (about 40 B), with the intersection split's copy again (x1.5 for new vertices). Per cut
 * triangle: its indices (12 B), a cell's 8 octant orders with ranks, reach and index data
 * (8 x (4 + 4 + 12) = 160 B), its 18 outside orders as index data (216 B) and the sort's
 * scratch (36 B). An estimate for refusing hopeless builds up front, not an exact count.
 */
export function sceneTreeBuildBytes(triangles: number, vertices: number): number {
  const perTriangle = 12 + OCTANTS * (4 + 4 + 12) + OUTSIDE_ORDER_COUNT * 12 + 36;
  return Math.ceil(CUT_GROWTH_ALLOWANCE * (triangles * perTriangle + vertices * 80 * 2));
}

const mb = (n: number) => `${Math.round(n / 1e6).toLocaleString('en-US')} MB`;

/**
 * Checks a scene before it is built (on the page, before anything is posted, and again in the
 * worker): a bad scene fails here with a message naming the object and the value, instead of
 * a NaN plane, an endless split or an out-of-memory crash inside the build.
 */
export function checkSceneObjects(objects: readonly SceneTreeObject[], limits: SceneInputLimits = {}): void {
  if (objects.length === 0) throw new SceneTreeInputError('scene tree: the scene has no objects');
  if (limits.maxObjects !== undefined && objects.length > limits.maxObjects) {
    throw new SceneTreeInputError(`scene tree: the scene has ${objects.length} objects, at most ${limits.maxObjects} are supported (one per-object matrix each)`);
  }
  let triangles = 0, vertices = 0;
  objects.forEach((o, id) => {
    const { positions, normals, indices } = o.mesh;
    if (positions.length % 3 !== 0 || indices.length % 3 !== 0) throw new SceneTreeInputError(`scene tree: object ${id} has ${positions.length} position values and ${indices.length} indices (3 per vertex and per triangle)`);
    if (normals.length !== positions.length) throw new SceneTreeInputError(`scene tree: object ${id} needs one normal per vertex (${normals.length / 3} normals for ${positions.length / 3} vertices)`);
    const bad = firstNonFinite(positions);
    if (bad >= 0) throw new SceneTreeInputError(`scene tree: object ${id} has a non-finite position (${positions[bad]} at vertex ${Math.floor(bad / 3)})`);
    const badNormal = firstNonFinite(normals);
    if (badNormal >= 0) throw new SceneTreeInputError(`scene tree: object ${id} has a non-finite normal (${normals[badNormal]} at vertex ${Math.floor(badNormal / 3)})`);
    if (o.modelMatrix.length !== 16) throw new SceneTreeInputError(`scene tree: object ${id}'s model matrix has ${o.modelMatrix.length} values, not 16`);
    for (let i = 0; i < 16; i++) if (!Number.isFinite(o.modelMatrix[i])) throw new SceneTreeInputError(`scene tree: object ${id}'s model matrix has a non-finite value (${o.modelMatrix[i]} at ${i})`);
    const nv = positions.length / 3;
    for (let i = 0; i < indices.length; i++) if (indices[i] >= nv) throw new SceneTreeInputError(`scene tree: object ${id} refers to vertex ${indices[i]} of ${nv}`);
    triangles += indices.length / 3;
    vertices += nv;
  });
  if (limits.memoryBudget !== undefined) {
    const need = sceneTreeBuildBytes(triangles, vertices);
    if (need > limits.memoryBudget) {
      throw new SceneTreeInputError(
        `scene tree: ${triangles.toLocaleString('en-US')} triangles need about ${mb(need)} to build, over the ${mb(limits.memoryBudget)} memory budget; try fewer or smaller objects, or scope=object`,
      );
    }
  }
}

function firstNonFinite(a: Float32Array): number {
  for (let i = 0; i < a.length; i++) if (!Number.isFinite(a[i])) return i;
  return -1;
}
