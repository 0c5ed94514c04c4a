"""The pipeline on a real local Dask cluster: the submit command as a user
runs it (a subprocess of this venv's python), real lightopt CLI and Blender
jobs, and references run one by one with the commands the README gives."""
import csv
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from lightopt_pipeline.runner import blender_environment

ROOT = Path(__file__).resolve().parents[3]
CLI = os.environ.get("LIGHTOPT_CLI", str(ROOT / "build/native/lightopt"))
OFFICE_GLB = ROOT / "scenes/small_office.glb"
# Small runs: two effective iterations of 20 ADAM steps on the small office.
QUICK = {"insert.threshold": 0.02, "dynamic.iterations": 2, "adam.iterations": 20}


@pytest.fixture(scope="session")
def office_blend(tmp_path_factory) -> Path:
    """The small office as a .blend, built by blender_scenes/small_office.py."""
    path = tmp_path_factory.mktemp("scenes") / "small_office.blend"
    done = subprocess.run(["blender", "-b", "--factory-startup", "--python-exit-code", "1", "--python",
                           str(ROOT / "blender_scenes/small_office.py"), "--", "--blend", str(path)],
                          capture_output=True, text=True, env=blender_environment())
    assert done.returncode == 0, done.stdout + done.stderr
    return path


def toml_value(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{ " + ", ".join(f'"{k}" = {toml_value(v)}' for k, v in value.items()) + " }"
    return json.dumps(value) if isinstance(value, (str, Path)) else str(value)


def write_manifest(folder: Path, jobs: list[dict], defaults=None, tools=None) -> Path:
    """A manifest of these [[jobs]] tables (and [tools]), output in folder/out."""
    lines = ['output = "out"', "[defaults]", f"settings = {toml_value(defaults or QUICK)}"]
    lines += ["[tools]"] + [f"{key} = {toml_value(value)}" for key, value in (tools or {}).items()]
    for job in jobs:
        lines += ["[[jobs]]"] + [f"{key} = {toml_value(value)}" for key, value in job.items()]
    path = folder / "jobs.toml"
    path.write_text("\n".join(lines) + "\n")
    return path


def submit(manifest: Path, *arguments: str, **popen) -> subprocess.CompletedProcess | subprocess.Popen:
    """python -m lightopt_pipeline submit MANIFEST ARGUMENTS (Popen if asked)."""
    argv = [sys.executable, "-m", "lightopt_pipeline", "submit", str(manifest), *arguments]
    environment = dict(os.environ, LIGHTOPT_CLI=CLI)
    if popen:
        return subprocess.Popen(argv, env=environment, **popen)
    done = subprocess.run(argv, env=environment, capture_output=True, text=True, timeout=300)
    print(done.stdout, done.stderr)
    return done


def summary(manifest: Path) -> dict[str, dict]:
    with open(manifest.parent / "out/summary.csv", newline="") as stream:
        return {row["job"]: row for row in csv.DictReader(stream)}


def result_of(report: Path) -> dict:
    """The lights and objective of a run's report."""
    return json.loads(report.read_text())["result"]


def one_by_one(scene: Path, settings: dict, seed: int, folder: Path) -> dict:
    """The reference: the job run by hand, `lightopt optimize` for a glTF,
    `blender -b` with the batch script for a .blend."""
    folder.mkdir(parents=True, exist_ok=True)
    report = folder / "report.json"
    if scene.suffix == ".blend":
        argv = ["blender", "-b", str(scene), "--factory-startup", "--python-exit-code", "1", "--python",
                str(ROOT / "addon/lightopt/batch.py"), "--", "--seed", str(seed), "--report", str(report)]
        argv += [flag for name, value in settings.items() for flag in ("--set", f"{name}={value}")]
    else:
        argv = [CLI, "optimize", str(scene), "--out", str(folder / "lit.glb"), "--report", str(report),
                "--seed", str(seed)]
        argv += [flag for name, value in settings.items()
                 for flag in ("--" + name.replace(".", "-").replace("_", "-"), str(value))]
    done = subprocess.run(argv, capture_output=True, text=True, env=blender_environment())
    assert done.returncode == 0, done.stdout + done.stderr
    return result_of(report)
