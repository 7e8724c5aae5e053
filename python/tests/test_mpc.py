"""safeset.mpc and safeset.MpcController on the small DT example (examples/mpc/double_integrator_dt.yaml)."""
import numpy as np
import pytest

import safeset


@pytest.fixture(scope="module")
def example(examples):
    return examples / "mpc" / "double_integrator_dt.yaml"


def test_mpc_job_runs_without_violations(example, tmp_path):
    ctrl = tmp_path / "ctrl.json"
    report = safeset.mpc(example, runs=4, steps=25, controller_out=ctrl, trajectories=1)
    assert report["command"] == "mpc" and report["violations"]["total"] == 0
    assert len(report["runs"]) == 4 and len(report["trajectories"]) == 1
    assert set(report["time_s"]["qp"]) == {"median", "p99", "max"}
    again = safeset.mpc(example, runs=4, steps=25, controller=ctrl)
    assert again["design"]["loaded_from"] == str(ctrl)
    assert [r["switch_step"] for r in again["runs"]] == [r["switch_step"] for r in report["runs"]]


def test_controller_build_save_load_step(example, tmp_path):
    controller = safeset.MpcController.build(example)
    path = tmp_path / "ctrl.json"
    controller.save(path)
    loaded = safeset.MpcController.load(example, path)
    x0 = controller.initial_state
    spec = safeset.load_spec(example)
    for c in (controller, loaded):
        c.reset(x0)
    C = np.array([[1.0, 0.0]])
    for _ in range(10):
        y = C @ controller.estimate
        u1, u2 = controller.step(y), loaded.step(y)
        np.testing.assert_allclose(u1, u2, atol=1e-12)
        assert spec.input_constraints.contains(u1, 1e-9)
    assert controller.time == 10
    assert controller.last_step["source"] in ("optimized", "infeasible", "check_failed", "terminal")


def test_bad_input(example):
    controller = safeset.MpcController.build(example)
    with pytest.raises(safeset.InvalidInputError):
        controller.step([0.0])  # before reset
    with pytest.raises(safeset.InfeasibleError):
        controller.reset([-4.9, 4.9])
    with pytest.raises(safeset.InvalidInputError, match="deadline_ms"):
        safeset.mpc(example, runs=1, deadline_ms=0)
