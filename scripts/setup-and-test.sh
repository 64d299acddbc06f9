#!/usr/bin/env bash
# Fresh machine to green test suite: installs the Debian packages, builds, runs every test.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
ctest --test-dir "${BUILD_DIR:-build}" --output-on-failure -j "${JOBS:-$(nproc 2>/dev/null || echo 2)}"
