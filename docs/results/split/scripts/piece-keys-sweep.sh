#!/bin/bash
# Issue 17 (a8v): none vs prepare=all (own keys) vs chosen piece keys (pieceKeys 'chosen', margin 0 and
# the default 0.05) on the CPU twin (neutral-emulate.mts), 8 Test-path + 8 inside views, alpha 1 and 0.5.
# (CONFIGS and SUFFIX override the configurations and the output names.) The three configurations that were worse than none at 512x512 first, the rest at 256x256.
cd "$(dirname "$0")/../../../.."
OUTDIR=docs/results/split/piece-keys
CONFIGS=${CONFIGS:-none,all,keys:64:own:0,keys:64:own:0.05}
for scene in stress:folded-sheet stress:thin-shell; do
  OUT=$OUTDIR/sweep-512${SUFFIX:-}.txt SIZE=512 CONFIGS=$CONFIGS bash docs/results/split/scripts/neutral-sweep.sh "$scene"
done
for scene in ${SCENES_256:-stress:crossing-planes teapot stress:cad-strips stress:stacked-layers default suzanne stress:boxes sponge-flat stress:blobs stress:non-manifold bunny ../shared/models/cow.obj ../shared/models/spot.obj ../shared/models/rocker-arm.obj ../shared/models/stanford-bunny.obj}; do
  OUT=$OUTDIR/sweep-256${SUFFIX:-}.txt SIZE=256 CONFIGS=$CONFIGS bash docs/results/split/scripts/neutral-sweep.sh "$scene"
done
