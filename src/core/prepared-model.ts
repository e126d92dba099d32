import type { Mesh, Model } from './mesh';
import type { PieceOrderKeys } from './split/piece-keys';
import { DEFAULT_LONG_EDGE_FACTOR, prepareMesh, type PrepareMeshOptions, type SplitMode, type SplitReport } from './split/index';

export type { SplitMode } from './split/index';
/** The long-edge split's default k (see its documentation in split/index.ts for the measurement). */
export { DEFAULT_LONG_EDGE_FACTOR };
export const SPLIT_MODES: readonly SplitMode[] = ['none', 'long', 'intersections', 'all'];

export interface PreparedModel extends Model {
  /** What the preprocessing did (absent for mode 'none'). */
  readonly split?: SplitReport;
  /**
   * Where the mesh was split: the unsplit mesh and, per output triangle, its source triangle
   * in it (PreparedMesh.source). What a raster-neutral draw needs (core/split/piece-clip.ts):
   * each piece is drawn as its source triangle; `reference` its corners in the source
   * (PreparedMesh.reference), or, for a baked file, `planes`: the fragment tests made from them
   * (pieceClipPlanes' layout). Absent when nothing was split.
   */
  readonly pieces?: { readonly original: Mesh; readonly source: Uint32Array; readonly reference?: Float64Array; readonly planes?: Float32Array; readonly keys?: PieceOrderKeys };
}

/** The split's settings beside its mode, as front ends pass them (PrepareMeshOptions). */
export type PrepareTuning = Omit<PrepareMeshOptions, 'mode'>;

export function parseSplitMode(text: string): SplitMode {
  if (!(SPLIT_MODES as readonly string[]).includes(text)) {
    throw new Error(`prepare '${text}' must be one of ${SPLIT_MODES.join(', ')}`);
  }
  return text as SplitMode;
}

/**
 * The model with its mesh preprocessed for fixed orders (split long and intersecting
 * triangles). Same name, source and normalisation: the split mesh covers the same surface in
 * the same model space, so images stay comparable with the unsplit one.
 */
export function prepareForOrdering(model: Model, mode: SplitMode, tuning: PrepareTuning = {}): PreparedModel {
  if (mode === 'none') return model;
  const { mesh, report, source, reference, keys } = prepareMesh(model.mesh, { ...tuning, mode });
  if (mesh === model.mesh) return { ...model, split: report };
  // Orders that came with the model (a baked file, a worker) belong to the old mesh.
  const { fixedOrders: _f, outsideOrders: _o, orderRanks: _r, outsideRanks: _s, ...rest } = model;
  return { ...rest, mesh, split: report, pieces: { original: model.mesh, source, reference, ...(keys ? { keys } : {}) } };
}
