import type { Bounds } from '../mesh';
import type { OctosortOptions } from '../octosort-options';
import type { CutSides } from '../split/index';
import { PART_SPLIT_SETTINGS, type SceneTree, type SceneTreeOptions } from './build';

/**
 * wholeOutside (octosort:scope=scene/wholeOutside=both|one, octosort/three's option of that
 * name): beside the kd tree, a second tree holding the whole scene as ONE cell, drawn for every
 * camera outside the scene's box. From outside, the kd tree's plane cuts are pure growth (the
 * camera sees every cell from one side anyway, and one cell's outside order is as exact as
 * the walk over many: measured on the assembly 1.279x -> 1.061x triangles, images better,
 * docs/notes/issue-15.md); from inside, the one cell would need octant passes of the whole
 * scene (2.2x), so there the kd cells draw. Every backend decides with the functions here.
 */

/** A leaf size no scene reaches: the whole scene stays one cell (only the intersection cut). */
export const WHOLE_SCENE_LEAF = Number.MAX_SAFE_INTEGER;

/**
 * The whole tree's build options from the kd tree's: the same preprocessing and orders, one
 * cell, the intersection cut of `cutSides`, and never the cross-part split (partSplit null):
 * that split exists for the kd cells' inside views; the whole tree is only drawn from outside,
 * where its extra pieces would be pure growth.
 */
export function wholeSceneTreeOptions<T extends SceneTreeOptions>(options: T, cutSides: CutSides): T & { readonly leafTriangles: number; readonly cutSides: CutSides; readonly partSplit: null } {
  if (cutSides !== 'both' && cutSides !== 'one') throw new RangeError(`scene tree: wholeOutside cutSides '${String(cutSides)}' must be both or one`);
  return { ...options, cutSides, leafTriangles: WHOLE_SCENE_LEAF, partSplit: null };
}

/** The kd tree's build options of a method's OctosortOptions (WebGL2 and WebGPU scope=scene build the same tree). */
export function sceneTreeOptionsOf(options: OctosortOptions): SceneTreeOptions {
  const rounds = options.scenePartRounds;
  return {
    ...(options.leafTriangles !== undefined ? { leafTriangles: options.leafTriangles } : {}),
    prepare: options.scenePrepare, orders: options.orders, cutSides: options.cutSides,
    // Rounds absent: the preset (the method's default: with wholeOutside and the smaller cells
    // that the split brings, the one setting that meets the image and work targets
    // inside and outside, docs/notes/issue-15.md, z15r), off with scenePrepare=none (the split
    // needs the preprocessing's reference coordinates; asked for explicitly, that is an
    // error); 0: off; N: the preset with N rounds.
    partSplit: rounds === 0 || (rounds === undefined && options.scenePrepare === 'none') ? null
      : { ...PART_SPLIT_SETTINGS, maxRounds: rounds ?? PART_SPLIT_SETTINGS.maxRounds, minEdgeOfMedian: options.scenePartMinEdge ?? PART_SPLIT_SETTINGS.minEdgeOfMedian },
  };
}

/** The whole tree's build options of a method's OctosortOptions, or null with wholeOutside=off. */
export function wholeSceneTreeOptionsOf(options: OctosortOptions): SceneTreeOptions | null {
  return options.wholeOutside === 'off' ? null : wholeSceneTreeOptions(sceneTreeOptionsOf(options), options.wholeOutside);
}

/**
 * Whether a point lies in the closed box. A camera exactly on a face counts as inside (the kd
 * cells draw): the one cell's outside order assumes the camera strictly on one side of its box,
 * and the kd cells are exact from everywhere. A non-finite camera is inside for the same reason.
 */
export function eyeInsideBounds(camera: ArrayLike<number>, bounds: Bounds): boolean {
  for (let a = 0; a < 3; a++) if (!(camera[a] >= bounds.min[a] && camera[a] <= bounds.max[a])) return Number.isNaN(camera[a]);
  return true;
}

/** Whether this frame draws the whole tree: there is one and the camera (world space) is outside its box; else the kd cells draw. */
export function drawsWholeCell(camera: ArrayLike<number>, whole: SceneTree | null): boolean {
  return whole !== null && !eyeInsideBounds(camera, whole.bounds);
}
