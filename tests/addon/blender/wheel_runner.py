"""What `blender -b [--factory-startup] [SCENE.blend] [--addons A,B]
--python-exit-code 1 --python SCRIPT -- ARGS` does, for the bpy wheel:

    python wheel_runner.py [the same options]

SCRIPT runs as __main__ with sys.argv = [SCRIPT, "--", *ARGS]; an uncaught
error exits 1, as with --python-exit-code 1."""
import runpy
import sys

import bpy

import addon_utils  # noqa: E402  (after bpy, which puts it on sys.path)

split = sys.argv.index("--")
options, arguments = sys.argv[1:split], sys.argv[split + 1:]
script = options[options.index("--python") + 1]
if "--factory-startup" in options:
    bpy.ops.wm.read_factory_settings()
else:  # Blender starts with the user's preferences (their add-ons enabled); bpy does not
    bpy.ops.wm.read_userpref()
for scene in (o for o in options if o.endswith(".blend")):
    bpy.ops.wm.open_mainfile(filepath=scene)
if "--addons" in options:
    for addon in options[options.index("--addons") + 1].split(","):
        addon_utils.enable(addon, default_set=True, handle_error=None)
sys.argv = [script, "--", *arguments]
runpy.run_path(script, run_name="__main__")
