"""safeset.traffic: the `safeset traffic` job in-process, compared with the CLI on the left turn of
Section 6.5.1 (DEU_Muc-3_1_T-1 at 10 m/s), with the planner, a CSV trajectory and an array."""
import json
import os
import subprocess

import numpy as np
import pytest

import safeset

from conftest import REPO

CLI = os.environ.get("SAFESET_CLI", str(REPO / "build" / "release" / "safeset"))
MUC = REPO / "data" / "commonroad" / "2018b" / "DEU_Muc-3_1_T-1.xml"


def verdicts(result):
    return {name: [(s["k"], s["verdict"], s["first_colliding_interval"], s["colliding_participant"])
                   for s in result[name]["steps"]]
            for name in ("traditional", "anytime") if name in result}


def cli_traffic(tmp_path, *args):
    out = tmp_path / "cli.json"
    run = subprocess.run([CLI, "traffic", str(MUC), "--out", str(out), "-q", *args], capture_output=True, text=True)
    return run, (json.loads(out.read_text()) if run.returncode == 0 else None)


def test_traffic_matches_the_cli(tmp_path):
    csv = tmp_path / "plan.csv"
    run, expected = cli_traffic(tmp_path, "--ego-speed", "10", "--steps", "3", "--horizon", "8", "--algorithm", "both",
                                "--write-trajectory", str(csv))
    assert run.returncode == 0, run.stderr
    result = safeset.traffic(MUC, ego_speed=10, steps=3, horizon=8, algorithm="both")
    assert result["command"] == "traffic"
    assert verdicts(result) == verdicts(expected)
    assert result["options"] == expected["options"] and result["trajectory"] == expected["trajectory"]
    assert result["comparison"]["verdicts_agree"] == expected["comparison"]["verdicts_agree"]

    from_csv = safeset.traffic(MUC, csv, steps=3, horizon=8, algorithm="both")
    assert from_csv["trajectory"]["source"] == str(csv)
    samples = np.loadtxt(csv, delimiter=",", skiprows=1)
    from_array = safeset.traffic(MUC, samples, steps=3, horizon=8, algorithm="both")
    assert from_array["trajectory"]["source"] == "array"
    assert verdicts(from_csv) == verdicts(from_array) == verdicts(expected)
    four_columns = safeset.traffic(MUC, samples[:, :4], steps=3, horizon=8)
    assert verdicts(four_columns)["anytime"] == verdicts(expected)["anytime"]


def test_options(tmp_path):
    result = safeset.traffic(MUC, steps=2, horizon=5, models=["M2", "M3"], refine=False, measurement_error=(0.1, 0.01, 0.2),
                             participant_errors={301: "0.2,0.02,0.3"}, figure_data="all", deadline_ms=1000)
    options = result["options"]
    assert options["models"]["anytime"] == ["M2", "M3"] and options["refine"] is False
    assert options["measurement_error"]["source"] == "option"
    assert "ego_occupancy" in result["anytime"]["steps"][0]
    assert options["deadline_ms"] == 1000


def test_errors_are_the_cli_errors(tmp_path):
    missing = tmp_path / "missing.xml"
    run, _ = cli_traffic(tmp_path)  # a valid run, so the CLI binary is there
    assert run.returncode == 0
    cli_missing = subprocess.run([CLI, "traffic", str(missing), "--out", str(tmp_path / "x.json")], capture_output=True,
                                 text=True)
    with pytest.raises(safeset.Error) as error:
        safeset.traffic(missing)
    assert error.value.code == cli_missing.returncode
    assert cli_missing.stderr.strip() == f"safeset: error: {error.value}"

    broken = tmp_path / "broken.xml"
    broken.write_text("<commonRoad><lanelet id='1'>")
    cli_broken = subprocess.run([CLI, "traffic", str(broken), "--out", str(tmp_path / "x.json")], capture_output=True,
                                text=True)
    with pytest.raises(safeset.InvalidInputError) as error:
        safeset.traffic(broken)
    assert cli_broken.returncode == 2 and cli_broken.stderr.strip() == f"safeset: error: {error.value}"

    with pytest.raises(safeset.InvalidInputError, match="steps"):
        safeset.traffic(MUC, steps=0)
    with pytest.raises(safeset.InvalidInputError, match="models"):
        safeset.traffic(MUC, models="M4")
    with pytest.raises(safeset.InvalidInputError, match="trajectory: expected 4 or 5 columns"):
        safeset.traffic(MUC, np.zeros((3, 2)))
    with pytest.raises(safeset.InvalidInputError, match="measurement_error"):
        safeset.traffic(MUC, measurement_error=(0.1, 0.1))
