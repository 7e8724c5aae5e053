"""Error mapping: one exception class per CLI exit code, the CLI's messages."""
import os
import subprocess

import pytest

import safeset

from conftest import double_integrator_ct

CLASSES = {
    2: safeset.InvalidInputError,
    3: safeset.InfeasibleError,
    4: safeset.SolverError,
    5: safeset.NotCertifiedError,
    6: safeset.IoError,
    70: safeset.InternalError,
}


@pytest.mark.parametrize("code", sorted(CLASSES))
def test_every_error_code_has_its_class(code):
    with pytest.raises(CLASSES[code]) as e:
        safeset._safeset._raise_error(code, "x: broken")
    assert isinstance(e.value, safeset.Error)
    assert e.value.code == code and str(e.value) == "x: broken"


def test_builtin_bases():
    assert issubclass(safeset.InvalidInputError, ValueError)
    assert issubclass(safeset.IoError, OSError)
    assert issubclass(safeset.InternalError, RuntimeError)


def test_spec_messages_name_the_field():
    spec = double_integrator_ct()
    spec["system"]["A"] = [[0, 1]]
    with pytest.raises(safeset.InvalidInputError, match=r"^spec: system\.A"):
        safeset.load_spec(spec)
    spec = double_integrator_ct()
    spec["system"]["dt"] = float("nan")
    with pytest.raises(safeset.InvalidInputError, match=r"system\.dt"):
        safeset.load_spec(spec)
    with pytest.raises(safeset.IoError):
        safeset.load_spec("/nonexistent/spec.yaml")
    with pytest.raises(TypeError):
        safeset.load_spec(42)
    with pytest.raises(safeset.InvalidInputError, match="taylor_order"):
        safeset.synthesize(double_integrator_ct(), taylor_order=-1)
    with pytest.raises(safeset.InvalidInputError, match="initial_set"):
        safeset.reach(double_integrator_ct())


@pytest.mark.skipif(not os.path.isfile(os.environ.get("SAFESET_CLI", "")), reason="SAFESET_CLI (the CLI binary) not built")
def test_messages_equal_the_cli(tmp_path):
    spec = tmp_path / "bad.yaml"
    spec.write_text("system: {time: continuous, A: [[0, 1], [0, 0]], B: [[0], [1]]}\n")
    cli = subprocess.run([os.environ["SAFESET_CLI"], "synth", str(spec), "-o", str(tmp_path / "r.json")],
                         capture_output=True, text=True)
    with pytest.raises(safeset.Error) as e:
        safeset.synthesize(spec)
    assert cli.returncode == e.value.code == 2
    assert cli.stderr.strip() == "safeset: error: " + str(e.value)
