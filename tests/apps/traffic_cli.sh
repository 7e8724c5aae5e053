#!/usr/bin/env bash
# `safeset traffic` end to end on the dissertation's two CommonRoad scenarios (Section 6.5):
# exit codes, the result file, verdict agreement of Alg. 6.1 and 6.2, the SVG figure (--plot, and
# `safeset plot` of a result written with --figure-data all: the same figure), a CSV
# trajectory round trip, and the documented errors for a malformed XML file and a bad CSV.
# Usage (CTest): bash traffic_cli.sh <path-to-safeset-binary> <source-dir>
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

muc="$src/data/commonroad/2018b/DEU_Muc-3_1_T-1.xml"
a9="$src/data/commonroad/2018b/DEU_A9-2_1_T-1.xml"

# Intersection: 3 cars, left turn, N = 17; both algorithms, figure of step 1 (Fig. 6.8).
run 0 traffic "$muc" --steps 5 --horizon 17 --algorithm both --out "$tmp/muc.json" --plot "$tmp/muc.svg" --plot-step 1 \
  --write-trajectory "$tmp/muc.csv"
# Highway: 2 cars, lane change to the right, 13 steps, M2 and M3 for both algorithms.
run 0 traffic "$a9" --steps 13 --algorithm both --models M2,M3 --out "$tmp/a9.json" --plot "$tmp/a9.svg" -q
[[ -s "$tmp/stderr" ]] && fail "--quiet printed: $(cat "$tmp/stderr")"

for f in muc a9; do
  [[ -s "$tmp/$f.svg" ]] && grep -q "<svg" "$tmp/$f.svg" || fail "$f.svg is not an SVG file"
  $py - "$tmp/$f.json" <<'EOF' || fail "$f.json: wrong content"
import json, sys
j = json.load(open(sys.argv[1]))
assert j["command"] == "traffic"
for a in ("traditional", "anytime"):
    steps = j[a]["steps"]
    assert len(steps) == j["options"]["steps"], a
    for s in steps:
        assert s["verdict"] in ("safe", "unsafe")
        assert (s["first_colliding_interval"] is None) == (s["verdict"] == "safe")
        for p in s["participants"]:
            assert len(p["models_used"]) == j["options"]["horizon"]
c = j["comparison"]
assert c["verdicts_agree"] is True, c
assert c["compared_steps"] == j["options"]["steps"], c
assert c["speedup"]["overall"] is not None
EOF
done

# The planned trajectory written as CSV and read back: the same verdicts.
run 0 traffic "$muc" --steps 5 --algorithm both --trajectory "$tmp/muc.csv" --out "$tmp/muc_csv.json" -q
$py - "$tmp/muc.json" "$tmp/muc_csv.json" <<'EOF' || fail "CSV round trip changed verdicts"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
for alg in ("traditional", "anytime"):
    assert [s["verdict"] for s in a[alg]["steps"]] == [s["verdict"] for s in b[alg]["steps"]]
assert b["trajectory"]["source"].endswith("muc.csv")
EOF

# Deadline 0: Alg. 6.2 stops at once, every step is unsafe (backup), exit 0.
run 0 traffic "$a9" --steps 3 --deadline-ms 0 --out "$tmp/d0.json" -q
$py -c "
import json
j = json.load(open('$tmp/d0.json'))
assert all(s['verdict'] == 'unsafe' for s in j['anytime']['steps'])
" || fail "deadline 0 did not give unsafe verdicts"

# `--figure-data all`: the result file holds what the figure needs, and `safeset plot` draws the
# same figure from it as `--plot` does (default --figure-data none: no figure fields).
run 0 traffic "$muc" --steps 3 --algorithm both --figure-data all --out "$tmp/fig.json" --plot "$tmp/fig_traffic.svg" \
  --plot-step 1 -q
