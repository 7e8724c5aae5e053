#!/usr/bin/env bash
# Regenerates the dissertation's Tables 3.2-3.7 and the Fig. 3.11 volume comparison with our
# numbers side by side (report/tables.md + one CSV per table). Usage:
#   scripts/report.sh [table_report options, e.g. --tables 3.2,3.5 --max-n 4]
# Expects the dependencies of scripts/install-deps.sh. Takes a few minutes for all tables.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset release >/dev/null
cmake --build --preset release --target table_report
OPENBLAS_NUM_THREADS=1 ./build/release/bench/table_report --out report "$@"
