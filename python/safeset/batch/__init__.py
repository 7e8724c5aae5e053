"""safeset.batch: many `safeset` CLI jobs on a Dask cluster (docs/batch.md).

Each job is one run of the `safeset` binary (JSON in, JSON out) in a Dask task; Dask does the
scheduling, re-runs the job of a worker that dies (at most ``distributed.scheduler.allowed-failures``
times, default 3, then the job is recorded as ``lost``), and scales from a LocalCluster on
loopback to a cluster of machines. The client writes, under ``out``::

    results/<job id>.json   the command's result file (written atomically, only on success)
    jobs/<job id>.json      the job's record: status, exit code, message, seconds, attempts, ...
    summary.json, summary.csv, summary.md

``python -m safeset.batch`` (and ``safeset batch``) is the command-line entry.
"""
import json
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
import time
import uuid

from ..errors import Error, InvalidInputError, IoError
from . import summary as summaries
from .execute import START_EVENT_TOPIC, run_job, warm_up
from .manifest import Job, ManifestError, MissingFileError, load_manifest

__all__ = ["Job", "ManifestError", "MissingFileError", "SchedulerError", "check_commands", "find_cli",
           "load_manifest", "run_batch", "run_job", "run_sequentially"]

#: Seconds to wait for a scheduler given by address.
SCHEDULER_TIMEOUT_S = 10


class SchedulerError(IoError):
    """The scheduler address cannot be reached (exit code 6)."""


def find_cli(cli=None):
    """The `safeset` binary: ``cli``, else ``$SAFESET_CLI`` (set by `safeset batch`), else PATH."""
    candidate = cli or os.environ.get("SAFESET_CLI") or shutil.which("safeset")
    if not candidate or not os.access(candidate, os.X_OK):
        raise IoError("cannot find the safeset binary (give cli=, set SAFESET_CLI, or put safeset on PATH)")
    return os.path.abspath(candidate)


def check_commands(jobs, cli, manifest="manifest"):
    """InvalidInputError naming the first command the binary does not have (one --help run each)."""
    for command in sorted({j.command for j in jobs}):
        probe = subprocess.run([cli, command, "--help"], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                               check=False)
        if probe.returncode != 0:
            lines = [line for line in probe.stderr.decode("utf-8", "replace").splitlines() if line.strip()]
            message = lines[-1].removeprefix("safeset: error: ") if lines else f"'{command}': not a command of {cli}"
            raise ManifestError(f"{manifest}: {message}")


def _write_atomically(path, data):
    """Writes under a temporary name in the same folder, then renames: never a partial file."""
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=path.parent, prefix="." + path.name + ".", delete=False) as f:
            temporary = f.name
            f.write(data if isinstance(data, bytes) else data.encode("utf-8"))
        os.replace(temporary, path)
    except OSError as e:
        raise IoError(f"{path}: cannot write ({e.strerror})") from None


def _valid_result(path, command):
    """A result file that a finished job wrote: it parses, and a JSON one names its command."""
    try:
        data = path.read_bytes()
    except OSError:
        return None
    if not data:
        return None
    if path.suffix != ".json":
        return data
    try:
        parsed = json.loads(data)
    except ValueError:
        return None
    if isinstance(parsed, dict) and parsed.get("command", command) != command:
        return None
    return data


class _Progress:
    """A one-line progress bar on stderr when it is a terminal (nothing otherwise)."""

    WIDTH = 30

    def __init__(self, total, enabled):
        self.total, self.done, self.failed = total, 0, 0
        self.enabled = enabled and total > 0
        self.start = time.monotonic()

    def update(self, ok):
        self.done += 1
        self.failed += not ok
        if self.enabled:
            filled = self.WIDTH * self.done // self.total
            sys.stderr.write(f"\rsafeset: batch [{'#' * filled}{'.' * (self.WIDTH - filled)}] {self.done}/{self.total} "
                             f"jobs, {self.failed} failed, {time.monotonic() - self.start:.0f} s")
            sys.stderr.flush()

    def close(self):
        if self.enabled:
            sys.stderr.write("\n")


def _record(job, base, outcome=None, status=None, attempts=0, figures=None, resumed=False):
    outcome = outcome or {}
    return {
        "id": job.id, "command": job.command, "input": job.input,
        "input_name": os.path.relpath(job.input, base) if job.input else "",
        "arguments": job.arguments(), "status": status, "exit_code": outcome.get("exit_code"),
        "message": outcome.get("message"), "seconds": outcome.get("seconds"), "attempts": attempts,
        "worker": outcome.get("worker"), "key_figures": figures or {}, "resumed": resumed,
        "result": f"results/{job.id}{job.out_suffix}" if status == "ok" else None,
        "stderr_tail": outcome.get("stderr_tail", ""),
    }


