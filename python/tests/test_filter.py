"""safeset.filter_run and safeset.SafetyFilter on the 2-D mass-spring-damper of Sec. 5.5.1, with a
disturbance so that updates can fire (k_x0 search to 15 to keep the design short)."""
import numpy as np
import pytest

import safeset


def msd_spec(w=0.0, steps=60):
    disturbance = ({"lower": [-w, -w], "upper": [w, w]} if w > 0 else {"center": [0, 0], "generators": []})
    return {
        "name": "msd 2-D (filter test)",
        "system": {"time": "discrete", "A": [[1.0, 0.1], [-0.3, 0.8]], "B": [[0.0], [0.1]], "dt": 0.1},
        "disturbance": disturbance,
        "constraints": {"state": {"lower": [-1, -0.4], "upper": [1, 1]}, "input": {"lower": [-2.5], "upper": [2.5]}},
        "feedback": {"K": [[-4.12, -5.32]]},
        "filter": {
            "training": {"samples": 200},
            "generators": "half_circle:20",
            "max_steps": 15,
            "initial_state": [0, 0],
            "initial_input": [0],
            "desired": "uniform",
            "steps": steps,
        },
    }


def test_filter_run_reports_a_safe_closed_loop():
    report = safeset.filter_run(msd_spec(w=0.01), steps=80, seed=2, trajectory=True)
    assert report["command"] == "filter"
    assert report["violations"]["total"] == 0
    assert len(report["trajectory"]["applied"]) == 80
    assert set(report["filter_step_s"]) == {"median", "p99", "max"}
    for update in report["updates"]:
        assert update["succeeded"], update["message"]


def test_safety_filter_build_save_load_filter(tmp_path):
    spec = msd_spec(w=0.01)
    built = safeset.SafetyFilter.build(spec)
    path = tmp_path / "filter.json"
    built.save(path)
    loaded = safeset.SafetyFilter.load(path)
    np.testing.assert_array_equal(built.A_D, loaded.A_D)
    assert built.k_x0 == loaded.k_x0
    A = np.array([[1.0, 0.1], [-0.3, 0.8]])
    B = np.array([[0.0], [0.1]])
    rng = np.random.default_rng(1)
    for f in (built, loaded):
        f.reset(np.zeros(1))
    x = np.zeros(2)
    for _ in range(40):
        desired = rng.uniform(-2.5, 2.5, size=1)
        u1 = built.filter(x, desired)
        u2 = loaded.filter(x, desired)
        np.testing.assert_array_equal(u1, u2)
        assert -2.5 <= u1[0] <= 2.5
        x = A @ x + B @ u1 + rng.uniform(-0.01, 0.01, size=2)
        assert -1 <= x[0] <= 1 and -0.4 <= x[1] <= 1
    assert built.counts["steps"] == 40
    assert isinstance(built.updates, list)
    info = built.step(x, np.zeros(1))
    assert set(info) >= {"input", "backup", "intervened", "conformant", "updating"}


def test_bad_input_raises_invalid_input():
    spec = msd_spec()
    spec["feedback"] = {"K": [[4.12, 5.32]]}
    with pytest.raises(safeset.InvalidInputError, match="does not stabilise"):
        safeset.filter_run(spec, steps=5)
    spec = msd_spec()
    spec["filter"]["desired"] = {"sines": [{"amplitude": [3.0], "frequency": 0.01}]}
    with pytest.raises(safeset.InvalidInputError, match="leaves U"):
        safeset.filter_run(spec, steps=5)
    with pytest.raises(safeset.IoError):
        safeset.SafetyFilter.load("/nonexistent/filter.json")


def test_draw_filter_inputs_on_an_axes():
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from safeset.draw import draw_filter_inputs

    result = {"trajectory": {"desired": [[0.5], [2.0], [1.0]], "applied": [[0.1], [1.5], [1.0]]},
              "updates": [{"installed_step": 2}]}
    fig, ax = plt.subplots()
    draw_filter_inputs(ax, result, dt=0.1)
    labels = [line.get_label() for line in ax.get_lines()]
    assert "desired input" in labels and "applied input" in labels and "intervention" in labels
    plt.close(fig)
    with pytest.raises(ValueError):
        draw_filter_inputs(ax, {"command": "filter"})


def test_draw_filter_updates_on_an_axes():
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from safeset.draw import draw_filter_updates

    result = {"steps": 100, "identification": {"W_D": {"lower": [-0.1], "upper": [0.1]}},
              "updates": [{"start_step": 5, "succeeded": True, "W_D": {"lower": [-0.12], "upper": [0.1]}},
                          {"start_step": 40, "succeeded": False, "W_D": {"lower": [-0.5], "upper": [0.5]}}]}
    fig, ax = plt.subplots()
    draw_filter_updates(ax, result)
    lines = ax.get_lines()
    lower = [line for line in lines if line.get_label() == "W_D lower bound, x_1"][0]
    assert list(lower.get_ydata()) == [-0.1, -0.12, -0.12]  # the failed update is not drawn
    assert ax.get_xscale() == "log"
    plt.close(fig)
    with pytest.raises(ValueError):
        draw_filter_updates(ax, {"command": "mpc"})
