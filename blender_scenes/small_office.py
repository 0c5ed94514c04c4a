"""The small office of the thesis (section 5.1.1, Fig. 5.1), built in Blender.

One closed room, 6 x 4 x 3 m, with two tables; a light target on each table
top and the room dark at the start (no lamp, black world). Every face of the
room and of the tables is its own grid with its own vertices, so vertex
normals are not averaged across corners, and the table tops are fine enough
(5 cm) for a per-vertex target.

Target: 500 lx on the table tops (EN 12464-1's value for office task areas),
painted white with the target strength 500 in lux. On the tables' albedo of
0.6 that is a radiance of 0.6 * 500 / (683 pi) = 0.1398 W/(m^2 sr); the
insertion threshold saved with the scene is scaled to it (0.02). Weight
(vertex group lightopt_weight): 1 on the table tops, 0 on the rest of the
tables; the room has no target, so it weighs 0.

    blender -b --factory-startup --python-exit-code 1 \
        --python blender_scenes/small_office.py -- \
        --blend out/small_office.blend --glb scenes/small_office.glb

The .glb (for the lightopt CLI) is written through the add-on's bridge:
lo_scene_create on the arrays the add-on sends the solver, then
lo_scene_write_gltf with up = z.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import bpy
import numpy as np

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO / "addon"))

import addon_utils  # noqa: E402

ROOM = (6.0, 4.0, 3.0)  # x, y, z in metres; the floor's centre is the origin
ROOM_CELL = 0.25
TABLE_SIZE = (1.6, 0.8)
TABLE_HEIGHT = 0.75
TABLE_THICKNESS = 0.04
TABLE_TOP_CELL = 0.05
LEG = 0.05
TABLES = {"Table.Left": (-1.5, 0.5), "Table.Right": (1.5, -0.5)}
TARGET_LUX = 500.0
# The default: 15% of the largest weighted target (the relative preset; the
# thesis's absolute 0.15 W/(m^2 sr) would be all of this scene's 0.14).
INSERT_THRESHOLD = 0.15
ALBEDO = {"Wall": 0.7, "Floor": 0.3, "Ceiling": 0.8, "Table": 0.6}


def grid(origin, u, v, cells_u: int, cells_v: int):
    """Vertices and quads of a grid over the parallelogram origin + s u + t v;
    the quads face u x v."""
    origin, u, v = (np.asarray(a, np.float64) for a in (origin, u, v))
    s = np.linspace(0.0, 1.0, cells_u + 1)
    t = np.linspace(0.0, 1.0, cells_v + 1)
    verts = origin + s[:, None, None] * u + t[None, :, None] * v
    index = np.arange((cells_u + 1) * (cells_v + 1)).reshape(cells_u + 1, cells_v + 1)
    quads = np.stack([index[:-1, :-1], index[1:, :-1], index[1:, 1:], index[:-1, 1:]], axis=-1)
    return verts.reshape(-1, 3), quads.reshape(-1, 4)


def cells(length: float, size: float) -> int:
    return max(1, round(length / size))


class MeshBuilder:
    """Grids appended one after another, each with its own vertices."""

    def __init__(self):
        self.verts, self.faces, self.materials, self.tags = [], [], [], []
        self.count = 0

    def add(self, origin, u, v, cell: float, material: int, tag: str = "") -> None:
        verts, quads = grid(origin, u, v, cells(np.linalg.norm(u), cell),
                            cells(np.linalg.norm(v), cell))
        self.verts.append(verts)
        self.faces.append(quads + self.count)
        self.materials.append(np.full(len(quads), material))
        self.tags.append(np.full(len(verts), tag, dtype=object))
        self.count += len(verts)

    def box(self, lo, hi, material: int, top_cell: float | None = None, top_tag: str = ""):
        """A box with outward faces; the top one subdivided by top_cell."""
        (x0, y0, z0), (x1, y1, z1) = lo, hi
        dx, dy, dz = (x1 - x0, 0, 0), (0, y1 - y0, 0), (0, 0, z1 - z0)
        big = 1e9
        self.add((x0, y0, z1), dx, dy, top_cell or big, material, top_tag)  # +z
        self.add((x0, y0, z0), dy, dx, big, material)  # -z
        self.add((x0, y0, z0), dx, dz, big, material)  # -y
        self.add((x0, y1, z0), dz, dx, big, material)  # +y
        self.add((x0, y0, z0), dz, dy, big, material)  # -x
        self.add((x1, y0, z0), dy, dz, big, material)  # +x

    def mesh(self, name: str):
        me = bpy.data.meshes.new(name)
        faces = np.concatenate(self.faces)
        me.from_pydata(np.concatenate(self.verts).tolist(), [], faces.tolist())
        me.polygons.foreach_set("material_index", np.concatenate(self.materials).astype(np.int32))
        me.update()
        return me

    def tagged(self, tag: str) -> np.ndarray:
        return np.concatenate(self.tags) == tag


def material(name: str, albedo):
    """A Lambertian material of the given albedo (a grey level or linear RGB):
    a Diffuse BSDF of roughness 0, which is what Cycles renders exactly as the
    solver models it (a Principled BSDF's diffuse lobe is Disney's, not
    Lambert's; see gather.material_albedo)."""
    rgba = (*np.broadcast_to(np.asarray(albedo, np.float64), (3,)).tolist(), 1.0)
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    nodes = mat.node_tree.nodes
    nodes.remove(nodes["Principled BSDF"])
    bsdf = nodes.new("ShaderNodeBsdfDiffuse")
    bsdf.inputs["Color"].default_value = rgba
    bsdf.inputs["Roughness"].default_value = 0.0  # Oren-Nayar above 0
    mat.node_tree.links.new(bsdf.outputs["BSDF"], nodes["Material Output"].inputs["Surface"])
    mat.diffuse_color = rgba
    return mat


def room(scene):
    x, y, z = ROOM
    builder = MeshBuilder()
    wall, floor, ceiling = 0, 1, 2
    # Inward-facing: u x v points into the room.
    builder.add((-x / 2, -y / 2, 0), (x, 0, 0), (0, y, 0), ROOM_CELL, floor)
    builder.add((-x / 2, -y / 2, z), (0, y, 0), (x, 0, 0), ROOM_CELL, ceiling)
    builder.add((-x / 2, -y / 2, 0), (0, 0, z), (x, 0, 0), ROOM_CELL, wall)  # y = -y/2
    builder.add((-x / 2, y / 2, 0), (x, 0, 0), (0, 0, z), ROOM_CELL, wall)  # y = +y/2
    builder.add((-x / 2, -y / 2, 0), (0, y, 0), (0, 0, z), ROOM_CELL, wall)  # x = -x/2
    builder.add((x / 2, -y / 2, 0), (0, 0, z), (0, y, 0), ROOM_CELL, wall)  # x = +x/2
    obj = bpy.data.objects.new("Room", builder.mesh("Room"))
    for name in ("Wall", "Floor", "Ceiling"):
        obj.data.materials.append(material(name, ALBEDO[name]))
    scene.collection.objects.link(obj)
    return obj


def table(scene, name: str, centre, table_material):
    from lightopt.blender import gather, operators

    cx, cy = centre
    w, d = TABLE_SIZE
    top_z = TABLE_HEIGHT
    builder = MeshBuilder()
    builder.box((cx - w / 2, cy - d / 2, top_z - TABLE_THICKNESS), (cx + w / 2, cy + d / 2, top_z),
                0, TABLE_TOP_CELL, "top")
    inset = 0.05
    for sx in (-1, 1):
        for sy in (-1, 1):
            lx = cx + sx * (w / 2 - inset) - LEG / 2
            ly = cy + sy * (d / 2 - inset) - LEG / 2
            builder.box((lx, ly, 0.0), (lx + LEG, ly + LEG, top_z - TABLE_THICKNESS), 0)
    obj = bpy.data.objects.new(name, builder.mesh(name))
    obj.data.materials.append(table_material)
    scene.collection.objects.link(obj)

    top = builder.tagged("top")
    colour = np.zeros((len(top), 4), np.float32)
    colour[:, 3] = 1.0
    colour[top, :3] = 1.0  # white: the full target strength
    operators.ensure_target(obj.data).data.foreach_set("color", colour.ravel())
    group = obj.vertex_groups.new(name=gather.WEIGHT_GROUP)
    group.add(np.flatnonzero(top).tolist(), 1.0, "REPLACE")
    return obj


def camera(scene):
    """In a corner under the ceiling, looking at the room's middle."""
    from mathutils import Vector

    cam = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    cam.data.lens = 18.0
    cam.location = (-2.8, -1.55, 2.5)
    look_at = Vector((1.0, 0.5, 0.3))
    cam.rotation_euler = (look_at - cam.location).to_track_quat("-Z", "Y").to_euler()
    scene.collection.objects.link(cam)
    scene.camera = cam


def dark_world(scene) -> None:
    """A world that gives no light: the lamps light the scene alone."""
    world = bpy.data.worlds.new("Dark")
    world.use_nodes = True
    world.node_tree.nodes["Background"].inputs["Strength"].default_value = 0.0
    world.color = (0.0, 0.0, 0.0)
    scene.world = world


def build(scene) -> None:
    """Fills an empty scene with the small office."""
    room(scene)
    table_material = material("Table", ALBEDO["Table"])
    for name, centre in TABLES.items():
        table(scene, name, centre, table_material)
    camera(scene)
    dark_world(scene)
    scene.lightopt.target_units = "ILLUMINANCE"
    scene.lightopt.target_strength = TARGET_LUX
    scene.lightopt_solver.insert_threshold = INSERT_THRESHOLD


def export_glb(context, path: Path) -> tuple[int, int]:
    """The scene as the solver sees it, written as glTF (z-up turned to y-up)."""
    from lightopt.blender import session, solve

    gathered = solve.gather_scene(context)
    handle = session.library().context()
    scene = handle.scene(gathered.arrays)
    scene.write_gltf(path, options=handle.options({"up": "z"}))
    return gathered.arrays.vertex_count, gathered.arrays.triangle_count


def main(argv: list[str]) -> None:
    parser = argparse.ArgumentParser(prog="small_office.py", description=__doc__.split("\n")[0])
    parser.add_argument("--blend", type=Path, help="save the scene as this .blend")
    parser.add_argument("--glb", type=Path, help="export it for the CLI as this .glb")
    args = parser.parse_args(argv)
    bpy.ops.wm.read_homefile(use_empty=True)
    addon_utils.enable("lightopt", default_set=True, handle_error=None)
    scene = bpy.context.scene
    build(scene)
    if args.blend:
        args.blend.parent.mkdir(parents=True, exist_ok=True)
        bpy.ops.wm.save_as_mainfile(filepath=str(args.blend.resolve()))
        print(f"small_office: saved {args.blend}")
    if args.glb:
        args.glb.parent.mkdir(parents=True, exist_ok=True)
        vertices, triangles = export_glb(bpy.context, args.glb.resolve())
        print(f"small_office: wrote {args.glb} ({vertices} vertices, {triangles} triangles, "
              f"{args.glb.stat().st_size} bytes)")


if __name__ == "__main__":
    main(sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else [])
