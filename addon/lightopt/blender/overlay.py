"""The light-candidate overlay: a Grease Pencil object of arrows and a text
object with the selected candidate's delta, in the collection
"lightopt overlay" (inside "lightopt"). Both are real objects, so they show
in the viewport and in renders; the panel's toggle hides or shows them.

Grease Pencil changed in Blender 4.3 (v3: object type GREASEPENCIL, strokes
in drawings with per-point position/radius/opacity); this module writes
either, chosen by bpy.app.version: legacy strokes on 3.x-4.2 (tested on
Debian's 3.4), v3 drawings on 4.3+ (tested on the bpy wheels 4.5 and 5.0).
The v3 datablocks are bpy.data.grease_pencils_v3 in 4.3-4.5 and
bpy.data.grease_pencils from 5.0 on.
"""
from __future__ import annotations

import math

import bpy

from ..core import arrows as arrow_geometry
from . import lamps
from .gather import TAG

COLLECTION = "lightopt overlay"
ARROWS = "lightopt candidates"
LABEL = "lightopt delta"
MATERIAL = "lightopt arrow"
LABEL_MATERIAL = "lightopt delta"
GREASE_PENCIL_V3 = bpy.app.version >= (4, 3, 0)
# A v2 stroke's line width in pixels is about 1/2000 m of radius per pixel
# in 3D space (measured in a Cycles render); v3 radii are in metres.
RADIUS_PER_WIDTH = 1.0 / 2000.0


def overlay_collection(scene):
    coll = bpy.data.collections.get(COLLECTION)
    if coll is None:
        coll = bpy.data.collections.new(COLLECTION)
    parent = lamps.collection(scene)
    if coll not in parent.children_recursive:
        parent.children.link(coll)
    return coll


def _arrow_material():
    material = bpy.data.materials.get(MATERIAL)
    if material is None or material.grease_pencil is None:
        material = bpy.data.materials.new(MATERIAL)
        bpy.data.materials.create_gpencil_data(material)
        # Vertex colour alpha 1 replaces this colour wholly with each arrow's.
        material.grease_pencil.color = (1.0, 1.0, 1.0, 1.0)
        material.grease_pencil.show_fill = False
    return material


def grease_pencil_datablocks():
    """Where this Blender keeps the overlay's kind of Grease Pencil."""
    if GREASE_PENCIL_V3 and hasattr(bpy.data, "grease_pencils_v3"):
        return bpy.data.grease_pencils_v3
    return bpy.data.grease_pencils


def _frame_number(scene) -> int:
    """A frame at or before every frame the user may look at."""
    return min(0, scene.frame_start, scene.frame_current)


def _write_strokes_v2(data, arrow_list, frame_number: int) -> None:
    frame = data.layers.new("arrows").frames.new(frame_number)
    for arrow in arrow_list:
        for points in (arrow.shaft, arrow.head):
            stroke = frame.strokes.new()
            stroke.display_mode = "3DSPACE"
            stroke.line_width = arrow.width
            stroke.material_index = 0
            stroke.points.add(len(points))
            stroke.points.foreach_set("co", points.astype("float32").ravel())
            for point in stroke.points:  # 2 or 3 points
                point.strength = arrow.opacity
                point.pressure = 1.0
                point.vertex_color = (*arrow.color, 1.0)


def _write_strokes_v3(data, arrow_list, frame_number: int) -> None:
    drawing = data.layers.new("arrows").frames.new(frame_number).drawing
    pieces = [(arrow, points) for arrow in arrow_list for points in (arrow.shaft, arrow.head)]
    if not pieces:
        return  # add_strokes([]) crashes Blender 4.5
    drawing.add_strokes([len(points) for _, points in pieces])
    for stroke, (arrow, points) in zip(drawing.strokes, pieces):
        stroke.material_index = 0
        for point, position in zip(stroke.points, points):
            point.position = tuple(position)
            point.radius = arrow.width * RADIUS_PER_WIDTH
            point.opacity = arrow.opacity
            point.vertex_color = (*arrow.color, 1.0)


