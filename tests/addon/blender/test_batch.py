"""The batch, as a pipeline runs it: blender -b scene.blend --python
batch.py -- ARGS with a Blender binary, python -m lightopt.batch scene.blend
ARGS on the bpy wheel; the same assertions hold for both."""
import csv
import json
import subprocess

import bpy
import numpy as np
from helpers import batch, without_targets
from launch import BPY_WHEEL
from office import build

BATCH_TIMEOUT = 300


def saved_office(tmp_path, remove_targets=False):
    scene = build()
    if remove_targets:
        without_targets(scene)
    path = tmp_path / "office.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(path))
    return path


def test_batch_writes_the_lit_scene_report_and_log(repo, tmp_path):
    blend = saved_office(tmp_path)
    out, report, log = tmp_path / "lit.blend", tmp_path / "report.json", tmp_path / "log.csv"
    result = batch(repo, blend, "--method", "dynamic", "--seed", str(2 ** 64 - 1),
                   "--set", "adam.step=0.2",
                   "--out", out, "--report", report, "--log", log)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "lightopt-batch: wrote the report" in result.stdout
    # What was asked for and nothing else (no temporary file, no backup of one).
    assert sorted(p.name for p in tmp_path.iterdir()) == ["lit.blend", "log.csv", "office.blend", "report.json"]
    data = json.loads(report.read_text())
    assert [line.split("effects: ", 1)[1] for line in result.stdout.splitlines()
            if line.startswith("lightopt-batch: effects: ")] == data["effects_plan"]["lines"]
    assert data["method"] == "dynamic"
    # The add-on's part of the report: the table per object, as printed.
    assert sorted(row["name"] for row in data["objects"]) == ["Table.Left", "Table.Right"]
    assert all(row["unit"] == "lx" and row["target_mean"] > 0 for row in data["objects"])
    assert sum(line.startswith("lightopt-batch: achieved: Table.") for line in
               result.stdout.splitlines()) == 2
    assert data["effects_line"].startswith("Simulating: ") and data["story"]
    assert data["settings"]["seed"] == str(2 ** 64 - 1) and data["settings"]["up"] == "z"
    assert float(data["settings"]["adam.step"]) == 0.2
    rows = list(csv.DictReader(log.open()))
    assert len(rows) == data["evaluations"] and rows[0]["phase"] == "start"

    bpy.ops.wm.open_mainfile(filepath=str(out))
    lamps = sorted((o for o in bpy.data.objects if o.type == "LIGHT"), key=lambda o: o.name)
    lights = data["result"]["lights"]
    assert len(lamps) == len(lights) > 0
    for lamp, light in zip(lamps, lights):
        np.testing.assert_allclose(lamp.matrix_world.translation, light["position"], atol=1e-5)
        assert abs(lamp.data.energy - light["power_watts"]) < 1e-4 * light["power_watts"]
    assert "lightopt candidates" in bpy.data.objects


def test_batch_fails_clearly_on_a_scene_without_a_target(repo, tmp_path):
    blend = saved_office(tmp_path, remove_targets=True)
    report = tmp_path / "report.json"
    result = batch(repo, blend, "--report", report)
    assert result.returncode == 1
    assert "lightopt-batch: error: No mesh has a lightopt target" in result.stderr
    assert not report.exists()


def test_batch_refuses_a_bad_setting_and_a_bad_command_line(repo, tmp_path):
    blend = saved_office(tmp_path)
    bad_value = batch(repo, blend, "--set", "adam.step=-3")
    assert bad_value.returncode == 1 and "adam.step: '-3' is not a number" in bad_value.stderr
    bad_syntax = batch(repo, blend, "--set", "adam.step")
    assert bad_syntax.returncode == 2 and "expected NAME=VALUE" in bad_syntax.stderr
    # The names, the methods and the seed's range are the registry's.
    unknown = batch(repo, blend, "--set", "adam.stride=1")
    assert unknown.returncode == 2 and "no option 'adam.stride'" in unknown.stderr
    method = batch(repo, blend, "--method", "newton")
    assert method.returncode == 2 and "choose from 'dynamic', 'adam', 'lbfgs'" in method.stderr
    seed = batch(repo, blend, "--seed", str(2 ** 64))
    assert seed.returncode == 2 and "from 0 to 18446744073709551615" in seed.stderr


