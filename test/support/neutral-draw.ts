// CPU twin of a raster-neutral octosort frame (WebGL2/WebGPU `octosort:prepare=...`, raster
// neutral, outside orders on): what the GPU draws, fragment by fragment, so the ordering error
// of a split can be measured and diagnosed in Node without a browser.
//
// Per object, every SOURCE triangle of the unsplit mesh is rasterised once with the reference
// rasteriser at SwiftShader's 4 sub-pixel bits (the same fragments every piece of it makes on
// the GPU), a second time with its reference coordinates as colour, and each fragment goes to
// the one piece whose test keeps it (pieceKeeps: the GLSL/WGSL test's CPU twin). The fragment
// is then drawn at its piece's rank in the order the GPU plan picks for it:
//   - the outside order k, when the camera is in a face or edge region of the object's box that
//     no ray grazes (outsideDirection, outsideRayCosine >= OUTSIDE_MIN_RAY_COSINE, as
//     planOctosort; the Test path views from outside are there);
//   - else the octant order of the fragment's ray direction in model space (the clipped pass
//     that keeps it). A one-pass plan is the same order (every visible fragment is in it).
// Objects are drawn back to front (backToFront), as every method does. With `prepared` null the
// mesh is drawn unsplit (each triangle its own piece): octosort without preprocessing.
// The orders are the product's: pieceMeshOrders (buildMeshOrders over pieceOrderInput(split),
// with the split's chosen piece keys when prepareMesh made them, pieceKeys 'chosen').
import { mat4 } from 'gl-matrix';
import type { Mesh } from '../../src/core/mesh';
import { pieceMeshOrders } from '../../src/core/split/piece-stream';
import { OUTSIDE_MIN_RAY_COSINE, outsideDirection, outsideRayCosine, type OutsideRanks } from '../../src/core/orders';
import { renderReference, mul4, transformPositions } from '../../src/core/reference/render';
import { Rasterizer, type FragmentSink } from '../../src/core/reference/rasterize';
import { FragmentBuffer } from '../../src/core/reference/fragments';
import { positionColours } from '../../src/core/reference/shading';
import { toUnorm8 } from '../../src/core/reference/fragments';
import { backToFront } from '../../src/core/scene';
import type { PreparedMesh } from '../../src/core/split/index';
import { pieceKeeps, rasterNeutralGeometry } from '../../src/core/split/piece-clip';
import type { Mat4, Vec3 } from '../../src/core/vec';

export interface NeutralObject {
  readonly original: Mesh;
  readonly modelMatrix: Mat4;
  /** The split drawn raster-neutrally, or null: the unsplit mesh, each triangle its own piece. */
  readonly prepared: PreparedMesh | null;
  /** The octant and outside orders by key (default) or repaired (`orders: 'repaired'`, core/order-repair.ts). */
  readonly orders?: 'key' | 'repaired';
}

/** What a frame needs of one object, built once per (object, split): orders and piece tests. */
export interface NeutralDrawData {
  readonly object: NeutralObject;
  readonly pieceCount: number;
  /** Per piece: its source triangle in `original`. */
  readonly source: Uint32Array;
  /** Pieces of source s: piecesOf[pieceStart[s] .. pieceStart[s + 1]). */
  readonly pieceStart: Uint32Array;
  readonly piecesOf: Uint32Array;
  readonly planes: Float32Array | null;
  /** rank[o * P + piece]: position in octant order o (0 = drawn first). */
  readonly octantRank: Uint32Array;
  /** rank[k * P + piece] in outside order k. */
  readonly outsideRank: Uint32Array;
  /** Piece centroids (float32, what the keys are made of), 3 per piece. */
  readonly centroids: Float32Array;
}

