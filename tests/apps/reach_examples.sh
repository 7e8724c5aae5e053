#!/usr/bin/env bash
# `safeset reach` on every bundled example: exit 0 and a result file of the documented structure.
# Usage (CTest): bash reach_examples.sh <path-to-safeset-binary> <source-dir>
set -euo pipefail
safeset="$1"
src="$2"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

for example in double_integrator_ct double_integrator_dt msd_chain_2; do
  steps=7
  out="$tmp/out/$example.json"  # out/ does not exist yet: reach creates it
  "$safeset" reach "$src/examples/$example.yaml" --steps "$steps" --out "$out" --quiet
  /usr/bin/python3 - "$out" "$steps" "$example" <<'PY'
import json, sys
path, steps, name = sys.argv[1], int(sys.argv[2]), sys.argv[3]
d = json.load(open(path))
def fail(msg):
    sys.exit(f"{name}: {msg}")
for key in ["K", "initial_set", "time_point", "time_interval", "input", "system", "taylor_order",
            "remainder_norm", "disturbance_set_dt", "timing", "safeset_version", "steps", "constraints"]:
    if key not in d:
        fail(f"missing key {key}")
nx = len(d["initial_set"]["center"])
nu = len(d["K"])
if any(len(row) != nx for row in d["K"]):
    fail("K is not n_u x n_x")
if len(d["time_point"]) != steps + 1 or len(d["time_interval"]) != steps or len(d["input"]) != steps:
    fail("wrong number of sets")
def check_zonotope(z, n, where):
    if set(z) != {"center", "generators"}:
        fail(f"{where}: keys {sorted(z)}")
    if len(z["center"]) != n or not all(isinstance(v, float) for v in z["center"]):
        fail(f"{where}: bad center")
    for g in z["generators"]:
        if len(g) != n:
            fail(f"{where}: generator of length {len(g)}, expected {n}")
for k, z in enumerate(d["time_point"]):
    check_zonotope(z, nx, f"time_point[{k}]")
for k, z in enumerate(d["time_interval"]):
    check_zonotope(z, nx, f"time_interval[{k}]")
for k, z in enumerate(d["input"]):
    check_zonotope(z, nu, f"input[{k}]")
check_zonotope(d["initial_set"], nx, "initial_set")
check_zonotope(d["disturbance_set_dt"], nx, "disturbance_set_dt")
if d["time_point"][0]["center"] != d["initial_set"]["center"]:
    fail("time_point[0] differs from initial_set")
sysd = d["system"]
if sysd["time"] not in ("continuous", "discrete") or not sysd["dt"] > 0:
    fail("bad system")
if len(sysd["A_D"]) != nx or len(sysd["B_D"]) != nx or len(sysd["B_D"][0]) != nu:
    fail("bad A_D / B_D")
if not d["closed_loop_spectral_radius"] < 1:
    fail("LQR closed loop not Schur")
if not (d["constraints"]["state"]["satisfied"] and d["constraints"]["input"]["satisfied"]):
    fail("example violates its constraints")
if not d["timing"]["total_s"] >= 0:
    fail("bad timing")
PY
done

# JSON spec accepted, output to stdout.
/usr/bin/python3 - "$src/examples/double_integrator_dt.yaml" > "$tmp/spec.json" <<'PY'
import json, sys
spec = {"system": {"time": "discrete", "A": [[1, 1], [0, 1]], "B": [[0], [1]], "E": [[1], [1]]},
        "disturbance": {"lower": [-0.1], "upper": [0.1]},
        "feedback": {"K": [[-0.4, -1.2]]},
        "initial_set": {"center": [0, 0], "generators": [[0.1, 0], [0, 0.1]]}}
print(json.dumps(spec, indent="\t"))
PY
"$safeset" reach "$tmp/spec.json" --steps 3 --out - --quiet > "$tmp/stdout.json"
/usr/bin/python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
assert d["K"] == [[-0.4, -1.2]], d["K"]
assert d["feedback"] == "given"
assert len(d["time_point"]) == 4 and "constraints" in d and d["constraints"] == {}
' "$tmp/stdout.json"

# --help and --version succeed.
"$safeset" --help > /dev/null
"$safeset" reach --help > /dev/null
"$safeset" --version | grep -Eq '^[0-9]+\.[0-9]+\.[0-9]+$'
echo "reach_examples: ok"
