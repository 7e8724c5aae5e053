#!/usr/bin/env bash
# Quick start: installs the Debian packages, builds safeset (release), computes the large safe
# set (3.20) of the bundled CT double integrator with its safety-preserving controller, checks
# it by simulating the true plant (and plots the safe set, its reachable sets and 50 of the
# runs), and computes the plant's reachable sets.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake --preset release
cmake --build --preset release -j "$(nproc)"
mkdir -p out
./build/release/safeset synth examples/double_integrator_ct/cop3.20.yaml --out out/safe_set.json
./build/release/safeset simulate examples/double_integrator_ct/cop3.20.yaml out/safe_set.json --runs 1000 --steps 300 \
  --plot out/safe_set.svg
./build/release/safeset reach examples/double_integrator_ct.yaml --steps 20 --out out/reach.json
echo "quickstart: wrote out/safe_set.json, out/safe_set.svg and out/reach.json"
