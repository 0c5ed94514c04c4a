"""The small office of blender_scenes/, for the tests."""
import sys

import bpy

from conftest import REPO

sys.path.insert(0, str(REPO / "blender_scenes"))
import small_office  # noqa: E402


def build():
    small_office.build(bpy.context.scene)
    return bpy.context.scene
