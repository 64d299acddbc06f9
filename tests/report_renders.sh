#!/usr/bin/env bash
# Usage: report_renders.sh OILC MAKE_REPORT_PY FOLDER. Checks that the report is complete.
set -euo pipefail
oilc=$1 script=$2 out=$3
rm -rf "$out"
"$oilc" report --output "$out" 2>/dev/null
/usr/bin/python3 "$script" "$out"
for png in fig3_4 fig3_5 fig3_6 fig3_7 fig3_8 regions sim_fig4_2 sim_fig4_4 sim_fig4_5 sim_fig3_2 robust_sensitivity robust_region noise_vs_kl pareto_front prelearn_fig4_6 q_filter frequency humanoid_fig4_2 humanoid_fig4_4 humanoid_fig4_5 humanoid_predictions; do
  [ -s "$out/$png.png" ] || { echo "missing $png.png"; exit 1; }
  grep -q "src='$png.png'" "$out/index.html" || { echo "index.html lacks $png.png"; exit 1; }
done
# The robustness data: the promised columns, and every spectral radius a finite number >= 0.
[ "$(head -1 "$out/robust_sensitivity.csv")" = "gains,mode,error,value,spectral_radius" ] || { echo "robust_sensitivity.csv header"; exit 1; }
[ "$(head -1 "$out/robust_tolerance.csv")" = "gains,mode,error,direction,limit,within_range" ] || { echo "robust_tolerance.csv header"; exit 1; }
awk -F, 'NR > 1 && !($5 + 0 >= 0 && $5 + 0 < 1e6) { bad = 1 } END { exit bad }' "$out/robust_sensitivity.csv" || { echo "robust_sensitivity.csv: bad rho"; exit 1; }
/usr/bin/python3 "$(dirname "$0")/check_report_data.py" "$out" "$oilc"
n=$(grep -c "<tr><td>" "$out/index.html")
[ "$n" -ge 15 ] || { echo "claims table has $n rows"; exit 1; }
echo "report ok: $n claims"
