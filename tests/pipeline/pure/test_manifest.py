"""Manifest parsing and sweep expansion, and the errors that name the key."""
from pathlib import Path

import pytest

from lightopt_pipeline.manifest import ManifestError, load, parse


def scenes(folder: Path) -> Path:
    for name in ("room.glb", "room.blend"):
        (folder / name).write_bytes(b"scene " + name.encode())
    return folder / "jobs.toml"


def test_sweep_is_the_product_of_values_and_seeds(tmp_path):
    path = scenes(tmp_path)
    manifest = parse('''
output = "out"
[defaults]
settings = { "insert.threshold" = 0.02, "adam.step" = 0.3 }
seeds = [7]
[[jobs]]
scene = "room.glb"
seeds = [1, 2]
sweep = { "adam.step" = [0.1, 0.2], "method" = ["dynamic", "adam"] }
[[jobs]]
scene = "room.blend"
name = "blend"
settings = { "merge.enabled" = false, "dynamic.iterations" = 3 }
''', path)
    assert manifest.output == tmp_path / "out"
    glb = [job for job in manifest.jobs if job.runner == "cli"]
    assert len(glb) == 8 and len(manifest.jobs) == 9
    assert {(dict(j.settings)["adam.step"], dict(j.settings)["method"], j.seed) for j in glb} == {
        (s, m, seed) for s in ("0.1", "0.2") for m in ("dynamic", "adam") for seed in (1, 2)}
    assert all(dict(j.settings)["insert.threshold"] == "0.02" for j in glb)
    blend = manifest.jobs[-1]
    assert blend.runner == "blender" and blend.seed == 7 and blend.name == "blend-seed7"
    assert dict(blend.settings) == {"insert.threshold": "0.02", "adam.step": "0.3",
                                    "merge.enabled": "false", "dynamic.iterations": "3"}
    assert glb[0].name == "room-adam.step=0.1-method=dynamic-seed1"
    assert glb[0].folder == tmp_path / "out" / glb[0].name
    assert len({job.folder for job in manifest.jobs}) == 9


def test_a_job_setting_overrides_a_default_sweep(tmp_path):
    manifest = parse('output = "o"\n[defaults]\nsweep = { "adam.step" = [0.1, 0.2] }\n'
                     '[[jobs]]\nscene = "room.glb"\nsettings = { "adam.step" = 0.5 }\n',
                     scenes(tmp_path))
    assert [dict(j.settings) for j in manifest.jobs] == [{"adam.step": "0.5"}]
    assert manifest.jobs[0].seed == 1


