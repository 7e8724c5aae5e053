#!/usr/bin/env bash
# `safeset synth` / `safeset simulate` on malformed specs, flags and result files: the documented
# exit code and one line "safeset: error: ..." on stderr naming the problem; never a signal,
# nothing on stdout, no output file. A controller that breaks its guarantee makes simulate exit 5.
# Usage (CTest): bash synth_errors.sh <path-to-safeset-binary> <source-dir>
set -uo pipefail
safeset="$1"
src="$2"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
failures=0

# expect <exit code> <substring of the message> <args...>
expect() {
  local code="$1" pattern="$2"
  shift 2
  rm -f "$tmp/o.json"
  "$safeset" "$@" > "$tmp/stdout" 2> "$tmp/stderr"
  local rc=$?
  local lines
  lines=$(wc -l < "$tmp/stderr")
  if [[ $rc -ne $code ]] || [[ $lines -ne 1 ]] || ! grep -qF -- "$pattern" "$tmp/stderr" \
     || ! grep -q '^safeset: error: ' "$tmp/stderr" || [[ -s "$tmp/stdout" ]] || [[ -e "$tmp/o.json" ]]; then
    echo "FAIL: safeset $* -> exit $rc (expected $code), stderr:"
    cat "$tmp/stderr"
    failures=$((failures + 1))
  fi
  if [[ $rc -ge 128 ]]; then
    echo "FAIL: safeset $* was killed by a signal (exit $rc)"
    failures=$((failures + 1))
  fi
}

spec() {  # spec <name> <text>: writes $tmp/<name>.yaml
  printf '%s\n' "$2" > "$tmp/$1.yaml"
}

# DT scalar plant x+ = 0.5 x + u + w, |w| <= 0.1, X = [-1, 1], U = [-0.5, 0.5].
plant='system: {time: discrete, A: [[0.5]], B: [[1]], E: [[1]]}
constraints: {state: {lower: [-1], upper: [1]}, input: {lower: [-0.5], upper: [0.5]}}
disturbance: {lower: [-0.1], upper: [0.1]}
feedback: {K: [[-0.25]]}'

spec unknown_method "$plant
synthesis: {method: alg9.9}"
expect 2 "synthesis.method: unknown method 'alg9.9'" synth "$tmp/unknown_method.yaml" --out "$tmp/o.json"

spec typo "$plant
synthesis: {method: alg3.1, epsilonn: 0.1}"
expect 2 "synthesis: unknown key 'epsilonn'" synth "$tmp/typo.yaml" --out "$tmp/o.json"

spec foreign_key "$plant
synthesis: {method: cop3.15, steps: 3}"
expect 2 "synthesis: unknown key 'steps'" synth "$tmp/foreign_key.yaml" --out "$tmp/o.json"

spec nested_typo "$plant
synthesis: {method: alg3.3, small: {method: alg3.1, epsilon: 0.01, order: 2}}"
expect 2 "synthesis.small: unknown key 'order'" synth "$tmp/nested_typo.yaml" --out "$tmp/o.json"

spec nosection "$plant"
expect 2 "synthesis: missing required section" synth "$tmp/nosection.yaml" --out "$tmp/o.json"

spec nogen "$plant
synthesis: {method: cop3.20, steps: 3}"
expect 2 "missing required field 'generators'" synth "$tmp/nogen.yaml" --out "$tmp/o.json"

spec badgen "$plant
synthesis: {method: cop3.23, generators: {rule: half_circle, count: 4}}"
expect 2 "synthesis.generators.rule: half_circle needs n_x = 2" synth "$tmp/badgen.yaml" --out "$tmp/o.json"

spec badsteps "$plant
synthesis: {method: cop3.23, steps: -2, generators: {rule: identity}}"
expect 2 "synthesis.steps: must be between 1 and" synth "$tmp/badsteps.yaml" --out "$tmp/o.json"

spec noinput 'system: {time: discrete, A: [[0.5]], B: [[1]], E: [[1]]}
constraints: {state: {lower: [-1], upper: [1]}}
disturbance: {lower: [-0.1], upper: [0.1]}
feedback: {K: [[-0.25]]}
synthesis: {method: alg3.1}'
expect 2 "constraints.input: missing required field" synth "$tmp/noinput.yaml" --out "$tmp/o.json"

spec nofeedback 'system: {time: discrete, A: [[0.5]], B: [[1]], E: [[1]]}
constraints: {state: {lower: [-1], upper: [1]}, input: {lower: [-0.5], upper: [0.5]}}
disturbance: {lower: [-0.1], upper: [0.1]}
synthesis: {method: alg3.1}'
expect 2 "feedback: missing required section (synthesis: method alg3.1 needs the gain K" synth "$tmp/nofeedback.yaml" --out "$tmp/o.json"

spec missing_terminal_file "$plant
synthesis: {method: cop3.22, generators: {rule: identity}, terminal: {file: nowhere.json}}"
expect 6 "nowhere.json: cannot open file" synth "$tmp/missing_terminal_file.yaml" --out "$tmp/o.json" -q

# (3.23) cannot hold a set returning into itself when W~ alone does not fit into X: infeasible.
spec infeasible 'system: {time: discrete, A: [[1]], B: [[1]], E: [[1]]}
constraints: {state: {lower: [-0.05], upper: [0.05]}, input: {lower: [-1], upper: [1]}}
disturbance: {lower: [-0.1], upper: [0.1]}
feedback: {K: [[-1]]}
synthesis: {method: cop3.23, controller: disturbance_feedback, generators: [[1]]}'
expect 3 "program infeasible" synth "$tmp/infeasible.yaml" --out "$tmp/o.json" -q

