"""Run by scripts/install-addon.sh inside Blender (or a Python with bpy):
    blender -b --python scripts/install_addon.py -- ADDON_DIR LIBRARY
    python scripts/install_addon.py -- ADDON_DIR LIBRARY
Copies the add-on package to the user's scripts/addons, the library into
its lib/, enables it and saves the preferences."""
import importlib.util
import shutil
import sys
from pathlib import Path

import bpy

import addon_utils  # noqa: E402  (after bpy, which puts it on sys.path in the bpy wheel)

source, library = (Path(a) for a in sys.argv[sys.argv.index("--") + 1:])
# core/platforms.py alone: importing the package from source would shadow the copy.
spec = importlib.util.spec_from_file_location("lightopt_platforms", source / "core" / "platforms.py")
platforms = importlib.util.module_from_spec(spec)
spec.loader.exec_module(platforms)
target = Path(bpy.utils.user_resource("SCRIPTS", path="addons", create=True)) / "lightopt"
if addon_utils.check("lightopt")[1]:
    addon_utils.disable("lightopt", default_set=True)
shutil.rmtree(target, ignore_errors=True)
shutil.copytree(source, target, ignore=shutil.ignore_patterns("__pycache__", "lib"))
(target / "lib").mkdir()
shutil.copy2(library, target / "lib" / platforms.library_file_name())
bpy.utils.refresh_script_paths()  # addons/ may be new: put it on sys.path
addon_utils.modules_refresh()
module = addon_utils.enable("lightopt", default_set=True, handle_error=None)
if module is None or Path(module.__file__).resolve().parent != target.resolve():
    raise SystemExit(f"install-addon: Blender did not enable the copy at {target}")

from lightopt.core import native  # noqa: E402  (the installed copy, now on sys.path)

loaded = native.load()
bpy.ops.wm.save_userpref()
print(f"install-addon: installed {target} with {loaded.path.name} (lightopt {loaded.version}); "
      f"enabled in {bpy.utils.user_resource('CONFIG')}")
