import { allOutsideOrdersFit, OUTSIDE_ORDER_COUNT } from './orders';

/** Option values as methods receive them (from the CLI, URLs, tests). */
export type OptionValues = Record<string, string | number | boolean>;

// octosort's options, parsed once for both backends (WebGL2: src/methods/octosort.ts,
// WebGPU: src/webgpu/methods/octosort.ts; multiDraw means nothing on WebGPU).

export interface OctosortOptions {
  /** 'auto' uses gl_ClipDistance where WEBGL_clip_cull_distance exists, else fragment discard. */
  clip: 'auto' | 'distance' | 'discard';
  /** 'auto' issues one multi-draw per object where WEBGL_multi_draw exists. */
  multiDraw: 'auto' | 'on' | 'off';
  cullByBounds: boolean;
  cullByFrustum: boolean;
  rangeLimit: boolean;
  /**
   * Widening of each clip plane, in pixels on screen (octosort.vert). It must exceed the
   * rasteriser's vertex snapping; a larger one rasterises more fragments twice.
   */
  clipMarginPx: number;
  /**
   * An object whose plan has a single pass is drawn without clip planes and without the
   * ray test: every visible fragment of it is in that octant, so the result is the same.
   */
  plainSinglePass: boolean;
  /**
   * Count shading normally keeps every rasterised fragment (it measures the clipping); with
   * this set it applies the ray test too, so each pixel's count equals method none's exactly
   * when every fragment is drawn in exactly one pass (the seam test).
   */
  countKeepsRayTest: boolean;
  /**
   * Count shading of a raster-neutral mesh (raster=neutral, a split model) applies the piece
   * test like any frame, so each pixel counts the unsplit mesh's fragments. With this off it
   * keeps every fragment each piece rasterises as its source triangle: the sum over pixels is
   * the piece stream's fragment cost (docs/results/split/scripts/fragment-cost.mts).
   */
  countKeepsPieceTest: boolean;
  /**
   * Outside orders (core/orders.ts): for a camera outside an object's box in a face or edge
   * region (not a corner), one plain draw of the matching outside order, in full, instead of
   * 2-4 clipped octant passes. They cost GPU memory: all 18 take 18 x 3T x indexBytes, so
   * the mesh holds 3.25x the index memory of the 8 octant orders alone.
   *   'on'    all 18, built up front (with the mesh's preparation).
   *   'slots' `outsideSlots` of them resident, each built (in a worker) when the camera first
   *           enters its region, the least recently used one replaced (core/outside-order-cache.ts);
   *           until it is there the frame draws the octant passes (same image, more work).
   *   'auto'  'on' when all 18 fit OUTSIDE_ALL_MAX_BYTES (64 MiB) for the mesh, else 'slots'.
   *   'off'   octant passes only.
   */
  outside: 'auto' | 'on' | 'slots' | 'off';
  /** Resident outside orders per mesh in 'slots' mode (1..18; default 2). */
  outsideSlots: number;
  /**
   * How a mesh split by preprocessing (PreparedModel.pieces) is drawn (WebGL2 and WebGPU):
   *   'neutral' each piece as its source triangle with a fragment test that keeps the piece's
   *             part (core/split/piece-clip.ts; the piece chunks of octosort/webgl, WebGPU's
   *             octosort-piece.wgsl; the stream of core/split/piece-stream.ts): coverage
   *             is the unsplit mesh's exactly, only the order changes; costs fragments (a
   *             source cut in k pieces is rasterised k times) and 216 bytes per piece.
   *   'retess'  the re-tessellated mesh as it is: every new vertex snaps to the rasteriser's
   *             grid on its own, so split contour edges move by up to 1/32 pixel.
   * Unsplit meshes are drawn the same either way. With scope=scene it applies to the scene's
   * cut mesh (intersection split and plane cuts: each cut triangle drawn as its source
   * triangle of the uncut scene, 264 bytes per piece).
   */
  raster: 'neutral' | 'retess';
  /**
   * raster=neutral with WEBGL_clip_cull_distance (default on): also clip each piece's source
   * triangle to the piece's internal edges with gl_ClipDistance[3..5], each pushed outwards by
   * pieceClipMarginPx on screen, so the rasteriser skips most of the source outside the piece
   * and the exact piece test decides only in that band (fragment cost 1.000-1.008x the unsplit
   * mesh's instead of up to 13x). Costs 36 bytes per piece (a vec3 per piece vertex). Without
   * the extension the piece test alone keeps the coverage exact (the whole source rasterised).
   */
  pieceClip: boolean;
  /**
   * pieceClip's band around each internal piece edge, in pixels on screen. It only has to cover
   * where the rasteriser puts the clipped polygon's new edge (vertex snapping, float error);
   * the piece test decides inside it, so any band that covers that keeps the coverage exact.
   */
  pieceClipMarginPx: number;
  /**
   * 'object' (default): each object's own orders, objects by their centres. 'scene': one
   * kd-tree partition of the whole static scene (core/scene-tree), exact across objects
   * (WebGL2 only so far).
   */
  scope: 'object' | 'scene';
  /** scope=scene: the partition's leaf size in triangles (default defaultLeafTriangles(the scene's triangles)). */
  leafTriangles: number | undefined;
  /** scope=scene: the preprocessing of the whole scene before partitioning (SceneTreeOptions.prepare). */
  scenePrepare: 'none' | 'long' | 'intersections' | 'all';
  /**
   * scope=scene with raster=neutral: 'both' (default) cuts both triangles of a crossing pair,
   * conformingly; 'one' cuts only the larger (SceneTreeOptions.cutSides): about half the
   * intersection pieces (assembly 1.28x -> 1.22x triangles submitted), but the whole triangles
   * left at the cuts are misordered more often from inside (docs/notes/issue-15.md), so it is
   * opt-in. With raster=retess it is an error (the cut mesh would have cracks).
   */
  cutSides: 'both' | 'one';
  /**
   * scope=scene: for a camera outside the scene's box, draw a second, WHOLE-scene cell instead
   * of the kd cells: the scene with its intersection cut only ('both': conforming, 'one':
   * one-sided, raster=neutral only), no plane cut, as one plain range of one of its orders.
   * Measured on the Test path (docs/notes/issue-15.md): assembly 1.28x -> 1.12x / 1.06x
   * triangles submitted, images against peel 0.062% -> 0.027% / 0.048% of pixels off; default
   * scene 1.09x -> 1.02x, 0.007% -> 0.000%. Costs a second tree (its orders and vertex data:
   * about 1.4-1.8x the memory) and its build. Default 'one' with raster=neutral and 'both'
   * with raster=retess: the only setting that keeps the Test path's work within issue 15's
   * 1.10x on the assembly. 'off': the kd cells from everywhere (half the memory).
   */
  wholeOutside: 'off' | 'both' | 'one';
  /**
   * scope=scene: rounds of the cross-part at-risk split (SceneTreeOptions.partSplit,
   * core/split/parts-at-risk.ts: pieces of different objects that an octant's key can misorder
   * are bisected); 0 turns it off; undefined: the preset's 3 rounds (PART_SPLIT_SETTINGS, the
   * method's default since z15r: sceneTreeOptionsOf).
   */
  scenePartRounds: number | undefined;
  /**
   * scope=scene, with scenePartRounds: the smallest triangle the cross-part split bisects, as a
   * multiple of the scene's median edge (ScenePartSplit.minEdgeOfMedian; default
   * PART_SPLIT_SETTINGS', 0.25). Larger splits less: 1 with 3 rounds costs +0.9% triangles on
   * the assembly for half its inside error at alpha 0.5 (docs/notes/issue-15.md).
   */
  scenePartMinEdge: number | undefined;
  /**
   * scope=scene: where the partition is built. 'thread' (default): on the page's thread, on the
   * first frame that shows the scene (that frame waits: the CLI, the benchmark and tests want
   * the tree in that frame). 'worker': in octosort/worker; until the tree arrives the method
   * draws the objects with scope=object (the demo's choice: the page keeps running).
   */
  sceneBuild: 'thread' | 'worker';
  /**
   * scope=scene: refuse a scene whose build is estimated (sceneTreeBuildBytes) over this many
   * MB, with a clear error, before building. Default 4096 (the loaders' budget); lower it on
   * phones.
   */
  sceneBudgetMB: number;
  /**
   * The orders' keys: 'key' (default) s·centroid; 'repaired' moved within each triangle's
   * radius so close pairs whose true order is fixed for the octant (or for the view cone of an
   * outside order: all 26 orders are repaired) come out right (core/order-repair.ts;
   * BuildMeshOrdersOptions.orders). Also the scene tree's cell orders.
   */
  orders: 'key' | 'repaired';
}