export function neutralDrawData(object: NeutralObject): NeutralDrawData {
  const { original, prepared } = object;
  const T = original.indices.length / 3;
  const split = prepared ? prepared.mesh : original;
  const P = split.indices.length / 3;
  const source = prepared ? prepared.source : Uint32Array.from({ length: T }, (_, t) => t);
  const pieceStart = new Uint32Array(T + 1);
  for (let t = 0; t < P; t++) pieceStart[source[t] + 1]++;
  for (let s = 0; s < T; s++) pieceStart[s + 1] += pieceStart[s];
  const at = pieceStart.slice(0, T), piecesOf = new Uint32Array(P);
  for (let t = 0; t < P; t++) piecesOf[at[source[t]]++] = t;
  const planes = prepared ? rasterNeutralGeometry(original, prepared.mesh, prepared.source, prepared.reference).planes : null;
  const orders = pieceMeshOrders(split, true, 'ranks', object.orders ?? 'key', prepared?.keys ? { pieces: { keys: prepared.keys } } : {}).orders;
  const octantRank = new Uint32Array(8 * P);
  orders.orders.triangleOrder.forEach((ord, o) => { for (let r = 0; r < P; r++) octantRank[o * P + ord[r]] = r; });
  const outside = orders.outside as OutsideRanks;
  const K = outside.triangleOrder.length / P;
  const outsideRank = new Uint32Array(K * P);
  for (let k = 0; k < K; k++) for (let r = 0; r < P; r++) outsideRank[k * P + outside.triangleOrder[k * P + r]] = r;
  const centroids = new Float32Array(P * 3);
  for (let t = 0; t < P; t++) {
    for (let c = 0; c < 3; c++) {
      const v = [0, 1, 2].map((k) => split.indices[t * 3 + k] * 3 + c);
      centroids[t * 3 + c] = (split.positions[v[0]] + split.positions[v[1]] + split.positions[v[2]]) / 3;
    }
  }
  return { object, pieceCount: P, source, pieceStart, piecesOf, planes, octantRank, outsideRank, centroids };
}

export interface NeutralCamera {
  readonly view: ArrayLike<number>;
  readonly projection: ArrayLike<number>;
  readonly eye: ArrayLike<number>;
}

/** A pair drawn out of depth order at a wrong pixel: `near` was drawn before `far`. */
export interface MisorderedPieces {
  readonly object: number;
  readonly near: number;
  readonly far: number;
  /** The order both were drawn in: 0..7 octant, 8 + k outside order k. */
  readonly order: number;
  readonly pixel: number;
}

export interface NeutralFrameReport {
  /** Pixels any of the two images covers. */
  covered: number;
  over2: number;
  over8: number;
  maxError: number;
  /** Per pixel: the largest channel difference to the truth (0..255). */
  readonly error: Uint8Array;
  /** Source fragments kept by no piece or by more than one (a raster-neutral draw has none). */
  notKeptOnce: number;
  /** The first of those (up to 64): object, source triangle, reference coordinates, pieces that kept it. */
  readonly notKeptOnceAt: { object: number; source: number; u: number; v: number; keptBy: number[]; pixel: number }[];
  /** With collectPairs: per wrong pixel (> 2/255), the pairs of fragments drawn out of depth order. */
  readonly pairs: MisorderedPieces[];
  /** With keepImage: the composited frame, 3 bytes (unorm8 RGB) per pixel, 0 where nothing was drawn. */
  readonly image?: Uint8Array;
}

/** Fragments closer than this in window z are ties, not an order to check. */
const DEPTH_TIE = 1e-7;

/**
 * One frame of raster-neutral octosort (see the file comment) against the exact reference of
 * the unsplit meshes (float64 depths, 4 sub-pixel bits, position shading, black background).
 */
