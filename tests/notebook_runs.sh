#!/usr/bin/env bash
# Usage: notebook_runs.sh NOTEBOOK. Executes the example notebook (docs/python.md) with Debian's
# jupyter-nbconvert and python3-ipykernel (PYTHONPATH names the built module), so that it cannot
# rot. Everything the run writes goes to one temporary directory, removed afterwards: the
# executed copy, the notebook's own files (it writes under TMPDIR), the kernel's and
# matplotlib's (HOME and the Jupyter and IPython directories point there). Checked: the committed
# notebook holds no outputs, every code cell ran without an error, the figures were drawn, and
# nothing beside the notebook was written.
set -euo pipefail
notebook=$1
dir=$(cd "$(dirname "$notebook")" && pwd)
tmp=$(mktemp -d "${TMPDIR:-/tmp}/oilc-notebook.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
/usr/bin/python3 - "$notebook" <<'PY'
import json, sys
nb = json.load(open(sys.argv[1], encoding="utf-8"))
for i, c in enumerate(nb["cells"]):
    if c["cell_type"] == "code" and (c.get("outputs") or c.get("execution_count") is not None):
        sys.exit(f"{sys.argv[1]}: cell {i} holds outputs or an execution count: commit it cleared")
PY
mkdir -p "$tmp/home" "$tmp/work"
touch "$tmp/before"
start=$(date +%s.%N)
HOME="$tmp/home" TMPDIR="$tmp/work" JUPYTER_RUNTIME_DIR="$tmp/home/runtime" JUPYTER_DATA_DIR="$tmp/home/data" \
  JUPYTER_CONFIG_DIR="$tmp/home/config" IPYTHONDIR="$tmp/home/ipython" MPLCONFIGDIR="$tmp/home/mpl" \
  PYTHONDONTWRITEBYTECODE=1 \
  jupyter-nbconvert --to notebook --execute --ExecutePreprocessor.timeout=600 --output-dir "$tmp" \
  --output executed "$notebook" 2>"$tmp/nbconvert.log" || { cat "$tmp/nbconvert.log"; exit 1; }
end=$(date +%s.%N)
/usr/bin/python3 - "$tmp/executed.ipynb" <<'PY'
import json, sys
nb = json.load(open(sys.argv[1], encoding="utf-8"))
code = [c for c in nb["cells"] if c["cell_type"] == "code"]
errors = [o for c in code for o in c.get("outputs", []) if o.get("output_type") == "error"]
images = [o for c in code for o in c.get("outputs", []) if "image/png" in o.get("data", {})]
if errors or any(c.get("execution_count") is None for c in code):
    sys.exit(f"{sys.argv[1]}: a cell did not run or raised")
if len(images) < 2:
    sys.exit(f"{sys.argv[1]}: {len(images)} figures drawn, expected at least 2")
print(f"notebook ok: {len(code)} code cells, {len(images)} figures")
PY
written=$(find "$dir" -newer "$tmp/before" -print)
[ -z "$written" ] || { echo "the notebook wrote beside itself: $written"; exit 1; }
awk -v a="$start" -v b="$end" 'BEGIN { printf "executed in %.1f s\n", b - a }'