expect 2 "--out is required" synth "$tmp/typo.yaml"
expect 6 "cannot open file" synth "$tmp/none.yaml" --out "$tmp/o.json"

# simulate: flags, result files.
spec good "$plant
synthesis: {method: alg3.1}"
/usr/bin/python3 - "$tmp/result.json" "$tmp/wrong_k.json" "$tmp/other_system.json" <<'PY'
import json, sys
# S = [-1, 1] with u = K x: certified by hand for K = -0.25 (x+ = 0.25 x + w); K = 0.7 leaves X.
def result(K, a=0.5):
    return {"command": "synth", "method": "alg3.1",
            "system": {"time": "discrete", "dt": 1.0, "A_D": [[a]], "B_D": [[1.0]]},
            "safe_set": {"center": [0.0], "generators": [[1.0]]},
            "controller": {"type": "state_feedback", "K": [[K]], "correction": [], "after": "state_feedback"},
            "disturbance_set_dt": {"center": [0.0, 0.0], "generators": [[0.1, 0.0]]},
            "return_step": 1}
json.dump(result(-0.25), open(sys.argv[1], "w"))
json.dump(result(0.7), open(sys.argv[2], "w"))
json.dump(result(-0.25, 0.6), open(sys.argv[3], "w"))
PY
expect 2 "--runs is required" simulate "$tmp/good.yaml" "$tmp/result.json" --steps 5
expect 2 "--steps" simulate "$tmp/good.yaml" "$tmp/result.json" --runs 5 --steps 0
expect 6 "cannot open file" simulate "$tmp/good.yaml" "$tmp/nothing.json" --runs 5 --steps 5
expect 2 "computed for another system" simulate "$tmp/good.yaml" "$tmp/other_system.json" --runs 5 --steps 5
printf '{"command": "reach"}\n' > "$tmp/reach.json"
expect 2 "not a synth result" simulate "$tmp/good.yaml" "$tmp/reach.json" --runs 5 --steps 5
printf '{"command": "synth", "system": {"time": "discrete", "dt": 1, "A_D": [[0.5]], "B_D": [[1]]}, "method": "alg3.1"}\n' \
  > "$tmp/truncated.json"
expect 2 "safe_set: missing field" simulate "$tmp/good.yaml" "$tmp/truncated.json" --runs 5 --steps 5

# A controller that violates its guarantee: summary on stdout, one error line, exit 5.
"$safeset" simulate "$tmp/good.yaml" "$tmp/wrong_k.json" --runs 6 --steps 10 > "$tmp/stdout" 2> "$tmp/stderr"
rc=$?
if [[ $rc -ne 5 ]] || ! grep -q '^violations: [1-9][0-9]* (state [0-9]*, input [0-9]*, controller 0) in 6 runs x 10 steps$' "$tmp/stdout" \
   || [[ $(wc -l < "$tmp/stderr") -ne 1 ]] || ! grep -q '^safeset: error: .*runs violate the guarantee' "$tmp/stderr"; then
  echo "FAIL: simulate with a wrong K -> exit $rc, stdout/stderr:"
  cat "$tmp/stdout" "$tmp/stderr"
  failures=$((failures + 1))
fi
# The certified one: exit 0, summary only.
"$safeset" simulate "$tmp/good.yaml" "$tmp/result.json" --runs 6 --steps 10 > "$tmp/stdout" 2> "$tmp/stderr"
rc=$?
if [[ $rc -ne 0 ]] || [[ "$(cat "$tmp/stdout")" != "violations: 0 (state 0, input 0, controller 0) in 6 runs x 10 steps" ]] \
   || [[ -s "$tmp/stderr" ]]; then
  echo "FAIL: simulate with the certified K -> exit $rc, stdout/stderr:"
  cat "$tmp/stdout" "$tmp/stderr"
  failures=$((failures + 1))
fi

# A CT result records its Taylor order: simulate takes it (no --taylor-order needed) and rejects
# another explicit one.
spec ct 'system: {time: continuous, A: [[0, 1], [-1, -1]], B: [[0], [1]], dt: 0.1}
constraints: {state: {lower: [-1, -1], upper: [1, 1]}, input: {lower: [-1], upper: [1]}}
disturbance: {lower: [-0.05, -0.05], upper: [0.05, 0.05]}
feedback: {lqr: {Q: [[1, 0], [0, 1]], R: [[1]]}}
synthesis: {method: alg3.1}'
if ! "$safeset" synth "$tmp/ct.yaml" --out "$tmp/ct.json" --taylor-order 3 --quiet \
   || ! "$safeset" simulate "$tmp/ct.yaml" "$tmp/ct.json" --runs 4 --steps 10 > /dev/null 2>&1; then
  echo "FAIL: simulate of a --taylor-order 3 result without the option"
  failures=$((failures + 1))
fi
expect 2 "--taylor-order: the result was computed with Taylor order 3, not 4" \
  simulate "$tmp/ct.yaml" "$tmp/ct.json" --runs 4 --steps 10 --taylor-order 4

"$safeset" synth --help > /dev/null || { echo "FAIL: synth --help"; failures=$((failures + 1)); }
"$safeset" simulate --help > /dev/null || { echo "FAIL: simulate --help"; failures=$((failures + 1)); }

if [[ $failures -ne 0 ]]; then
  echo "synth_errors: $failures failure(s)"
  exit 1
fi
echo "synth_errors: ok"
