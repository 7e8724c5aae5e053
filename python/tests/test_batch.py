"""safeset.batch and `safeset batch` (run by CTest as python.batch): real LocalClusters with worker
processes on loopback, the real `safeset` binary, no mocks.

- a manifest of every CommonRoad scenario plus example specs (>= 20 jobs) on 2 workers gives the
  summary of running the same jobs one after another;
- a worker process killed while it runs a job: the batch completes, the job ran twice, every job
  has exactly one record and one result;
- an interrupted batch continued with --resume does not re-run the finished jobs;
- malformed manifests, unknown commands, missing files, an unreachable scheduler: one-line errors
  with the documented exit codes.
"""
import csv
import json
import os
import pathlib
import signal
import subprocess
import time

import psutil
import pytest

import safeset.batch as batch

from conftest import REPO

CLI = os.environ.get("SAFESET_CLI", str(REPO / "build" / "release" / "safeset"))
COMMONROAD = sorted((REPO / "data" / "commonroad").glob("*/*.xml"))
EXAMPLES = REPO / "examples"

PLANS = REPO / "examples" / "batch" / "plans"


def traffic_jobs(options):
    """One job per scenario; a straight-drive plan where the planner has no route (as commonroad.yaml)."""
    jobs = []
    for scenario in COMMONROAD:
        plan = PLANS / f"{scenario.stem}.csv"
        extra = {"trajectory": str(plan)} if plan.exists() else {}
        jobs.append({"command": "traffic", "scenario": str(scenario), "options": {**options, **extra}})
    return jobs


#: Fast jobs (each well under a second here): every scenario with a short horizon and both
#: algorithms, small example specs, and one job that fails (exit 2).
FAST_JOBS = traffic_jobs({"steps": 2, "horizon": 5, "algorithm": "both"}) + [
    {"command": "synth", "spec": str(EXAMPLES / "double_integrator_ct/alg3.1.yaml")},
    {"command": "synth", "spec": str(EXAMPLES / "double_integrator_ct/alg3.3.yaml")},
    {"command": "synth", "glob": str(EXAMPLES / "double_integrator_dt/cop3.23_*.yaml")},
    {"command": "synth", "spec": str(EXAMPLES / "msd_chain/msd_2_alg3.3.yaml")},
    {"command": "reach", "spec": str(EXAMPLES / "msd_chain_2.yaml"), "options": {"steps": 20}},
    {"command": "reach", "spec": str(EXAMPLES / "double_integrator_ct.yaml"), "options": {"steps": 10}},
    {"command": "identify", "data": str(EXAMPLES / "identification/msd_2d.csv"),
     "options": {"method": "box", "dt": 0.1, "template": str(EXAMPLES / "identification/msd_2d_template.yaml")}},
    {"command": "mpc", "spec": str(EXAMPLES / "mpc/double_integrator_dt.yaml"), "options": {"runs": 2, "steps": 10}},
    {"command": "reach", "spec": str(EXAMPLES / "msd_chain_2.yaml"), "options": {"steps": 0}, "name": "bad-steps"},
]


def write_manifest(folder, jobs):
    path = folder / "manifest.yaml"
    path.write_text(json.dumps({"jobs": jobs}, indent=1))  # JSON is YAML
    return path


def run_cli(*args, timeout=300):
    return subprocess.run([CLI, "batch", *map(str, args)], capture_output=True, text=True, timeout=timeout)


@pytest.fixture(scope="module")
def fast_batch(tmp_path_factory):
    """The fast manifest on a LocalCluster of 2 workers (once for the module)."""
    folder = tmp_path_factory.mktemp("fast")
    manifest = write_manifest(folder, FAST_JOBS)
    summary = batch.run_batch(manifest, folder / "out", workers=2, cli=CLI, progress=False)
    return manifest, folder / "out", summary


def test_two_workers_match_sequential_runs(fast_batch):
    manifest, out, summary = fast_batch
    jobs = batch.load_manifest(manifest)
    assert len(jobs) >= 20 and len(COMMONROAD) == 11
    sequential = {job.id: (outcome, figures) for job, outcome, figures in batch.run_sequentially(manifest, cli=CLI)}
    assert [r["id"] for r in summary["jobs"]] == [j.id for j in jobs]
    for record in summary["jobs"]:
        outcome, figures = sequential[record["id"]]
        assert record["exit_code"] == outcome["exit_code"], record["id"]
        assert record["key_figures"] == figures, record["id"]
        assert record["message"] == outcome["message"], record["id"]
    counts = summary["counts"]
    assert counts == {"jobs": len(jobs), "ok": len(jobs) - 1, "failed": 1, "lost": 0, "resumed": 0}
    bad = next(r for r in summary["jobs"] if r["id"].startswith("bad-steps"))
    assert bad["status"] == "failed" and bad["exit_code"] == 2 and "steps" in bad["message"]
    # One result file per successful job (exactly those), one record per job, no temporary files.
    results = sorted(p.name for p in (out / "results").iterdir())
    assert results == sorted(pathlib.Path(r["result"]).name for r in summary["jobs"] if r["status"] == "ok")
    assert len(list((out / "jobs").iterdir())) == len(jobs)
    for record in summary["jobs"]:
        if record["status"] == "ok" and record["command"] != "identify":
            assert json.loads((out / record["result"]).read_text())["command"] == record["command"]
    # The three summary files agree.
    assert json.loads((out / "summary.json").read_text())["counts"] == counts
    rows = list(csv.DictReader((out / "summary.csv").open()))
    assert [r["id"] for r in rows] == [j.id for j in jobs] and rows[-1]["exit_code"] == "2"
    markdown = (out / "summary.md").read_text()
    assert all(j.id in markdown for j in jobs) and "## CommonRoad verification" in markdown


