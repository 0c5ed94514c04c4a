"""A living room as an artist would model and paint it (issue 12).

5 x 4 m, 2.6 m high: a room box with its normals flipped inwards, a sofa,
a coffee table and a bookshelf, each made of a few scaled cubes joined into
one low-poly object (parts stand on the floor, against the wall and inside
one another, as they do when an artist blocks out furniture), matte
Principled BSDF base colours, no lamp, a dark world, a camera.

Targets are painted on whole objects, hidden faces included (the sofa's
bottom lies on the floor, its back against the wall, its armrests sink into
its seat): 300 lx on the coffee table, 100 lx on the sofa. In Illuminance
mode at a target strength of 300 lx, the table is painted white and the
sofa a third of that. Every other setting is the default.

    blender -b --factory-startup --python-exit-code 1 \\
        --python blender_scenes/living_room.py -- --blend out/living_room.blend
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import bmesh
import bpy
import numpy as np

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO / "addon"))
sys.path.insert(0, str(REPO / "blender_scenes"))

import addon_utils  # noqa: E402
import small_office  # noqa: E402

ROOM = (5.0, 4.0, 2.6)  # x, y, z; the floor's corner is the origin
TABLE_LUX, SOFA_LUX = 300.0, 100.0
COLOURS = {"Wall": (0.80, 0.78, 0.72), "Floor": (0.35, 0.24, 0.15),
           "Ceiling": (0.85, 0.85, 0.85), "Sofa": (0.20, 0.26, 0.42),
           "Wood": (0.45, 0.30, 0.18), "Shelf": (0.55, 0.45, 0.35)}
# Each piece of furniture: its boxes (lo, hi corners in metres).
SOFA = (((1.5, 3.05, 0.0), (3.5, 3.95, 0.42)),    # seat block, on the floor
        ((1.5, 3.75, 0.42), (3.5, 4.0, 0.85)),    # back, against the wall
        ((1.4, 3.05, 0.0), (1.62, 3.95, 0.62)),   # armrests, sunk into the seat
        ((3.38, 3.05, 0.0), (3.6, 3.95, 0.62)))
TABLE = (((2.0, 1.7, 0.40), (3.0, 2.3, 0.45)),    # top
         ((2.05, 1.75, 0.0), (2.1, 1.8, 0.40)), ((2.9, 1.75, 0.0), (2.95, 1.8, 0.40)),
         ((2.05, 2.2, 0.0), (2.1, 2.25, 0.40)), ((2.9, 2.2, 0.0), (2.95, 2.25, 0.40)))
SHELF = (((0.0, 0.6, 0.0), (0.35, 1.6, 1.9)),)    # a closed block against the west wall
FURNITURE = {"Sofa": SOFA, "Coffee Table": TABLE, "Bookshelf": SHELF}


# The Principled input that scales its specular layer: 4.0's BSDF (v2) takes
# the layer's energy from the diffuse lobe beneath it, about a tenth at the
# default level, which the solver, reading the base colour as a Lambertian
# albedo, does not model. Matte paint and fabric have none.
SPECULAR = "Specular IOR Level" if bpy.app.version >= (4, 0, 0) else "Specular"


def principled(name: str, colour):
    material = bpy.data.materials.new(name)
    material.use_nodes = True
    bsdf = material.node_tree.nodes["Principled BSDF"]
    bsdf.inputs["Base Color"].default_value = (*colour, 1)
    bsdf.inputs[SPECULAR].default_value = 0.0
    material.diffuse_color = (*colour, 1)
    return material


def boxes_object(scene, name: str, boxes, cuts: int, colour, inward: bool = False):
    """Cubes scaled to each box, subdivided a little, joined into one mesh."""
    mesh = bmesh.new()
    for lo, hi in boxes:
        lo, hi = np.asarray(lo), np.asarray(hi)
        made = bmesh.ops.create_cube(mesh, size=1.0)["verts"]
        for vert in made:
            vert.co = (lo + (np.asarray(vert.co) + 0.5) * (hi - lo)).tolist()
    if cuts:
        bmesh.ops.subdivide_edges(mesh, edges=mesh.edges[:], cuts=cuts, use_grid_fill=True)
    if inward:
        bmesh.ops.reverse_faces(mesh, faces=mesh.faces[:])
    data = bpy.data.meshes.new(name)
    mesh.to_mesh(data)
    mesh.free()
    obj = bpy.data.objects.new(name, data)
    obj.data.materials.append(principled(name, colour))
    scene.collection.objects.link(obj)
    return obj


def room(scene):
    """One cube, normals flipped to face in; walls, floor and ceiling by material."""
    obj = boxes_object(scene, "Room", [((0, 0, 0), ROOM)], 7, COLOURS["Wall"], inward=True)
    for name in ("Floor", "Ceiling"):
        obj.data.materials.append(principled(name, COLOURS[name]))
    mesh = obj.data
    normals = np.array([p.normal for p in mesh.polygons])
    index = np.where(normals[:, 2] > 0.9, 1, np.where(normals[:, 2] < -0.9, 2, 0))
    mesh.polygons.foreach_set("material_index", index.astype(np.int32))
    mesh.update()
    return obj


def paint(obj, level: float) -> None:
    """The whole object at level times the target strength, as Create Target
    and a full-strength brush over every face would leave it."""
    from lightopt.blender import operators
    rgba = np.ones((len(obj.data.vertices), 4), np.float32)
    rgba[:, :3] = level
    operators.ensure_target(obj.data).data.foreach_set("color", rgba.ravel())
    obj.data.update()


def camera(scene):
    from mathutils import Vector
    cam = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    cam.data.lens = 18.0
    cam.location = (4.7, 0.3, 1.7)
    cam.rotation_euler = (Vector((2.2, 2.6, 0.4)) - cam.location).to_track_quat(
        "-Z", "Y").to_euler()
    scene.collection.objects.link(cam)
    scene.camera = cam


def build(scene) -> None:
    """Fills an empty scene with the living room and its targets."""
    room(scene)
    sofa = boxes_object(scene, "Sofa", SOFA, 2, COLOURS["Sofa"])
    table = boxes_object(scene, "Coffee Table", TABLE, 3, COLOURS["Wood"])
    boxes_object(scene, "Bookshelf", SHELF, 2, COLOURS["Shelf"])
    camera(scene)
    small_office.dark_world(scene)
    scene.lightopt.target_units = "ILLUMINANCE"
    scene.lightopt.target_strength = TABLE_LUX
    paint(table, 1.0)
    paint(sofa, SOFA_LUX / TABLE_LUX)


def main(argv: list[str]) -> None:
    parser = argparse.ArgumentParser(prog="living_room.py", description=__doc__.split("\n")[0])
    parser.add_argument("--blend", type=Path, required=True, help="save the scene as this .blend")
    args = parser.parse_args(argv)
    bpy.ops.wm.read_homefile(use_empty=True)
    addon_utils.enable("lightopt", default_set=True, handle_error=None)
    build(bpy.context.scene)
    args.blend.parent.mkdir(parents=True, exist_ok=True)
    bpy.ops.wm.save_as_mainfile(filepath=str(args.blend.resolve()))
    print(f"living_room: saved {args.blend}")


if __name__ == "__main__":
    main(sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else [])
