"""`python -m safeset.batch MANIFEST --out DIR [--scheduler ADDRESS] [--workers N] [--resume]`
(what `safeset batch` runs). Exit codes (docs/batch.md): 0 every job succeeded; 1 the batch
finished but some jobs failed or were lost (see the summary); 2 malformed manifest, unknown
command, bad command line; 6 a missing or unreadable file, an output folder that cannot be
written, an unreachable scheduler; 70 internal error; 130 interrupted (--resume continues).
"""
import argparse
import sys

from ..errors import Error
from . import run_batch

#: Exit code when the batch finished but at least one job failed or was lost.
EXIT_JOBS_FAILED = 1
EXIT_INTERRUPTED = 130
EXIT_INTERNAL = 70
DEFAULT_WORKERS = 2


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        sys.stderr.write(f"safeset: error: batch: {message} (see 'safeset batch --help')\n")
        sys.exit(2)


def main(argv=None):
    parser = _Parser(prog="safeset batch", description=(
        "Run the jobs of a manifest (safeset commands with their inputs and options) on a Dask cluster: "
        "a LocalCluster on 127.0.0.1 by default, or a running scheduler. Writes one result file per job, "
        "a record per job and summary.json, summary.csv, summary.md under --out (docs/batch.md)."))
    parser.add_argument("manifest", metavar="MANIFEST", help="YAML manifest listing the jobs")
    parser.add_argument("--out", "-o", required=True, metavar="DIR", help="folder of the results and the summary")
    parser.add_argument("--scheduler", metavar="ADDRESS",
                        help="address of a running Dask scheduler (tcp://host:8786; tls:// with Dask's security "
                             "settings); default: start a LocalCluster")
    parser.add_argument("--workers", type=int, metavar="N",
                        help="worker processes of the LocalCluster (one job at a time each; default 2)")
    parser.add_argument("--resume", action="store_true",
                        help="keep the jobs whose result in --out is valid, run the others")
    verbosity = parser.add_mutually_exclusive_group()
    verbosity.add_argument("--quiet", "-q", action="store_true", help="print nothing but errors")
    verbosity.add_argument("--verbose", "-v", action="store_true", help="also print one line per failed job")
    args = parser.parse_args(argv)
    if args.scheduler is not None and args.workers is not None:
        parser.error("--workers applies to the LocalCluster only; the scheduler's workers are started with it")

    try:
        summary = run_batch(args.manifest, args.out, scheduler=args.scheduler, workers=DEFAULT_WORKERS if args.workers is None else args.workers,
                            resume=args.resume, progress=None if not args.quiet else False)
    except Error as e:
        sys.stderr.write(f"safeset: error: {e}\n")
        return e.code
    except KeyboardInterrupt:
        sys.stderr.write(f"\nsafeset: batch: interrupted; the finished jobs are in {args.out} "
                         f"(run again with --resume to continue)\n")
        return EXIT_INTERRUPTED
    except Exception as e:  # a bug of the batch layer or of Dask: exit 70, never 1
        sys.stderr.write(f"safeset: error: internal error: {type(e).__name__}: {e}\n")
        return EXIT_INTERNAL
    counts = summary["counts"]
    if args.verbose:
        for record in summary["jobs"]:
            if record["status"] != "ok":
                sys.stderr.write(f"safeset: batch: {record['id']}: {record['status']} "
                                 f"(exit {record['exit_code']}): {record['message']}\n")
    if not args.quiet:
        sys.stderr.write(f"safeset: batch: {counts['jobs']} jobs: {counts['ok']} ok, {counts['failed']} failed, "
                         f"{counts['lost']} lost, {counts['resumed']} kept by --resume; "
                         f"{summary['timing']['wall_s']:.1f} s -> {args.out}/summary.md\n")
    return 0 if counts["ok"] == counts["jobs"] else EXIT_JOBS_FAILED


if __name__ == "__main__":
    sys.exit(main())