def test_traffic_report_covers_every_scenario(fast_batch):
    _, _, summary = fast_batch
    report = summary["traffic"]
    assert report["scenarios"] == len(COMMONROAD)
    assert set(report["algorithms"]) == {"Alg. 6.1", "Alg. 6.2"}
    for stats in report["algorithms"].values():
        assert stats["safe_steps"] + stats["unsafe_steps"] == 2 * len(COMMONROAD)
        p = stats["verdict_us"]
        assert 0 < p["p50"] <= p["p90"] <= p["p99"] <= p["p100"]
    assert report["agreement"]["compared_scenarios"] == len(COMMONROAD)
    for row in report["unsafe"]:
        assert row["steps"] and len(row["steps"]) == len(row["intervals"])


def test_the_commonroad_report_of_docs_batch_md(tmp_path):
    """examples/batch/commonroad.yaml gives the verdicts docs/batch.md reports."""
    summary = batch.run_batch(EXAMPLES / "batch" / "commonroad.yaml", tmp_path / "out", workers=2, cli=CLI,
                              progress=False)
    report = summary["traffic"]
    assert summary["counts"]["ok"] == report["scenarios"] == len(COMMONROAD)
    for stats in report["algorithms"].values():
        assert (stats["safe_steps"], stats["unsafe_steps"], stats["unsafe_scenarios"]) == (49, 61, 8)
    assert report["agreement"]["agreeing_scenarios"] == len(COMMONROAD)
    assert report["agreement"]["disagreeing_steps"] == 0
    assert {(u["scenario"], u["participant"]) for u in report["unsafe"]} == {
        ("DEU_A9-2_1_T-1", 2), ("DEU_Muc-3_1_T-1", 2), ("USA_US101-1_1_T-1", 484), ("USA_US101-1_1_T-1", 489),
        ("USA_US101-3_3_T-1", 399), ("DEU_Guetersloh-36_1_T-1", 38), ("DEU_Moelln-7_1_T-1", 316),
        ("FRA_Anglet-1_1_T-1", 310)}
    assert all(u["algorithms"] == ["Alg. 6.1", "Alg. 6.2"] for u in report["unsafe"])


