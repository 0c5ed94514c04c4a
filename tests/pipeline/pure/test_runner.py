"""The command line a job runs and the environment it runs in."""
import os
from pathlib import Path

from lightopt_pipeline.manifest import Job
from lightopt_pipeline.runner import Tools, clean_environment, command

TOOLS = Tools(lightopt="/opt/lightopt", blender="blender", batch="/src/batch.py")
SETTINGS = (("adam.step", "0.2"), ("candidates.distance_factor", "3"), ("grid", "2x2"),
            ("max_lights", "4"))


def job(scene: str) -> Job:
    return Job(name="j", scene=Path(scene), settings=SETTINGS, seed=5, folder=Path("/out/j"))


def test_a_gltf_runs_through_the_cli_with_every_setting_a_flag():
    assert command(job("/s/room.glb"), TOOLS) == [
        "/opt/lightopt", "optimize", "/s/room.glb", "--out", "/out/j/lit.glb",
        "--report", "/out/j/report.json", "--log", "/out/j/log.csv", "--seed", "5", "--grid", "2x2",
        "--adam-step", "0.2", "--candidates-distance-factor", "3", "--max-lights", "4"]


def test_a_blend_runs_through_blender_and_the_batch_script():
    assert command(job("/s/room.blend"), TOOLS) == [
        "blender", "-b", "/s/room.blend", "--factory-startup", "--python-exit-code", "1",
        "--python", "/src/batch.py", "--", "--out", "/out/j/lit.blend", "--report", "/out/j/report.json",
        "--log", "/out/j/log.csv", "--seed", "5", "--grid", "2x2", "--set", "adam.step=0.2",
        "--set", "candidates.distance_factor=3", "--set", "max_lights=4"]


def test_the_environment_loses_venv_and_pyenv_pythons_and_python_variables(tmp_path):
    venv = tmp_path / "venv"
    (venv / "bin").mkdir(parents=True)
    (venv / "pyvenv.cfg").write_text("home = /usr/bin\n")
    pyenv = tmp_path / "pyenv/versions/3.11.7/bin"
    pyenv.mkdir(parents=True)
    (pyenv / "python3").write_text("")
    path = os.pathsep.join([str(pyenv), str(venv / "bin"), "/usr/local/bin", "/usr/bin"])
    clean = clean_environment({"PATH": path, "PYTHONHOME": "/x", "PYTHONPATH": "/y",
                               "VIRTUAL_ENV": str(venv), "HOME": "/root"})
    assert clean == {"PATH": os.pathsep.join(["/usr/local/bin", "/usr/bin"]), "HOME": "/root"}


def test_tools_come_from_the_manifest_then_the_environment(monkeypatch):
    monkeypatch.setenv("LIGHTOPT_CLI", "/env/lightopt")
    monkeypatch.delenv("LIGHTOPT_BLENDER", raising=False)
    tools = Tools.resolve({"blender": "/m/blender"})
    assert (tools.lightopt, tools.blender) == ("/env/lightopt", "/m/blender")
    assert tools.batch.endswith("addon/lightopt/batch.py") and Path(tools.batch).is_file()
