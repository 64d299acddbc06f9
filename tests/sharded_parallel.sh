#!/usr/bin/env bash
# A sweep run as 4 shards by GNU parallel (the line of docs/cluster.md) and merged with
# `oilc merge` must equal the unsharded run byte for byte, CSV and JSON sidecar.
#   tests/sharded_parallel.sh OILC_BINARY WORK_DIR
set -euo pipefail
OILC=$1
WORK=$2
rm -rf "$WORK" && mkdir -p "$WORK" && cd "$WORK"
export PARALLEL_HOME="$WORK/parallel-home"  # GNU parallel keeps its state here, not in $HOME
GRID=(--waypoints 240 --t-iter 0.1:2.4:0.1 --kf 0.8 --kl 0.5:2.5:0.25 --quiet --threads 1)
"$OILC" sweep "${GRID[@]}" --output whole.csv
# The docs/cluster.md line, with this test's grid:
parallel -j 2 --halt now,fail=1 "$OILC" sweep "${GRID[@]}" --shard {}/4 --output shard{}.csv ::: 0 1 2 3
test "$(ls shard?.csv | wc -l)" -eq 4
"$OILC" merge --output merged.csv shard0.csv shard1.csv shard2.csv shard3.csv
cmp whole.csv merged.csv
cmp whole.csv.json merged.csv.json
rows=$(($(wc -l < whole.csv) - 1))
test "$rows" -eq 216  # 24 T_iter x 9 k_l configurations
# The shards are real parts: none holds the whole grid.
for i in 0 1 2 3; do test $(($(wc -l < shard$i.csv) - 1)) -lt "$rows"; done
echo "sharded_parallel: 4 shards by GNU parallel, merged = unsharded ($rows rows), byte for byte"
