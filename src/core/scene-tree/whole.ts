import type { Bounds } from '../mesh';
import type { OctosortOptions } from '../octosort-options';
import type { CutSides, SplitMode } from '../split/index';
import { PART_SPLIT_SETTINGS, type SceneTree, type SceneTreeOptions } from './build';
import type { ScenePartSplit, SceneTreeObject } from './world-geometry';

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

/**
 * The cross-part split a scene gets when its options do not name one (the methods' and
 * octosort/three's default): PART_SPLIT_SETTINGS, or none with prepare 'none' (the split needs
 * the preprocessing's reference coordinates). buildSceneTree's own default stays
 * DEFAULT_PART_SPLIT (off), so a direct call builds what it asks for.
 */
export function defaultScenePartSplit(prepare: SplitMode | undefined): ScenePartSplit | null {
  return prepare === 'none' ? null : PART_SPLIT_SETTINGS;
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

/**
 * The objects' world-space box as the trees will have it (each used vertex model -> world in
 * float64, rounded once to float32, as worldGeometry does), before either tree exists: which
 * tree the first frame needs. The trees' own boxes hold the same vertices plus cut points
 * inside the source triangles, so they equal this box (smaller only where a degenerate piece
 * was dropped).
 */
export function sceneObjectsBounds(objects: readonly SceneTreeObject[]): Bounds {
  const min: [number, number, number] = [Infinity, Infinity, Infinity];
  const max: [number, number, number] = [-Infinity, -Infinity, -Infinity];
  for (const o of objects) {
    const m = o.modelMatrix, p = o.mesh.positions, ix = o.mesh.indices;
    for (let i = 0; i < ix.length; i++) {
      const v = ix[i] * 3, x = p[v], y = p[v + 1], z = p[v + 2];
      for (let a = 0; a < 3; a++) {
        const w = Math.fround(m[a] * x + m[4 + a] * y + m[8 + a] * z + m[12 + a]);
        if (w < min[a]) min[a] = w;
        if (w > max[a]) max[a] = w;
      }
    }
  }
  return { min, max };
}

/** Which of a scene's two trees (the kd cells, or wholeOutside's one cell). */
export type SceneTreeKind = 'kd' | 'whole';

/**
 * The tree a frame needs, so that each tree is built only once a frame needs it (a camera that
 * never leaves the box never pays for the one-cell tree, one that stays outside never for the
 * kd cells): 'whole' when wholeOutside is on and the camera is outside `bounds`, else 'kd'.
 * `bounds`: the whole tree's box once built (then this is `drawsWholeCell`), else the kd
 * tree's, else `sceneObjectsBounds`.
 */
export function neededSceneTree(camera: ArrayLike<number>, bounds: Bounds, wholeOutside: boolean): SceneTreeKind {
  return wholeOutside && !eyeInsideBounds(camera, bounds) ? 'whole' : 'kd';
}

/**
 * The tree a frame draws among those built (null: none yet). The whole tree where
 * `drawsWholeCell`; else the kd cells; else, while the kd tree is still being built in a worker,
 * the whole tree from inside its box: its one cell drawn as clipped octant passes, exact as
 * every camera's cell is, at about twice the triangles.
 */
export function drawnSceneTree(camera: ArrayLike<number>, kd: SceneTree | null, whole: SceneTree | null): SceneTreeKind | null {
  if (drawsWholeCell(camera, whole)) return 'whole';
  return kd ? 'kd' : whole ? 'whole' : null;
}
