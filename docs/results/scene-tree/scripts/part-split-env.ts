// PARTS=off | preset (PART_SPLIT_SETTINGS: 3 rounds since z15r, the scope=scene default; 2 before) | rounds[,minEdgeOfMedian[,refineBoth[,keep|skip[,minRatio]]]]: SceneTreeOptions.partSplit for the measuring scripts
// (unset: the build's default).
import { PART_SPLIT_SETTINGS, type SceneTreeOptions } from '../../../../src/core/scene-tree/index';

export function partSplitFromEnv(): Pick<SceneTreeOptions, 'partSplit'> {
  const v = process.env.PARTS;
  if (v === undefined || v === '') return {};
  if (v === 'off') return { partSplit: null };
  if (v === 'preset') return { partSplit: PART_SPLIT_SETTINGS };
  const [rounds, minEdge = '0.25', both = '0.7', touching = 'keep', ratio = '0'] = v.split(',');
  return { partSplit: { maxRounds: Number(rounds), minEdgeOfMedian: Number(minEdge), refineBoth: Number(both), skipTouching: touching === 'skip', minRatio: Number(ratio) } };
}
