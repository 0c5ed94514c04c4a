"""Starting another Blender like the one that runs the tests: the Blender
binary (`blender -b [--factory-startup] [SCENE] [--addons A] --python SCRIPT
-- ARGS`), or, on the bpy wheel, this Python running SCRIPT through
wheel_runner.py, which does what those options of Blender's do. Either way in
lightopt's blender_environment (no foreign python3 first on PATH)."""
import subprocess
import sys
from pathlib import Path

import bpy

from lightopt.core.launch import batch_module_environment, blender_environment

WHEEL_RUNNER = Path(__file__).with_name("wheel_runner.py")
BPY_WHEEL = not bpy.app.binary_path


def blender_command(script, arguments=(), blend=None, addons=(), factory_startup=True):
    options = (["--factory-startup"] if factory_startup else []) + (
        [str(blend)] if blend else []) + (["--addons", ",".join(addons)] if addons else [])
    launcher = [sys.executable, str(WHEEL_RUNNER)] if BPY_WHEEL else [bpy.app.binary_path, "-b"]
    return [*launcher, *options, "--python-exit-code", "1", "--python", str(script), "--",
            *map(str, arguments)]


def run(command, environment, timeout=120, cwd=None):
    return subprocess.run(command, env=environment, capture_output=True, text=True,
                          timeout=timeout, cwd=cwd)


def run_blender(script, arguments=(), *, env=None, timeout=120, cwd=None, **options):
    return run(blender_command(script, arguments, **options), blender_environment(env), timeout,
               cwd)


def run_batch(repo, blend, arguments, timeout):
    """The batch as a pipeline starts it: `blender -b SCENE --python batch.py
    -- ARGS` with a Blender binary, `python -m lightopt.batch SCENE ARGS` on
    the bpy wheel (addon/ on PYTHONPATH)."""
    if not BPY_WHEEL:
        return run_blender(repo / "addon" / "lightopt" / "batch.py", arguments, blend=blend,
                           timeout=timeout)
    scene = [str(blend)] if blend else []
    return run([sys.executable, "-m", "lightopt.batch", *scene, *map(str, arguments)],
               batch_module_environment(repo / "addon"), timeout)
