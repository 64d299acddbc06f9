#!/usr/bin/env bash
# Fresh machine to the main job: installs the Debian packages, builds, computes the report's
# data (oilc report) and draws it (reports/make_report.py) into reports/out/index.html.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
OUT=${OUT:-reports/out}
./build/oilc report --output "$OUT"
/usr/bin/python3 reports/make_report.py "$OUT"
echo "report: $(pwd)/$OUT/index.html"
