#!/usr/bin/env bash
# docs/methods.md holds exactly what `safeset synth --list-methods` prints (the registry), and
# `safeset synth --help` lists every method of the registry.
# Usage: methods_doc.sh SAFESET_BINARY SOURCE_DIR
set -euo pipefail
safeset=$1
src=$2
expected=$(sed -n '/^<!-- BEGIN safeset synth --list-methods -->$/,/^<!-- END safeset synth --list-methods -->$/p' \
  "$src/docs/methods.md" | sed '1d;$d')
actual=$("$safeset" synth --list-methods)
if [ "$expected" != "$actual" ]; then
  diff <(echo "$expected") <(echo "$actual") || true
  echo "FAIL: docs/methods.md is out of date: run scripts/update_methods_doc.sh"
  exit 1
fi
help=$("$safeset" synth --help)
for id in $("$safeset" synth --list-methods | sed -n 's/^| `\([a-z0-9.]*\)` | `.*/\1/p'); do
  grep -q "^  $id " <<<"$help" || { echo "FAIL: synth --help does not list $id"; exit 1; }
done
echo "methods doc: up to date"
