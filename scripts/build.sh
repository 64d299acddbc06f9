#!/usr/bin/env bash
# Configures and builds oilc into ./build (Release, warnings are errors).
# Extra CMake arguments pass through, e.g. scripts/build.sh -DOILC_SANITIZE=ON with BUILD_DIR set.
# It says first what the build will be: new (every file compiles), reconfigured (a build type or
# an option that differs from the one the folder was configured with: CMake recompiles what it
# touches, everything for the build type or compiler flags), or incremental. The compiler's lines
# go to $BUILD_DIR/build.log and are shown only when the build fails (VERBOSE=1 shows them as
# they come).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
JOBS=${JOBS:-$(nproc 2>/dev/null || echo 2)}
TYPE=${BUILD_TYPE:-Release}
ARGS=(-DCMAKE_BUILD_TYPE="$TYPE" -DOILC_WERROR=ON "$@")
CACHE="$BUILD_DIR/CMakeCache.txt"

# The cached value of KEY (CMakeCache.txt lines are KEY:TYPE=VALUE).
cached() { sed -n "s/^$1:[A-Z]*=//p" "$CACHE" | head -n 1; }

if [ ! -f "$CACHE" ]; then
  echo "build.sh: a new $TYPE build in $BUILD_DIR: every file compiles (10 to 20 min on 2 cores)"
else
  changed=()
  for arg in "${ARGS[@]}"; do
    case "$arg" in
      -D*=*)
        assignment=${arg#-D}
        key=${assignment%%=*}
        key=${key%%:*}
        value=${assignment#*=}
        old=$(cached "$key")
        if [ "$old" != "$value" ]; then changed+=("$key '$old' -> '$value'"); fi
        ;;
    esac
  done
  if [ ${#changed[@]} -gt 0 ]; then
    echo "build.sh: $BUILD_DIR was configured otherwise (${changed[*]}): CMake recompiles what that" \
      "touches, everything for a build type or compiler flags (10 to 20 min on 2 cores)"
  else
    echo "build.sh: $BUILD_DIR is configured alike: only what changed since its last build compiles"
  fi
fi

mkdir -p "$BUILD_DIR"
LOG="$BUILD_DIR/build.log"
if ! cmake -S . -B "$BUILD_DIR" "${ARGS[@]}" >"$LOG" 2>&1; then
  cat "$LOG" >&2
  echo "build.sh: configuring $BUILD_DIR failed (above)" >&2
  exit 1
fi
start=$(date +%s)
if [ "${VERBOSE:-0}" = 1 ]; then
  cmake --build "$BUILD_DIR" -j "$JOBS" 2>&1 | tee -a "$LOG"
elif ! cmake --build "$BUILD_DIR" -j "$JOBS" >>"$LOG" 2>&1; then
  echo "build.sh: the build failed; its error lines, then its end (the whole log: $LOG):" >&2
  grep -n -E "error|Error" "$LOG" | head -n 40 >&2 || true
  tail -n 30 "$LOG" >&2
  exit 1
fi
echo "build.sh: built $BUILD_DIR in $(($(date +%s) - start)) s"
