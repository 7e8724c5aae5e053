#!/usr/bin/env bash
# `safeset mpc` end to end on the small DT example: design, closed-loop runs (zero violations),
# the controller file written and reused, forced deadline overruns; and the bad inputs of issue 13
# (undetectable pair, noise or error set without 0, unstable L, no feasible initial plan, a
# deadline <= 0, a controller file for another spec): the documented exit code and one line
# "safeset: error: ..." on stderr, nothing on stdout, no output file.
# Usage (CTest): bash mpc_cli.sh <path-to-safeset-binary> <source-dir>
set -uo pipefail
safeset="$1"
src="$2"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
failures=0
example="$src/examples/mpc/double_integrator_dt.yaml"

# expect <exit code> <substring of the message> <args...>
expect() {
  local code="$1" pattern="$2"
  shift 2
  rm -f "$tmp/o.json" "$tmp/c.json"
  "$safeset" "$@" -q > "$tmp/stdout" 2> "$tmp/stderr"
  local rc=$?
  local lines
  lines=$(wc -l < "$tmp/stderr")
  if [[ $rc -ne $code ]] || [[ $lines -ne 1 ]] || ! grep -qF -- "$pattern" "$tmp/stderr" \
     || ! grep -q '^safeset: error: ' "$tmp/stderr" || [[ -s "$tmp/stdout" ]] || [[ -e "$tmp/o.json" ]] \
     || [[ -e "$tmp/c.json" ]]; then
    echo "FAIL: safeset $* -> exit $rc (expected $code), stderr:"
    cat "$tmp/stderr"
    failures=$((failures + 1))
  fi
}

# edit <name> <sed expression>: the example with one edit, as $tmp/<name>.yaml
edit() { sed -e "$2" "$example" > "$tmp/$1.yaml"; }

# 1. design + runs + controller file; then the same runs from the file.
if ! "$safeset" mpc "$example" --runs 6 --steps 30 --out "$tmp/r1.json" --controller-out "$tmp/ctrl.json" -q; then
  echo "FAIL: mpc on the example"; failures=$((failures + 1))
fi
if ! "$safeset" mpc "$example" --runs 6 --steps 30 --out "$tmp/r2.json" --controller "$tmp/ctrl.json" \
     --overrun-steps 2,3,4 -q; then
  echo "FAIL: mpc with --controller"; failures=$((failures + 1))
fi
if ! "$safeset" mpc "$example" --runs 3 --steps 20 --controller "$tmp/ctrl.json" --plot "$tmp/fig.svg" \
     --plot-series "$tmp/series.svg" --out "$tmp/r3.json" -q \
     || ! grep -q "terminal set Z" "$tmp/fig.svg" || ! grep -q "3 runs: x(t_k)" "$tmp/fig.svg" \
     || ! grep -q "reachable sets of the initial plan" "$tmp/fig.svg" \
     || ! grep -q "3 runs: x(t_k), u(t_k)" "$tmp/series.svg" || ! grep -q "t \[s\]" "$tmp/series.svg"; then
  echo "FAIL: mpc --plot"; failures=$((failures + 1))
fi
# The same figures from the result file: safeset plot (Fig. 4.4) and safeset plot --series (Fig. 4.5).
if ! "$safeset" plot "$tmp/r3.json" --out "$tmp/fig2.svg" -q || ! grep -q "reachable sets of the initial plan" "$tmp/fig2.svg" \
   || ! "$safeset" plot "$tmp/r3.json" --series --out "$tmp/series2.svg" -q \
   || ! grep -q "3 runs: x(t_k), u(t_k)" "$tmp/series2.svg"; then
  echo "FAIL: safeset plot of an mpc result"; failures=$((failures + 1))
fi
expect 2 "--series draws one mpc result" plot "$tmp/r3.json" "$tmp/r3.json" --series --out "$tmp/o.json"
/usr/bin/python3 - "$tmp/r1.json" "$tmp/r2.json" <<'PY' || failures=$((failures + 1))
import json, sys
r1, r2 = (json.load(open(p)) for p in sys.argv[1:3])
assert r1["command"] == "mpc" and r1["violations"]["total"] == 0 and r2["violations"]["total"] == 0
assert len(r1["runs"]) == 6 and all(r["switch_step"] is not None for r in r1["runs"]), r1["runs"]
assert r2["design"]["loaded_from"].endswith("ctrl.json")
assert all(r["steps_by_source"]["deadline_missed"] == 3 for r in r2["runs"])
for key in ("step", "observer", "qp", "bookkeeping"):
    assert set(r1["time_s"][key]) == {"median", "p99", "max"}
PY

# 2. bad input
edit undetectable 's/    C: \[\[1, 0\]\]/    C: [[0, 0]]/'
expect 2 "not detectable" mpc "$tmp/undetectable.yaml" --out "$tmp/o.json" --controller-out "$tmp/c.json"
edit noise 's/noise: {lower: \[-0.01\], upper: \[0.01\]}/noise: {lower: [0.01], upper: [0.02]}/'
expect 2 "V_D must contain the origin" mpc "$tmp/noise.yaml" --out "$tmp/o.json"
edit error 's/initial_error: {lower: \[-0.05, -0.05\]/initial_error: {lower: [0.01, 0.01]/'
expect 2 "E(t_0) must contain the origin" mpc "$tmp/error.yaml" --out "$tmp/o.json"
edit unstable 's/  horizon: 6/  horizon: 6\n  observer: {L: [[0], [0]]}/'
expect 2 "not Schur" mpc "$tmp/unstable.yaml" --out "$tmp/o.json"
edit far 's/initial_state: \[-3, 1\]/initial_state: [-4.9, 4.9]/'
expect 3 "no feasible initial plan" mpc "$tmp/far.yaml" --out "$tmp/o.json" --controller-out "$tmp/c.json"
expect 2 "--deadline-ms must be > 0" mpc "$example" --deadline-ms 0 --out "$tmp/o.json"
expect 2 "--deadline-ms must be > 0" mpc "$example" --deadline-ms -5 --out "$tmp/o.json"
edit deadline 's/  horizon: 6/  horizon: 6\n  deadline_ms: 0/'
expect 2 "mpc.deadline_ms" mpc "$tmp/deadline.yaml" --out "$tmp/o.json"
edit other 's/  A: \[\[1, 1\],/  A: [[1, 1.1],/'
expect 2 "does not match the spec: A_D differs" mpc "$tmp/other.yaml" --controller "$tmp/ctrl.json" --out "$tmp/o.json"
edit horizon 's/  horizon: 6/  horizon: 7/'
expect 2 "does not match the spec: N = 6" mpc "$tmp/horizon.yaml" --controller "$tmp/ctrl.json" --out "$tmp/o.json"
expect 6 "missing.json" mpc "$example" --controller "$tmp/missing.json" --out "$tmp/o.json"
expect 2 "--dims" mpc "$example" --runs 1 --plot "$tmp/o.svg" --dims 1,3

if [[ $failures -ne 0 ]]; then
  echo "$failures failure(s)"
  exit 1
fi
echo "mpc CLI: all checks passed"
