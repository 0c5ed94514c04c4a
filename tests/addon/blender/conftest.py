"""Tests inside headless Blender (tests/addon/run_pytest.py runs them).
Each test starts from an empty scene with the add-on enabled."""
import sys
from pathlib import Path

import addon_utils
import bpy
import pytest

REPO = Path(__file__).resolve().parents[3]
for folder in ("addon", "blender_scenes"):  # the add-on and the scenes built from it
    if str(REPO / folder) not in sys.path:
        sys.path.insert(0, str(REPO / folder))


def enable_addon():
    if not addon_utils.check("lightopt")[1]:
        addon_utils.enable("lightopt", default_set=True, handle_error=None)


@pytest.fixture(autouse=True)
def empty_scene():
    bpy.ops.wm.read_homefile(use_empty=True)
    enable_addon()
    yield bpy.context.scene


@pytest.fixture
def repo():
    return REPO
