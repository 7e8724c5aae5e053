#!/usr/bin/env python3
"""Writes the training data of the identification examples of dissertation Section 5.5 into
examples/identification/ (CSV in the format of `safeset identify`, docs/cli.md).

As in Sec. 5.5, x(t_k) and u(t_k) are sampled uniformly from X and U and w_D(t_k) uniformly
from W_D; x(t_{k+1}) = A x + B u + w_D. Fixed seeds, Python's own Mersenne Twister (no numpy),
so the files are reproducible. Run from the repository root:
    python3 scripts/make_identification_data.py
The generated files are committed; this script is only needed to change them.
"""
import os
import random

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "examples", "identification")

# Sec. 5.5.1: 2-D mass-spring-damper, X = [-1, 1] x [-0.4, 1], U = [-2.5, 2.5].
MSD = {
    "A": [[1.0, 0.1], [-0.3, 0.8]],
    "B": [[0.0], [0.1]],
    "x_lower": [-1.0, -0.4], "x_upper": [1.0, 1.0],
    "u_lower": [-2.5], "u_upper": [2.5],
}
# Sec. 5.5.2: unstable 3-D system, X = [-1, 1]^3, U = [-1, 1]^2, W_D = [-0.04, 0.04]^3.
UNSTABLE3 = {
    "A": [[-0.5, 1.4, 0.4], [-0.9, 0.3, -1.5], [1.1, 1.0, -0.4]],
    "B": [[0.1, -0.3], [-0.1, -0.7], [0.7, -1.0]],
    "x_lower": [-1.0] * 3, "x_upper": [1.0] * 3,
    "u_lower": [-1.0] * 2, "u_upper": [1.0] * 2,
}


def write(name, plant, w_radius, samples, seed, comment):
    rng = random.Random(seed)
    nx, nu = len(plant["A"]), len(plant["B"][0])
    lines = [",".join([f"x{i+1}" for i in range(nx)] + [f"u{i+1}" for i in range(nu)] +
                      [f"x{i+1}_next" for i in range(nx)])]
    for _ in range(samples):
        x = [rng.uniform(lo, hi) for lo, hi in zip(plant["x_lower"], plant["x_upper"])]
        u = [rng.uniform(lo, hi) for lo, hi in zip(plant["u_lower"], plant["u_upper"])]
        w = [rng.uniform(-r, r) for r in w_radius]
        nxt = [sum(a * v for a, v in zip(plant["A"][i], x)) + sum(b * v for b, v in zip(plant["B"][i], u)) + w[i]
               for i in range(nx)]
        lines.append(",".join(repr(v) for v in x + u + nxt))
    with open(os.path.join(ROOT, name), "w", encoding="utf-8") as f:
        f.write("\n".join(lines) + "\n")
    print(f"{name}: {samples} samples ({comment})")


def main():
    os.makedirs(ROOT, exist_ok=True)
    write("msd_2d.csv", MSD, [0.0, 0.0], 600, 1, "Sec. 5.5.1, W_D = {0}")
    write("msd_2d_noisy.csv", MSD, [0.1, 0.1], 600, 2, "Fig. 5.4, W_D = [-0.1, 0.1]^2")
    write("unstable_3d.csv", UNSTABLE3, [0.04] * 3, 100, 3, "Sec. 5.5.2, W_D = [-0.04, 0.04]^3")


if __name__ == "__main__":
    main()