def _free(data) -> None:
    """Removes a datablock nothing uses any more (a curve or grease pencil)."""
    if data is None or data.users:
        return
    for datablocks in (bpy.data.curves, grease_pencil_datablocks()):
        if datablocks.get(data.name) == data:
            datablocks.remove(data)
            return


def _replace_object(name: str, data, coll):
    """The object `name` holding data (made when missing), its old data freed."""
    obj = bpy.data.objects.get(name)
    if obj is None:
        obj = bpy.data.objects.new(name, data)
        obj[TAG] = True
        coll.objects.link(obj)
        return obj
    old = obj.data
    obj.data = data
    _free(old)
    data.name = name  # the new datablock took name.001 while the old one existed
    return obj


def _label_material(color):
    material = bpy.data.materials.get(LABEL_MATERIAL) or bpy.data.materials.new(LABEL_MATERIAL)
    material.diffuse_color = (*color, 1.0)  # the Solid viewport's colour
    material.use_nodes = True
    tree = material.node_tree
    tree.nodes.clear()
    emission = tree.nodes.new("ShaderNodeEmission")
    emission.inputs["Color"].default_value = (*color, 1.0)
    emission.inputs["Strength"].default_value = 1.0
    output = tree.nodes.new("ShaderNodeOutputMaterial")
    tree.links.new(emission.outputs["Emission"], output.inputs["Surface"])
    return material


def _place_label(scene, obj, arrow) -> None:
    length = float(((arrow.shaft[1] - arrow.shaft[0]) ** 2).sum() ** 0.5)
    size = min(max(0.15 * length, 0.05), 1.0)
    obj.data.size = size
    obj.data.align_x = "CENTER"
    obj.location = tuple(arrow.shaft[1] + (0.0, 0.0, 0.6 * size))
    obj.constraints.clear()
    if scene.camera is not None:  # face the camera that renders it
        track = obj.constraints.new("TRACK_TO")
        track.target = scene.camera
        track.track_axis = "TRACK_Z"
        track.up_axis = "UP_Y"
    else:  # upright, readable from the front view
        obj.rotation_euler = (math.pi / 2, 0.0, 0.0)


def draw_candidates(scene, candidates) -> None:
    """Arrows for the candidates (native.CANDIDATE_DTYPE), the label beside
    the selected one; replaces what the overlay showed before."""
    arrow_list = arrow_geometry.arrows_from_candidates(candidates)
    coll = overlay_collection(scene)
    data = grease_pencil_datablocks().new(ARROWS)
    data.materials.append(_arrow_material())
    (_write_strokes_v3 if GREASE_PENCIL_V3 else _write_strokes_v2)(data, arrow_list,
                                                                     _frame_number(scene))
    _replace_object(ARROWS, data, coll)

    selected = next((a for a in arrow_list if a.selected), None)
    props = scene.lightopt
    props.has_selected_candidate = selected is not None
    props.selected_delta = selected.delta if selected else 0.0
    label = bpy.data.objects.get(LABEL)
    if selected is None:
        if label is not None:
            data = label.data
            bpy.data.objects.remove(label, do_unlink=True)
            _free(data)
    else:
        curve = bpy.data.curves.new(LABEL, "FONT")
        curve.body = arrow_geometry.delta_label(selected.delta)
        curve.materials.append(_label_material(selected.color))
        label = _replace_object(LABEL, curve, coll)
        _place_label(scene, label, selected)
    set_visible(scene, props.show_candidates)


def overlay_objects() -> list:
    return [o for o in (bpy.data.objects.get(ARROWS), bpy.data.objects.get(LABEL)) if o]


def set_visible(scene, visible: bool) -> None:
    for obj in overlay_objects():
        obj.hide_viewport = not visible
        obj.hide_render = not visible


def clear(scene) -> None:
    for obj in overlay_objects():
        data = obj.data
        bpy.data.objects.remove(obj, do_unlink=True)
        _free(data)
    scene.lightopt.has_selected_candidate = False
