"""safeset.draw: sets, reachable sets, trajectories and the MPC figures on a matplotlib Axes (Agg)."""
import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

import safeset  # noqa: E402
from safeset import draw  # noqa: E402

from conftest import double_integrator_ct  # noqa: E402


def _area(vertices):
    x, y = vertices[:, 0], vertices[:, 1]
    return 0.5 * (np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def test_set_polygons_are_exact_projections():
    # <0, [e1, e2, e1 + e2]> in 3-D projected on (0, 1): a hexagon of area 12, counter-clockwise.
    z = safeset.Zonotope(np.zeros(3), np.array([[1.0, 0.0, 1.0], [0.0, 1.0, 1.0], [5.0, 5.0, 5.0]]))
    hexagon = draw.set_polygon(z, (0, 1))
    assert hexagon.shape == (6, 2)
    assert _area(hexagon) == pytest.approx(12.0)
    expected = {(2, 2), (0, 2), (-2, 0), (-2, -2), (0, -2), (2, 0)}
    assert {tuple(int(round(c)) for c in v) for v in hexagon} == expected
    box = draw.set_polygon({"lower": [-1, -2, 0], "upper": [1, 2, 3]}, (2, 1))
    assert _area(box) == pytest.approx(12.0)
    square = draw.set_polygon({"H": [[1, 0], [-1, 0], [0, 1], [0, -1], [1, 1]], "h": [1, 1, 1, 1, 1.5]})
    assert len(square) == 5 and _area(square) == pytest.approx(4.0 - 0.125)
    point = draw.set_polygon({"center": [1.0, 2.0], "generators": []})
    np.testing.assert_allclose(point, [[1.0, 2.0]])
    with pytest.raises(ValueError, match="dims"):
        draw.set_polygon(z, (0, 3))
    with pytest.raises(TypeError):
        draw.set_polygon([1, 2])


def test_draw_safe_set_reachable_sets_and_trajectories(tmp_path):
    spec = double_integrator_ct()
    result = safeset.synthesize(spec)
    report = safeset.simulate(spec, result, runs=3, steps=20, trajectories=3)
    fig, ax = plt.subplots()
    patch = draw.draw_set(ax, result["safe_set"], label="safe set")
    assert _area(patch.get_xy()[:-1]) > 0.0  # matplotlib closes the path
    S = safeset.Zonotope.from_dict(result["safe_set"])
    patches = draw.draw_sets(ax, [a * S for a in (0.25, 0.5, 0.75)], label="scaled")
    assert len(patches) == 3
    lines = draw.draw_trajectories(ax, [t["states"] for t in report["trajectories"]], label="runs")
    assert len(lines) == 3
    labels = ax.get_legend_handles_labels()[1]
    assert labels == ["safe set", "scaled", "runs"]
    fig.savefig(tmp_path / "fig.png")
    assert (tmp_path / "fig.png").stat().st_size > 0
    plt.close(fig)


def test_mpc_figures(examples, tmp_path):
    report = safeset.mpc(examples / "mpc" / "double_integrator_dt.yaml", runs=2, steps=25, trajectories=2)
    plan = report["trajectories"][0]["initial_plan"]
    assert len(plan["reachable_sets"]) == report["design"]["horizon"] + 1
    fig, ax = plt.subplots()
    draw.draw_mpc_result(ax, report, dims=(0, 1))
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels[0] == "terminal set Z*(t_N)"
    assert "reachable sets of the initial plan (run 0)" in labels and "2 runs: x(t_k)" in labels
    fig.savefig(tmp_path / "fig44.png")
    plt.close(fig)
    fig, axes = plt.subplots(3, 1, sharex=True)
    draw.draw_mpc_time_series(axes, report, run=1)
    mode2 = report["runs"][1]["switch_step"] is not None  # a dotted line at the switch
    assert len(axes[0].get_lines()) == 2 + mode2 and len(axes[2].get_lines()) == 1 + mode2  # x, x̂; one input
    fig.savefig(tmp_path / "fig45.png")
    plt.close(fig)
    svg = safeset.plot(report, series=True)  # the SVG of `safeset plot --series`
    assert "2 runs: x(t_k), u(t_k)" in svg
    with pytest.raises(safeset.InvalidInputError, match="series"):
        safeset.plot([report, report], series=True)
    with pytest.raises(ValueError, match="keeps 2 runs"):
        draw.draw_mpc_time_series(axes, report, run=2)
    with pytest.raises(ValueError, match="need 3 Axes"):
        draw.draw_mpc_time_series(axes[:2], report)
    with pytest.raises(ValueError, match="mpc result"):
        draw.draw_mpc_result(ax, {"command": "reach"})
