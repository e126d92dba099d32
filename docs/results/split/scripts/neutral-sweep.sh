#!/bin/bash
# Issue 17's never-worse / 0.01% table on the CPU twin of raster-neutral octosort
# (neutral-emulate.mts): every scene x 8 Test-path / 8 inside views x alpha 1, 0.5 at SIZE,
# CONFIGS side by side (the first is the baseline, normally none). One line per figure in OUT.
#   OUT=file SIZE=512 CONFIGS=none,all,close:4:0.5:2 neutral-sweep.sh SCENE...
cd "${ROOT:-$(dirname "$0")/../../../..}"
for scene in "$@"; do
  npx tsx docs/results/split/scripts/neutral-emulate.mts "$scene" "${SIZE:-512}" 'test*8|inside*8' 1,0.5 "${CONFIGS:-none,all}" 2>&1 | grep -E "growth|Error|prepare|piece keys" >> "$OUT"
done
