#!/usr/bin/env bash
# Quick start: installs the Debian packages, builds safeset (release) and computes the
# reachable sets of the bundled CT double-integrator example into out/reach.json.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake --preset release
cmake --build --preset release -j "$(nproc)"
mkdir -p out
./build/release/safeset reach examples/double_integrator_ct.yaml --steps 20 --out out/reach.json
echo "quickstart: wrote out/reach.json"
