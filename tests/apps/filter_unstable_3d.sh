#!/usr/bin/env bash
# `safeset filter` on the unstable 3-D system of Sec. 5.5.2 (design ~20 s: labelled slow): the
# (5.6) box from 100 samples lies strictly inside W_D, so updates fire; the true plant never
# leaves X, every update finds a safe set, and the bounds stay near the true W_D = [-0.04, 0.04]^3
# (residuals also carry the model error (A - Â) x + (B - B̂) u: measured up to 0.051 in 10^5 steps).
# Usage (CTest): bash filter_unstable_3d.sh <path-to-safeset-binary> <source-dir>
set -uo pipefail
safeset="$1"
src="$2"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
"$safeset" filter "$src/examples/filter/unstable_3d.yaml" --steps 3000 --seed 1 --out "$tmp/r.json" -q \
  || { echo "FAIL: filter unstable_3d (exit $?)"; exit 1; }
python3 - "$tmp/r.json" <<'PY' || exit 1
import json, sys
r = json.load(open(sys.argv[1]))
c = r["counts"]
assert r["violations"]["total"] == 0, r["violations"]
assert c["updates"] >= 1 and c["failed_updates"] == 0, c
for u in r["updates"]:
    assert u["succeeded"], u["message"]
    assert all(-0.06 <= v <= 0.06 for v in u["W_D"]["lower"] + u["W_D"]["upper"]), u["W_D"]
print("unstable 3-D: %d updates in %d steps, %d interventions, filter step median %.0f us"
      % (c["updates"], r["steps"], c["interventions"], r["filter_step_s"]["median"] * 1e6))
PY
