"""The large office with several floors (thesis 3.5, Fig. 3.8), built in
headless Blender: a stack of open-plan floors with desks, the light target
(500 lx on each desk top) painted as a colour attribute. Saves the .blend and
writes the glTF that `lightopt optimize` reads with liblightopt's own writer,
through the add-on's ctypes bridge (lo_scene_create, lo_scene_write_gltf):
target = COLOR_0 linear RGB with alpha = weight, albedo = _ALBEDO.

  blender -b --factory-startup --python-exit-code 1 \
      --python blender_scenes/multi_floor_office.py -- \
      --gltf OUT.glb [--blend OUT.blend] [--floors 3] [--cell 0.25]

--cell is the edge length (m) of the grid every face is cut into: the
target's resolution.

Blender is z-up; the file is written y-up (glTF's convention)."""
import argparse
import math
import sys
from pathlib import Path

import bpy
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "addon"))
from lightopt.core import native, packing  # noqa: E402

LUX_PER_WATT = 683.0
DESK_ALBEDO = 0.7
TARGET_LUX = 500.0
# Desk-top radiance for 500 lx: L = rho E / pi with E in W/m^2.
DESK_TARGET = DESK_ALBEDO * TARGET_LUX / LUX_PER_WATT / math.pi

ALBEDO = {"floor": 0.3, "ceiling": 0.8, "wall": 0.6, "desk": DESK_ALBEDO}


def parse_args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    parser = argparse.ArgumentParser(prog="multi_floor_office.py")
    parser.add_argument("--gltf", required=True)
    parser.add_argument("--blend")
    parser.add_argument("--floors", type=int, default=3)
    parser.add_argument("--cell", type=float, default=0.25)
    return parser.parse_args(argv)


class Builder:
    """Axis-aligned rectangles, each cut into a grid of about cell x cell and
    kept as its own vertices so that every vertex has its face's normal."""

    def __init__(self, cell):
        self.cell = cell
        self.patches = {}  # material -> list of (verts, faces, target or None)

    def rect(self, material, origin, u, v, target=None):
        origin, u, v = (np.asarray(a, float) for a in (origin, u, v))
        nu = max(1, math.ceil(np.linalg.norm(u) / self.cell))
        nv = max(1, math.ceil(np.linalg.norm(v) / self.cell))
        i, j = np.meshgrid(np.arange(nu + 1) / nu, np.arange(nv + 1) / nv, indexing="ij")
        verts = origin + i[..., None] * u + j[..., None] * v
        index = lambda a, b: a * (nv + 1) + b
        faces = [(index(a, b), index(a + 1, b), index(a + 1, b + 1), index(a, b + 1))
                 for a in range(nu) for b in range(nv)]
        self.patches.setdefault(material, []).append((verts.reshape(-1, 3), faces, target))

    def box_room(self, x0, y0, z0, sx, sy, sz):
        """Floor, ceiling and four walls of a room, facing inwards."""
        self.rect("floor", (x0, y0, z0), (sx, 0, 0), (0, sy, 0))
        self.rect("ceiling", (x0, y0, z0 + sz), (0, sy, 0), (sx, 0, 0))
        self.rect("wall", (x0, y0, z0), (0, 0, sz), (sx, 0, 0))
        self.rect("wall", (x0, y0 + sy, z0), (sx, 0, 0), (0, 0, sz))
        self.rect("wall", (x0, y0, z0), (0, sy, 0), (0, 0, sz))
        self.rect("wall", (x0 + sx, y0, z0), (0, 0, sz), (0, sy, 0))

    def desk(self, cx, cy, z0, sx, sy, height=0.75):
        """A solid desk block; its top holds the target."""
        x0, y0, top = cx - sx / 2, cy - sy / 2, z0 + height
        self.rect("desk", (x0, y0, top), (sx, 0, 0), (0, sy, 0), target=DESK_TARGET)
        self.rect("desk", (x0, y0, z0), (sx, 0, 0), (0, 0, height))
        self.rect("desk", (x0, y0 + sy, z0), (0, 0, height), (sx, 0, 0))
        self.rect("desk", (x0, y0, z0), (0, 0, height), (0, sy, 0))
        self.rect("desk", (x0 + sx, y0, z0), (0, sy, 0), (0, 0, height))


# Desk layouts per floor (centres in metres, desk size): each floor differs,
# so that the lights of one floor cannot simply be copied to the next.
FLOOR_LAYOUTS = [
    [((x, y), (1.6, 0.8)) for x in (3.0, 8.0, 13.0) for y in (2.5, 7.5)],
    [((x, y), (1.6, 0.8)) for x in (4.0, 12.0) for y in (2.5, 5.0, 7.5)],
    [((8.0, 5.0), (4.0, 1.4)), ((2.5, 2.0), (1.6, 0.8)), ((13.5, 8.0), (1.6, 0.8))],
]
FLOOR_SIZE = (16.0, 10.0)
STOREY, ROOM_HEIGHT = 3.5, 3.0


