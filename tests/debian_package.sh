#!/usr/bin/env bash
# `cpack -G DEB` from the build directory: one .deb whose version is project(VERSION) and that
# holds the program, the headers, the libraries, the CMake package and the Python module.
#   tests/debian_package.sh BUILD_DIR VERSION WORK_DIR
set -euo pipefail
BUILD=$1
VERSION=$2
WORK=$3
rm -rf "$WORK" && mkdir -p "$WORK"
(cd "$BUILD" && cpack -G DEB -B "$WORK" >"$WORK/cpack.log")
debs=("$WORK"/*.deb)
test "${#debs[@]}" -eq 1 || { echo "expected one .deb, got ${debs[*]}"; exit 1; }
deb=${debs[0]}
test "$(dpkg-deb -f "$deb" Package)" = oilc
test "$(dpkg-deb -f "$deb" Version)" = "$VERSION" || { echo "version $(dpkg-deb -f "$deb" Version) != $VERSION"; exit 1; }
dpkg-deb -f "$deb" Depends | grep -q libeigen3-dev
dpkg-deb -c "$deb" >"$WORK/contents.txt"
for f in ./usr/bin/oilc ./usr/include/oilc/oilc.h ./usr/include/oilc/model/learner.h ./usr/lib/cmake/oilc/oilcConfig.cmake \
         ./usr/lib/liboilc_analysis.a $(ls "$BUILD"/python/oilc/_oilc*.so >/dev/null 2>&1 && echo ./usr/lib/python3/dist-packages/oilc/__init__.py); do
  grep -q " $f\$" "$WORK/contents.txt" || { echo "not in the package: $f"; exit 1; }
done
# The packaged program runs and reports the same version.
dpkg-deb -x "$deb" "$WORK/root"
"$WORK/root/usr/bin/oilc" --version | grep -qx "$VERSION"
echo "debian_package: $(basename "$deb"), version $VERSION"
