"""The batch pipeline's benchmark: N small jobs (the small office glTF, one
per seed, two effective iterations) run one after another by the job runner
alone, then on a local Dask cluster of 1 and of 2 worker processes; the wall
time and the scheduler's overhead per job, written to docs/RESULTS.md
between its pipeline markers.

    build/venv-pipeline/bin/python bench/pipeline_bench.py [--jobs 20] [--repeats 3]

Overhead per job, with w workers: (wall - sum of the jobs' process seconds / w)
/ (jobs / w), the time each job adds to its worker's lane beyond its own
process (submission, scheduling, the result's way back). Starting and
closing the cluster is timed apart.
"""
from __future__ import annotations

import argparse
import platform
import statistics
import sys
import tempfile
import time
from pathlib import Path

from lightopt_pipeline import hashing, manifest, runner, submit
from results_md import machine, write_section

ROOT = Path(__file__).resolve().parent.parent
BEGIN, END = "<!-- pipeline:begin -->", "<!-- pipeline:end -->"
SETTINGS = '{ "insert.threshold" = 0.02, "dynamic.iterations" = 2, "adam.iterations" = 20 }'


def jobs(count: int, output: Path) -> list[tuple]:
    text = (f'output = "{output}"\n[defaults]\nsettings = {SETTINGS}\nseeds = {list(range(1, count + 1))}\n'
            f'[[jobs]]\nscene = "{ROOT / "scenes/small_office.glb"}"\n')
    return [(job, hashing.job_hash(job), None) for job in manifest.parse(text, output / "bench.toml").jobs]


def one_after_another(todo: list[tuple], tools: runner.Tools) -> tuple[float, float, dict]:
    start = time.perf_counter()
    results = {job.name: runner.run_job(job, digest, tools) for job, digest, _ in todo}
    return 0.0, time.perf_counter() - start, results


def on_cluster(workers: int):
    def measure(todo: list[tuple], tools: runner.Tools) -> tuple[float, float, dict]:
        start = time.perf_counter()
        with submit.connect(None, workers, 3) as client:
            client.wait_for_workers(workers)
            ready = time.perf_counter()
            results = submit.run(client, todo, tools, show_progress=False)
            done = time.perf_counter()
        return ready - start + time.perf_counter() - done, done - ready, results
    return measure


def bench(count: int, repeats: int, folder: Path) -> dict[str, dict]:
    tools = runner.Tools.resolve({})
    ways = {"one after another (no Dask)": (1, one_after_another),
            "Dask, 1 worker": (1, on_cluster(1)), "Dask, 2 workers": (2, on_cluster(2))}
    figures, objectives = {}, set()
    for label, (workers, way) in ways.items():
        runs = []
        for repeat in range(repeats):
            todo = jobs(count, folder / f"{label[:6].strip()}-{workers}-{repeat}")
            setup, wall, results = way(todo, tools)
            assert all(r["status"] == "ok" for r in results.values()), results
            objectives.add(tuple(sorted((name, r["objective"]) for name, r in results.items())))
            seconds = sum(r["seconds"] for r in results.values())
            runs.append({"setup": setup, "wall": wall, "job_seconds": seconds,
                         "overhead": (wall - seconds / workers) / (count / workers)})
            print(f"{label}, run {repeat + 1}: wall {wall:.2f} s, jobs {seconds:.2f} s, "
                  f"cluster start and close {setup:.2f} s", flush=True)
        figures[label] = {key: statistics.median(r[key] for r in runs) for key in runs[0]}
    assert len(objectives) == 1, "the same jobs gave different results"
    return figures


def section(figures: dict[str, dict], count: int, repeats: int, elapsed: float) -> str:
    serial = figures["one after another (no Dask)"]["wall"]
    lines = [BEGIN, "## Batch pipeline on Dask (issue 18)", "",
             f"Made by `build/venv-pipeline/bin/python bench/pipeline_bench.py --jobs {count} --repeats "
             f"{repeats}` in {elapsed:.0f} s on {machine()}, `{platform.platform()}`, Python "
             f"{platform.python_version()}; a machine shared with other builds and tests, so treat the "
             "times as upper bounds.", "",
             f"{count} small jobs: the small office glTF (`scenes/small_office.glb`), one job per seed, "
             "`insert.threshold = 0.02`, `dynamic.iterations = 2`, `adam.iterations = 20`; each job a "
             "`lightopt optimize` process. Every configuration gave the same objectives. Medians of "
             f"{repeats} runs. Overhead per job = (wall − Σ job process seconds / workers) / (jobs / "
             "workers): what a job adds to its worker's lane besides its own process.", "",
             "| configuration | wall (s) | wall / one after another | Σ job process time (s) | "
             "overhead per job (ms) | cluster start + close (s) |", "|---|---|---|---|---|---|"]
    for label, f in figures.items():
        lines.append(f"| {label} | {f['wall']:.2f} | {f['wall'] / serial:.2f} | {f['job_seconds']:.2f} | "
                     f"{1000 * f['overhead']:.0f} | {f['setup']:.2f} |")
    drift = figures["Dask, 1 worker"]["job_seconds"] / figures["one after another (no Dask)"]["job_seconds"]
    lines += ["", f"On 1 worker the same job processes took {drift:.2f} times as long as one after "
              "another: on a loaded machine the wall-time ratios follow its load as much as Dask; the "
              "overhead per job is Dask's own figure. With 2 workers on 2 cores two solvers, each "
              "multithreaded, share the cores: the column of job process time shows what that costs each "
              "job.", "", END]
    return "\n".join(lines) + "\n"


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--jobs", type=int, default=20)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--results", type=Path, default=ROOT / "docs/RESULTS.md")
    args = parser.parse_args(argv)
    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="pipeline-bench-") as folder:
        figures = bench(args.jobs, args.repeats, Path(folder))
    text = section(figures, args.jobs, args.repeats, time.perf_counter() - start)
    write_section(args.results, BEGIN, END, text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
