#!/bin/bash
# usage: batch.sh VIEWS SIZE ALPHA CONFIGS models...
V=$1; S=$2; A=$3; C=$4; shift 4
for m in "$@"; do npx tsx docs/notes/issue-17/emulate.mts "$m" "$V" $S $A $C 2>&1 | sed 's/ || vs split truth: / || /' ; done
