#!/usr/bin/env bash
# Installs every Debian package oilc needs to build, test, benchmark and render its report.
# Idempotent: packages already present are left alone; nothing is downloaded when all are there.
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config
  libeigen3-dev            # dense linear algebra, eigensolvers
  libsuitesparse-dev       # sparse LU (UMFPACK) for large lifted fixed points
  libnlopt-cxx-dev         # derivative-free gain selection
  libceres-dev             # nonlinear least squares: fitting models to logs
  libgtest-dev libgmock-dev
  libbenchmark-dev
  libcli11-dev             # command-line parsing
  nlohmann-json3-dev       # JSON output
  libyaml-cpp-dev          # YAML configuration files
  libtbb-dev               # parallel sweeps
  libspectra-dev           # Arnoldi eigenvalues of large lifted systems
  libdart-dev libdart-utils-urdf-dev   # the humanoid plant: multi-body dynamics, contacts, URDF
  dart-doc                 # DART's data: the Atlas robot (atlas_v3_no_head.urdf) and its ground
  pybind11-dev python3-pybind11 python3-pytest   # the Python module and its tests
  python3-scipy            # independent cross-checks in the Python tests
  jupyter-nbconvert python3-ipykernel python3-nbformat   # the example notebook, executed by the suite
  clang-format             # the style check of .ci/run (scripts/format.sh --check)
  parallel                 # GNU parallel: the sharded-sweep test (docs/cluster.md)
  python3 python3-numpy python3-matplotlib   # report figures, numpy cross-check in bench
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
