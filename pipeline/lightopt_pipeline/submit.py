"""Submits a manifest's jobs to a Dask distributed scheduler.

Sent where: the client (this process) reads the manifest and hashes the
scenes; each job that has no finished result of its hash goes to the
scheduler as a task (the Job: paths and settings, no scene data); a worker
runs it as a process of its own, which reads the scene and writes the outputs
in the job's folder (so workers need the same paths: one machine, or a shared
file system); the worker sends back a small result (status, objective,
lights, seconds), from which the client writes the summary. A worker that
dies has its job rerun by the scheduler on another (distributed's
allowed-failures, 3 by default, then the job is lost: KilledWorker).
"""
from __future__ import annotations

import contextlib
import os
import shutil
import subprocess
import sys
from pathlib import Path

import dask
from distributed import Client, LocalCluster, as_completed
from tqdm import tqdm

from . import hashing, runner, summary
from .manifest import RUN_OPTIONS, Manifest, ManifestError


def known_options(tools: runner.Tools) -> set[str] | None:
    """The solver options `lightopt options` lists (None without the CLI)."""
    try:
        listed = subprocess.run([tools.lightopt, "options"], capture_output=True, text=True, check=True)
    except (OSError, subprocess.CalledProcessError):
        return None
    return {line.split()[0] for line in listed.stdout.splitlines() if line.strip()}


def check_settings(manifest: Manifest, options: set[str]) -> None:
    for job in manifest.jobs:
        for name, _ in job.settings:
            if name not in options and name not in RUN_OPTIONS:
                raise ManifestError(manifest.path, name, f"not a lightopt option (in {job.name}); "
                                    "`lightopt options` lists them")


def plan(manifest: Manifest) -> list[tuple]:
    """(job, hash, stored result or None) per job; a stored result is one
    that finished with the same hash."""
    planned = []
    for job in manifest.jobs:
        digest = hashing.job_hash(job)
        stored = runner.read_result(job.folder)
        finished = stored and stored.get("hash") == digest and stored.get("status") == "ok"
        planned.append((job, digest, stored if finished else None))
    return planned


@contextlib.contextmanager
def connect(scheduler: str | None, workers: int | None, allowed_failures: int):
    """A client of the scheduler at that address, or of a local cluster of
    one single-threaded worker process per core (or per `workers`)."""
    if scheduler:
        with Client(scheduler) as client:
            yield client
        return
    with dask.config.set({"distributed.scheduler.allowed-failures": allowed_failures}):
        with LocalCluster(n_workers=workers or os.cpu_count(), threads_per_worker=1, processes=True,
                          host="127.0.0.1", dashboard_address=None) as cluster, Client(cluster) as client:
            yield client


def run(client: Client, todo: list[tuple], tools: runner.Tools, show_progress: bool) -> dict:
    """Runs the jobs on the cluster; their results by job name."""
    names = {}
    for job, digest, _ in todo:
        shutil.rmtree(job.folder, ignore_errors=True)  # an older run's outputs
        future = client.submit(runner.run_job, job, digest, tools, key=f"lightopt-{job.name}-{digest[:16]}")
        names[future] = job.name
    results = {}
    bar = tqdm(total=len(names), unit="job", disable=not show_progress)
    for future in as_completed(names):
        try:
            results[names[future]] = future.result()
        except Exception as error:  # the scheduler gave the job up (e.g. KilledWorker)
            results[names[future]] = {"status": "lost", "message": f"{type(error).__name__}: {error}"}
        if show_progress:
            bar.write(f"{names[future]}: {results[names[future]]['status']}")
        bar.update()
    bar.close()
    return results


def submit(manifest: Manifest, scheduler: str | None = None, workers: int | None = None,
           allowed_failures: int = 3, show_progress: bool = True) -> list[dict[str, str]]:
    """Runs what is not finished yet; writes and returns the summary rows."""
    tools = runner.Tools.resolve(manifest.tools)
    options = known_options(tools)
    if options is not None:
        check_settings(manifest, options)
    planned = plan(manifest)
    todo = [item for item in planned if item[2] is None]
    print(f"lightopt-pipeline: {len(planned)} jobs, {len(planned) - len(todo)} finished before, "
          f"{len(todo)} to run", flush=True)
    results = {}
    if todo:
        with connect(scheduler, workers, allowed_failures) as client:
            results = run(client, todo, tools, show_progress)
    rows = [summary.row(job, results.get(job.name) or dict(stored, status="cached"), manifest.path.parent)
            for job, _, stored in planned]
    table, text = summary.write(rows, manifest.output)
    sys.stdout.write("\n" + summary.markdown(rows))
    print(f"lightopt-pipeline: wrote {table} and {text}")
    return rows
