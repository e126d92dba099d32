// The CONFIG argument of the CPU-twin scripts (neutral-emulate.mts, close-diagnose.mts):
//   none | all (prepare=all, defaults) | noclose (prepare=all without the close-layer split)
//   | close:F:M:R[:C[:P[:Q]]]: the close-layer split at factor F, minimum M x the median longest
//     edge, R rounds, facing C, P=1: partners split too, Q=1: orderCheck 'reject', Q=2: 'split',
//     G=1: toGap (refine the close region to the gap), O=1: the close stage's risk test counts the outside orders,
//     X: outsideFactor (a number; 'r3' = F / sqrt 3, the derived one)
//   | keys[:S[:TIES[:MARGIN]]]: prepare=all with piece keys chosen by sampled visibility (S lines per split source)
//   | inherit: prepare=all with every piece at its source's key (draws as none)
import type { PrepareMeshOptions } from '../../../../src/core/split/index';

export function configOptions(cfg: string): PrepareMeshOptions | null {
  if (cfg === 'none') return null;
  if (cfg === 'all') return { mode: 'all' };
  if (cfg === 'noclose') return { mode: 'all', closeLayers: null };
  if (cfg === 'inherit') return { mode: 'all', pieceKeys: 'chosen', pieceKeyOptions: { decide: 'inherit' } };
  if (cfg.startsWith('keys')) {
    const [, S, ties, margin] = cfg.split(':');
    return { mode: 'all', pieceKeys: 'chosen', pieceKeyOptions: { ...(S ? { samples: Number(S) } : {}), ...(ties ? { ties: ties as 'own' | 'inherit' } : {}), ...(margin ? { margin: Number(margin) } : {}) } };
  }
  const [kind, F, M, R, C, P, Q, G, O, X] = cfg.split(':');
  if (kind !== 'close') throw new Error(`unknown config ${cfg}`);
  return { mode: 'all', closeLayers: { factor: Number(F), minEdgeOfMedian: Number(M), rounds: Number(R), minFacing: Number(C ?? 0.5), partners: P === '1', ...(Q === '1' ? { orderCheck: 'reject' as const } : Q === '2' ? { orderCheck: 'split' as const } : {}),
    ...(G === '1' ? { toGap: true } : {}), ...(O === '1' ? { riskOutside: true } : {}),
    ...(X ? { outsideFactor: X === 'r3' ? Number(F) / Math.sqrt(3) : Number(X) } : {}) } };
}
