"""One job, as a Dask worker (or a plain loop) runs it: the `safeset` binary as a subprocess.

The result file is written by the CLI into a private temporary folder of the worker and
returned as bytes, so workers need no shared output folder and only the client writes the
batch's files (exactly once per job). The inputs must exist on the worker under the same
paths (a shared file system, or the same checkout at the same place).
"""
import os
import shutil
import signal
import socket
import subprocess
import tempfile
import time

#: Lines of a failed job's stderr kept in its record.
STDERR_TAIL_LINES = 20
#: Dask event topic of job starts (one event per attempt; the client counts them).
START_EVENT_TOPIC = "safeset-batch-start"

#: util-linux's setpriv starts a job with the parent-death signal SIGKILL (PR_SET_PDEATHSIG), so the
#: job dies with its worker and no orphan computes on; without it, jobs start directly. (A
#: preexec_fn would do the same but makes every start a full fork of the worker, ~20 ms.)
_SETPRIV = shutil.which("setpriv")
_DIE_WITH_WORKER = [_SETPRIV, "--pdeathsig", "KILL", "--"] if _SETPRIV else []


def _log_start(job):
    try:
        from distributed import get_worker
    except ImportError:
        return
    try:
        worker = get_worker()
    except ValueError:  # not inside a Dask task
        return
    worker.log_event(START_EVENT_TOPIC, {"id": job["id"], "run": job.get("run"), "worker": worker.address})


def warm_up():
    """Run on every worker at the start (client.run): importing this module on the worker then
    counts as the cluster's start, not as the first job's time."""
    return None


def error_message(stderr_text, exit_code):
    """The CLI's one-line error (the last "safeset: error:" line), or a description of the exit."""
    for line in reversed(stderr_text.splitlines()):
        if line.startswith("safeset: error: "):
            return line[len("safeset: error: "):]
    if exit_code < 0:
        return f"killed by signal {-exit_code} ({signal.Signals(-exit_code).name})"
    return f"exit code {exit_code} without an error message"


def run_job(job, cli):
    """Runs ``cli`` with the job's arguments and ``--out`` in a temporary folder.

    job: :meth:`safeset.batch.manifest.Job.to_dict`. ``SAFESET_CLI`` in the worker's
    environment overrides ``cli`` (for workers that have the binary elsewhere). Returns a dict:
    id, exit_code (negative: killed by that signal), message (None on success), seconds (the
    subprocess's wall time), result (the bytes of the result file; None if
    the job failed),
    stderr_tail, worker (host:pid).
    """
    _log_start(job)
    binary = os.environ.get("SAFESET_CLI", cli)
    worker = f"{socket.gethostname()}:{os.getpid()}"
    if not os.access(binary, os.X_OK):
        return {"id": job["id"], "exit_code": 6, "message": f"cannot run {binary} on {worker}: not an executable file",
                "seconds": 0.0, "result": None, "stderr_tail": "", "worker": worker}
    with tempfile.TemporaryDirectory(prefix="safeset-batch-") as folder:
        out = os.path.join(folder, "result" + job["out_suffix"])
        argv = [*_DIE_WITH_WORKER, binary, *job["arguments"], "--out", out]
        start = time.perf_counter()
        try:
            process = subprocess.run(argv, cwd=job["cwd"], stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                     stderr=subprocess.PIPE, check=False)
        except OSError as e:
            return {"id": job["id"], "exit_code": 6, "message": f"cannot run {binary} in {job['cwd']}: {e.strerror}",
                    "seconds": time.perf_counter() - start, "result": None, "stderr_tail": "",
                    "worker": worker}
        seconds = time.perf_counter() - start
        stderr_text = process.stderr.decode("utf-8", "replace")
        result, message = None, None
        if process.returncode == 0:
            try:
                with open(out, "rb") as f:
                    result = f.read()
            except OSError:
                message = "the command exited 0 but wrote no result file"
        else:
            message = error_message(stderr_text, process.returncode)
    return {
        "id": job["id"],
        "exit_code": process.returncode,
        "message": message,
        "seconds": seconds,
        "result": result,
        "stderr_tail": "" if process.returncode == 0 else "\n".join(stderr_text.splitlines()[-STDERR_TAIL_LINES:]),
        "worker": worker,
    }
