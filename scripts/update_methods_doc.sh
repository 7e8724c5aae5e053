#!/usr/bin/env bash
# Rewrites the generated part of docs/methods.md from `safeset synth --list-methods`.
# Usage: scripts/update_methods_doc.sh [SAFESET_BINARY]   (default: build/release/safeset)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build/release/safeset}
doc=docs/methods.md
begin='<!-- BEGIN safeset synth --list-methods -->'
end='<!-- END safeset synth --list-methods -->'
{
  sed "/^$begin\$/q" "$doc"
  "$bin" synth --list-methods
  echo "$end"
} > "$doc.tmp"
mv "$doc.tmp" "$doc"
