#!/usr/bin/env bash
# Malformed specs and arguments: the documented exit code and one line "safeset: error: ..."
# on stderr naming the problem; never a signal or crash (exit code < 128), nothing on stdout.
# Usage (CTest): bash reach_errors.sh <path-to-safeset-binary> <source-dir>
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
  "$safeset" "$@" > "$tmp/stdout" 2> "$tmp/stderr"
  local rc=$?
  local lines
  lines=$(wc -l < "$tmp/stderr")
  if [[ $rc -ne $code ]] || [[ $lines -ne 1 ]] || ! grep -qF -- "$pattern" "$tmp/stderr" \
     || ! grep -q '^safeset: error: ' "$tmp/stderr" || [[ -s "$tmp/stdout" ]]; then
    echo "FAIL: safeset $* -> exit $rc (expected $code), stderr:"
    cat "$tmp/stderr"
    failures=$((failures + 1))
  fi
  if [[ $rc -ge 128 ]]; then
    echo "FAIL: safeset $* was killed by a signal (exit $rc)"
    failures=$((failures + 1))
  fi
}

good="$src/examples/double_integrator_ct.yaml"
base_system='system: {time: continuous, A: [[0, 1], [0, 0]], B: [[0], [1]], dt: 0.1}'
rest='disturbance: {lower: [-0.1, -0.1], upper: [0.1, 0.1]}
feedback: {lqr: {Q: [[1, 0], [0, 1]], R: [[1]]}}
initial_set: {lower: [-0.2, -0.2], upper: [0.2, 0.2]}'

spec() {  # spec <name> <text>: writes $tmp/<name>.yaml
  printf '%s\n' "$2" > "$tmp/$1.yaml"
}

spec row "system: {time: continuous, A: [[0, 1], [0, 0, 1]], B: [[0], [1]], dt: 0.1}
$rest"
expect 2 "system.A: row 2 has 3 entries, expected 2" reach "$tmp/row.yaml" --out "$tmp/o.json"

spec nan "system: {time: continuous, A: [[0, 1], [0, .nan]], B: [[0], [1]], dt: 0.1}
$rest"
expect 2 "system.A: entry (2, 2) is not finite" reach "$tmp/nan.yaml" --out "$tmp/o.json"

spec nodt "system: {time: continuous, A: [[0, 1], [0, 0]], B: [[0], [1]]}
$rest"
expect 2 "system: missing required field 'dt'" reach "$tmp/nodt.yaml" --out "$tmp/o.json"

spec typo "$base_system
$rest
initial_sets: {lower: [0], upper: [0]}"
expect 2 "unknown key 'initial_sets'" reach "$tmp/typo.yaml" --out "$tmp/o.json"

spec wlen "$base_system
disturbance: {lower: [-0.1, -0.1, -0.1], upper: [0.1, 0.1]}
feedback: {K: [[-1, -1]]}
initial_set: {lower: [-0.2, -0.2], upper: [0.2, 0.2]}"
expect 2 "disturbance.lower: expected 2 numbers, got 3" reach "$tmp/wlen.yaml" --out "$tmp/o.json"

spec noinit "$base_system
disturbance: {lower: [-0.1, -0.1], upper: [0.1, 0.1]}
feedback: {K: [[-1, -1]]}"
expect 2 "initial_set: missing required field" reach "$tmp/noinit.yaml" --out "$tmp/o.json"

spec syntax "$base_system
disturbance: {lower: [-0.1, -0.1], upper: [0.1, 0.1]
feedback: {K: [[-1, -1]]}"
expect 2 "YAML syntax error at line" reach "$tmp/syntax.yaml" --out "$tmp/o.json"

spec notstab "system: {time: discrete, A: [[0.5, 0], [0, 2]], B: [[1], [0]]}
disturbance: {lower: [-0.1, -0.1], upper: [0.1, 0.1]}
feedback: {lqr: {Q: [[1, 0], [0, 1]], R: [[1]]}}
initial_set: {lower: [-0.1, -0.1], upper: [0.1, 0.1]}"
expect 2 "not stabilizable" reach "$tmp/notstab.yaml" --out "$tmp/o.json"

printf '\x00\x01\xff\xfe garbage' > "$tmp/binary.yaml"
expect 2 "binary.yaml" reach "$tmp/binary.yaml" --out "$tmp/o.json"
: > "$tmp/empty.yaml"
expect 2 "the spec is empty" reach "$tmp/empty.yaml" --out "$tmp/o.json"

# Files.
expect 6 "cannot open file for reading" reach "$tmp/does-not-exist.yaml" --out "$tmp/o.json"
expect 6 "is a directory" reach "$tmp" --out "$tmp/o.json"
touch "$tmp/blocker"
expect 6 "cannot create directory" reach "$good" --out "$tmp/blocker/sub/o.json"

# Command line.
expect 2 "--out is required" reach "$good"
expect 2 "SPEC is required" reach --out "$tmp/o.json"
expect 2 "--steps" reach "$good" --out "$tmp/o.json" --steps 0
expect 2 "--steps" reach "$good" --out "$tmp/o.json" --steps -3
expect 2 "--steps" reach "$good" --out "$tmp/o.json" --steps 99999999999999999999
expect 2 "--steps" reach "$good" --out "$tmp/o.json" --steps many
expect 2 "steps would store about" reach "$good" --out "$tmp/o.json" --steps 5000
expect 2 "steps would store about" reach "$src/examples/msd_chain_2.yaml" --out "$tmp/o.json" --steps 1000
expect 2 "--taylor-order" reach "$good" --out "$tmp/o.json" --taylor-order 99
expect 2 "--quiet" reach "$good" --out "$tmp/o.json" --quiet --verbose
expect 2 "subcommand" 
expect 2 "unknown command 'frobnicate'" frobnicate
expect 2 "--bogus" reach "$good" --out "$tmp/o.json" --bogus

if [[ -e "$tmp/o.json" ]]; then
  echo "FAIL: a failed run left $tmp/o.json behind"
  failures=$((failures + 1))
fi
if [[ $failures -ne 0 ]]; then
  echo "reach_errors: $failures failure(s)"
  exit 1
fi
echo "reach_errors: ok"
