#!/usr/bin/env bash
# A sweep and a robust region map, each run as 4 shards by GNU parallel (the lines of
# docs/cluster.md) and merged with `oilc merge`, must equal the unsharded run byte for byte, CSV
# and JSON sidecar.
#   tests/sharded_parallel.sh OILC_BINARY WORK_DIR
set -euo pipefail
OILC=$1
WORK=$2
BOX="$(cd "$(dirname "$0")/.." && pwd)/examples/toro_gains_uncertain.yaml"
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

# The robust region line of docs/cluster.md, on a coarser grid.
MAP=(--robust "$BOX" --kf 0:1.5:0.25 --kl -1:2.5:0.25 --quiet)
"$OILC" region "${MAP[@]}" --output region_whole.csv > /dev/null
parallel -j 2 --halt now,fail=1 "$OILC" region "${MAP[@]}" --threads 1 --shard {}/4 --output part{}.csv ::: 0 1 2 3
"$OILC" merge --output region_merged.csv part0.csv part1.csv part2.csv part3.csv
cmp region_whole.csv region_merged.csv
cmp region_whole.csv.json region_merged.csv.json
cells=$(($(wc -l < region_whole.csv) - 1))
test "$cells" -eq 105  # 7 k_f x 15 k_l cells
for i in 0 1 2 3; do test $(($(wc -l < part$i.csv) - 1)) -lt "$cells"; done
echo "sharded_parallel: a robust region map in 4 shards, merged = unsharded ($cells cells), byte for byte"
