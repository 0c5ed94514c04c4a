"""The add-on's preferences (Edit > Preferences > Add-ons/Extensions >
lightopt): the library to load. The environment variable LIGHTOPT_LIBRARY,
when set, still wins (core/native.py)."""
from __future__ import annotations

import os

import bpy
from bpy.props import StringProperty

from ..core import native

# "lightopt", or "bl_ext.<repository>.lightopt" when installed as an extension
ADDON = __package__.rpartition(".")[0]


def _apply(path: str) -> None:
    native.configured_path = bpy.path.abspath(path) if path else ""


def _library_path_changed(self, _context):
    _apply(self.library_path)
    try:
        native.load(reload=True)
    except native.LibraryNotFound:
        pass  # the panel and this page say why


class LIGHTOPT_AP_preferences(bpy.types.AddonPreferences):
    bl_idname = ADDON

    library_path: StringProperty(
        name="Library Path", subtype="FILE_PATH", update=_library_path_changed,
        description=f"The {native.LIBRARY_NAME} to load instead of the add-on's own; "
        f"the environment variable {native.ENV_LIBRARY} wins over it")

    def draw(self, _context):
        layout = self.layout
        layout.prop(self, "library_path")
        if os.environ.get(native.ENV_LIBRARY):
            layout.label(text=f"{native.ENV_LIBRARY} is set and wins: {os.environ[native.ENV_LIBRARY]}",
                         icon="INFO")
        problem = native.load_error()
        if problem:
            layout.label(text=problem, icon="ERROR")
        else:
            layout.label(text=f"Loaded {native.load().path}", icon="CHECKMARK")


def register() -> None:
    bpy.utils.register_class(LIGHTOPT_AP_preferences)
    addon = bpy.context.preferences.addons.get(ADDON)
    _apply(addon.preferences.library_path if addon and addon.preferences else "")


def unregister() -> None:
    bpy.utils.unregister_class(LIGHTOPT_AP_preferences)
    native.configured_path = ""
