"""lightopt.core.launch: what a missing numpy in Debian's Blender means, and
the environment that avoids it (the real Blender case: test_batch.py)."""
import os
import subprocess
import sys

from lightopt.core import launch


def test_a_foreign_prefix_is_named_with_the_fix():
    text = launch.explain_missing_numpy(ImportError("No module named 'numpy'"),
                                        prefix="/home/me/venv", python3="/home/me/venv/bin/python3")
    assert text.startswith("numpy cannot be imported into Blender's Python (No module named "
                           "'numpy'). Blender's Python runs from /home/me/venv, not /usr")
    assert "first python3 on PATH (/home/me/venv/bin/python3)" in text
    assert "PATH=/usr/bin:$PATH" in text


def test_debian_s_own_prefix_asks_for_numpy():
    text = launch.explain_missing_numpy(ImportError("x"), prefix="/usr", python3="/usr/bin/python3")
    assert "apt-get install python3-numpy" in text and "first python3" not in text


def test_blender_environment_drops_every_python_but_debian_s(tmp_path):
    """A venv's bin, pyenv's version bin and shims, conda's bin (even one
    without a python3) and the variables that point a Python elsewhere go;
    other folders and Debian's python3 stay, in order."""
    venv = tmp_path / "venv"
    subprocess.run(["/usr/bin/python3", "-m", "venv", "--without-pip", str(venv)], check=True)
    pyenv_version = tmp_path / "pyenv/versions/3.11.7/bin"
    shims = tmp_path / "pyenv/shims"
    conda = tmp_path / "conda/envs/r/bin"
    plain = tmp_path / "tools"
    for folder in (pyenv_version, shims, conda, plain):
        folder.mkdir(parents=True)
    for folder in (pyenv_version, shims):
        (folder / "python3").write_text("#!/bin/sh\n")
    (conda.parent / "conda-meta").mkdir()
    folders = [venv / "bin", pyenv_version, shims, conda, plain, "/usr/bin", "/bin"]
    python = {name: "/x" for name in launch.PYTHON_VARIABLES}
    env = launch.blender_environment({"PATH": os.pathsep.join(map(str, folders)), "HOME": "/root",
                                      **python})
    assert env == {"PATH": os.pathsep.join([str(plain), "/usr/bin", "/bin"]), "HOME": "/root"}


def test_the_batch_module_environment_is_blender_s_with_the_add_on_on_the_path(tmp_path):
    venv = tmp_path / "venv"
    subprocess.run(["/usr/bin/python3", "-m", "venv", "--without-pip", str(venv)], check=True)
    env = launch.batch_module_environment(
        tmp_path / "addon", {"PATH": f"{venv / 'bin'}{os.pathsep}/usr/bin", "PYTHONPATH": "/old",
                             "VIRTUAL_ENV": str(venv)})
    assert env == {"PATH": "/usr/bin", "PYTHONPATH": str(tmp_path / "addon")}


def test_check_numpy_passes_where_numpy_is():
    launch.check_numpy()
    assert "numpy" in sys.modules