/**
 * Default of OctosortOptions.pieceClipMarginPx (and of SceneDrawer's and octosort/three's):
 * 1/16 pixel. The band only has to hold the clipped polygon's new edge where the rasteriser
 * puts it: its new vertices snap to the subpixel grid (1/16 px on SwiftShader, whose 4-bit
 * snapping the CPU reference reproduces; 1/256 px on most GPUs), at most half a step per axis,
 * 1/32 x sqrt(2) = 0.044 px off the line, plus float error; 1/16 px covers that. Measured
 * (SwiftShader, docs/notes/issue-17.md "pieceClip on by default"): on 17 meshes x 20 views the
 * counts and images are those without pieceClip at 1/16 px (and at 1/64), not at 0; the
 * fragment cost at 512x512 falls from 1.000-1.033x (0.25 px) to 1.0000-1.0076x.
 */
export const DEFAULT_PIECE_CLIP_MARGIN_PX = 1 / 16;

/** How a mesh keeps its outside orders (see OctosortOptions.outside). */
export type OutsideResidency = 'all' | 'slots' | 'none';

export function outsideResidency(mode: OctosortOptions['outside'], triangleCount: number, indexBytes: number): OutsideResidency {
  if (mode === 'off') return 'none';
  if (mode === 'on') return 'all';
  if (mode === 'slots') return 'slots';
  return allOutsideOrdersFit(triangleCount, indexBytes) ? 'all' : 'slots';
}

