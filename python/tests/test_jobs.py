"""reach, synthesize and simulate on the CT double integrator (Section 3.6.1), a few seconds."""
import json

import numpy as np
import pytest

import safeset

from conftest import double_integrator_ct


@pytest.fixture(scope="module")
def di_result():
    return safeset.synthesize(double_integrator_ct())


def test_synthesize_dict_and_file_agree(di_result, examples):
    from_file = safeset.synthesize(examples / "double_integrator_ct" / "alg3.3.yaml")
    assert di_result["method"] == from_file["method"] == "alg3.3"
    assert di_result["certificate"]["holds"]
    assert di_result["safe_set"] == from_file["safe_set"]
    assert di_result["spec"] == "spec" and from_file["spec"].endswith("alg3.3.yaml")
    S = safeset.Zonotope.from_dict(di_result["safe_set"])
    X = safeset.load_spec(double_integrator_ct()).state_constraints
    assert safeset.is_contained(S, X)
    json.dumps(di_result)  # plain JSON types only


def test_synthesize_reports_progress():
    lines = []
    safeset.synthesize(double_integrator_ct(), progress=lines.append)
    assert lines and all(isinstance(line, str) for line in lines)


def test_spec_object_exposes_the_parsed_problem(di_spec):
    spec = safeset.load_spec(di_spec, source="di")
    assert (spec.nx, spec.nu, spec.nw, spec.time, spec.dt) == (2, 1, 2, "continuous", 0.1)
    np.testing.assert_array_equal(spec.A, [[0, 1], [0, 0]])
    assert spec.initial_set is None
    np.testing.assert_allclose(spec.disturbance.interval_hull().upper, [0.1, 0.1])
    assert spec.source == "di"
    assert safeset.synthesize(spec)["spec"] == "di"


def test_reach_from_the_safe_set(di_result, di_spec):
    di_spec["initial_set"] = di_result["safe_set"]
    del di_spec["synthesis"]
    r = safeset.reach(di_spec, steps=5)
    assert len(r["time_point"]) == 6 and len(r["time_interval"]) == 5
    assert r["constraints"]["state"]["satisfied"]
    first = safeset.Zonotope.from_dict(r["time_point"][0])
    np.testing.assert_allclose(first.center, di_result["safe_set"]["center"])


def test_numpy_arrays_in_a_spec_dict(di_spec):
    di_spec["system"]["A"] = np.array([[0.0, 1.0], [0.0, 0.0]])
    di_spec["system"]["dt"] = np.float64(0.1)
    assert safeset.load_spec(di_spec).nx == 2


def test_simulate_with_trajectories(di_result, di_spec, tmp_path):
    report = safeset.simulate(di_spec, di_result, runs=8, steps=30, trajectories=3)
    assert report["violations"]["total"] == 0
    assert report["runs"] == 8 and report["result"] == "result"
    assert [t["run"] for t in report["trajectories"]] == [0, 1, 2]
    t = report["trajectories"][0]
    assert np.asarray(t["states"]).shape == (31, 2)
    assert np.asarray(t["inputs"]).shape == (30, 1)
    assert np.asarray(t["substates"]).shape == (30 * 10 + 1, 2)
    np.testing.assert_allclose(t["substates"][10], t["states"][1])
    assert "trajectories" not in safeset.simulate(di_spec, di_result, runs=2, steps=5)

    path = tmp_path / "result.json"
    path.write_text(json.dumps(di_result))
    from_file = safeset.simulate(di_spec, path, runs=8, steps=30, trajectories=3)
    assert from_file["result"] == str(path)
    assert from_file["trajectories"] == report["trajectories"]  # same seed, same runs


def test_simulate_raises_on_violations(di_result, di_spec):
    grown = json.loads(json.dumps(di_result))
    grown["safe_set"]["generators"] = [[3 * v for v in g] for g in grown["safe_set"]["generators"]]
    with pytest.raises(safeset.NotCertifiedError, match=r"^\d+ of 4 runs violate the guarantee") as e:
        safeset.simulate(di_spec, grown, runs=4, steps=5)
    assert e.value.code == 5 and e.value.report["violations"]["total"] > 0
    report = safeset.simulate(di_spec, grown, runs=4, steps=5, check=False)
    assert report["runs_with_violation"] > 0
