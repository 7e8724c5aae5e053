#!/usr/bin/env python3
"""Fails when a file of a layer includes a header of a layer it may not use.

The layers and what each may include (besides itself) are listed in LAYERS below, the same
graph as the safeset_layer() lines of CMakeLists.txt (link order). Checked: every
`#include "safeset/<layer>/..."` in include/safeset/<layer>/ and src/<layer>/. The CMake link
graph catches an upward *call*; this catches an upward *include*, which compiles silently when
the higher header happens to be header-only.

Usage: layering_check.py [ROOT]      (ROOT: the source tree, default: two folders up)
Exit status 0 if clean, 1 with one line per offending include otherwise.
"""
import pathlib
import re
import sys

# layer -> the layers it may include (directly or not); keep in step with CMakeLists.txt.
BELOW = {
    "core": [],
    "opt": ["core"],
    "sets": ["opt"],
    "reach": ["sets"],
    "synthesis": ["reach"],
    "control": ["synthesis"],
    "mpc": ["control"],
    "filter": ["control"],
    "traffic": ["core"],
    "formats": ["mpc", "filter", "traffic"],
    "jobs": ["formats"],
    "plot": ["formats"],
}


def allowed(layer):
    """The layer itself and everything below it (transitively)."""
    out, todo = set(), [layer]
    while todo:
        current = todo.pop()
        if current not in out:
            out.add(current)
            todo.extend(BELOW[current])
    return out


INCLUDE = re.compile(r'^\s*#\s*include\s+"safeset/([a-z_]+)/')


def check(root):
    problems = []
    for layer in BELOW:
        ok = allowed(layer)
        for folder in (root / "include" / "safeset" / layer, root / "src" / layer):
            if not folder.is_dir():
                continue
            for path in sorted(folder.rglob("*")):
                if path.suffix not in (".hpp", ".cpp", ".h"):
                    continue
                for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
                    match = INCLUDE.match(line)
                    if match and match.group(1) not in ok:
                        target = match.group(1)
                        kind = "unknown layer" if target not in BELOW else "higher or unrelated layer"
                        problems.append(f"{path.relative_to(root)}:{number}: layer '{layer}' includes "
                                        f"'{target}' ({kind}; {layer} may use {', '.join(sorted(ok - {layer})) or 'nothing'})")
    for layer_dir in (root / "include" / "safeset").iterdir():
        if layer_dir.is_dir() and layer_dir.name not in BELOW:
            problems.append(f"include/safeset/{layer_dir.name}: a folder that is not a layer of {__file__}")
    return problems


def main():
    root = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parents[2]
    problems = check(root)
    for p in problems:
        print(p)
    if problems:
        print(f"layering check: {len(problems)} upward include(s)")
        return 1
    print("layering check: clean")
    return 0


if __name__ == "__main__":
    sys.exit(main())