export function neutralFrame(objects: readonly NeutralDrawData[], cam: NeutralCamera, size: number, alpha: number,
  options: { collectPairs?: boolean; truth?: Uint8Array; keepImage?: boolean } = {}): NeutralFrameReport {
  const truthImage = options.truth ?? renderReference({
    objects: objects.map((d) => ({ model: { mesh: d.object.original }, modelMatrix: d.object.modelMatrix })),
    view: cam.view, projection: cam.projection, width: size, height: size, alpha, background: [0, 0, 0], subpixelBits: 4,
  }).data;
  const frags = new FragmentBuffer(1 << 18);
  const raster = new Rasterizer(size, size, frags, 4);
  let piece = new Int32Array(1 << 18), obj = new Uint8Array(1 << 18);
  let notKeptOnce = 0;
  const notKeptOnceAt: NeutralFrameReport['notKeptOnceAt'] = [];
  // The reference coordinates of the source's fragments, in generation order (same as frags').
  let uvAt = 0;
  let uv = new Float64Array(1 << 19);
  const uvSink: FragmentSink = {
    push: (_px, _d, _r, u, v) => {
      if (uvAt * 2 + 2 > uv.length) { const g = new Float64Array(uv.length * 2); g.set(uv); uv = g; }
      uv[uvAt * 2] = u; uv[uvAt * 2 + 1] = v; uvAt++;
    },
  };
  const uvRaster = new Rasterizer(size, size, uvSink, 4);
  const basis = new Float32Array([1, 0, 0, 1, 0, 1, 0, 1, 0, 0, 1, 1]);
  const corner = new Float64Array(12);
  const vp = mul4(cam.projection, cam.view);
  const drawOrder = backToFront(objects.map((d) => ({ modelMatrix: d.object.modelMatrix })), [cam.eye[0], cam.eye[1], cam.eye[2]] as Vec3);
  const objRank = new Uint32Array(objects.length);
  drawOrder.forEach((o, i) => { objRank[o] = i; });
  const outsideOf: number[] = [], invModel: mat4[] = [];
  for (const [oi, d] of objects.entries()) {
    const m = d.object.original;
    const clip = transformPositions(mul4(vp, d.object.modelMatrix), m.positions);
    const colour = positionColours(m.positions, alpha);
    const mi = mat4.invert(mat4.create(), d.object.modelMatrix as unknown as mat4);
    if (!mi) throw new Error(`neutral frame: object ${oi}'s model matrix is singular`);
    invModel.push(mi);
    const e = cam.eye;
    const camModel = [0, 1, 2].map((r) => mi[r] * e[0] + mi[4 + r] * e[1] + mi[8 + r] * e[2] + mi[12 + r]);
    const bounds = (d.object.prepared ? d.object.prepared.mesh : m).bounds;
    const k = outsideDirection(bounds, camModel);
    outsideOf.push(k >= 0 && outsideRayCosine(bounds, camModel, k) >= OUTSIDE_MIN_RAY_COSINE ? k : -1);
    for (let s = 0; s < m.indices.length / 3; s++) {
      const f0 = frags.count;
      raster.triangle(clip, colour, m.indices[s * 3], m.indices[s * 3 + 1], m.indices[s * 3 + 2]);
      const f1 = frags.count;
      if (f1 > piece.length) {
        const g = new Int32Array(Math.max(f1, piece.length * 2)); g.set(piece); piece = g;
        const h = new Uint8Array(g.length); h.set(obj); obj = h;
      }
      obj.fill(oi, f0, f1);
      const p0 = d.pieceStart[s], p1 = d.pieceStart[s + 1];
      if (p1 - p0 === 1 || !d.planes) { piece.fill(p1 > p0 ? d.piecesOf[p0] : -1, f0, f1); continue; }
      if (f1 === f0) continue;
      // The same clip coordinates in the same corner order: the same fragments, in the same order.
      for (let k = 0; k < 3; k++) for (let c = 0; c < 4; c++) corner[k * 4 + c] = clip[m.indices[s * 3 + k] * 4 + c];
      uvAt = 0;
      uvRaster.triangle(corner, basis, 0, 1, 2);
      if (uvAt !== f1 - f0) throw new Error(`neutral frame: source ${s} rasterised ${f1 - f0} then ${uvAt} fragments`);
      for (let f = 0; f < uvAt; f++) {
        let keptBy = -1, kept = 0;
        for (let q = p0; q < p1; q++) {
          const t = d.piecesOf[q];
          if (pieceKeeps(d.planes, t, uv[f * 2], uv[f * 2 + 1])) { keptBy = t; kept++; }
        }
        if (kept !== 1 && notKeptOnce++ < 64) {
          const keptBy: number[] = [];
          for (let q = p0; q < p1; q++) if (pieceKeeps(d.planes, d.piecesOf[q], uv[f * 2], uv[f * 2 + 1])) keptBy.push(d.piecesOf[q]);
          notKeptOnceAt.push({ object: oi, source: s, u: uv[f * 2], v: uv[f * 2 + 1], keptBy, pixel: frags.pixel[f0 + f] });
        }
        piece[f0 + f] = keptBy;
      }
    }
  }
  // Per pixel lists (CSR).
  const n = frags.count, px = size * size;
  const start = new Uint32Array(px + 1);
  for (let f = 0; f < n; f++) start[frags.pixel[f] + 1]++;
  for (let p = 0; p < px; p++) start[p + 1] += start[p];
  const cur = start.slice(0, px), list = new Uint32Array(n);
  for (let f = 0; f < n; f++) list[cur[frags.pixel[f]]++] = f;
  const inv = mat4.invert(mat4.create(), vp as unknown as mat4);
  if (!inv) throw new Error('neutral frame: the view-projection matrix is singular');
  const error = new Uint8Array(px);
  const image = options.keepImage ? new Uint8Array(px * 3) : undefined;
  const pairs: MisorderedPieces[] = [];
  let covered = 0, over2 = 0, over8 = 0, maxError = 0;
  const orderOf = new Int32Array(objects.length);
  const rankOf = (f: number): number => {
    const oi = obj[f], d = objects[oi], t = piece[f];
    const o = orderOf[oi];
    const r = t < 0 ? 0 : o >= 8 ? d.outsideRank[(o - 8) * d.pieceCount + t] : d.octantRank[o * d.pieceCount + t];
    return objRank[oi] * 2 ** 26 + r;
  };
  const ids: number[] = [];
  for (let p = 0; p < px; p++) {
    const s = start[p], e = start[p + 1], to = p * 4;
    const truthCovered = truthImage[to] + truthImage[to + 1] + truthImage[to + 2] > 0;
    if (s === e && !truthCovered) continue;
    covered++;
    // The pixel's ray direction, then its octant in each object's model space.
    const x = ((p % size) + 0.5) / size * 2 - 1, y = 1 - (Math.floor(p / size) + 0.5) / size * 2;
    const w = [0, 0, 0, 0];
    for (let r = 0; r < 4; r++) w[r] = inv[r] * x + inv[4 + r] * y + inv[8 + r] + inv[12 + r];
    const dir = [w[0] / w[3] - cam.eye[0], w[1] / w[3] - cam.eye[1], w[2] / w[3] - cam.eye[2]];
    for (let oi = 0; oi < objects.length; oi++) {
      if (outsideOf[oi] >= 0) { orderOf[oi] = 8 + outsideOf[oi]; continue; }
      const mi = invModel[oi];
      const dm = [0, 1, 2].map((r) => mi[r] * dir[0] + mi[4 + r] * dir[1] + mi[8 + r] * dir[2]);
      orderOf[oi] = (dm[0] > 0 ? 1 : 0) | (dm[1] > 0 ? 2 : 0) | (dm[2] > 0 ? 4 : 0);
    }
    ids.length = 0;
    for (let i = s; i < e; i++) if (piece[list[i]] >= 0) ids.push(list[i]);
    ids.sort((a, b) => rankOf(a) - rankOf(b) || a - b);
    let r = 0, g = 0, b = 0;
    for (const f of ids) {
      const o = f * 4, a = frags.rgba[o + 3];
      r = frags.rgba[o] + (1 - a) * r; g = frags.rgba[o + 1] + (1 - a) * g; b = frags.rgba[o + 2] + (1 - a) * b;
    }
    const err = Math.max(Math.abs(toUnorm8(r) - truthImage[to]), Math.abs(toUnorm8(g) - truthImage[to + 1]), Math.abs(toUnorm8(b) - truthImage[to + 2]));
    error[p] = err;
    if (image) { image[p * 3] = toUnorm8(r); image[p * 3 + 1] = toUnorm8(g); image[p * 3 + 2] = toUnorm8(b); }
    if (err > maxError) maxError = err;
    if (err > 2) over2++;
    if (err > 8) over8++;
    if (err > 2 && options.collectPairs) {
      for (let i = 0; i < ids.length; i++) {
        for (let j = i + 1; j < ids.length; j++) {
          const fi = ids[i], fj = ids[j];
          // fi drawn first must be the farther one (larger window z).
          if (obj[fi] === obj[fj] && frags.depth[fi] < frags.depth[fj] - DEPTH_TIE) {
            pairs.push({ object: obj[fi], near: piece[fi], far: piece[fj], order: orderOf[obj[fi]], pixel: p });
          }
        }
      }
    }
  }
  return { covered, over2, over8, maxError, error, notKeptOnce, notKeptOnceAt, pairs, ...(image ? { image } : {}) };
}
