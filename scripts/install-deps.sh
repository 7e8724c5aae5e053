#!/usr/bin/env bash
# Installs the Debian 12 (bookworm) packages safeset builds and tests with. Needs root (or sudo).
set -euo pipefail
PACKAGES=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev coinor-libclp-dev coinor-libipopt-dev libsdp-dev
  libsuitesparse-dev                   # CHOLMOD: supernodal Cholesky of the interior point method
  libopenblas0-serial                  # optimised serial BLAS/LAPACK for CHOLMOD, Clp, MUMPS (numerics §5.6)
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libboost-dev libpugixml-dev          # traffic: Boost.Geometry, CommonRoad XML; filter: Boost.Odeint
  pybind11-dev python3-dev python3-numpy python3-pytest   # the Python module and its tests
  librsvg2-bin python3-pil              # rendering test of the SVG plots (rsvg-convert, pixel checks)
  python3   # CLI end-to-end tests check the JSON output with the standard library
  python3-matplotlib                    # Python helpers that draw sets and time series on an Axes
  python3-distributed                   # safeset.batch: many CLI jobs on a Dask cluster
)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
