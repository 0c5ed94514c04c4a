"""Runs on a worker thread: progress, current lights, cancel, errors."""
import time

import pytest
from scenes import box_room

from lightopt.core import job as jobs
from lightopt.core import native


def make_run(context, **options):
    scene = context.scene(box_room())
    values = {"up": "z", "insert.threshold": "0.01", **options}
    return scene.run(None, context.options(values))


def test_a_job_runs_on_a_worker_and_reports_progress_while_the_caller_polls(context):
    run = make_run(context, **{"dynamic.iterations": "4"})
    assert jobs.Job(run).progress == jobs.Progress()  # before the first evaluation
    job = jobs.Job(run).start()
    seen = set()
    while not job.finished:
        seen.add(job.progress.evaluations)
        job.current_lights()  # allowed while lo_run_execute runs
        time.sleep(0.0005)
    assert job.error is None
    assert job.summary.light_count > 0 and not job.summary.cancelled
    assert job.progress.evaluations == job.summary.evaluations
    assert job.progress.max_effective_iterations == 4
    assert all(0 <= e <= job.summary.evaluations for e in seen)


def test_progress_moves_while_a_long_job_runs(context):
    job = jobs.Job(make_run(context, **{"dynamic.iterations": "100000"})).start()
    seen, deadline = set(), time.monotonic() + 30
    while len(seen) < 3 and time.monotonic() < deadline:
        seen.add(job.progress.evaluations)
        time.sleep(0.001)
    job.cancel()
    assert job.wait(timeout=30)
    assert len(seen) >= 3, "the progress did not move while the run went on"


def test_cancel_stops_with_the_best_lights_so_far(context):
    run = make_run(context, **{"dynamic.iterations": "100000", "adam.iterations": "1000"})
    job = jobs.Job(run).start()
    deadline = time.monotonic() + 30
    while job.progress.evaluations < 20 and time.monotonic() < deadline:
        time.sleep(0.005)
    job.cancel()
    assert job.wait(timeout=30), "the run did not stop after lo_run_cancel"
    assert job.error is None and job.summary.cancelled == 1 and job.cancel_requested
    best = run.lights()
    assert len(best) == job.summary.light_count
    assert job.summary.normalized_objective < 1.0


def test_the_synchronous_path_reports_each_effective_iteration_once(context):
    run = make_run(context, **{"dynamic.iterations": "2"})
    seen = []
    summary = jobs.run_synchronously(run, seen.append)
    assert [p.effective_iteration for p in seen] == [0, 1, 2]
    assert seen[-1].max_effective_iterations == 2
    assert 0.0 <= seen[-1].fraction <= 1.0
    assert summary.evaluations >= seen[-1].evaluations
    assert "lights, iteration" in seen[-1].describe()


def test_a_native_error_on_the_worker_reaches_the_caller(context):
    run = make_run(context, **{"dynamic.iterations": "1"})
    run.execute()
    job = jobs.Job(run).start()
    job.wait(timeout=30)
    assert isinstance(job.error, native.InvalidArgument)
    assert "executed already" in str(job.error)


def test_run_results_checkpoints_and_log(context, tmp_path):
    run = make_run(context, **{"dynamic.iterations": "3"})
    summary = run.execute()
    assert summary.checkpoint_count >= 2
    lights, objective = run.checkpoint(0)
    assert len(lights) == 0 and objective == pytest.approx(1.0)
    log = run.log()
    assert len(log) == summary.evaluations and log[0]["phase"] == 0
    with pytest.raises(native.InvalidArgument, match="checkpoint 999 does not exist"):
        run.checkpoint(999)
    run.write_report(tmp_path / "r.json")
    run.write_log(tmp_path / "l.csv")
    assert (tmp_path / "r.json").stat().st_size > 0
    assert (tmp_path / "l.csv").read_text().startswith("evaluation,")
