#!/usr/bin/env bash
# The layering check passes on the tree and fails on a planted upward include.
# Usage: layering_check_test.sh SOURCE_DIR
set -euo pipefail
src=$1
check="$src/tests/architecture/layering_check.py"
python3 "$check" "$src"

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/include/safeset" "$tmp/src"
cp -r "$src/include/safeset/." "$tmp/include/safeset/"
cp -r "$src/src/." "$tmp/src/"
python3 "$check" "$tmp" > /dev/null
# core including a job header: the check must fail and name the file.
sed -i '0,/#include/s//#include "safeset\/jobs\/synth_job.hpp"\n#include/' "$tmp/include/safeset/core/linalg.hpp"
if out=$(python3 "$check" "$tmp"); then
  echo "FAIL: planted upward include not detected"; exit 1
fi
grep -q "include/safeset/core/linalg.hpp:.*layer 'core' includes 'jobs'" <<<"$out" || { echo "FAIL: $out"; exit 1; }
# jobs and plot are siblings: plot including a job header fails too.
cp "$src/include/safeset/core/linalg.hpp" "$tmp/include/safeset/core/linalg.hpp"
echo '#include "safeset/jobs/reach_job.hpp"' >> "$tmp/src/plot/plot.cpp"
if python3 "$check" "$tmp" > /dev/null; then
  echo "FAIL: plot -> jobs include not detected"; exit 1
fi
echo "layering check: detects planted upward includes"
