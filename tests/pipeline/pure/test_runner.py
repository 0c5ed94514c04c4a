"""The command line a job runs and the environment it runs in."""
import os
import subprocess
from pathlib import Path

from lightopt_pipeline.manifest import Job
from lightopt_pipeline.runner import Tools, command, environment

TOOLS = Tools(lightopt="/opt/lightopt", blender="blender", batch="/src/batch.py")
SETTINGS = (("adam.step", "0.2"), ("candidates.distance_factor", "3"), ("grid", "2x2"),
            ("max_lights", "4"))


def job(scene: str, runner: str) -> Job:
    return Job(name="j", scene=Path(scene), settings=SETTINGS, seed=5, folder=Path("/out/j"),
               runner=runner)


def test_a_gltf_runs_through_the_cli_with_every_setting_a_flag():
    assert command(job("/s/room.glb", "cli"), TOOLS) == [
        "/opt/lightopt", "optimize", "/s/room.glb", "--out", "/out/j/lit.glb",
        "--report", "/out/j/report.json", "--log", "/out/j/log.csv", "--seed", "5", "--grid", "2x2",
        "--adam-step", "0.2", "--candidates-distance-factor", "3", "--max-lights", "4"]


def test_a_blend_runs_through_blender_and_the_batch_script():
    assert command(job("/s/room.blend", "blender"), TOOLS) == [
        "blender", "-b", "/s/room.blend", "--factory-startup", "--python-exit-code", "1",
        "--python", "/src/batch.py", "--", "--out", "/out/j/lit.blend", "--report", "/out/j/report.json",
        "--log", "/out/j/log.csv", "--seed", "5", "--grid", "2x2", "--set", "adam.step=0.2",
        "--set", "candidates.distance_factor=3", "--set", "max_lights=4"]


def test_a_blend_on_the_bpy_runner_runs_the_batch_module_on_that_python():
    tools = Tools(lightopt="/opt/lightopt", blender="blender", batch="/src/addon/lightopt/batch.py",
                  bpy_python="/venv/bin/python")
    assert command(job("/s/room.blend", "bpy"), tools) == [
        "/venv/bin/python", "-m", "lightopt.batch", "/s/room.blend", "--out", "/out/j/lit.blend",
        "--report", "/out/j/report.json", "--log", "/out/j/log.csv", "--seed", "5", "--grid", "2x2",
        "--set", "adam.step=0.2", "--set", "candidates.distance_factor=3", "--set", "max_lights=4"]
    bpy_environment = environment(job("/s/room.blend", "bpy"), tools)
    assert bpy_environment["PYTHONPATH"] == "/src/addon"
    assert "PYTHONPATH" not in environment(job("/s/room.blend", "blender"), tools)


def test_every_runner_s_environment_has_no_venv_on_the_path(tmp_path, monkeypatch):
    venv = tmp_path / "venv"
    subprocess.run(["/usr/bin/python3", "-m", "venv", "--without-pip", str(venv)], check=True)
    monkeypatch.setenv("PATH", f"{venv / 'bin'}{os.pathsep}/usr/bin")
    monkeypatch.setenv("PYTHONHOME", str(venv))
    for runner in ("cli", "blender", "bpy"):
        env = environment(job("/s/room.blend", runner), TOOLS)
        assert env["PATH"] == "/usr/bin" and "PYTHONHOME" not in env, runner


def test_tools_come_from_the_manifest_then_the_environment(monkeypatch):
    monkeypatch.setenv("LIGHTOPT_CLI", "/env/lightopt")
    monkeypatch.delenv("LIGHTOPT_BLENDER", raising=False)
    tools = Tools.resolve({"blender": "/m/blender"})
    assert (tools.lightopt, tools.blender) == ("/env/lightopt", "/m/blender")
    assert tools.batch.endswith("addon/lightopt/batch.py") and Path(tools.batch).is_file()
