"""Achieved against target, in the scene: two colour attributes per mesh,
the false-colour view and the per-object table the panel shows.

- `lightopt_result` (FLOAT_COLOR, POINT): the achieved radiance, W/(m² sr),
  or in Illuminance mode the illuminance, lx, per channel;
- `lightopt_ratio` (FLOAT_COLOR, POINT): achieved / target as false colour
  (core.results.ratio_colours: blue half, green exact, red double, grey
  nothing asked, magenta unreachable).
The false-colour view makes `lightopt_ratio` each mesh's active colour
attribute and sets every 3D View's solid shading to show it ('VERTEX' is
"Attribute" there since 3.2, and still in 4.x and 5.x). The table is kept
here until the next run starts (not saved in the file).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import bpy
import numpy as np

from ..core import results, units
from . import gather

RESULT_ATTRIBUTE = "lightopt_result"
RATIO_ATTRIBUTE = "lightopt_ratio"


@dataclass
class Shown:
    rows: list = field(default_factory=list)  # core.results.ObjectResult
    unlit: list = field(default_factory=list)  # lines of text
    mean_radiance: float = 0.0  # over the reachable targets, W/(m² sr)


shown: Shown | None = None
_recorded = None  # (native scene, options, gathered, unlit) of the last record


def clear() -> None:
    global shown, _recorded
    shown, _recorded = None, None


def _attribute(mesh, name: str):
    attribute = mesh.color_attributes.get(name)
    if attribute is not None and (attribute.domain != "POINT"
                                  or attribute.data_type != "FLOAT_COLOR"):
        mesh.color_attributes.remove(attribute)
        attribute = None
    return attribute or mesh.color_attributes.new(name, "FLOAT_COLOR", "POINT")


def _write(mesh, name: str, rgba: np.ndarray) -> None:
    _attribute(mesh, name).data.foreach_set("color", np.ascontiguousarray(rgba, np.float32).ravel())


def _rgba(rgb: np.ndarray) -> np.ndarray:
    out = np.ones((len(rgb), 4), np.float32)
    out[:, :3] = rgb
    return out


def writable_meshes(gathered):
    """(source, mesh) for each gathered object whose mesh has the vertices
    the solver saw (not an instance, no modifier that changed the count)."""
    for source in gathered.sources:
        obj = bpy.data.objects.get(source.name)
        if (obj is not None and not source.instance and obj.type == "MESH"
                and len(obj.data.vertices) == source.count):
            yield source, obj.data


def record(context, scene, options, gathered, unlit, lights: np.ndarray) -> Shown:
    """Evaluates the lights on the native scene (gathered from the Blender
    scene, with its unreachable targets), writes both attributes onto the
    gathered meshes and keeps the table."""
    global shown, _recorded
    radiance = scene.evaluate(lights, options, radiance=True).radiance
    reason, gap = unlit
    arrays, target_units = gathered.arrays, context.scene.lightopt.target_units
    achieved = results.in_units(radiance, arrays.albedo, target_units)
    target = results.in_units(arrays.target, arrays.albedo, target_units)
    per_channel = (units.illuminance_from_radiance(radiance, arrays.albedo)
                   if target_units == units.ILLUMINANCE else radiance)
    ratio = results.ratio_colours(achieved, target, arrays.weight, reason)
    for source, mesh in writable_meshes(gathered):
        part = slice(source.start, source.start + source.count)
        _write(mesh, RESULT_ATTRIBUTE, _rgba(per_channel[part]))
        _write(mesh, RATIO_ATTRIBUTE, ratio[part])
        mesh.update()
    shown = Shown(results.object_table(gathered.sources, arrays, radiance, target_units, reason),
                  results.unlit_lines(gathered.sources, arrays.weight, reason, gap),
                  results.mean_radiance(arrays, radiance, reason))
    _recorded = (scene, options, gathered, unlit)
    if context.scene.lightopt.show_ratio:
        set_false_colour(context.scene, True)
    return shown


def refresh(context, lights: np.ndarray) -> None:
    """The same for other lights of the scene last recorded (a checkpoint)."""
    if _recorded is not None:
        record(context, *_recorded, lights)


def _view_spaces():
    for screen in bpy.data.screens:
        for area in screen.areas:
            for space in area.spaces:
                if space.type == "VIEW_3D":
                    yield space


def set_false_colour(scene, on: bool) -> None:
    """Shows lightopt_ratio in every 3D View's solid shading, or the target
    again (and the shading's own colour) when off."""
    name = RATIO_ATTRIBUTE if on else gather.TARGET_ATTRIBUTE
    for obj in scene.objects:
        if obj.type == "MESH" and obj.data.color_attributes.get(name) is not None:
            obj.data.color_attributes.active_color = obj.data.color_attributes[name]
    props = scene.lightopt
    for space in _view_spaces():
        if on:
            if space.shading.color_type != "VERTEX":
                props.shading_color_type = space.shading.color_type
            space.shading.type, space.shading.color_type = "SOLID", "VERTEX"
        elif space.shading.color_type == "VERTEX":
            space.shading.color_type = props.shading_color_type
