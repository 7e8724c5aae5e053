#!/usr/bin/env bash
# `safeset filter` on the quadrotor example of Sec. 5.5.3 with its design reduced so the test
# stays short (the full design takes minutes, docs/numerics.md §11.6): the 6-D nonlinear
# plant (5.13) integrated by dopri5, with 12 instead of 48 directions (pairs:4) and k_x0 <= 30.
# Checks: the plant, the scaled update rule, no constraint violation of the true plant, every
# failed update says why (the old backup keeps running), and the figure of --plot-updates.
# Labelled slow (the reduced design is ~30 s CPU, 65 s on a loaded machine). The 12-D example
# has no short run: its reduced designs are flat sets without x(t_0) (numerics §11.6).
# Usage (CTest): bash filter_quadrotor.sh <path-to-safeset-binary> <source-dir>
set -uo pipefail
safeset="$1"
src="$2"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
sed -e 's/pairs:16:1-3,2-4,5-6/pairs:4:1-3,2-4,5-6/' -e 's/max_steps: 50/max_steps: 30/' \
  "$src/examples/filter/quadrotor_6d.yaml" > "$tmp/q6.yaml"
"$safeset" filter "$tmp/q6.yaml" --steps 200 --seed 1 --out "$tmp/q6.json" --plot-updates "$tmp/q6.svg" -q \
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
grep -q 'log10 t' "$tmp/q6.svg" || { echo "FAIL: no updates figure (Figs. 5.5/5.6)"; exit 1; }
