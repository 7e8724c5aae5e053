#!/usr/bin/env bash
# `safeset plot` and `--plot` rendered by a real SVG rasteriser (rsvg-convert): synth a safe set
# of the CT double integrator, simulate with recorded trajectories, plot, rasterise, and check
# pixels where the numbers say the sets are (safe-set centre, X outside the safe set, outside X,
# a trajectory's start marker).
# Usage (CTest): bash plot_render.sh <path-to-safeset-binary> <source-dir>
set -euo pipefail
safeset="$1"
src="$2"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
spec="$src/examples/double_integrator_ct/alg3.3.yaml"
command -v rsvg-convert >/dev/null || { echo "rsvg-convert missing (apt-get install librsvg2-bin)"; exit 1; }

"$safeset" synth "$spec" --out "$tmp/s.json" -q
"$safeset" simulate "$spec" "$tmp/s.json" --runs 20 --steps 60 --trajectories 20 --out "$tmp/sim.json" -q
"$safeset" plot "$tmp/s.json" --max-steps 0 --out "$tmp/safe.svg" -q
"$safeset" plot "$tmp/s.json" "$tmp/sim.json" --dims 1,2 --dims 2,1 --out "$tmp/all.svg" -q
# The one-go forms.
"$safeset" simulate "$spec" "$tmp/s.json" --runs 5 --steps 20 --plot "$tmp/sim_plot.svg" -q
"$safeset" synth "$spec" --out "$tmp/s2.json" --plot "$tmp/synth_plot.svg" --dims 2,1 -q
# Bad dims fail before any work, with exit 2 and no file.
set +e
"$safeset" plot "$tmp/s.json" --dims 1,3 --out "$tmp/bad.svg" 2>"$tmp/err"; rc=$?
set -e
[ "$rc" -eq 2 ] || { echo "bad --dims: exit $rc, expected 2"; exit 1; }
grep -q -- "--dims: dimensions 1,3 out of range" "$tmp/err" || { cat "$tmp/err"; exit 1; }
[ ! -e "$tmp/bad.svg" ] || { echo "bad --dims left a file"; exit 1; }

for f in safe all sim_plot synth_plot; do
  rsvg-convert "$tmp/$f.svg" -o "$tmp/$f.png"
done

/usr/bin/python3 - "$tmp" <<'PY'
import json, re, sys
from PIL import Image

tmp = sys.argv[1]
result = json.load(open(f"{tmp}/s.json"))
report = json.load(open(f"{tmp}/sim.json"))

def panel_map(svg_path, index):
    svg = open(svg_path).read()
    m = re.search(r'<g id="panel%d" data-view="([^"]+)" data-plot-area="([^"]+)"' % index, svg)
    if not m:
        sys.exit(f"{svg_path}: panel{index} without data-view")
    x0, x1, y0, y1 = map(float, m.group(1).split())
    left, top, w, h = map(float, m.group(2).split())
    return lambda x, y: (int(left + (x - x0) * w / (x1 - x0)), int(top + (y1 - y) * h / (y1 - y0)))

def rgb(img, p):
    return img.convert("RGB").getpixel(p)

def near(c, want, tol=4):
    return all(abs(a - b) <= tol for a, b in zip(c, want))

def fail(msg):
    sys.exit("plot_render: " + msg)

c = result["safe_set"]["center"]
gens = result["safe_set"]["generators"]

def in_safe_set(p, margin):
    # 2-D zonotope: p is inside iff for every edge normal n (perpendicular to a generator)
    # |n.(p - c)| <= sum_i |n.g_i| (minus a margin in world units along unit normals).
    for g in gens:
        n = (-g[1], g[0])
        norm = (n[0] ** 2 + n[1] ** 2) ** 0.5
        if norm == 0:
            continue
        n = (n[0] / norm, n[1] / norm)
        support = sum(abs(n[0] * q[0] + n[1] * q[1]) for q in gens)
        if abs(n[0] * (p[0] - c[0]) + n[1] * (p[1] - c[1])) > support - margin:
            return False
    return True

# X of the example: the box [-1, 1]^2 (examples/double_integrator_ct/*.yaml).
lo, hi = -1.0, 1.0

# 1. Only X and the safe set: the centre is the safe-set fill, X outside the safe set is grey,
#    beyond X is background.
to_px = panel_map(f"{tmp}/safe.svg", 0)
img = Image.open(f"{tmp}/safe.png")
SAFE, X, WHITE = (173, 203, 240), (226, 226, 226), (255, 255, 255)
if not near(rgb(img, to_px(*c)), SAFE):
    fail(f"safe-set centre {c} at {to_px(*c)} is {rgb(img, to_px(*c))}, expected {SAFE}")
found = False
for i in range(1, 40):
    for j in range(1, 40):
        p = (lo + 0.05 * i * (hi - lo) / 2, lo + 0.05 * j * (hi - lo) / 2)
        if not (lo + 0.05 < p[0] < hi - 0.05 and lo + 0.05 < p[1] < hi - 0.05):
            continue
        if in_safe_set(p, -0.05):  # well outside S
            continue
        if not near(rgb(img, to_px(*p)), X):
            fail(f"point {p} in X outside S at {to_px(*p)} is {rgb(img, to_px(*p))}, expected {X}")
        found = True
if not found:
    fail("no test point in X outside the safe set")
outside = (hi + 0.02 * (hi - lo), hi + 0.02 * (hi - lo))
if not near(rgb(img, to_px(*outside)), WHITE):
    fail(f"point {outside} outside X is {rgb(img, to_px(*outside))}, expected background")

# 2. Everything, two panels: the start marker of each trajectory is dark (panel 2 mirrored).
img = Image.open(f"{tmp}/all.png")
for panel, swap in ((0, False), (1, True)):
    to_px = panel_map(f"{tmp}/all.svg", panel)
    for t in report["trajectories"][:5]:
        x0 = t["states"][0]
        p = (x0[1], x0[0]) if swap else (x0[0], x0[1])
        col = rgb(img, to_px(*p))
        if max(col) > 110:
            fail(f"panel {panel}: start marker of run {t['run']} at {to_px(*p)} is {col}, expected dark")

# 3. synth --plot --dims 2,1 (no trajectories): the reachable sets tint the safe-set centre green.
to_px = panel_map(f"{tmp}/synth_plot.svg", 0)
col = rgb(Image.open(f"{tmp}/synth_plot.png"), to_px(c[1], c[0]))
if near(col, SAFE, 10) or not col[1] > col[0] + 20:
    fail(f"safe-set centre {col} is not tinted by the reachable sets")

# 4. The one-go plots rendered to non-blank images of the expected size.
for f in ("sim_plot", "synth_plot"):
    img = Image.open(f"{tmp}/{f}.png").convert("RGB")
    if img.size[0] < 400 or len(set(img.getdata())) < 10:
        fail(f"{f}.png looks blank")
print("plot_render: ok")
PY
