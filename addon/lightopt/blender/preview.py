"""The lights of a run in progress, drawn in every 3D viewport.

The modal operator hands over lo_run_current_lights a few times a second;
drawing them with the gpu module (a dot per light in its colour, a circle
whose size follows its power) changes nothing in the scene, so the result
still lands as one undo step and a failed run leaves the scene as it was.
Only used in a window (never in blender -b); the tests draw it in a window
under Xvfb on 3.4 and into a gpu.types.GPUOffScreen on the bpy wheels.
Built-in shader names lost their 2D_/3D_ prefix in Blender 4.0; only the gpu
module is used (no bgl, which 5.0 removed).
"""
from __future__ import annotations

import math

import bpy
import gpu
import numpy as np
from gpu_extras.batch import batch_for_shader

_handle = None
_points: np.ndarray = np.zeros((0, 3), np.float32)
_colors: np.ndarray = np.zeros((0, 4), np.float32)
_rings: list = []
RING_SEGMENTS = 24
# (points, lines): 4.x deprecates points drawn with FLAT_COLOR
SHADERS = (("POINT_FLAT_COLOR", "FLAT_COLOR") if bpy.app.version >= (4, 0, 0)
           else ("3D_FLAT_COLOR", "3D_FLAT_COLOR"))


def set_lights(lights) -> None:
    """lights: native.LIGHT_DTYPE array."""
    global _points, _colors, _rings
    _points = np.asarray(lights["position"], np.float32).reshape(-1, 3)
    colors = np.ones((len(lights), 4), np.float32)
    colors[:, :3] = np.asarray(lights["color"], np.float32).reshape(-1, 3)
    _colors = colors
    # A ring in the horizontal plane, radius growing with the cube root of
    # the power, so a 100x brighter light is about 4.6x wider.
    angles = np.linspace(0.0, 2.0 * math.pi, RING_SEGMENTS, endpoint=False)
    circle = np.stack([np.cos(angles), np.sin(angles), np.zeros_like(angles)], axis=1)
    _rings = [(p + circle * 0.05 * max(float(w), 0.0) ** (1.0 / 3.0)).astype(np.float32)
              for p, w in zip(_points, lights["power"])]
    _redraw()


def _redraw() -> None:
    for window in bpy.context.window_manager.windows:
        for area in window.screen.areas:
            if area.type == "VIEW_3D":
                area.tag_redraw()


def _draw() -> None:
    if not len(_points):
        return
    point_shader, shader = (gpu.shader.from_builtin(name) for name in SHADERS)
    gpu.state.point_size_set(10.0)
    gpu.state.blend_set("ALPHA")
    batch_for_shader(point_shader, "POINTS", {"pos": _points, "color": _colors}).draw(point_shader)
    for ring, color in zip(_rings, _colors):
        edges = np.roll(np.repeat(ring, 2, axis=0), -1, axis=0)
        batch_for_shader(shader, "LINES", {"pos": edges,
                                          "color": np.tile(color, (len(edges), 1))}).draw(shader)
    gpu.state.point_size_set(1.0)
    gpu.state.blend_set("NONE")


def enable() -> None:
    global _handle
    if _handle is None:
        _handle = bpy.types.SpaceView3D.draw_handler_add(_draw, (), "WINDOW", "POST_VIEW")


def disable() -> None:
    global _handle, _points, _rings
    if _handle is not None:
        bpy.types.SpaceView3D.draw_handler_remove(_handle, "WINDOW")
        _handle = None
    _points, _rings = np.zeros((0, 3), np.float32), []
    _redraw()
