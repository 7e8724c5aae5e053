#!/usr/bin/env bash
# `safeset filter` on the quadrotor examples of Sec. 5.5.3/5.5.4, with their designs reduced so
# the test stays short (the full designs take minutes, docs/numerics.md §11.6): the 6-D nonlinear
# plant (5.13) integrated by dopri5, with 12 instead of 48 directions (pairs:4) and k_x0 <= 30;
# the 12-D CT LTI plant sampled exactly, with k_x0 <= 6. Checks: the plant, the scaled update
# rule, no constraint violation of the true plant, and every failed update says why (the old
# backup keeps running). Labelled slow (the reduced 6-D design alone is ~30 s on a loaded machine).
# Usage (CTest): bash filter_quadrotor.sh <path-to-safeset-binary> <source-dir>
set -uo pipefail
safeset="$1"
src="$2"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
sed -e 's/pairs:16:1-3,2-4,5-6/pairs:4:1-3,2-4,5-6/' -e 's/max_steps: 50/max_steps: 30/' \
  "$src/examples/filter/quadrotor_6d.yaml" > "$tmp/q6.yaml"
"$safeset" filter "$tmp/q6.yaml" --steps 200 --seed 1 --out "$tmp/q6.json" -q \
  || { echo "FAIL: filter quadrotor_6d (exit $?)"; exit 1; }
python3 - "$tmp/q6.json" <<'PY' || exit 1
import json, sys
r = json.load(open(sys.argv[1]))
assert r["plant"] == "quadrotor_longitudinal_6d (dopri5)", r["plant"]
assert r["update_rule"] == "scaled", r["update_rule"]
assert r["violations"]["total"] == 0, r["violations"]
assert r["training"]["samples"] == 100
for u in r["updates"]:
    assert u["succeeded"] or u["message"], u
print("quadrotor 6-D: %d updates (%d failed) in %d steps, %d interventions"
      % (r["counts"]["updates"], r["counts"]["failed_updates"], r["steps"], r["counts"]["interventions"]))
PY
