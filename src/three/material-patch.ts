import { DoubleSide, Vector2, type Material, type WebGLProgramParametersWithUniforms, type WebGLRenderer } from 'three';
import type { OctosortFeatureOptions, OctosortFeatures } from '../webgl/features';
import { OctosortThreeError } from './errors';
import { injectOctosort } from './shader-inject';

type Extensions = { clipCullDistance?: boolean; multiDraw?: boolean };
type Patchable = Material & { extensions?: Extensions; isRawShaderMaterial?: boolean };

interface Patch {
  users: number;
  readonly ownOnBeforeCompile: boolean;
  readonly onBeforeCompile: Material['onBeforeCompile'];
  readonly ownCacheKey: boolean;
  readonly customProgramCacheKey: Material['customProgramCacheKey'];
  /** undefined: the material had no `extensions` (built-in materials), else its two flags. */
  readonly extensions: Extensions | undefined;
  readonly forceSinglePass: boolean;
  /** Patched with the piece chunks (raster-neutral split meshes): its program reads their attributes; 'clip' also pieceClip's. */
  readonly pieces: MeshPieces;
  /** pieceClip: (2 x margin / viewport width, 2 x margin / height), the uniform octosortPieceClipPixel, set by each mesh before its draw. */
  readonly pieceClipPixel: { value: Vector2 };
  /** pieceClip's margin in pixels (one per material: its uniform is uploaded once per material and frame). */
  readonly pieceClipMarginPx: number;
}

/** How a mesh's material draws pieces: 'none' (not a raster-neutral split), 'test' (the piece test), 'clip' (the test and pieceClip's clip distances). */
export type MeshPieces = 'none' | 'test' | 'clip';

const patches = new WeakMap<Material, Patch>();

/**
 * Puts octosort's chunks into a user's material (shared by every octosort mesh that uses it,
 * counted), without touching its own shading:
 * - `onBeforeCompile` runs the material's own hook first, then injects the chunks (see
 *   injectOctosort) with the features of the renderer's context;
 * - `customProgramCacheKey` extends the material's own key, so three keeps one program per
 *   material state and never rebuilds it per frame;
 * - `extensions.clipCullDistance` / `multiDraw` make three write the `#extension` lines;
 * - a DoubleSide material gets `forceSinglePass`: three would otherwise draw it twice (back
 *   faces, then front faces), and octosort's orders already order both.
 * A mesh drawn with the patched material but not by octosort is unaffected: the ray test is
 * off (octosort_rayTest is 0 except around octosort's own draws) and clip distances that are
 * not enabled are ignored.
 */
export function patchMaterial(material: Material, features: (renderer: WebGLRenderer) => OctosortFeatures, options: OctosortFeatureOptions, label: string, piecesMode: MeshPieces = 'none', pieceClipMarginPx = 0): void {
  const m = material as Patchable;
  const existing = patches.get(m);
  const pieces = piecesMode !== 'none';
  if (existing) {
    // One program per material: a raster-neutral split mesh's program tests pieces, which a
    // mesh without a piece stream cannot feed.
    if ((existing.pieces !== 'none') !== pieces) {
      throw new OctosortThreeError(`${label}: the material '${m.name || m.uuid.slice(0, 8)}' is shared with an octosort mesh that is${pieces ? ' not' : ''} a split drawn raster-neutrally; give ${pieces ? 'this split mesh' : 'this mesh'} a material of its own (material.clone()), or raster: 'retess'`);
    }
    if (existing.pieces !== piecesMode || (piecesMode === 'clip' && existing.pieceClipMarginPx !== pieceClipMarginPx)) {
      throw new OctosortThreeError(`${label}: the material '${m.name || m.uuid.slice(0, 8)}' is shared with a split octosort mesh with other pieceClip settings (${existing.pieces === 'clip' ? `pieceClipMarginPx ${existing.pieceClipMarginPx}` : 'pieceClip off'}); use the same pieceClip options, or a material of its own (material.clone())`);
    }
    existing.users++;
    return;
  }
  const patch: Patch = {
    users: 1,
    ownOnBeforeCompile: Object.prototype.hasOwnProperty.call(m, 'onBeforeCompile'),
    onBeforeCompile: m.onBeforeCompile,
    ownCacheKey: Object.prototype.hasOwnProperty.call(m, 'customProgramCacheKey'),
    customProgramCacheKey: m.customProgramCacheKey,
    extensions: m.extensions ? { clipCullDistance: m.extensions.clipCullDistance, multiDraw: m.extensions.multiDraw } : undefined,
    forceSinglePass: m.forceSinglePass,
    pieces: piecesMode,
    pieceClipPixel: { value: new Vector2() },
    pieceClipMarginPx,
  };
  patches.set(m, patch);
  const raw = m.isRawShaderMaterial === true;
  const key = `octosort:${options.clip ?? 'auto'}:${options.multiDraw ?? 'auto'}${pieces ? `:pieces:${piecesMode}` : ''}`;
  m.onBeforeCompile = function (this: Material, shader: WebGLProgramParametersWithUniforms, renderer: WebGLRenderer) {
    patch.onBeforeCompile.call(this, shader, renderer);
    injectOctosort(shader, features(renderer), raw, label, piecesMode);
    if (piecesMode === 'clip') shader.uniforms.octosortPieceClipPixel = patch.pieceClipPixel;
  };
  m.customProgramCacheKey = function (this: Material) {
    return `${patch.customProgramCacheKey.call(this)}|${key}`;
  };
  const ext: Extensions = m.extensions ?? {};
  if (options.clip !== 'discard') ext.clipCullDistance = true;
  if (options.multiDraw !== 'off') ext.multiDraw = true;
  m.extensions = ext;
  if (m.side === DoubleSide) m.forceSinglePass = true;
  m.needsUpdate = true;
}

/** pieceClip's uniform of a patched material (OctosortMesh writes it before each draw), or null. */
export function pieceClipPixelOf(material: Material): Vector2 | null {
  const p = patches.get(material);
  return p && p.pieces === 'clip' ? p.pieceClipPixel.value : null;
}

/** Undoes patchMaterial once the last octosort mesh using the material lets go. */
export function unpatchMaterial(material: Material): void {
  const m = material as Patchable;
  const patch = patches.get(m);
  if (!patch || --patch.users > 0) return;
  patches.delete(m);
  restore(m, 'onBeforeCompile', patch.ownOnBeforeCompile, patch.onBeforeCompile);
  restore(m, 'customProgramCacheKey', patch.ownCacheKey, patch.customProgramCacheKey);
  if (patch.extensions) Object.assign(m.extensions as Extensions, patch.extensions);
  else delete m.extensions;
  m.forceSinglePass = patch.forceSinglePass;
  m.needsUpdate = true;
}

function restore<K extends 'onBeforeCompile' | 'customProgramCacheKey'>(m: Material, k: K, own: boolean, value: Material[K]): void {
  if (own) m[k] = value;
  else delete (m as Partial<Material>)[k];
}
