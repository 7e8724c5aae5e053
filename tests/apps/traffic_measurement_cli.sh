#!/usr/bin/env bash
# `safeset traffic` on recorded data and with measurement errors: the recorded-data default
# bounds in the result, the broad-phase counts, --no-broad-phase giving the same verdicts,
# explicit and per-participant bounds, the warning when the bounds alone make the plan unsafe
# from the start, and the errors for invalid bounds.
# Usage (CTest): bash traffic_measurement_cli.sh <path-to-safeset-binary> <source-dir>
set -uo pipefail
safeset="$1"
src="$2"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
failures=0
py=/usr/bin/python3
fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}
run() {  # run <expected exit code> <args...>
  local code="$1"
  shift
  "$safeset" "$@" > "$tmp/stdout" 2> "$tmp/stderr"
  local rc=$?
  if [[ $rc -ne $code ]]; then
    fail "safeset $* -> exit $rc (expected $code): $(cat "$tmp/stderr")"
  fi
  return 0
}

us101="$src/data/commonroad/2018b/USA_US101-3_3_T-1.xml"
muc="$src/data/commonroad/2018b/DEU_Muc-3_1_T-1.xml"

# Recorded data: the default bounds apply and are reported; broad phase on and off agree.
run 0 traffic "$us101" --steps 4 --algorithm both --out "$tmp/on.json"
grep -q "measurement error (recorded-data default)" "$tmp/stderr" || fail "no measurement-error line: $(cat "$tmp/stderr")"
run 0 traffic "$us101" --steps 4 --algorithm both --no-broad-phase --out "$tmp/off.json" -q
$py - "$tmp/on.json" "$tmp/off.json" <<'EOF' || fail "broad phase: wrong content"
import json, sys
on, off = (json.load(open(p)) for p in sys.argv[1:3])
e = on["options"]["measurement_error"]
assert e["source"] == "recorded-data default" and e["position"] == 0.2 and e["heading"] == 0.05 and e["speed"] == 0.5, e
assert on["options"]["broad_phase"] is True and off["options"]["broad_phase"] is False
for a in ("traditional", "anytime"):
    for s_on, s_off in zip(on[a]["steps"], off[a]["steps"]):
        assert s_on["verdict"] == s_off["verdict"], (a, s_on["k"])
        assert s_on["first_colliding_interval"] == s_off["first_colliding_interval"]
        assert s_off["discarded_participants"] == 0
        assert s_on["discarded_participants"] == sum(p["discarded"] for p in s_on["participants"])
    assert on[a]["totals"]["discarded_participant_steps"] > 0, a
EOF

# Exact scenario: no error unless asked; explicit and per-participant bounds are recorded.
run 0 traffic "$muc" --steps 2 --ego-speed 10 --out "$tmp/exact.json" --measurement-error 0.1,0.01,0.2 \
  --participant-error 2:0.3,0.02,0.5
$py - "$tmp/exact.json" <<'EOF' || fail "explicit bounds: wrong content"
import json, sys
e = json.load(open(sys.argv[1]))["options"]["measurement_error"]
assert e["source"] == "option" and e["position"] == 0.1, e
assert e["participants"]["2"] == {"position": 0.3, "heading": 0.02, "speed": 0.5}, e
EOF
# Bounds so large that the plan is unsafe from the start: said so.
run 0 traffic "$muc" --steps 1 --ego-speed 10 --out "$tmp/huge.json" --measurement-error 40,0,0
grep -q "unsafe from k = 0" "$tmp/stderr" || fail "no unsafe-from-start warning: $(cat "$tmp/stderr")"

# Bad bounds: exit 2, one line naming the option.
for bad in -0.1,0,0 nan,0,0 0,4,0 0,0,inf 1,2 a,b,c; do
  run 2 traffic "$muc" --steps 1 --out "$tmp/bad.json" --measurement-error "$bad"
  grep -q "error: --measurement-error" "$tmp/stderr" || fail "--measurement-error $bad: $(cat "$tmp/stderr")"
  [[ -e "$tmp/bad.json" ]] && fail "--measurement-error $bad left a result file"
done
run 2 traffic "$muc" --steps 1 --out "$tmp/bad.json" --participant-error 2-0.1,0,0
grep -q "error: --participant-error" "$tmp/stderr" || fail "--participant-error: $(cat "$tmp/stderr")"

if [[ $failures -ne 0 ]]; then
  echo "$failures failure(s)"
  exit 1
fi
echo "traffic measurement-error CLI: ok"
