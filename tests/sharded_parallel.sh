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

# `oilc ARGS` whole (NAME_whole.csv) and as 4 shards by the docs/cluster.md line (NAME0..3.csv),
# merged (NAME_merged.csv) and compared byte for byte; the shards must be real parts, none
# holding every data row. Prints the data rows.
sharded() {
  local name=$1
  shift
  "$OILC" "$@" --output "${name}_whole.csv" > /dev/null
  parallel -j 2 --halt now,fail=1 "$OILC" "$@" --threads 1 --shard {}/4 --output "${name}{}.csv" ::: 0 1 2 3
  test "$(ls "$name"?.csv | wc -l)" -eq 4
  "$OILC" merge --output "${name}_merged.csv" "${name}0.csv" "${name}1.csv" "${name}2.csv" "${name}3.csv"
  cmp "${name}_whole.csv" "${name}_merged.csv"
  cmp "${name}_whole.csv.json" "${name}_merged.csv.json"
  local rows=$(($(wc -l < "${name}_whole.csv") - 1))
  for i in 0 1 2 3; do test $(($(wc -l < "$name$i.csv") - 1)) -lt "$rows"; done
  echo "$rows"
}

rows=$(sharded shard sweep --waypoints 240 --t-iter 0.1:2.4:0.1 --kf 0.8 --kl 0.5:2.5:0.25 --quiet)
test "$rows" -eq 216  # 24 T_iter x 9 k_l configurations
echo "sharded_parallel: a sweep in 4 shards by GNU parallel, merged = unsharded ($rows rows), byte for byte"
# The robust region line of docs/cluster.md, on a coarser grid.
cells=$(sharded part region --robust "$BOX" --kf 0:1.5:0.25 --kl -1:2.5:0.25 --quiet)
test "$cells" -eq 105  # 7 k_f x 15 k_l cells
echo "sharded_parallel: a robust region map in 4 shards, merged = unsharded ($cells cells), byte for byte"