def test_batch_runs_a_baseline_from_a_grid(repo, tmp_path):
    blend = saved_office(tmp_path)
    report = tmp_path / "report.json"
    result = batch(repo, blend, "--method", "lbfgs", "--grid", "2x2", "--grid-power", "20",
                   "--set", "iterations=20", "--set", "preset=thesis", "--report", report)
    assert result.returncode == 0, result.stdout + result.stderr
    data = json.loads(report.read_text())
    assert data["method"] == "lbfgs" and len(data["result"]["lights"]) == 4
    assert data["checkpoints"][0]["lights"][0]["power_watts"] == 20.0


def test_batch_says_which_scene_it_cannot_open(repo, tmp_path):
    missing = tmp_path / "nowhere.blend"
    result = batch(repo, None, missing, "--report", tmp_path / "report.json")
    assert result.returncode == 1
    assert "lightopt-batch: error:" in result.stderr and str(missing) in result.stderr
    assert not (tmp_path / "report.json").exists()


if BPY_WHEEL:
    def test_python_m_needs_the_scene(repo):
        result = batch(repo, None, "--method", "dynamic")
        assert result.returncode == 2 and "name the .blend to optimize" in result.stderr
else:
    def test_a_blender_started_from_a_virtual_environment_says_why_numpy_is_missing(
            repo, tmp_path):
        """Debian's Blender takes its Python prefix from the first python3 on
        PATH: from a venv without numpy the batch says so and how to fix it;
        started in blender_environment() the same command works."""
        import os

        from lightopt.core.launch import blender_environment

        blend = saved_office(tmp_path)
        venv = tmp_path / "venv"
        subprocess.run(["/usr/bin/python3", "-m", "venv", "--without-pip", str(venv)], check=True)
        command = [bpy.app.binary_path, "-b", "--factory-startup", str(blend),
                   "--python-exit-code", "1", "--python", str(repo / "addon/lightopt/batch.py"),
                   "--", "--set", "iterations=1"]
        env = dict(os.environ, PATH=f"{venv / 'bin'}{os.pathsep}{os.environ['PATH']}")
        broken = subprocess.run(command, env=env, capture_output=True, text=True,
                                timeout=BATCH_TIMEOUT)
        assert broken.returncode == 1, broken.stdout + broken.stderr
        assert "lightopt-batch: error: numpy cannot be imported" in broken.stderr
        assert f"Blender's Python runs from {venv}" in broken.stderr
        assert "first python3 on PATH" in broken.stderr and "PATH=/usr/bin:$PATH" in broken.stderr
        fixed = subprocess.run(command, env=blender_environment(env), capture_output=True,
                               text=True, timeout=BATCH_TIMEOUT)
        assert fixed.returncode == 0, fixed.stdout + fixed.stderr
        # The add-on itself, enabled there, says the same.
        enable = (f"import sys; sys.path.insert(0, {str(repo / 'addon')!r}); import addon_utils; "
                  "addon_utils.enable('lightopt', handle_error=None)")
        enabled = subprocess.run([bpy.app.binary_path, "-b", "--factory-startup",
                                  "--python-exit-code", "1", "--python-expr", enable], env=env,
                                 capture_output=True, text=True, timeout=BATCH_TIMEOUT)
        assert f"Blender's Python runs from {venv}" in enabled.stdout + enabled.stderr


def test_a_render_says_when_it_needs_exposure_and_whether_it_is_denoised(repo, tmp_path):
    import _cycles
    scene = build()
    scene.lightopt.target_strength = 50.0  # lx: a dim room, about 3.7 stops below mid grey
    blend, image = tmp_path / "dim.blend", tmp_path / "dim.png"
    bpy.ops.wm.save_as_mainfile(filepath=str(blend))
    result = batch(repo, blend, "--render", image, "--samples", "1", "--resolution", "64", "36",
                   # 15% of its target; keep the lights under 3.14 W it needs
                   "--set", "insert.threshold=0.002", "--set", "remove.dim=false")
    assert result.returncode == 0, result.stdout + result.stderr
    assert image.stat().st_size > 0
    assert "stops below mid grey: set Color Management > Exposure to +3." in result.stdout
    denoised = ("denoised (OpenImageDenoise)" if _cycles.with_openimagedenoise
                else "not denoised: this Blender's Cycles has no denoiser")
    assert f"lightopt-batch: render: 1 samples, {denoised}" in result.stdout