def test_worker_killed_during_a_job_is_retried(tmp_path):
    # Jobs of about two seconds, so that one is surely running when its worker is killed.
    jobs = [{"command": "synth", "spec": str(EXAMPLES / "msd_chain/msd_4_alg3.2.yaml"), "name": f"msd4-{i}"}
            for i in range(4)]
    manifest = write_manifest(tmp_path, jobs)
    out = tmp_path / "out"
    process = subprocess.Popen([CLI, "batch", str(manifest), "--out", str(out), "--workers", "2"],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    killed = None
    deadline = time.monotonic() + 120
    while killed is None and time.monotonic() < deadline and process.poll() is None:
        for child in psutil.Process(process.pid).children(recursive=True):
            try:
                command = child.cmdline()
            except psutil.Error:
                continue
            if len(command) > 2 and command[0] == CLI and command[1] == "synth" and "--out" in command:
                worker = child.parent()
                killed = (command, worker.pid)
                worker.kill()
                break
        time.sleep(0.05)
    stdout, stderr = process.communicate(timeout=300)
    assert killed is not None, "no running job was seen"
    assert process.returncode == 0, stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["counts"]["ok"] == summary["counts"]["jobs"] == len(jobs)
    retried = [r for r in summary["jobs"] if r["attempts"] >= 2]
    assert len(retried) >= 1, [(r["id"], r["attempts"]) for r in summary["jobs"]]
    assert all(r["attempts"] >= 1 for r in summary["jobs"])
    assert len(list((out / "results").iterdir())) == len(list((out / "jobs").iterdir())) == summary["counts"]["jobs"]


def test_existing_scheduler(tmp_path):
    from distributed import LocalCluster

    manifest = write_manifest(tmp_path, FAST_JOBS[-10:-1])
    with LocalCluster(n_workers=2, threads_per_worker=1, host="127.0.0.1", dashboard_address=None) as cluster:
        result = run_cli(manifest, "--out", tmp_path / "out", "--scheduler", cluster.scheduler_address)
    assert result.returncode == 0, result.stderr
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["cluster"].startswith(f"the scheduler {cluster.scheduler_address} (2 workers")
    assert summary["counts"]["ok"] == summary["counts"]["jobs"] == len(batch.load_manifest(manifest))


def test_interrupted_batch_resumes_without_rerunning_finished_jobs(tmp_path):
    manifest = write_manifest(tmp_path, traffic_jobs({"steps": 10, "horizon": 17}))  # 0.1-1 s each
    out = tmp_path / "out"
    process = subprocess.Popen([CLI, "batch", str(manifest), "--out", str(out), "--workers", "1"],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and process.poll() is None:
        if (out / "jobs").is_dir() and len(list((out / "jobs").glob("*.json"))) >= 3:
            break
        time.sleep(0.02)
    process.send_signal(signal.SIGINT)
    _, stderr = process.communicate(timeout=120)
    assert process.returncode == 130, stderr
    assert "--resume" in stderr
    finished = {p.stem: p.stat().st_mtime_ns for p in (out / "jobs").glob("*.json")}
    assert 3 <= len(finished) < len(COMMONROAD)

    resumed = run_cli(manifest, "--out", out, "--workers", "1", "--resume")
    assert resumed.returncode == 0, resumed.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["counts"]["ok"] == len(COMMONROAD)
    assert summary["counts"]["resumed"] == len(finished)
    for record in summary["jobs"]:
        assert record["resumed"] == (record["id"] in finished)
    # The records of the finished jobs were not rewritten, i.e. those jobs did not run again.
    assert {k: (out / "jobs" / f"{k}.json").stat().st_mtime_ns for k in finished} == finished

    again = batch.run_batch(manifest, out, workers=1, resume=True, cli=CLI, progress=False)
    assert again["counts"]["resumed"] == len(COMMONROAD) and again["cluster"].startswith("no cluster")


def test_python_entry_matches_cli_help():
    help_text = run_cli("--help", timeout=60)
    assert help_text.returncode == 0 and "--scheduler" in help_text.stdout and "--resume" in help_text.stdout


@pytest.mark.parametrize("text, code, message", [
    ("jobs: [", 2, "not valid YAML"),
    ("tasks: []", 2, "expected a map with the key 'jobs'"),
    ("jobs: []", 2, "jobs: expected a non-empty list"),
    ("jobs:\n  - command: synth\n    specs: x.yaml\n", 2, "jobs[0]: unknown key 'specs'"),
    ("jobs:\n  - command: frobnicate\n    spec: manifest.yaml\n", 2, "unknown command 'frobnicate'"),
    ("jobs:\n  - command: synth\n    spec: nowhere.yaml\n", 6, "jobs[0]: spec: nowhere.yaml: no such file"),
    ("jobs:\n  - command: traffic\n    glob: '*.xml'\n", 2, "matches no file"),
    ("jobs:\n  - command: traffic\n    glob: '*.yaml'\n  - command: traffic\n    scenario: manifest.yaml\n", 2,
     "the same job as jobs[0]"),
    ("jobs:\n  - command: synth\n    spec: manifest.yaml\n    options: {out: x.json}\n", 2, "set by the batch"),
])
def test_manifest_errors(tmp_path, text, code, message):
    manifest = tmp_path / "manifest.yaml"
    manifest.write_text(text)
    result = run_cli(manifest, "--out", tmp_path / "out", timeout=60)
    assert result.returncode == code, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("safeset: error: ") and message in lines[0], result.stderr


def test_command_line_errors(tmp_path):
    missing = run_cli(tmp_path / "none.yaml", "--out", tmp_path / "out", timeout=60)
    assert missing.returncode == 6 and "no such manifest file" in missing.stderr
    manifest = write_manifest(tmp_path, FAST_JOBS[1:2])
    unreachable = run_cli(manifest, "--out", tmp_path / "out", "--scheduler", "tcp://127.0.0.1:9", timeout=60)
    assert unreachable.returncode == 6 and "--scheduler tcp://127.0.0.1:9: cannot connect" in unreachable.stderr
    both = run_cli(manifest, "--out", tmp_path / "out", "--scheduler", "tcp://127.0.0.1:9", "--workers", "2",
                   timeout=60)
    assert both.returncode == 2 and "--workers applies to the LocalCluster only" in both.stderr
    unwritable = run_cli(manifest, "--out", "/proc/safeset-batch", timeout=60)
    assert unwritable.returncode == 6 and "--out /proc/safeset-batch: cannot create the folder" in unwritable.stderr
    no_out = run_cli(manifest, timeout=60)
    assert no_out.returncode == 2 and "--out" in no_out.stderr
    with pytest.raises(batch.MissingFileError):
        batch.run_batch(tmp_path / "none.yaml", tmp_path / "out", cli=CLI)


def test_failed_jobs_give_exit_code_1(tmp_path):
    manifest = write_manifest(tmp_path, FAST_JOBS[-1:])
    result = run_cli(manifest, "--out", tmp_path / "out", "--workers", "1", "-v", timeout=120)
    assert result.returncode == 1, result.stderr
    assert "failed (exit 2)" in result.stderr
