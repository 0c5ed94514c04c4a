"""python -m lightopt_pipeline submit MANIFEST [--scheduler ADDRESS] [--workers N]
                                  [--allowed-failures N] [--no-progress]

Runs every job of the manifest that has not finished before with the same
inputs, on the Dask scheduler at ADDRESS (e.g. tcp://10.0.0.5:8786) or on a
local cluster of N single-threaded worker processes (default: one per core).
Writes summary.csv and summary.md in the manifest's output folder.

Exit status: 0 when every job finished, 1 when one failed or was lost,
2 for a bad manifest or command line.
"""
from __future__ import annotations

import argparse
import sys

from .manifest import ManifestError, load
from .submit import submit

PROGRAM = "lightopt-pipeline"


def parse_arguments(argv: list[str]) -> argparse.Namespace:
    parser = argparse.ArgumentParser(prog="python -m lightopt_pipeline",
                                     description="Run a manifest of lightopt jobs on Dask.")
    commands = parser.add_subparsers(dest="command", required=True)
    run = commands.add_parser("submit", help="run the manifest's jobs and write its summary")
    run.add_argument("manifest", help="the jobs (TOML)")
    run.add_argument("--scheduler", metavar="ADDRESS",
                     help="a running Dask scheduler; default: a local cluster")
    run.add_argument("--workers", type=int, metavar="N",
                     help="worker processes of the local cluster (default: one per core)")
    run.add_argument("--allowed-failures", type=int, default=3, metavar="N",
                     help="reruns of a job whose worker died, on the local cluster (default 3)")
    run.add_argument("--no-progress", dest="progress", action="store_false",
                     help="no progress bar")
    return parser.parse_args(argv)


def main(argv: list[str]) -> int:
    args = parse_arguments(argv)
    try:
        rows = submit(load(args.manifest), scheduler=args.scheduler, workers=args.workers,
                      allowed_failures=args.allowed_failures, show_progress=args.progress)
    except ManifestError as error:
        print(f"{PROGRAM}: error: {error}", file=sys.stderr)
        return 2
    return 0 if all(row["status"] in ("ok", "cached") for row in rows) else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
