"""scripts/install-addon.sh: an artist who opens Blender finds the add-on
enabled, with its own copy of the library."""
import json
import os
import subprocess
import sys

import bpy
from launch import run_blender

from lightopt.core.native import LIBRARY_NAME

PROBE = r"""
import addon_utils, json
from lightopt.core import native
from lightopt.blender import properties
print("PROBE " + json.dumps({"enabled": addon_utils.check("lightopt"),
                             "library": str(native.load().path),
                             "solver": properties.solver_registered()}))
"""


def test_install_script_leaves_an_enabled_add_on_with_its_library(repo, tmp_path):
    env = {k: v for k, v in os.environ.items() if not k.startswith("BLENDER_USER")}
    # BLENDER: the Blender binary, or this Python with the bpy wheel
    env.update(BLENDER=bpy.app.binary_path or sys.executable,
               BLENDER_USER_SCRIPTS=str(tmp_path / "scripts"),
               BLENDER_USER_CONFIG=str(tmp_path / "config"),
               LIGHTOPT_LIBRARY=os.environ.get("LIGHTOPT_LIBRARY",
                                               str(repo / "build/native" / LIBRARY_NAME)))
    installed = subprocess.run([str(repo / "scripts" / "install-addon.sh")], env=env,
                               capture_output=True, text=True, timeout=300)
    assert installed.returncode == 0, installed.stdout + installed.stderr
    assert "install-addon: installed" in installed.stdout
    target = tmp_path / "scripts" / "addons" / "lightopt"
    assert (target / "lib" / LIBRARY_NAME).is_file()
    assert (target / "blender_manifest.toml").is_file() and not (target / "__pycache__").exists()

    # A new Blender session, as the artist starts it: user preferences, no
    # LIGHTOPT_LIBRARY, no checkout on the path.
    (tmp_path / "probe.py").write_text(PROBE)
    del env["LIGHTOPT_LIBRARY"]
    opened = run_blender(tmp_path / "probe.py", env=env, cwd=tmp_path, factory_startup=False)
    assert opened.returncode == 0, opened.stdout + opened.stderr
    line = next(l for l in opened.stdout.splitlines() if l.startswith("PROBE "))
    probe = json.loads(line[len("PROBE "):])
    assert probe["enabled"] == [True, True]
    assert probe["library"] == str(target / "lib" / LIBRARY_NAME)
    assert probe["solver"]