def _parsed(data, suffix):
    if suffix != ".json":
        return None
    try:
        return json.loads(data)
    except ValueError:
        return None


def _start_cluster(workers):
    import logging

    from distributed import LocalCluster

    # Loopback only, no dashboard; one job at a time per worker process.
    return LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                        dashboard_address=None, silence_logs=logging.ERROR)


def _connect(scheduler, workers):
    from distributed import Client

    if scheduler is None:
        cluster = _start_cluster(workers)
        return Client(cluster), cluster, f"a LocalCluster of {workers} worker processes"
    try:
        client = Client(scheduler, timeout=SCHEDULER_TIMEOUT_S)
    except (OSError, TimeoutError) as e:
        raise SchedulerError(f"--scheduler {scheduler}: cannot connect ({e})") from None
    except ValueError as e:
        raise InvalidInputError(f"--scheduler {scheduler}: not a scheduler address ({e})") from None
    count = len(client.scheduler_info()["workers"])
    return client, None, f"the scheduler {scheduler} ({count} workers at the start)"


def run_batch(manifest, out, scheduler=None, workers=2, resume=False, cli=None, progress=None):
    """Runs the jobs of ``manifest`` (a path) and writes their results and the summary to ``out``.

    scheduler: None starts a LocalCluster of ``workers`` processes on 127.0.0.1; else the address
    of a running Dask scheduler (``tcp://host:8786``, ``tls://...`` with Dask's security config).
    resume: keep the jobs whose record says ok and whose result file is valid. cli: the binary
    (default :func:`find_cli`). progress: draw a progress bar on stderr (default: if a terminal).
    Returns the summary dict (also written as summary.json). Raises ManifestError (exit 2),
    MissingFileError / SchedulerError / IoError (exit 6); a job's failure is a record, not an
    exception. KeyboardInterrupt stops the batch; the finished jobs stay recorded.
    """
    if not isinstance(workers, int) or workers < 1:
        raise InvalidInputError(f"--workers: {workers} is not a positive number of worker processes")
    manifest_path = pathlib.Path(manifest)
    jobs = load_manifest(manifest_path)
    binary = find_cli(cli)
    check_commands(jobs, binary, str(manifest_path))
    out = pathlib.Path(out)
    try:
        (out / "results").mkdir(parents=True, exist_ok=True)
        (out / "jobs").mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise IoError(f"--out {out}: cannot create the folder ({e.strerror})") from None
    base = manifest_path.resolve().parent

    records, results, pending = {}, {}, []
    for job in jobs:
        kept = _resumable(job, out) if resume else None
        if kept is None:
            pending.append(job)
            continue
        record, data = kept
        record["resumed"] = True
        records[job.id] = record
        parsed = _parsed(data, job.out_suffix)
        if parsed is not None:
            results[job.id] = parsed

    started = time.perf_counter()
    cluster_label, cluster_start_s, jobs_wall_s = "no cluster (every job kept by --resume)", 0.0, 0.0
    if pending:
        bar = _Progress(len(pending), sys.stderr.isatty() if progress is None else progress)
        client, cluster = None, None
        try:
            client, cluster, cluster_label = _connect(scheduler, workers)
            try:
                client.run(warm_up)
            except Exception as e:  # warm_up does nothing: only its import can fail (Dask re-raises it as Exception)
                raise IoError(f"the workers cannot import safeset.batch (install the package there or put it on "
                              f"their PYTHONPATH): {e}") from None
            cluster_start_s = time.perf_counter() - started
            jobs_started = time.perf_counter()
            try:
                attempts = _run_pending(client, pending, binary, uuid.uuid4().hex, out, base, records, results, bar)
            except Error:
                raise
            except OSError as e:  # the connection to the scheduler (CommClosedError is an OSError)
                raise SchedulerError(f"lost the connection to the scheduler ({e}); --resume continues") from None
            jobs_wall_s = time.perf_counter() - jobs_started
            for job in pending:
                records[job.id]["attempts"] = attempts.get(job.id, records[job.id]["attempts"])
                _write_atomically(out / "jobs" / f"{job.id}.json", json.dumps(records[job.id], indent=2) + "\n")
        finally:
            bar.close()
            if client is not None:
                client.close()
            if cluster is not None:
                cluster.close()

    ordered = [records[j.id] for j in jobs]
    summary = {
        "manifest": str(manifest_path), "out": str(out), "cluster": cluster_label,
        "counts": {
            "jobs": len(ordered), "ok": sum(r["status"] == "ok" for r in ordered),
            "failed": sum(r["status"] == "failed" for r in ordered), "lost": sum(r["status"] == "lost" for r in ordered),
            "resumed": sum(r["resumed"] for r in ordered),
        },
        "timing": {"wall_s": time.perf_counter() - started, "cluster_start_s": cluster_start_s,
                   "jobs_wall_s": jobs_wall_s,
                   "job_seconds_sum": sum(r["seconds"] or 0.0 for r in ordered if not r["resumed"])},
        "jobs": ordered,
        "traffic": summaries.traffic_report(ordered, results),
    }
    _write_atomically(out / "summary.json", summaries.summary_json(summary))
    _write_atomically(out / "summary.csv", summaries.summary_csv(summary))
    _write_atomically(out / "summary.md", summaries.summary_markdown(summary))
    return summary