@pytest.mark.parametrize("text, key", [
    ('[[jobs]]\nscene = "room.glb"\n', "output"),
    ('output = "o"\n', "jobs"),
    ('output = "o"\n[[jobs]]\nscene = "room.glb"\nseed = 3\n', "jobs[0].seed"),
    ('output = "o"\n[[jobs]]\nscene = "room.glb"\nseeds = [1.5]\n', "jobs[0].seeds"),
    ('output = "o"\n[[jobs]]\nscene = "room.glb"\nsettings = { seed = 2 }\n', "jobs[0].settings.seed"),
    ('output = "o"\n[[jobs]]\nscene = "room.glb"\nsweep = { "adam.step" = 0.1 }\n',
     "jobs[0].sweep.adam.step"),
    ('output = "o"\n[[jobs]]\nscene = "room.glb"\nsweep = { "adam.step" = [] }\n',
     "jobs[0].sweep.adam.step"),
    ('output = "o"\n[[jobs]]\nscene = "room.glb"\nsettings = { "adam.step" = [1] }\n',
     "jobs[0].settings.adam.step"),
    ('output = "o"\n[[jobs]]\nscene = "room.glb"\nsettings = { "adam.step" = 1 }\n'
     'sweep = { "adam.step" = [1, 2] }\n', "jobs[0].sweep.adam.step"),
    ('output = "o"\n[[jobs]]\nscene = "missing.glb"\n', "jobs[0].scene"),
    ('output = "o"\n[[jobs]]\nscene = "jobs.toml"\n', "jobs[0].scene"),
    ('output = "o"\n[[jobs]]\nname = "x"\n', "jobs[0].scene"),
    ('output = "o"\n[default]\n[[jobs]]\nscene = "room.glb"\n', "default"),
    ('output = "o"\n[tools]\ncycles = "x"\n[[jobs]]\nscene = "room.glb"\n', "tools.cycles"),
    ('output = "o"\n[[jobs]]\nscene = "room.glb"\n[[jobs]]\nscene = "room.glb"\n', "jobs"),
    ('output = "o"\n[[jobs]\n', "(syntax)"),
    ('output = "o"\n[[jobs]]\nscene = "room.blend"\nrunner = "cycles"\n', "jobs[0].runner"),
    ('output = "o"\n[tools]\nbpy_python = "py"\n[[jobs]]\nscene = "room.glb"\nrunner = "bpy"\n',
     "jobs[0].runner"),
    ('output = "o"\n[[jobs]]\nscene = "room.blend"\nrunner = "bpy"\n', "jobs[0].runner"),
    ('output = "o"\n[defaults]\nrunner = "bpy"\n[[jobs]]\nscene = "room.blend"\n', "defaults.runner"),
])
def test_a_bad_manifest_names_the_file_and_key(tmp_path, text, key):
    path = scenes(tmp_path)
    (path).write_text(text)
    with pytest.raises(ManifestError) as caught:
        load(path)
    assert str(caught.value).startswith(f"{path}: {key}: ")


def test_a_missing_manifest_is_a_manifest_error(tmp_path):
    with pytest.raises(ManifestError, match="missing.toml: \\(file\\): No such file"):
        load(tmp_path / "missing.toml")


def test_tools_paths_are_relative_to_the_manifest_and_names_stay_names(tmp_path):
    manifest = parse('output = "o"\n[tools]\nlightopt = "bin/lightopt"\nblender = "blender-4.5"\n'
                     '[[jobs]]\nscene = "room.glb"\n', scenes(tmp_path))
    assert manifest.tools == {"lightopt": str(tmp_path / "bin/lightopt"), "blender": "blender-4.5"}


def test_a_blend_job_runs_on_blender_unless_it_or_its_defaults_say_bpy(tmp_path):
    (tmp_path / "venv/bin").mkdir(parents=True)
    (tmp_path / "venv/bin/python").symlink_to("/usr/bin/python3")  # as in a venv: kept, not resolved
    manifest = parse('output = "o"\n[tools]\nbpy_python = "venv/bin/python"\n[defaults]\n'
                     'runner = "bpy"\n[[jobs]]\nscene = "room.blend"\nname = "wheel"\n'
                     '[[jobs]]\nscene = "room.blend"\nname = "binary"\nrunner = "blender"\n'
                     '[[jobs]]\nscene = "room.glb"\n', scenes(tmp_path))
    assert [job.runner for job in manifest.jobs] == ["bpy", "blender", "cli"]
    assert manifest.tools == {"bpy_python": str(tmp_path / "venv/bin/python")}


def test_the_bpy_runner_s_errors_say_what_to_write(tmp_path):
    path = scenes(tmp_path)
    with pytest.raises(ManifestError, match='needs tools.bpy_python, a Python with the bpy wheel '
                       r'\(e.g. bpy_python = "build/venv-bpy-5.0/bin/python"'):
        parse('output = "o"\n[[jobs]]\nscene = "room.blend"\nrunner = "bpy"\n', path)
    with pytest.raises(ManifestError, match='must be "blender" .* or "bpy"'):
        parse('output = "o"\n[[jobs]]\nscene = "room.blend"\nrunner = "wheel"\n', path)
    with pytest.raises(ManifestError, match="only a .blend job has a runner to choose: room.glb"):
        parse('output = "o"\n[[jobs]]\nscene = "room.glb"\nrunner = "blender"\n', path)
