"""Tests inside Blender, in any of three ways:
- the Blender binary: tests/addon/run_pytest.py runs pytest inside
  `blender -b --factory-startup`;
- the bpy wheel: `build/venv-bpy-X.Y/bin/python -m pytest tests/addon/blender/...`;
- the bpy wheel with LIGHTOPT_TEST_EXTENSION=ZIP: the add-on under test is
  that extension zip (scripts/build-extension.sh), installed and enabled
  through Blender's own extension machinery, and it must load the library
  it carries (run with LIGHTOPT_LIBRARY unset).
Otherwise the add-on is the checkout's addon/lightopt. Each test starts
from an empty scene with the add-on enabled."""
import os
import sys
from pathlib import Path

import bpy  # first: the bpy wheel puts Blender's modules (addon_utils) on sys.path

import addon_utils  # noqa: E402  (isort: after bpy)
import pytest  # noqa: E402

REPO = Path(__file__).resolve().parents[3]
for folder in ("addon", "blender_scenes"):  # the add-on and the scenes built from it
    if str(REPO / folder) not in sys.path:
        sys.path.insert(0, str(REPO / folder))

EXTENSION_ZIP = os.environ.get("LIGHTOPT_TEST_EXTENSION")
EXTENSION_MODULE = "bl_ext.user_default.lightopt"
ADDON = EXTENSION_MODULE if EXTENSION_ZIP else "lightopt"


def enable_addon():
    if not addon_utils.check(ADDON)[1]:
        addon_utils.enable(ADDON, default_set=True, handle_error=None)


def _install_extension(zip_path: str) -> None:
    """Installs and enables the zip as Blender would from Install from Disk;
    `lightopt` then names the installed package, so the tests' imports reach it."""
    result = bpy.ops.extensions.package_install_files(filepath=zip_path, repo="user_default",
                                                       enable_on_install=True)
    assert result == {"FINISHED"} and addon_utils.check(ADDON)[1], f"{zip_path} did not enable"
    for name, module in list(sys.modules.items()):
        if name == ADDON or name.startswith(ADDON + "."):
            sys.modules["lightopt" + name[len(ADDON):]] = module
    from lightopt.core import native
    installed = Path(sys.modules[ADDON].__file__).parent
    library = native.load().path
    assert library == installed / "lib" / native.LIBRARY_NAME, library
    os.environ[native.ENV_LIBRARY] = str(library)  # for the Blenders the tests start


if EXTENSION_ZIP:
    _install_extension(EXTENSION_ZIP)
enable_addon()  # before the test files import lightopt, so that both see the same modules


def pytest_terminal_summary(terminalreporter):
    """Which Blender, which copy of the add-on and which library the tests ran on."""
    from lightopt.core import native
    terminalreporter.write_line(
        f"lightopt: Blender {bpy.app.version_string} ({'bpy wheel' if not bpy.app.binary_path else bpy.app.binary_path}), "
        f"add-on {ADDON} at {Path(sys.modules[ADDON].__file__).parent}, library {native.load().path}")


@pytest.fixture(autouse=True)
def empty_scene():
    bpy.ops.wm.read_homefile(use_empty=True)
    enable_addon()
    yield bpy.context.scene


@pytest.fixture
def repo():
    return REPO
