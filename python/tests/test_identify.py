"""identify (set-membership identification, Sec. 5.3) on the examples of Sec. 5.5, a second."""
import random

import pytest

import safeset


def test_identify_csv_with_template_gives_a_synth_spec(examples):
    data = examples / "identification" / "unstable_3d.csv"
    template = examples / "identification" / "unstable_3d_template.yaml"
    model = safeset.identify(data, method="box", template=template, dt=0.1)
    assert model["method"] == "box"
    assert model["conformance"]["samples"] == 100
    assert model["conformance"]["margin"] >= -1e-9
    assert model["W"].num_generators == 3
    assert 0 < model["volume"] < 0.08 ** 3
    assert model["spec"].time == "discrete" and model["spec"].dt == 0.1
    assert model["spec"].state_constraints is not None
    assert "synthesis:" in model["spec_text"]


def test_identify_dict_data_recovers_a_noise_free_plant():
    rng = random.Random(1)
    a, b = 0.5, 2.0
    xs = [[rng.uniform(-1, 1)] for _ in range(20)]
    us = [[rng.uniform(-1, 1)] for _ in range(20)]
    nxt = [[a * x[0] + b * u[0]] for x, u in zip(xs, us)]
    model = safeset.identify({"x": xs, "u": us, "x_next": nxt})
    assert abs(model["A_D"][0][0] - a) < 1e-8
    assert abs(model["B_D"][0][0] - b) < 1e-8


def test_identify_errors():
    with pytest.raises(safeset.InvalidInputError, match="too few samples"):
        safeset.identify({"x": [[0.0], [1.0]], "u": [[0.0], [1.0]], "x_next": [[0.0], [1.0]]})
    with pytest.raises(safeset.InvalidInputError, match="unknown key 'y'"):
        safeset.identify({"x": [[0.0]], "u": [[0.0]], "x_next": [[0.0]], "y": 1})
    with pytest.raises(safeset.InvalidInputError, match="unknown identification method"):
        safeset.identify({"x": [[0.0]], "u": [[0.0]], "x_next": [[0.0]]}, method="boxx")
    with pytest.raises(safeset.IoError):
        safeset.identify("/nonexistent/data.csv")
