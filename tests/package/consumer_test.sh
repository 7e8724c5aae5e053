#!/usr/bin/env bash
# Installs the build tree into a temporary prefix, builds tests/package/consumer against it with
# find_package(safeset) and runs it. Args: $1 = build dir, $2 = source dir.
set -euo pipefail
build=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
cmake -S "$src/tests/package/consumer" -B "$tmp/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$tmp/prefix" >/dev/null
cmake --build "$tmp/build" >/dev/null
"$tmp/build/consumer"
test -x "$tmp/prefix/bin/safeset"
"$tmp/prefix/bin/safeset" --version
