#!/usr/bin/env bash
# Acceptance sweep of issue 3: for every example spec given (default: all of examples/), run
# `safeset synth` and then `safeset simulate --runs 1000 --steps 300` on its result, and print
# one line per example: synth time, certificate min margin, simulate time and the violation
# summary. Specs with an `mpc:` section instead run `safeset mpc --runs R` (their own run length),
# twice: as is, and with forced QP overruns on steps 1,2,3,5,8,13,21,34 (the fallback paths);
# specs with a `filter:` section `safeset filter --seed 1` (the spec's filter.steps);
# specs with none of these sections, or without a system (templates), are skipped. Usage: scripts/sweep.sh [--runs R] [--steps T] [--timeout S] [SPEC.yaml ...]
# Expects a release build (cmake --preset release && cmake --build --preset release).
set -uo pipefail
cd "$(dirname "$0")/.."
runs=1000 steps=300 limit=3600
while [[ $# -gt 0 && $1 == --* ]]; do
  case $1 in
    --runs) runs=$2; shift 2 ;;
    --steps) steps=$2; shift 2 ;;
    --timeout) limit=$2; shift 2 ;;
    *) echo "sweep: unknown option $1" >&2; exit 2 ;;
  esac
done
specs=("$@")
[[ ${#specs[@]} -eq 0 ]] && mapfile -t specs < <(find examples -mindepth 2 -name '*.yaml' | sort)
cli=./build/release/safeset
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for f in "${specs[@]}"; do
  name=$(basename "$(dirname "$f")")/$(basename "$f" .yaml)
  result=$out/$(echo "$name" | tr / _).json
  t0=$(date +%s.%N)
  if ! grep -q '^system:' "$f"; then
    echo "$name: skipped (no system: section, e.g. an identification template)"
    continue
  fi
  if ! grep -q '^synthesis:' "$f"; then
    if grep -q '^mpc:' "$f"; then
      # An MPC spec (Chapter 4): design and closed-loop runs of its own length (20 s of the plant),
      # then the same runs with the QP forced to overrun (an expired deadline) on chosen steps,
      # so that the fallback (4.9)/(4.12) runs also where the QP would have been accepted.
      summary=$(timeout "$limit" "$cli" mpc "$f" --runs "$runs" --controller-out "$out/ctrl.json" 2>"$out/err")
      rc=$?
      [[ $rc -ne 0 ]] && summary="$summary (exit $rc: $(tail -1 "$out/err"))"
      echo "$name: mpc $(echo "$(date +%s.%N) - $t0" | bc) s: $summary"
      if [[ $rc -eq 0 || $rc -eq 5 ]]; then
        t0=$(date +%s.%N)
        summary=$(timeout "$limit" "$cli" mpc "$f" --runs "$runs" --controller "$out/ctrl.json" \
          --overrun-steps 1,2,3,5,8,13,21,34 2>"$out/err")
        rc=$?
        [[ $rc -ne 0 ]] && summary="$summary (exit $rc: $(tail -1 "$out/err"))"
        echo "$name: mpc --overrun-steps 1,2,3,5,8,13,21,34 $(echo "$(date +%s.%N) - $t0" | bc) s: $summary"
      fi
    elif grep -q '^filter:' "$f"; then
      # A safety-filter spec (Chapter 5): identification, design, one closed loop with updates.
      summary=$(timeout "$limit" "$cli" filter "$f" --seed 1 2>"$out/err")
      rc=$?
      [[ $rc -ne 0 ]] && summary="$summary (exit $rc: $(tail -1 "$out/err"))"
      echo "$name: filter $(echo "$(date +%s.%N) - $t0" | bc) s: $summary"
    else
      echo "$name: skipped (no synthesis:, mpc: or filter: section)"
    fi
    continue
  fi
  if ! timeout "$limit" "$cli" synth "$f" --out "$result" -q 2>"$out/err"; then
    echo "$name: synth FAILED after $(echo "$(date +%s.%N) - $t0" | bc) s: $(tail -1 "$out/err")"
    continue
  fi
  t1=$(date +%s.%N)
  margin=$(python3 -c "import json,sys; c=json.load(open(sys.argv[1])).get('certificate'); print(c['min_margin'] if c else 'n/a')" "$result")
  if grep -q '"safe_set_polytope"' "$result"; then
    echo "$name: synth $(echo "$t1 - $t0" | bc) s, certified polytope (no controller to simulate)"
    continue
  fi
  summary=$(timeout "$limit" "$cli" simulate "$f" "$result" --runs "$runs" --steps "$steps" 2>"$out/err")
  rc=$?
  t2=$(date +%s.%N)
  [[ $rc -ne 0 ]] && summary="$summary (exit $rc: $(grep -v 'simulate: runs' "$out/err" | tail -1))"
  echo "$name: synth $(echo "$t1 - $t0" | bc) s, certificate min margin $margin; simulate $(echo "$t2 - $t1" | bc) s: $summary"
done
