#!/usr/bin/env bash
# Runs every test: installs missing Debian packages, builds the release preset (warnings as
# errors) and runs its full CTest suite, then builds the ASan/UBSan preset and runs the unit
# tests under the sanitizers. Exit status is non-zero if any step fails.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
export OPENBLAS_NUM_THREADS=1
jobs=$(nproc)

cmake --preset release
cmake --build --preset release -j "$jobs"
ctest --preset release -j "$jobs"

if [ "${SAFESET_SKIP_SANITIZERS:-0}" != "1" ]; then
  cmake --preset asan
  cmake --build --preset asan -j "$jobs"
  ctest --preset asan -j "$jobs"
fi
