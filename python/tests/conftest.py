"""Shared fixtures of the safeset Python tests (run by CTest as python.pytest)."""
import pathlib

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def examples():
    return REPO / "examples"


def double_integrator_ct():
    """examples/double_integrator_ct/alg3.3.yaml as a dict (the same problem)."""
    return {
        "name": "double integrator (continuous time)",
        "system": {"time": "continuous", "A": [[0, 1], [0, 0]], "B": [[0], [1]], "dt": 0.1},
        "constraints": {
            "state": {"lower": [-1, -1], "upper": [1, 1]},
            "input": {"lower": [-1], "upper": [1]},
        },
        "disturbance": {"lower": [-0.1, -0.1], "upper": [0.1, 0.1]},
        "feedback": {"lqr": {"Q": [[1, 0], [0, 1]], "R": [[1]]}},
        "names": {"states": ["position", "velocity"], "inputs": ["acceleration"]},
        "synthesis": {"method": "alg3.3", "epsilon": 0.01, "small": {"method": "alg3.1", "epsilon": 0.01}},
    }


@pytest.fixture
def di_spec():
    return double_integrator_ct()
