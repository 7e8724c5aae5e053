"""plot: the figure of the quick start (safe set, its reachable sets, simulated trajectories); a traffic result."""
import json
import os
import subprocess

import pytest

import safeset

from conftest import REPO, double_integrator_ct


def test_plot_safe_set_reachable_sets_and_trajectories(tmp_path):
    spec = double_integrator_ct()
    result = safeset.synthesize(spec)
    report = safeset.simulate(spec, result, runs=5, steps=20, trajectories=5)
    out = tmp_path / "figures" / "fig.svg"
    svg = safeset.plot([result, report], spec=spec, dims=[(0, 1)], out=out)
    assert svg.lstrip().startswith(("<?xml", "<svg")) and svg.rstrip().endswith("</svg>")
    assert out.read_text() == svg
    for label in ("safe set", "5 simulated trajectories", "velocity"):
        assert label in svg
    assert "safe set" in safeset.plot(result)  # no spec: the safe set alone


def test_plot_errors():
    result = safeset.synthesize(double_integrator_ct())
    with pytest.raises(safeset.InvalidInputError, match="dims"):
        safeset.plot(result, dims=[(0, 2)])
    with pytest.raises(safeset.InvalidInputError, match="aspect"):
        safeset.plot(result, aspect="square")
    with pytest.raises(safeset.IoError):
        safeset.plot("/nonexistent/result.json")


CLI = os.environ.get("SAFESET_CLI", "")


@pytest.mark.skipif(not os.path.isfile(CLI), reason="SAFESET_CLI (the CLI binary) not built")
def test_plot_traffic_result(tmp_path):
    """A traffic result (no traffic entry point in Python: written by the CLI) is drawn like traffic --plot."""
    scenario = REPO / "data" / "commonroad" / "2018b" / "DEU_Muc-3_1_T-1.xml"
    subprocess.run([CLI, "traffic", str(scenario), "--steps", "2", "--figure-data", "all", "--out",
                    str(tmp_path / "r.json"), "--plot", str(tmp_path / "t.svg"), "--plot-step", "1", "-q"], check=True)
    svg = safeset.plot(tmp_path / "r.json", step=1)
    assert svg == (tmp_path / "t.svg").read_text()
    assert "DEU_Muc-3_1_T-1, k = 1" in svg and "lanelets" in svg
    result = json.loads((tmp_path / "r.json").read_text())
    assert "k = 0" in safeset.plot(result)  # a dict: the scenario path as written (absolute here)
    with pytest.raises(safeset.InvalidInputError, match="--step: 2 is not a verified step"):
        safeset.plot(result, step=2)
    with pytest.raises(safeset.InvalidInputError, match="drawn alone"):
        safeset.plot([result, result])
    result["scenario"]["path"] = str(tmp_path / "missing.xml")
    with pytest.warns(UserWarning, match="the lanelets are not drawn"):
        assert ">lanelets<" not in safeset.plot(result, step=1)
