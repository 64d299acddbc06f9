#!/usr/bin/env bash
# Usage: report_renders.sh OILC MAKE_REPORT_PY FOLDER. Checks that the report is complete.
set -euo pipefail
oilc=$1 script=$2 out=$3
rm -rf "$out"
"$oilc" report --output "$out" 2>/dev/null
/usr/bin/python3 "$script" "$out"
for png in fig3_4 fig3_5 fig3_6 fig3_7 fig3_8 regions sim_fig4_2 sim_fig4_4 sim_fig4_5 sim_fig3_2; do
  [ -s "$out/$png.png" ] || { echo "missing $png.png"; exit 1; }
  grep -q "src='$png.png'" "$out/index.html" || { echo "index.html lacks $png.png"; exit 1; }
done
n=$(grep -c "<tr><td>" "$out/index.html")
[ "$n" -ge 15 ] || { echo "claims table has $n rows"; exit 1; }
echo "report ok: $n claims"
