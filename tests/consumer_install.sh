#!/usr/bin/env bash
# Installs the build into a fresh prefix, builds examples/consumer against it (nothing from the
# source or build tree on its paths) and runs the consumer's own tests.
#   tests/consumer_install.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -euo pipefail
BUILD=$1
SRC=$2
WORK=$3
rm -rf "$WORK" && mkdir -p "$WORK"
PREFIX="$WORK/prefix"
cmake --install "$BUILD" --prefix "$PREFIX" >"$WORK/install.log"
for f in include/oilc/oilc.h include/oilc/oilc_version.h include/oilc/internal/model/learner.h \
         include/oilc/internal/analysis/iteration_model.h lib/cmake/oilc/oilcConfig.cmake lib/cmake/oilc/oilcConfigVersion.cmake \
         lib/liboilc_model.a lib/liboilc_analysis.a bin/oilc; do
  test -e "$PREFIX/$f" || { echo "not installed: $f"; exit 1; }
done
# The installed package must not point back into the source or build tree.
if grep -rlF -e "$SRC" -e "$BUILD" "$PREFIX/lib/cmake/oilc"; then echo "installed CMake files refer to the build or source tree"; exit 1; fi
# The consumer includes the public header alone (docs/library.md: the internal headers are not
# stable), so that building it shows <oilc/oilc.h> compiles by itself against the install.
if grep -nE '#include *[<"](oilc/internal/|model/|analysis/|io/|sweeps/|reports/)' "$SRC"/examples/consumer/*.cc; then
  echo "examples/consumer includes internal headers"; exit 1
fi
grep -q '#include <oilc/oilc.h>' "$SRC/examples/consumer/my_controller.cc" || { echo "the consumer does not include <oilc/oilc.h>"; exit 1; }
# A copy of the consumer, so that its build cannot see the oilc sources beside it.
cp -r "$SRC/examples/consumer" "$WORK/consumer"
cmake -S "$WORK/consumer" -B "$WORK/consumer-build" -DCMAKE_PREFIX_PATH="$PREFIX" >"$WORK/configure.log"
cmake --build "$WORK/consumer-build" -j "${JOBS:-2}" >"$WORK/build.log"
ctest --test-dir "$WORK/consumer-build" --output-on-failure
# Each documented component alone, in a project whose program links it (configured and
# generated, not built): the package must find every target that component's libraries link (a
# missing find_dependency fails at CMake's generate step, "target ... not found"), and load no
# module above it.
for c in model analysis io sweeps reports; do
  mkdir -p "$WORK/component-$c"
  echo 'int main() { return 0; }' >"$WORK/component-$c/main.cc"
  cat >"$WORK/component-$c/CMakeLists.txt" <<CMAKE
cmake_minimum_required(VERSION 3.25)
project(oilc_component_$c LANGUAGES CXX)
find_package(oilc CONFIG REQUIRED COMPONENTS $c)
set(order model analysis io sweeps reports)
list(FIND order $c mine)
foreach(other IN LISTS order)
  list(FIND order \${other} theirs)
  if(theirs GREATER mine AND TARGET oilc::\${other})
    message(FATAL_ERROR "COMPONENTS $c also loaded oilc::\${other}")
  endif()
endforeach()
add_executable(uses_$c main.cc)
target_link_libraries(uses_$c PRIVATE oilc::$c)
CMAKE
  cmake -S "$WORK/component-$c" -B "$WORK/component-$c/build" -DCMAKE_PREFIX_PATH="$PREFIX" \
    >"$WORK/component-$c.log" 2>&1 || { echo "COMPONENTS $c alone:"; cat "$WORK/component-$c.log"; exit 1; }
done
mkdir -p "$WORK/components"
cat >"$WORK/components/CMakeLists.txt" <<'CMAKE'
cmake_minimum_required(VERSION 3.25)
project(oilc_components LANGUAGES CXX)
find_package(oilc CONFIG REQUIRED COMPONENTS analysis)
if(NOT TARGET oilc::model OR NOT TARGET oilc::analysis OR TARGET oilc::sweeps)
  message(FATAL_ERROR "COMPONENTS analysis should load model and analysis only")
endif()
CMAKE
cmake -S "$WORK/components" -B "$WORK/components-build" -DCMAKE_PREFIX_PATH="$PREFIX" >"$WORK/components.log"

# The installed Python module imports from the prefix alone (when the build has it).
if ls "$BUILD"/python/oilc/_oilc*.so >/dev/null 2>&1; then
  (cd "$WORK" && PYTHONPATH="$PREFIX/lib/python3/dist-packages" PYTHONDONTWRITEBYTECODE=1 /usr/bin/python3 -c "
import oilc, sys
assert oilc.__file__.startswith(sys.argv[1]), oilc.__file__
assert oilc.eig(waypoints=1, kf=0.5, kl=0.5).spectral_radius < 1
print('installed Python module:', oilc.__file__)" "$PREFIX")
fi
echo "consumer_install: built and tested against $PREFIX"
