#!/usr/bin/env bash
# Configures and builds oilc into ./build (Release, warnings are errors).
# Extra CMake arguments pass through, e.g. scripts/build.sh -DOILC_SANITIZE=ON with BUILD_DIR set.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
JOBS=${JOBS:-$(nproc 2>/dev/null || echo 2)}
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-Release}" -DOILC_WERROR=ON "$@" >/dev/null
cmake --build "$BUILD_DIR" -j "$JOBS"