run 0 plot "$tmp/fig.json" --step 1 --out "$tmp/fig_plot.svg"
grep -q "scenario DEU_Muc-3_1_T-1" "$tmp/stderr" || fail "plot did not read the scenario: $(cat "$tmp/stderr")"
cmp -s "$tmp/fig_traffic.svg" "$tmp/fig_plot.svg" || fail "safeset plot of the traffic result differs from traffic --plot"
[[ $(grep -c "<polygon" "$tmp/fig_plot.svg") -gt 40 ]] || fail "fig_plot.svg: too few polygons"
grep -q "DEU_Muc-3_1_T-1, k = 1" "$tmp/fig_plot.svg" || fail "fig_plot.svg: no title of step 1"
run 0 plot "$tmp/fig.json" --out "$tmp/fig0.svg" -q
grep -q "DEU_Muc-3_1_T-1, k = 0" "$tmp/fig0.svg" || fail "plot: the default step is not 0"
$py - "$tmp/fig.json" "$tmp/muc.json" "$tmp/moved.json" <<'PY' || fail "figure fields wrong"
import json, sys
j, default = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
assert j["options"]["figure_data"] == "all" and default["options"]["figure_data"] == "none"
for a in ("traditional", "anytime"):
    for s in j[a]["steps"]:
        assert len(s["ego_occupancy"]) == j["options"]["horizon"] and len(s["ego_body"]) == 4
        assert s["obstacle_bodies"] and all(len(b["parts"]) > 0 for b in s["obstacle_bodies"])
        for p in s["participants"]:  # discarded by the broad phase: no sets
            assert len(p["occupancy"]) == (0 if p["discarded"] else j["options"]["horizon"])
            assert all(isinstance(o["whole_plane"], bool) for o in p["occupancy"])
    for s in default[a]["steps"]:
        assert not {"ego_occupancy", "ego_body", "obstacle_bodies"} & s.keys()
        assert all("occupancy" not in p for p in s["participants"])
j["scenario"]["path"] = "elsewhere/muc.xml"
json.dump(j, open(sys.argv[3], "w"))
PY
# The scenario cannot be found: a note, the figure without the lanelets.
run 0 plot "$tmp/moved.json" --step 1 --out "$tmp/moved.svg"
grep -q "note: .*elsewhere/muc.xml' was not found: the lanelets are not drawn" "$tmp/stderr" ||
  fail "no note for a missing scenario: $(cat "$tmp/stderr")"
[[ $(grep -c "<polygon" "$tmp/moved.svg") -lt $(grep -c "<polygon" "$tmp/fig_plot.svg") ]] || fail "moved.svg has the lanelets"

# Errors: one line on stderr, the documented exit code.
expect_error() {  # expect_error <code> <substring> <args...>
  local code="$1" pattern="$2"
  shift 2
  "$safeset" "$@" > "$tmp/stdout" 2> "$tmp/stderr"
  local rc=$?
  if [[ $rc -ne $code ]] || [[ $(wc -l < "$tmp/stderr") -ne 1 ]] || ! grep -qF -- "$pattern" "$tmp/stderr"; then
    fail "safeset $* -> exit $rc (expected $code, '$pattern'): $(cat "$tmp/stderr")"
  fi
}
printf '<?xml version="1.0"?>\n<commonRoad benchmarkID="X" commonRoadVersion="2018b" timeStepSize="0.1">\n<lanelet id="1">\n' \
  > "$tmp/broken.xml"
expect_error 2 "broken.xml" traffic "$tmp/broken.xml" --out "$tmp/o.json"
printf 't,x,y,theta\n0,0,0,0\n0.1,1,abc,0\n' > "$tmp/bad.csv"
expect_error 2 "bad.csv:3: column 3 (y): 'abc' is not a number" traffic "$muc" --trajectory "$tmp/bad.csv" --out "$tmp/o.json"
printf 't,x,y,theta\n0,0,0,0\n0.1,1,0,0\n' > "$tmp/short.csv"
expect_error 2 "the trajectory covers" traffic "$muc" --trajectory "$tmp/short.csv" --out "$tmp/o.json"
expect_error 6 "nonexistent" traffic "$src/nonexistent.xml" --out "$tmp/o.json"
expect_error 2 "--models" traffic "$muc" --models M1,M7 --out "$tmp/o.json"
expect_error 2 "--algorithm" traffic "$muc" --algorithm fastest --out "$tmp/o.json"
expect_error 2 "--figure-data" traffic "$muc" --figure-data some --out "$tmp/o.json"
expect_error 2 "--step: 3 is not a verified step of $tmp/fig.json (k = 0..2)" plot "$tmp/fig.json" --step 3 --out "$tmp/o.svg"
expect_error 2 "anytime.steps[0].participants[0].occupancy: missing (no figure data: the result was written with --figure-data none)" \
  plot "$tmp/muc.json" --out "$tmp/o.svg"
expect_error 2 "is a traffic result: it is drawn alone" plot "$tmp/fig.json" "$tmp/fig.json" --out "$tmp/o.svg"
[[ -e "$tmp/o.svg" ]] && fail "a failed plot left o.svg"

if [[ $failures -ne 0 ]]; then
  echo "$failures failure(s)"
  exit 1
fi
echo "traffic CLI: all checks passed"
