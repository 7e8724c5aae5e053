"""plot: the figure of the quick start (safe set, its reachable sets, simulated trajectories)."""
import pytest

import safeset

from conftest import double_integrator_ct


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
