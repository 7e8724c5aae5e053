#!/usr/bin/env python3
"""The two measurements of docs/batch.md, in one run on the same jobs:

1. speed-up: the jobs of MANIFEST (default examples/batch/commonroad.yaml) one after another in
   this process (safeset.batch.run_sequentially: the same subprocess per job, no Dask) and as a
   batch on a LocalCluster of 2 workers, alternating, REPEAT times; prints the medians and the
   ratio of the batch's job phase (first submit to last result) and of its whole run (with the
   start of the cluster) to the sequential time;
2. what the machine gives two processes: the longest job of MANIFEST twice at once (two
   subprocesses) against twice one after another, REPEAT times (no Dask involved; on an idle
   2-core machine the ratio is about 0.5);
3. per-job overhead of the batch layer: N short jobs (`safeset reach` of 1 step) run directly with
   subprocess one after another, and as a batch on 1 worker; (job phase - direct) / N.

Usage: PYTHONPATH=build/release/python /usr/bin/python3 scripts/bench_batch.py [MANIFEST] [--repeat R] [--jobs N]
(SAFESET_CLI, or build/release/safeset).
"""
import argparse
import json
import os
import pathlib
import statistics
import subprocess
import tempfile
import time

import safeset.batch as batch

ROOT = pathlib.Path(__file__).resolve().parents[1]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("manifest", nargs="?", default=str(ROOT / "examples" / "batch" / "commonroad.yaml"))
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--jobs", type=int, default=40)
    args = parser.parse_args()
    cli = batch.find_cli(os.environ.get("SAFESET_CLI") or str(ROOT / "build" / "release" / "safeset"))

    sequential, phase, whole = [], [], []
    for _ in range(args.repeat):
        start = time.perf_counter()
        rows = batch.run_sequentially(args.manifest, cli=cli)
        sequential.append(time.perf_counter() - start)
        assert all(outcome["exit_code"] == 0 for _, outcome, _ in rows)
        with tempfile.TemporaryDirectory() as out:
            summary = batch.run_batch(args.manifest, out, workers=2, cli=cli, progress=False)
        assert summary["counts"]["ok"] == summary["counts"]["jobs"]
        phase.append(summary["timing"]["jobs_wall_s"])
        whole.append(summary["timing"]["wall_s"])
    s, p, w = (statistics.median(v) for v in (sequential, phase, whole))
    print(f"{args.manifest}: {len(rows)} jobs, medians of {args.repeat}: sequential {s:.2f} s; 2 workers: "
          f"job phase {p:.2f} s ({p / s:.2f}x), whole run with the cluster start {w:.2f} s ({w / s:.2f}x)")

    longest, _, _ = max(rows, key=lambda row: row[1]["seconds"])
    with tempfile.TemporaryDirectory() as folder:
        argv = [[cli, *longest.arguments(), "--out", os.path.join(folder, f"{i}.json")] for i in range(2)]
        one_after_another, at_once = [], []
        for _ in range(args.repeat):
            start = time.perf_counter()
            for a in argv:
                subprocess.run(a, cwd=longest.cwd, check=True, stderr=subprocess.DEVNULL)
            one_after_another.append(time.perf_counter() - start)
            start = time.perf_counter()
            for process in [subprocess.Popen(a, cwd=longest.cwd, stderr=subprocess.DEVNULL) for a in argv]:
                process.wait()
            at_once.append(time.perf_counter() - start)
    a, b = statistics.median(one_after_another), statistics.median(at_once)
    print(f"the longest job ({longest.id}) twice: one after another {a:.2f} s, at once {b:.2f} s ({b / a:.2f}x)")

    with tempfile.TemporaryDirectory() as folder:
        folder = pathlib.Path(folder)
        spec = ROOT / "examples" / "double_integrator_ct.yaml"
        jobs = [{"command": "reach", "spec": str(spec), "options": {"steps": 1}, "name": f"r{i}"} for i in range(args.jobs)]
        manifest = folder / "short.yaml"
        manifest.write_text(json.dumps({"jobs": jobs}))
        start = time.perf_counter()
        for i in range(args.jobs):
            subprocess.run([cli, "reach", str(spec), "--steps", "1", "--out", str(folder / "direct.json")], check=True,
                           stderr=subprocess.DEVNULL)
        direct = time.perf_counter() - start
        summary = batch.run_batch(manifest, folder / "out", workers=1, cli=cli, progress=False)
        phase_s = summary["timing"]["jobs_wall_s"]
        in_jobs = summary["timing"]["job_seconds_sum"]
        print(f"{args.jobs} short jobs: direct {direct:.2f} s ({1e3 * direct / args.jobs:.1f} ms each); batch on 1 "
              f"worker: job phase {phase_s:.2f} s, of which {in_jobs:.2f} s in the subprocesses; overhead "
              f"{1e3 * (phase_s - direct) / args.jobs:.1f} ms per job (vs direct), "
              f"{1e3 * (phase_s - in_jobs) / args.jobs:.1f} ms per job (vs the subprocess times); cluster start "
              f"{summary['timing']['cluster_start_s']:.2f} s")


if __name__ == "__main__":
    main()