def build(args):
    b = Builder(args.cell)
    for floor in range(args.floors):
        z0 = floor * STOREY
        b.box_room(0, 0, z0, *FLOOR_SIZE, ROOM_HEIGHT)
        for (cx, cy), (sx, sy) in FLOOR_LAYOUTS[floor % len(FLOOR_LAYOUTS)]:
            b.desk(cx, cy, z0, sx, sy)
    return b


def make_objects(builder):
    """One Blender object per material, with a 'target' colour attribute
    (point domain, linear) whose alpha is the weight."""
    bpy.ops.wm.read_homefile(use_empty=True)
    objects = []
    for name, patches in builder.patches.items():
        verts, faces, colours, offset = [], [], [], 0
        for v, f, target in patches:
            verts.append(v)
            faces += [tuple(i + offset for i in face) for face in f]
            colour = (target, target, target, 1.0) if target is not None else (0.0, 0.0, 0.0, 0.0)
            colours.append(np.tile(colour, (len(v), 1)))
            offset += len(v)
        mesh = bpy.data.meshes.new(name)
        mesh.from_pydata(np.concatenate(verts).tolist(), [], faces)
        mesh.update()
        attribute = mesh.color_attributes.new("target", "FLOAT_COLOR", "POINT")
        attribute.data.foreach_set("color", np.concatenate(colours).astype(np.float32).ravel())
        material = bpy.data.materials.new(name)
        material.use_nodes = True
        rho = ALBEDO[name]
        material.node_tree.nodes["Principled BSDF"].inputs["Base Color"].default_value = (rho, rho, rho, 1)
        material.diffuse_color = (rho, rho, rho, 1)
        mesh.materials.append(material)
        obj = bpy.data.objects.new(name, mesh)
        bpy.context.scene.collection.objects.link(obj)
        objects.append(obj)
    return objects


def gather(objects):
    """The evaluated meshes in world space as flat arrays."""
    depsgraph = bpy.context.evaluated_depsgraph_get()
    parts = {k: [] for k in ("positions", "normals", "albedo", "target", "weight", "triangles")}
    offset = 0
    for obj in objects:
        evaluated = obj.evaluated_get(depsgraph)
        mesh = evaluated.to_mesh()
        n = len(mesh.vertices)
        co = np.zeros(3 * n, np.float32)
        normal = np.zeros(3 * n, np.float32)
        mesh.vertices.foreach_get("co", co)
        mesh.vertices.foreach_get("normal", normal)
        matrix = np.array(evaluated.matrix_world)
        co = co.reshape(-1, 3) @ matrix[:3, :3].T + matrix[:3, 3]
        normal = normal.reshape(-1, 3) @ np.linalg.inv(matrix[:3, :3])
        colour = np.zeros(4 * n, np.float32)
        mesh.color_attributes["target"].data.foreach_get("color", colour)
        colour = colour.reshape(-1, 4)
        mesh.calc_loop_triangles()
        tris = np.zeros(3 * len(mesh.loop_triangles), np.int64)
        mesh.loop_triangles.foreach_get("vertices", tris)
        rho = mesh.materials[0].diffuse_color[:3]
        parts["positions"].append(co)
        parts["normals"].append(normal)
        parts["albedo"].append(np.tile(rho, (n, 1)))
        parts["target"].append(colour[:, :3])
        parts["weight"].append(colour[:, 3])
        parts["triangles"].append(tris.reshape(-1, 3) + offset)
        offset += n
        evaluated.to_mesh_clear()
    return {k: np.concatenate(v) for k, v in parts.items()}


def main():
    args = parse_args()
    objects = make_objects(build(args))
    if args.blend:
        bpy.ops.wm.save_as_mainfile(filepath=str(Path(args.blend).resolve()))
    arrays = gather(objects)
    context = native.load().context()
    scene = context.scene(packing.scene_arrays(**arrays))
    scene.write_gltf(Path(args.gltf).resolve(), options=context.options({"up": "z"}))
    weighted = int(np.count_nonzero(arrays["weight"]))
    print(f"multi_floor_office: {args.floors} floors, {len(arrays['positions'])} vertices "
          f"({weighted} with a target of {DESK_TARGET:.4f} W/(m^2 sr)), "
          f"{len(arrays['triangles'])} triangles -> {args.gltf}")


if __name__ == "__main__":  # compare_cycles.py imports the layout
    main()
