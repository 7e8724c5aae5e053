#!/usr/bin/env python3
"""Writes examples/batch/plans/<scenario>.csv: a straight drive at the initial speed along the
initial heading for every bundled CommonRoad scenario whose goal has no position (the
centre-line planner of `safeset traffic` has no route there). The same plan as the straight
drive of tests/traffic/bundled_plans.hpp; 28 samples cover --steps 10 --horizon 17.

Usage: scripts/make_straight_plans.py     (from any folder; rewrites the CSV files)
"""
import math
import pathlib
import xml.etree.ElementTree as ET

ROOT = pathlib.Path(__file__).resolve().parents[1]
SAMPLES = 10 + 17 + 1


def exact(element, name):
    node = element.find(name)
    value = node.find("exact")
    return float((value if value is not None else node).text)


def main():
    out = ROOT / "examples" / "batch" / "plans"
    out.mkdir(parents=True, exist_ok=True)
    for path in sorted((ROOT / "data" / "commonroad").glob("*/*.xml")):
        scenario = ET.parse(path).getroot()
        problem = scenario.find("planningProblem")
        if problem.find("goalState").find("position") is not None:  # a lanelet or a shape the planner finds
            continue
        dt = float(scenario.get("timeStepSize"))
        initial = problem.find("initialState")
        point = initial.find("position").find("point")
        x, y = float(point.find("x").text), float(point.find("y").text)
        theta, v, step = exact(initial, "orientation"), exact(initial, "velocity"), exact(initial, "time")
        lines = ["t,x,y,theta,v"]
        for i in range(SAMPLES):
            t = (step + i) * dt
            lines.append(f"{t:.10g},{x + v * i * dt * math.cos(theta):.10g},{y + v * i * dt * math.sin(theta):.10g},"
                         f"{theta:.10g},{v:.10g}")
        (out / f"{path.stem}.csv").write_text("\n".join(lines) + "\n")
        print(f"{path.relative_to(ROOT)} -> {(out / (path.stem + '.csv')).relative_to(ROOT)}")


if __name__ == "__main__":
    main()
