"""Export as Job: the open scene becomes a job of the batch pipeline's
manifest, which the pipeline reads and runs through the batch script with
the panel's settings and seed: on a Blender binary through its blender
runner, on the bpy wheel through its bpy runner (this Python)."""
import json
import sys
from dataclasses import replace

import bpy
from conftest import REPO
from launch import BPY_WHEEL
from office import build

sys.path.insert(0, str(REPO / "pipeline"))
from lightopt_pipeline import hashing, manifest, runner  # noqa: E402


def panel_option(scene, name, value):
    group = scene.lightopt_solver
    setattr(group, next(o.identifier for o in group.options if o.name == name), value)


def test_the_scene_exported_as_a_job_runs_with_the_panels_settings(tmp_path):
    scene = build()
    panel_option(scene, "seed", "4")  # u64 decimal text
    panel_option(scene, "dynamic.iterations", 2)
    path = tmp_path / "jobs" / "farm.toml"
    assert bpy.ops.lightopt.export_job(filepath=str(path)) == {"FINISHED"}
    assert bpy.ops.lightopt.export_job(filepath=str(path)) == {"FINISHED"}  # no second table
    jobs = manifest.load(path)
    assert jobs.output == tmp_path / "jobs" / "farm-results"
    [job] = jobs.jobs
    assert job.runner == "blender" and job.seed == 4 and job.scene.is_file()
    assert job.scene.parent == path.parent
    if BPY_WHEEL:
        job = replace(job, runner="bpy")
    tools = runner.Tools.resolve({"blender": bpy.app.binary_path, "bpy_python": sys.executable})
    result = runner.run_job(job, hashing.job_hash(job), tools)
    assert result["status"] == "ok", (job.folder / runner.LOG).read_text()
    report = json.loads((job.folder / "report.json").read_text())
    assert report["settings"]["seed"] == "4" and report["settings"]["dynamic.iterations"] == "2"
    assert result["lights"] == report["result"]["light_count"] > 0
