#!/usr/bin/env bash
# `safeset identify` end to end: the examples of Sec. 5.5 give specs that `synth` accepts as they
# are; malformed data give the documented exit code and one line "safeset: error: ..." naming
# the problem, nothing on stdout and no output file.
# Usage (CTest): bash identify_cli.sh <path-to-safeset-binary> <source-dir>
set -uo pipefail
safeset="$1"
src="$2"
ex="$src/examples/identification"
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
  rm -f "$tmp/o.yaml"
  "$safeset" "$@" > "$tmp/stdout" 2> "$tmp/stderr"
  local rc=$?
  local lines
  lines=$(wc -l < "$tmp/stderr")
  if [[ $rc -ne $code ]] || [[ $lines -ne 1 ]] || ! grep -qF -- "$pattern" "$tmp/stderr" \
     || ! grep -q '^safeset: error: ' "$tmp/stderr" || [[ -s "$tmp/stdout" ]] || [[ -e "$tmp/o.yaml" ]]; then
    fail "safeset $* -> exit $rc (expected $code), stderr:"
    cat "$tmp/stderr"
  fi
}

# Every method on the noisy 2-D data; the written spec parses (reach needs no synthesis section).
for method in box parallelotope lls; do
  "$safeset" identify "$ex/msd_2d_noisy.csv" --method $method --out "$tmp/$method.yaml" -q \
    || fail "identify --method $method"
done
head -101 "$ex/msd_2d_noisy.csv" > "$tmp/msd_100.csv"  # (5.7) is the slow program: 100 samples
"$safeset" identify "$tmp/msd_100.csv" --method zonotope --generators half_circle:10 \
  --template "$ex/msd_2d_template.yaml" --out "$tmp/zonotope.yaml" 2> "$tmp/stderr" || fail "identify zonotope"
grep -q "s_X" "$tmp/stderr" || fail "zonotope with a template reports s_X"
grep -q "^disturbance:" "$tmp/box.yaml" || fail "box.yaml has no disturbance"
"$safeset" identify "$ex/unstable_3d.csv" --out - -q | grep -q "time: discrete" || fail "identify --out -"

# The identified 2-D model with an Alg. 3.1 template goes to synth as it is.
cat > "$tmp/alg31.yaml" <<'YAML'
constraints:
  state: {lower: [-1, -0.4], upper: [1, 1]}
  input: {lower: [-2.5], upper: [2.5]}
feedback: {K: [[-4.12, -5.32]]}
synthesis: {method: alg3.1, epsilon: 0.01}
YAML
"$safeset" identify "$ex/msd_2d.csv" --template "$tmp/alg31.yaml" --dt 0.1 --out "$tmp/msd.yaml" -q \
  || fail "identify msd_2d"
"$safeset" synth "$tmp/msd.yaml" --out "$tmp/msd.json" -q || fail "synth on the identified spec"
[[ -s "$tmp/msd.json" ]] || fail "no synth result"

# ... and with an initial set in the template, to reach.
cat > "$tmp/reach_template.yaml" <<'YAML'
constraints: {state: {lower: [-1, -1, -1], upper: [1, 1, 1]}, input: {lower: [-1, -1], upper: [1, 1]}}
feedback: {K: [[-2.45, -1.29, -2.40], [-0.61, -0.03, -2.18]]}
initial_set: {lower: [-0.1, -0.1, -0.1], upper: [0.1, 0.1, 0.1]}
YAML
"$safeset" identify "$ex/unstable_3d.csv" --template "$tmp/reach_template.yaml" --dt 0.1 --out "$tmp/u3.yaml" -q \
  || fail "identify unstable_3d"
"$safeset" reach "$tmp/u3.yaml" --steps 5 --out "$tmp/u3.json" -q || fail "reach on the identified spec"

# Bad data and options.
printf 'x1,u1,x1_next\n1,2,3\n4,5\n' > "$tmp/ragged.csv"
expect 2 "ragged.csv: line 3: has 2 fields, the header has 3" identify "$tmp/ragged.csv" --out "$tmp/o.yaml"
printf 'x1,u1,x1_next\n1,nan,3\n' > "$tmp/nan.csv"
expect 2 "'nan' is not a finite number" identify "$tmp/nan.csv" --out "$tmp/o.yaml"
printf 'x1,v1,x1_next\n1,2,3\n' > "$tmp/names.csv"
expect 2 "'v1' is not a column name" identify "$tmp/names.csv" --out "$tmp/o.yaml"
head -4 "$ex/msd_2d_noisy.csv" > "$tmp/few.csv"
expect 2 "too few samples: N = 3" identify "$tmp/few.csv" --out "$tmp/o.yaml"
{ echo "x1,u1,x1_next"; for i in 1 2 3 4 5 6; do echo "$i,1,$((2 * i))"; done; } > "$tmp/rank.csv"
expect 2 "rank-deficient" identify "$tmp/rank.csv" --out "$tmp/o.yaml"
expect 6 "cannot open" identify "$tmp/missing.csv" --out "$tmp/o.yaml"
expect 3 "no bounded optimum" identify "$ex/msd_2d.csv" --method parallelotope --out "$tmp/o.yaml"
expect 2 "unknown identification method 'boxx'" identify "$ex/msd_2d.csv" --method boxx --out "$tmp/o.yaml"
expect 2 "needs --generators" identify "$ex/msd_2d.csv" --method zonotope --out "$tmp/o.yaml"
expect 2 "unknown rule" identify "$ex/msd_2d.csv" --method zonotope --generators circle:3 --out "$tmp/o.yaml"
expect 2 "only by --method zonotope" identify "$ex/msd_2d.csv" --generators identity --out "$tmp/o.yaml"
printf 'system: {time: discrete}\n' > "$tmp/bad_template.yaml"
expect 2 "bad_template.yaml: system: is written by identify" identify "$ex/msd_2d.csv" \
  --template "$tmp/bad_template.yaml" --out "$tmp/o.yaml"
expect 2 "--dt" identify "$ex/msd_2d.csv" --dt -1 --out "$tmp/o.yaml"

if [[ $failures -ne 0 ]]; then
  echo "$failures failure(s)"
  exit 1
fi
echo "identify CLI: all checks passed"
