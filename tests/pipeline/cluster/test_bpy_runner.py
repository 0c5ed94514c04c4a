"""A .blend job on the bpy wheel (runner = "bpy": python -m lightopt.batch on
the newest bpy venv) on a local cluster gives the result of the same job
through the pipeline's runner without a cluster, on the wheel and on
Debian's Blender binary alike."""
import os
from dataclasses import replace
from pathlib import Path

from conftest import ROOT, result_of, submit, summary, write_manifest

from lightopt_pipeline import hashing, manifest, runner

BPY_PYTHON = Path(os.environ.get("LIGHTOPT_BPY_PYTHON", ROOT / "build/venv-bpy-5.0/bin/python"))


def test_a_blend_job_on_the_bpy_wheel_matches_the_runner_without_a_cluster(tmp_path, office_blend):
    assert BPY_PYTHON.is_file(), f"no bpy wheel at {BPY_PYTHON}: run scripts/setup-bpy.sh"
    path = write_manifest(tmp_path, [{"scene": str(office_blend), "name": "wheel", "runner": "bpy",
                                      "seeds": [3]}], tools={"bpy_python": str(BPY_PYTHON)})
    done = submit(path, "--workers", "1")
    assert done.returncode == 0, done.stderr
    [job] = manifest.load(path).jobs
    row, log = summary(path)[job.name], (job.folder / runner.LOG).read_text()
    assert row["status"] == "ok", log
    assert f"$ {BPY_PYTHON} -m lightopt.batch {office_blend}" in log
    assert (job.folder / "lit.blend").stat().st_size > 0
    tools = runner.Tools.resolve({"bpy_python": str(BPY_PYTHON)})
    for program in ("bpy", "blender"):
        alone = replace(job, folder=tmp_path / program, runner=program)
        reference = runner.run_job(alone, hashing.job_hash(alone), tools)
        assert reference["status"] == "ok", (alone.folder / runner.LOG).read_text()
        assert result_of(alone.folder / "report.json") == result_of(job.folder / "report.json")
        assert int(row["lights"]) == reference["lights"] > 0
        assert float(row["objective"]) == float(f"{reference['objective']:.6g}")
