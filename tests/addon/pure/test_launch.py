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
    venv = tmp_path / "venv"
    subprocess.run(["/usr/bin/python3", "-m", "venv", "--without-pip", str(venv)], check=True)
    other = tmp_path / "other"
    other.mkdir()
    (other / "python3").write_text("#!/bin/sh\n")
    plain = tmp_path / "tools"
    plain.mkdir()
    path = os.pathsep.join([str(venv / "bin"), str(other), str(plain), "/usr/bin", "/bin"])
    env = launch.blender_environment({"PATH": path, "PYTHONHOME": "/opt/py", "HOME": "/root"})
    kept = env["PATH"].split(os.pathsep)
    assert kept[:2] == [str(plain), "/usr/bin"]  # the venv and the other python3 are gone
    assert "PYTHONHOME" not in env and env["HOME"] == "/root"


def test_check_numpy_passes_where_numpy_is():
    launch.check_numpy()
    assert "numpy" in sys.modules
