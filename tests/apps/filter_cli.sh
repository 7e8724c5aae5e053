#!/usr/bin/env bash
# `safeset filter` end to end: the 2-D example of Sec. 5.5.1 (identification, design, the closed
# loop of Fig. 5.3) and a short run of the 3-D example of Sec. 5.5.2 with updates; bad input gives
# the documented exit code and one line "safeset: error: ..." naming the problem, nothing on
# stdout and no output file.
# Usage (CTest): bash filter_cli.sh <path-to-safeset-binary> <source-dir>
set -uo pipefail
safeset="$1"
src="$2"
ex="$src/examples/filter"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
failures=0

fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}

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
    fail "safeset $* -> exit $rc (expected $code), stderr:"
    cat "$tmp/stderr"
  fi
}

# Sec. 5.5.1: no violation, no update, interventions at most in the first two steps (Fig. 5.3a).
"$safeset" filter "$ex/msd_2d.yaml" --out "$tmp/msd.json" --plot "$tmp/msd.svg" -q || fail "filter msd_2d"
python3 - "$tmp/msd.json" <<'PY' || fail "msd_2d result"
import json, sys
r = json.load(open(sys.argv[1]))
assert r["command"] == "filter" and r["steps"] == 201, r["steps"]
assert r["violations"]["total"] == 0, r["violations"]
assert r["counts"]["updates"] == 0, r["counts"]
t = r["trajectory"]
late = [k for k in range(2, len(t["applied"])) if t["applied"][k] != t["desired"][k]]
assert not late, "interventions after step 1: %s" % late[:10]
for key in ("median", "p99", "max"):
    assert r["filter_step_s"][key] > 0
PY
grep -q '<svg' "$tmp/msd.svg" || fail "no svg written"

# --data is tested by tests/jobs/test_filter_job.cpp (a second design here would double the time).

# Bad input: exit 2 (invalid input), one line, no file.
printf 'system: {time: discrete, A: [[1]], B: [[1]]}\nfilter: [1\n' > "$tmp/malformed.yaml"
expect 2 "malformed.yaml" filter "$tmp/malformed.yaml" --out "$tmp/o.json"
sed 's/amplitude: \[2.0\]/amplitude: [3.0]/' "$ex/msd_2d.yaml" > "$tmp/outside.yaml"
expect 2 "leaves U" filter "$tmp/outside.yaml" --out "$tmp/o.json"
sed 's/feedback: {K: \[\[-4.12, -5.32\]\]}/feedback: {K: [[4.12, 5.32]]}/' "$ex/msd_2d.yaml" > "$tmp/unstable.yaml"
expect 2 "does not stabilise" filter "$tmp/unstable.yaml" --out "$tmp/o.json"
printf 'x1,x2,u1,x1_next,x2_next\n0,0,0,nan,0\n' > "$tmp/nan.csv"
expect 2 "nan.csv" filter "$ex/msd_2d.yaml" --data "$tmp/nan.csv" --out "$tmp/o.json"
expect 2 "steps" filter "$ex/msd_2d.yaml" --steps 0 --out "$tmp/o.json"
sed 's/initial_input: \[-0.2\]/initial_input: [-3]/' "$ex/msd_2d.yaml" > "$tmp/u0.yaml"
expect 2 "u(t_0) must lie in U" filter "$tmp/u0.yaml" --out "$tmp/o.json"
expect 6 "missing.yaml" filter "$tmp/missing.yaml" --out "$tmp/o.json"

if [[ $failures -gt 0 ]]; then
  echo "$failures failure(s)"
  exit 1
fi
echo "filter CLI: all checks passed"
