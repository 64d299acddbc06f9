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
# Run-time libraries as the machine provides them: LAPACK by its alternative ("liblapack3 |
# liblapack.so.3"), never one BLAS implementation pinned by name.
if dpkg-deb -f "$deb" Depends | grep -q -E "libatlas|libopenblas|libblis"; then
  echo "a BLAS implementation is pinned in Depends: $(dpkg-deb -f "$deb" Depends)"; exit 1
fi
dpkg-deb -c "$deb" >"$WORK/contents.txt"
for f in ./usr/bin/oilc ./usr/include/oilc/oilc.h ./usr/include/oilc/internal/model/learner.h ./usr/lib/cmake/oilc/oilcConfig.cmake \
         ./usr/lib/liboilc_analysis.a $(ls "$BUILD"/python/oilc/_oilc*.so >/dev/null 2>&1 && echo ./usr/lib/python3/dist-packages/oilc/__init__.py); do
  grep -q " $f\$" "$WORK/contents.txt" || { echo "not in the package: $f"; exit 1; }
done
# usr/include/oilc holds the public headers and internal/; every folder under internal/ is a
# module's and holds headers (no empty folders of what a checkout held beside them).
grep -E "^d.* \./usr/include/oilc/.+/$" "$WORK/contents.txt" | sed 's|.* \./usr/include/oilc/||' | while read -r d; do
  case "$d" in
    internal/) continue ;;
    internal/model/ | internal/analysis/ | internal/io/ | internal/sweeps/ | internal/reports/) ;;
    *) echo "not the internal folder or a module's folder under it: usr/include/oilc/$d"; exit 1 ;;
  esac
  grep -q -E " \./usr/include/oilc/$d[a-z_0-9]+\.h\$" "$WORK/contents.txt" || { echo "no header in usr/include/oilc/$d"; exit 1; }
done
# The public headers, and only they, sit in usr/include/oilc itself.
public=$(grep -E " \./usr/include/oilc/[^/]+\.h\$" "$WORK/contents.txt" | sed 's|.* \./usr/include/oilc/||' | sort | paste -sd' ' -)
[ "$public" = "oilc.h oilc_version.h" ] || { echo "public headers in usr/include/oilc: '$public'"; exit 1; }
# The packaged program runs and reports the same version.
dpkg-deb -x "$deb" "$WORK/root"
"$WORK/root/usr/bin/oilc" --version | grep -qx "$VERSION"
echo "debian_package: $(basename "$deb"), version $VERSION"
