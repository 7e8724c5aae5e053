#!/usr/bin/env bash
# `safeset synth` + `safeset simulate` on small bundled examples and on specs that take their
# terminal set and generators from an earlier result file: exit 0, a certified result of the
# documented structure, zero violations in the Monte-Carlo runs.
# Usage (CTest): bash synth_examples.sh <path-to-safeset-binary> <source-dir>
set -euo pipefail
safeset="$1"
src="$2"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
ex="$src/examples"

check() {  # check <result.json> <method> <type> <after>
  /usr/bin/python3 - "$@" <<'PY'
import json, sys
path, method, ctype, after = sys.argv[1:5]
d = json.load(open(path))
def fail(msg):
    sys.exit(f"{path}: {msg}")
for key in ["safeset_version", "command", "spec", "method", "method_name", "system", "safe_set", "controller",
            "disturbance_set_dt", "return_step", "scaling", "cost", "certificate", "timing", "solver", "details"]:
    if key not in d:
        fail(f"missing key {key}")
if d["command"] != "synth" or d["method"] != method:
    fail(f"command/method {d['command']}/{d['method']}")
nx = len(d["system"]["A_D"])
nu = len(d["system"]["B_D"][0])
z = d["safe_set"]
if len(z["center"]) != nx or any(len(g) != nx for g in z["generators"]):
    fail("safe_set is not n_x-dimensional")
if len(d["disturbance_set_dt"]["center"]) != nx + nu:
    fail("disturbance_set_dt is not the augmented W~")
c = d["controller"]
if c["type"] != ctype or c["after"] != after:
    fail(f"controller {c['type']}/{c['after']}, expected {ctype}/{after}")
m, gw = len(z["generators"]), len(d["disturbance_set_dt"]["generators"])
for k, corr in enumerate(c["correction"]):
    expected = m if ctype == "state_feedback" else m + k * gw
    if len(corr["center"]) != nu or len(corr["generators"]) != expected:
        fail(f"correction[{k}] has {len(corr['generators'])} generators, expected {expected}")
if after == "terminal" and "safe_set" not in c["terminal"]:
    fail("no terminal set")
cert = d["certificate"]
if not cert["holds"] or not cert["checks"] or not all(ch["holds"] for ch in cert["checks"]):
    fail("certificate does not hold")
if not any(ch["test"] in ("2.14", "2.15") for ch in cert["checks"]):
    fail("no containment check (2.14)/(2.15) in the certificate")
for key in ["model_s", "solve_s", "certify_s", "total_s"]:
    if not d["timing"][key] >= 0:
        fail(f"timing.{key}")
PY
}

run() {  # run <spec> <name> <method> <type> <after> <runs> <steps>
  "$safeset" synth "$1" --out "$tmp/$2.json" --quiet
  check "$tmp/$2.json" "$3" "$4" "$5"
  local summary
  summary=$("$safeset" simulate "$1" "$tmp/$2.json" --runs "$6" --steps "$7" --substeps 5 --seed 3)
  if [[ "$summary" != "violations: 0 (state 0, input 0, controller 0) in $6 runs x $7 steps" ]]; then
    echo "FAIL: $2: $summary"
    exit 1
  fi
}

run "$ex/double_integrator_ct/alg3.1.yaml" alg31 alg3.1 state_feedback state_feedback 200 100
run "$ex/double_integrator_ct/alg3.3.yaml" alg33 alg3.3 state_feedback state_feedback 200 100
run "$ex/double_integrator_ct/cop3.15.yaml" cop315 cop3.15 disturbance_feedback restart 40 50
run "$ex/double_integrator_ct/alg3.2_k1.yaml" alg32 alg3.2 disturbance_feedback restart 40 50
run "$ex/double_integrator_dt/cop3.23_sum.yaml" cop323 cop3.23 state_feedback restart 40 50

# Nested results from files: the alg3.3 set above as the terminal set of (3.22) and as the
# source of G_fixed (reduced to order 1); cop3.20 with a fixed horizon.
sed '/^synthesis:/,$d' "$ex/double_integrator_ct/alg3.3.yaml" > "$tmp/base.yaml"
{ cat "$tmp/base.yaml"; printf 'synthesis:\n  method: large_terminal\n  steps: 5\n  cost: sum\n'
  printf '  generators: {file: alg33.json, order: 1}\n  terminal: {file: alg33.json}\n'; } > "$tmp/cop322.yaml"
run "$tmp/cop322.yaml" cop322 cop3.22 state_feedback terminal 100 100
{ cat "$tmp/base.yaml"; printf 'synthesis:\n  method: cop3.20\n  steps: 10\n  cost: sum\n'
  printf '  generators: {rule: half_circle, count: 6}\n  small: {method: alg3.1, epsilon: 0.01}\n'; } > "$tmp/cop320.yaml"
run "$tmp/cop320.yaml" cop320 cop3.20 state_feedback state_feedback 100 100
/usr/bin/python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
assert len(d["controller"]["correction"]) == 10 and d["return_step"] == 10, d["return_step"]
assert d["recurrent"]["method"] == "alg3.1" and d["recurrent"]["certificate"]["holds"]
' "$tmp/cop320.json"

# Result on stdout, report file.
"$safeset" synth "$ex/double_integrator_ct/alg3.1.yaml" --out - --quiet > "$tmp/stdout.json"
check "$tmp/stdout.json" alg3.1 state_feedback state_feedback
"$safeset" simulate "$ex/double_integrator_ct/alg3.1.yaml" "$tmp/stdout.json" --runs 10 --steps 20 \
  --out "$tmp/report.json" > /dev/null
/usr/bin/python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
assert d["command"] == "simulate" and d["runs"] == 10 and d["steps"] == 20 and d["substeps"] == 10
assert d["violations"] == {"state": 0, "input": 0, "controller": 0, "total": 0}, d["violations"]
assert d["worst_state_margin"] >= 0 and d["worst_input_margin"] >= 0 and d["first_violations"] == []
' "$tmp/report.json"
echo "synth_examples: ok"