export function octosortOptions(o: OptionValues = {}): OctosortOptions {
  const pick = <T extends string>(k: string, allowed: readonly T[], d: T): T => {
    const v = o[k];
    if (v === undefined) return d;
    const s = typeof v === 'boolean' ? (v ? 'on' : 'off') : String(v);
    if (!allowed.includes(s as T)) throw new Error(`octosort: option ${k}=${v} is not one of ${allowed.join(', ')}`);
    return s as T;
  };
  const flag = (k: string, d = true) => {
    const v = o[k];
    if (v === undefined) return d;
    if (v === true || v === 'true' || v === 'on') return true;
    if (v === false || v === 'false' || v === 'off') return false;
    throw new Error(`octosort: option ${k}=${v} is not true or false`);
  };
  const slots = o.outsideSlots === undefined ? 2 : Number(o.outsideSlots);
  if (!Number.isInteger(slots) || slots < 1 || slots > OUTSIDE_ORDER_COUNT) throw new Error(`octosort: option outsideSlots=${o.outsideSlots} is not an integer in 1..${OUTSIDE_ORDER_COUNT}`);
  const margin = o.clipMarginPx === undefined ? 0.25 : Number(o.clipMarginPx);
  if (!Number.isFinite(margin) || margin < 0) throw new Error(`octosort: option clipMarginPx=${o.clipMarginPx} is not a number >= 0`);
  const pieceMargin = o.pieceClipMarginPx === undefined ? DEFAULT_PIECE_CLIP_MARGIN_PX : Number(o.pieceClipMarginPx);
  if (!Number.isFinite(pieceMargin) || pieceMargin < 0) throw new Error(`octosort: option pieceClipMarginPx=${o.pieceClipMarginPx} is not a number >= 0`);
  const sceneBudget = o.sceneBudgetMB === undefined ? 4096 : Number(o.sceneBudgetMB);
  if (!(Number.isFinite(sceneBudget) && sceneBudget > 0)) throw new Error(`octosort: option sceneBudgetMB=${o.sceneBudgetMB} is not a number > 0`);
  const partRounds = o.scenePartRounds === undefined ? undefined : Number(o.scenePartRounds);
  if (partRounds !== undefined && !(Number.isInteger(partRounds) && partRounds >= 0 && partRounds <= 16)) throw new Error(`octosort: option scenePartRounds=${o.scenePartRounds} is not an integer in 0..16`);
  const partMinEdge = o.scenePartMinEdge === undefined ? undefined : Number(o.scenePartMinEdge);
  if (partMinEdge !== undefined && !(Number.isFinite(partMinEdge) && partMinEdge >= 0)) throw new Error(`octosort: option scenePartMinEdge=${o.scenePartMinEdge} is not a number >= 0`);
  const leaf = o.leafTriangles === undefined ? undefined : Number(o.leafTriangles);
  if (leaf !== undefined && !(Number.isInteger(leaf) && leaf >= 1)) throw new Error(`octosort: option leafTriangles=${o.leafTriangles} is not an integer >= 1`);
  const raster = pick('raster', ['neutral', 'retess'] as const, 'neutral');
  const cutSides = pick('cutSides', ['both', 'one'] as const, 'both');
  if (cutSides === 'one' && raster === 'retess') throw new Error('octosort: option cutSides=one needs raster=neutral (the one-sided cut leaves T-junctions that a re-tessellated drawing shows as cracks)');
  const wholeOutside = pick('wholeOutside', ['off', 'both', 'one'] as const, raster === 'retess' ? 'both' : 'one');
  if (wholeOutside === 'one' && raster === 'retess') throw new Error('octosort: option wholeOutside=one needs raster=neutral (the one-sided cut leaves T-junctions that a re-tessellated drawing shows as cracks)');
  return {
    clip: pick('clip', ['auto', 'distance', 'discard'] as const, 'auto'),
    multiDraw: pick('multiDraw', ['auto', 'on', 'off'] as const, 'auto'),
    cullByBounds: flag('cullByBounds'),
    cullByFrustum: flag('cullByFrustum'),
    rangeLimit: flag('rangeLimit'),
    clipMarginPx: margin,
    plainSinglePass: flag('plainSinglePass'),
    countKeepsRayTest: flag('countKeepsRayTest', false),
    countKeepsPieceTest: flag('countKeepsPieceTest'),
    outside: pick('outside', ['auto', 'on', 'slots', 'off'] as const, 'auto'),
    outsideSlots: slots,
    raster,
    pieceClip: flag('pieceClip'),
    pieceClipMarginPx: pieceMargin,
    scope: pick('scope', ['object', 'scene'] as const, 'object'),
    leafTriangles: leaf,
    scenePrepare: pick('scenePrepare', ['none', 'long', 'intersections', 'all'] as const, 'intersections'),
    cutSides,
    wholeOutside,
    scenePartRounds: partRounds,
    scenePartMinEdge: partMinEdge,
    sceneBuild: pick('sceneBuild', ['thread', 'worker'] as const, 'thread'),
    sceneBudgetMB: sceneBudget,
    orders: pick('orders', ['key', 'repaired'] as const, 'key'),
  };
}
