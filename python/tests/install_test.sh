#!/usr/bin/env bash
# `cmake --install --component python` into a temporary DESTDIR, then imports the installed
# package (not the build tree) and runs a small job from it; the installed `safeset batch` runs
# the installed safeset.batch.
# Usage: install_test.sh BUILD_DIR PYTHON INSTALL_DIR (INSTALL_DIR absolute, without DESTDIR)
set -euo pipefail
build=$1 python=$2 install_dir=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
DESTDIR=$tmp cmake --install "$build" --component python >/dev/null
# The CLI too (the default component), to check that `safeset batch` finds the installed package.
DESTDIR=$tmp cmake --install "$build" --component Unspecified >/dev/null
cli=$(find "$tmp" -path '*/bin/safeset' -type f)
PYTHONDONTWRITEBYTECODE=1 "$cli" batch --help | grep -q -- '--scheduler'
cd "$tmp"
PYTHONPATH=$tmp$install_dir PYTHONDONTWRITEBYTECODE=1 "$python" - "$tmp$install_dir" <<'PY'
import sys

import numpy as np

import safeset

assert safeset.__file__.startswith(sys.argv[1]), safeset.__file__
z = safeset.Zonotope(np.zeros(2), np.eye(2)).reduce("girard", 1)
assert z.num_generators == 2
spec = {"system": {"time": "discrete", "A": [[0.5]], "B": [[1]]},
        "disturbance": {"lower": [-0.1], "upper": [0.1]}, "feedback": {"K": [[0]]},
        "initial_set": {"lower": [-1], "upper": [1]}}
assert len(safeset.reach(spec, steps=3)["time_point"]) == 4
try:
    safeset.load_spec({})
except safeset.InvalidInputError as e:
    assert e.code == 2
else:
    raise AssertionError("no InvalidInputError")
import safeset.batch

assert safeset.batch.__file__.startswith(sys.argv[1]), safeset.batch.__file__
assert callable(safeset.traffic)
print("installed safeset", safeset.__version__, "imports from", safeset.__file__)
PY