def _resumable(job, out):
    try:
        record = json.loads((out / "jobs" / f"{job.id}.json").read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(record, dict) or record.get("id") != job.id or record.get("status") != "ok":
        return None
    data = _valid_result(out / "results" / f"{job.id}{job.out_suffix}", job.command)
    return None if data is None else (record, data)


def _run_pending(client, pending, binary, run, out, base, records, results, bar):
    from distributed import as_completed
    from distributed.scheduler import KilledWorker

    by_key = {}
    futures = []
    for job in pending:
        future = client.submit(run_job, {**job.to_dict(), "run": run}, binary, key=f"safeset-batch-{run}-{job.id}",
                               pure=False)
        by_key[future.key] = job
        futures.append(future)
    try:
        for future in as_completed(futures):
            job = by_key[future.key]
            try:
                outcome = future.result()
            except KilledWorker as e:
                records[job.id] = _record(job, base, {"message": f"lost: {e}"}, status="lost")
                bar.update(False)
                continue
            if outcome["result"] is not None:
                _write_atomically(out / "results" / f"{job.id}{job.out_suffix}", outcome["result"])
                parsed = _parsed(outcome["result"], job.out_suffix)
                if parsed is not None:
                    results[job.id] = parsed
                figures = summaries.key_figures(job.command, parsed)
                records[job.id] = _record(job, base, outcome, status="ok", attempts=1, figures=figures)
            else:
                records[job.id] = _record(job, base, outcome, status="failed", attempts=1)
            # Written now, so an interrupted batch keeps it; rewritten with the attempt count at the end.
            _write_atomically(out / "jobs" / f"{job.id}.json", json.dumps(records[job.id], indent=2) + "\n")
            bar.update(records[job.id]["status"] == "ok")
        return _attempts(client, run, by_key)
    except BaseException:
        client.cancel(futures)
        raise


def _attempts(client, run, by_key):
    """Runs per job id: the starts run_job logged as events in this batch run, or one more than the
    worker deaths the scheduler counted for the task (a start event may die with its worker)."""

    # Nested, so that it is pickled by value: the scheduler need not have safeset installed.
    def worker_deaths(keys, dask_scheduler=None):
        return {key: dask_scheduler.tasks[key].suspicious for key in keys if key in dask_scheduler.tasks}

    counts = {}
    for _, event in client.get_events(START_EVENT_TOPIC):
        if event.get("run") == run:
            counts[event["id"]] = counts.get(event["id"], 0) + 1
    for key, deaths in client.run_on_scheduler(worker_deaths, list(by_key)).items():
        job_id = by_key[key].id
        counts[job_id] = max(counts.get(job_id, 0), deaths + 1)
    return counts


def run_sequentially(manifest, cli=None):
    """The jobs of ``manifest`` one after another in this process, without Dask (a reference for
    tests and measurements); returns a list of (Job, outcome, key figures)."""
    binary = find_cli(cli)
    rows = []
    for job in load_manifest(manifest):
        outcome = run_job(job.to_dict(), binary)
        parsed = _parsed(outcome["result"], job.out_suffix) if outcome["result"] is not None else None
        rows.append((job, outcome, summaries.key_figures(job.command, parsed)))
    return rows

