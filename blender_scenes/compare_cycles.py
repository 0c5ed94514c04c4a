"""lightopt's radiance against Cycles' (issue 6): the same meshes and point
lamps, baked per vertex by Cycles in headless Blender and evaluated by
liblightopt through the add-on's bridge.

What Cycles 3.4 writes (checked on a plane 1 m under a 4 pi^2 W lamp, see
tests/addon/blender/test_cycles.py): a DIFFUSE bake with pass_filter
{DIRECT, COLOR} to a FLOAT_COLOR attribute on the POINT domain holds the
outgoing radiance of the diffuse reflection of direct light, in W/(m^2 sr),
scene-linear, no view transform (the same under Filmic): albedo * E / pi.
{DIRECT} alone is that divided by the albedo; {DIRECT, INDIRECT, COLOR} adds
the light that arrives after bounces. Each vertex is shaded at the vertex
itself (the first triangle around it gives the barycentrics and the normal).

Both renderers see the same normals because every flat face of these scenes
is its own grid with its own vertices (small_office.MeshBuilder): the
vertices are split at every hard edge, so a vertex normal (what lightopt
reads) equals the face normal (what Cycles shades flat faces with).

Materials are Diffuse BSDFs of roughness 0 (Lambert), the reflection lightopt
models; world black; lamps of radius 0 (hard shadows, as lightopt's point
lights).

The error of a scene is the area-weighted mean relative error
    sum_v A_v sum_k |L_vk - C_vk| / sum_v A_v sum_k C_vk
with L lightopt's radiance, C Cycles', A_v the vertex area (a third of the
triangles around v) and k the RGB channels: vertices in shadow count by what
they miss, not by dividing by nearly zero. Cycles' noise is measured the same
way between two bakes with different seeds.

What the comparison found: no constant factor (units, pi, 4 pi, colour
management and vertex areas agree: 1.000 under the 4 pi^2 W lamp); vertices
on a room's concave edges that lightopt left dark (a shadow ray starting on
the adjacent face hit it at t = 0; fixed on branch indirect, where the ray
tracer ignores a back-face hit next to the origin, and pinned by
tests/native/test_direct_radiance.cpp); a Principled BSDF is not
Lambertian in Cycles (so these scenes and the small office use Diffuse
BSDFs); lightopt's indirect light is a little low on coarse meshes (vertex
to vertex transport), less so with finer cells.

    blender -b --factory-startup --python-exit-code 1 \\
        --python blender_scenes/compare_cycles.py -- [--samples N] [--results docs/RESULTS.md]
        [--types spot area_rectangle area_disk ies_point] [--scenes]

writes the figures to the file between the markers <!-- cycles:begin -->
and <!-- cycles:end -->; with --types, the light types' (issue 14) between
<!-- cycles_types:begin --> and <!-- cycles_types:end --> (`--scenes` with no
name leaves the point-light section as it is).

Cycles' conventions for the light types (Cycles 3.4, checked with bakes as
above): a spot is a point light cut by its cone; an area lamp's energy is
its whole emission, one-sided; an IES Texture node's value is the profile's
candela times 4 pi / 177.83 (Cycles' ies.cpp: D65's luminous efficacy), so a
lamp of P W with a profile of c candela gives P c / 177.83 W/sr, and the
profile's vertical angle 0 is local -Z, its horizontal angle 0 local -Y, 90
local -X (h = atan2(x, y) + pi of the local direction).
"""
from __future__ import annotations

import argparse
import math
import os
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import bpy
import numpy as np

REPO = Path(__file__).resolve().parent.parent
for folder in ("addon", "blender_scenes"):
    if str(REPO / folder) not in sys.path:
        sys.path.insert(0, str(REPO / folder))

import addon_utils  # noqa: E402
import multi_floor_office  # noqa: E402
import small_office  # noqa: E402
from mathutils import Vector  # noqa: E402
from small_office import MeshBuilder, material  # noqa: E402

from lightopt.blender import gather, lamps, session  # noqa: E402
from lightopt.core.settings import fixed_values  # noqa: E402

BAKE_ATTRIBUTE = "cycles_bake"
DIRECT = frozenset({"DIRECT", "COLOR"})
ALL_LIGHT = frozenset({"DIRECT", "INDIRECT", "COLOR"})
MARK_BEGIN, MARK_END = "<!-- cycles:begin -->", "<!-- cycles:end -->"
TYPES_BEGIN, TYPES_END = "<!-- cycles_types:begin -->", "<!-- cycles_types:end -->"
# A vertex counts in the per-vertex relative errors where Cycles gives it more
# than this fraction of the scene's mean radiance (the rest is in shadow or
# outside a cone, where a relative error divides by nearly nothing).
LIT_FRACTION = 0.05
# Grid cells of the box and the partition room, and of what stands in them (m).
ROOM_CELL, OBJECT_CELL = 0.25, 0.1


# ---- scenes ----------------------------------------------------------------------

def add_mesh(scene, name: str, builder: MeshBuilder, materials) -> None:
    obj = bpy.data.objects.new(name, builder.mesh(name))
    for mat in materials:
        obj.data.materials.append(mat)
    scene.collection.objects.link(obj)


def add_lamp(scene, name: str, location, watts: float, colour=(1.0, 1.0, 1.0), kind="POINT",
             aim=None, ies: Path | None = None, **settings) -> None:
    """A lamp of the given Blender type; aim: a point its -Z axis turns to;
    ies: an IES profile its Emission strength takes (the add-on's node);
    settings: the lamp's own (spot_size, shape, size ...)."""
    data = bpy.data.lights.new(name, kind)
    data.energy = watts
    data.color = colour
    data.shadow_soft_size = 0.0  # a point: hard shadows, as lightopt models it
    for key, value in settings.items():
        setattr(data, key, value)
    if ies is not None:
        lamps.set_ies(data, ies.read_text())
    obj = bpy.data.objects.new(name, data)
    obj.location = location
    if aim is not None:
        direction = Vector(aim) - Vector(location)
        obj.rotation_mode = "QUATERNION"
        obj.rotation_quaternion = direction.to_track_quat("-Z", "Y")
    scene.collection.objects.link(obj)


def inward_room(builder: MeshBuilder, size, cell: float, floor: int, ceiling: int,
                walls) -> None:
    """The six faces of a box of the given size (floor centred on the
    origin), facing in; walls: the material of the faces at -y, +y, -x, +x."""
    x, y, z = size
    builder.add((-x / 2, -y / 2, 0), (x, 0, 0), (0, y, 0), cell, floor)
    builder.add((-x / 2, -y / 2, z), (0, y, 0), (x, 0, 0), cell, ceiling)
    builder.add((-x / 2, -y / 2, 0), (0, 0, z), (x, 0, 0), cell, walls[0])
    builder.add((-x / 2, y / 2, 0), (x, 0, 0), (0, 0, z), cell, walls[1])
    builder.add((-x / 2, -y / 2, 0), (0, y, 0), (0, 0, z), cell, walls[2])
    builder.add((x / 2, -y / 2, 0), (0, 0, z), (0, y, 0), cell, walls[3])


def outward_box(builder: MeshBuilder, lo, hi, cell: float, material_index: int) -> None:
    """A box facing out, every face a grid of about cell."""
    (x0, y0, z0), (x1, y1, z1) = lo, hi
    dx, dy, dz = (x1 - x0, 0, 0), (0, y1 - y0, 0), (0, 0, z1 - z0)
    for origin, u, v in (((x0, y0, z1), dx, dy), ((x0, y0, z0), dy, dx),
                         ((x0, y0, z0), dx, dz), ((x0, y1, z0), dz, dx),
                         ((x0, y0, z0), dz, dy), ((x1, y0, z0), dy, dz)):
        builder.add(origin, u, v, cell, material_index)


def box_room(scene) -> None:
    """A closed 4 x 4 x 3 m box with a red and a green wall and a block inside
    (its footprint off the floor's grid lines, so no floor vertex lies on a
    shadow's edge)."""
    room = MeshBuilder()
    inward_room(room, (4.0, 4.0, 3.0), ROOM_CELL, floor=0, ceiling=1, walls=(2, 2, 3, 4))
    add_mesh(scene, "Box", room, [material("Floor", 0.5), material("Ceiling", 0.8),
                                  material("White", 0.75), material("Red", (0.8, 0.15, 0.1)),
                                  material("Green", (0.15, 0.7, 0.2))])
    block = MeshBuilder()
    outward_box(block, (-0.43, -0.61, 0.0), (0.57, 0.19, 1.2), OBJECT_CELL, 0)
    add_mesh(scene, "Block", block, [material("Block", (0.7, 0.6, 0.3))])


def build_box(scene) -> None:
    """The box with three point lamps of different colours."""
    box_room(scene)
    add_lamp(scene, "Lamp.White", (-1.0, -0.8, 2.4), 150.0)
    add_lamp(scene, "Lamp.Warm", (1.2, 0.9, 2.2), 100.0, (1.0, 0.8, 0.6))
    add_lamp(scene, "Lamp.Blue", (0.3, -1.4, 1.3), 60.0, (0.6, 0.7, 1.0))


def build_office(scene) -> None:
    """The small office of blender_scenes/small_office.py, a lamp over each
    table and one by the window wall."""
    small_office.build(scene)
    for name, (x, y) in small_office.TABLES.items():
        add_lamp(scene, f"Lamp.{name}", (x, y, 2.4), 120.0)
    add_lamp(scene, "Lamp.Wall", (0.2, 1.6, 2.0), 60.0, (1.0, 0.9, 0.8))


def build_partition(scene) -> None:
    """A 6 x 4 x 2.6 m room split by a full-height partition with an opening
    at one end: the lamps on one side leave most of the other in shadow."""
    room = MeshBuilder()
    inward_room(room, (6.0, 4.0, 2.6), ROOM_CELL, floor=0, ceiling=1, walls=(2, 2, 2, 2))
    add_mesh(scene, "Room", room, [material("Floor", 0.4), material("Ceiling", 0.8),
                                   material("Wall", 0.7)])
    partition = MeshBuilder()
    outward_box(partition, (0.44, -2.0, 0.0), (0.56, 0.8, 2.6), OBJECT_CELL, 0)
    add_mesh(scene, "Partition", partition, [material("Partition", (0.6, 0.65, 0.7))])
    add_lamp(scene, "Lamp.Left", (-1.5, -0.5, 2.3), 200.0)
    add_lamp(scene, "Lamp.Corner", (-2.4, 1.4, 1.6), 100.0, (1.0, 0.85, 0.7))
    add_lamp(scene, "Lamp.Right", (2.2, 1.5, 2.2), 50.0, (0.7, 0.8, 1.0))


# The furnished L-shaped room (issue 16): 6 x 5 m less a 3 x 2.5 m corner, 2.7 m
# high, a pillar and a table on four legs; one lamp 0.1 m under the ceiling,
# whose hot spot the gather into the rest of the room must integrate.
L_ROOM_HEIGHT = 2.7
# How far under the furnished room's ceiling its ceiling lamp hangs (m): the
# nearer, the sharper the hot spot it puts on the ceiling.
CEILING_LAMP_DROP = 0.1


def l_shaped_room(builder: MeshBuilder, cell: float, floor: int, ceiling: int, wall: int) -> None:
    """Inward faces of the L: x in [-3, 3], y in [-2.5, 0], and x in [-3, 0], y
    in [0, 2.5]; floor and ceiling as two rectangles each."""
    z = L_ROOM_HEIGHT
    for x0, y0, sx, sy in ((-3.0, -2.5, 6.0, 2.5), (-3.0, 0.0, 3.0, 2.5)):
        builder.add((x0, y0, 0), (sx, 0, 0), (0, sy, 0), cell, floor)
        builder.add((x0, y0, z), (0, sy, 0), (sx, 0, 0), cell, ceiling)
    up = (0, 0, z)
    builder.add((-3.0, -2.5, 0), up, (6.0, 0, 0), cell, wall)  # y = -2.5, facing +y
    builder.add((-3.0, 2.5, 0), (3.0, 0, 0), up, cell, wall)  # y = 2.5, facing -y
    builder.add((-3.0, -2.5, 0), (0, 5.0, 0), up, cell, wall)  # x = -3, facing +x
    builder.add((3.0, -2.5, 0), up, (0, 2.5, 0), cell, wall)  # x = 3, facing -x
    builder.add((0.0, 0.0, 0), (3.0, 0, 0), up, cell, wall)  # the notch, y = 0, facing -y
    builder.add((0.0, 0.0, 0), up, (0, 2.5, 0), cell, wall)  # the notch, x = 0, facing -x


def build_furnished(scene) -> None:
    """The L-shaped room with a pillar, a table (top 1.4 x 0.8 m at 0.75 m,
    0.05 m legs) and three lamps, one CEILING_LAMP_DROP under the ceiling."""
    room = MeshBuilder()
    l_shaped_room(room, ROOM_CELL, floor=0, ceiling=1, wall=2)
    add_mesh(scene, "LRoom", room, [material("Floor", (0.45, 0.4, 0.35)), material("Ceiling", 0.8),
                                    material("Wall", 0.7)])
    pillar = MeshBuilder()
    outward_box(pillar, (1.13, -1.37, 0.0), (1.43, -1.07, L_ROOM_HEIGHT), OBJECT_CELL, 0)
    add_mesh(scene, "Pillar", pillar, [material("Pillar", (0.6, 0.6, 0.65))])
    table = MeshBuilder()
    top, thickness, leg = 0.75, 0.04, 0.05
    (x0, y0), (x1, y1) = (-2.23, -1.67), (-0.83, -0.87)
    outward_box(table, (x0, y0, top - thickness), (x1, y1, top), OBJECT_CELL, 0)
    for lx, ly in ((x0 + 0.05, y0 + 0.05), (x1 - 0.1, y0 + 0.05), (x0 + 0.05, y1 - 0.1),
                   (x1 - 0.1, y1 - 0.1)):
        outward_box(table, (lx, ly, 0.0), (lx + leg, ly + leg, top - thickness), OBJECT_CELL, 0)
    add_mesh(scene, "Table", table, [material("Table", (0.6, 0.45, 0.3))])
    add_lamp(scene, "Lamp.Ceiling", (-1.6, 1.3, L_ROOM_HEIGHT - CEILING_LAMP_DROP), 60.0)
    add_lamp(scene, "Lamp.Table", (-1.2, -1.0, 2.2), 120.0, (1.0, 0.85, 0.7))
    add_lamp(scene, "Lamp.Far", (2.1, -1.6, 2.0), 80.0, (0.8, 0.85, 1.0))


def build_office_floor(scene) -> None:
    """One floor of blender_scenes/multi_floor_office.py (16 x 10 x 3 m, its
    first desk layout, its albedos and 0.25 m cells) with a lamp over each
    desk, CEILING_LAMP_DROP under the ceiling, where its optimised lights
    hang when they want height. Its floors are closed rooms, so one floor
    holds what the office's indirect light does near its ceilings."""
    (sx, sy), height = multi_floor_office.FLOOR_SIZE, multi_floor_office.ROOM_HEIGHT
    albedo = multi_floor_office.ALBEDO
    room = MeshBuilder()
    inward_room(room, (sx, sy, height), ROOM_CELL, floor=0, ceiling=1, walls=(2, 2, 2, 2))
    add_mesh(scene, "Floor", room, [material("Floor", albedo["floor"]), material("Ceiling", albedo["ceiling"]),
                                    material("Wall", albedo["wall"])])
    desks = MeshBuilder()
    for (cx, cy), (dx, dy) in multi_floor_office.FLOOR_LAYOUTS[0]:
        x, y = cx - sx / 2, cy - sy / 2
        outward_box(desks, (x - dx / 2, y - dy / 2, 0.0), (x + dx / 2, y + dy / 2, 0.75), ROOM_CELL, 0)
        add_lamp(scene, f"Lamp.{cx:g}_{cy:g}", (x, y, height - CEILING_LAMP_DROP), 60.0)
    add_mesh(scene, "Desks", desks, [material("Desk", albedo["desk"])])


SCENES = {"box": build_box, "small_office": build_office, "partition": build_partition,
          "furnished": build_furnished}
# Scenes compared for their indirect light only (--indirect).
INDIRECT_ONLY_SCENES = {"office_floor": build_office_floor}
# The scenes whose lamps hang CEILING_LAMP_DROP under the ceiling.
CEILING_LAMP_SCENES = ("furnished", "office_floor")

# The light types (issue 14), one lamp each in the box, turned so that the
# block shadows part of its light and its direction matters.
IES_PROFILE = REPO / "scenes" / "ies" / "asymmetric_downlight.ies"


def build_spot(scene) -> None:
    box_room(scene)
    add_lamp(scene, "Spot", (-0.9, -1.1, 2.7), 500.0, (1.0, 0.9, 0.8), "SPOT", aim=(0.4, 0.3, 0.0),
             spot_size=math.radians(75.0), spot_blend=0.35)


def build_area_rectangle(scene) -> None:
    box_room(scene)
    add_lamp(scene, "Rectangle", (0.7, 0.6, 2.85), 300.0, kind="AREA", aim=(0.4, 0.1, 0.0),
             shape="RECTANGLE", size=1.2, size_y=0.5)


def build_area_disk(scene) -> None:
    box_room(scene)
    add_lamp(scene, "Disk", (-1.2, 1.1, 2.4), 250.0, (0.8, 0.9, 1.0), "AREA",
             aim=(0.6, -0.5, 0.3), shape="DISK", size=0.8)


def build_ies_point(scene) -> None:
    box_room(scene)
    add_lamp(scene, "IES", (0.8, -0.9, 2.5), 4.0, kind="POINT", aim=(0.2, -0.4, 0.0),
             ies=IES_PROFILE)


TYPED_SCENES = {"spot": build_spot, "area_rectangle": build_area_rectangle,
                "area_disk": build_area_disk, "ies_point": build_ies_point}


def load_scene(name: str):
    """An empty file with the add-on enabled, filled with the named scene."""
    bpy.ops.wm.read_homefile(use_empty=True)
    if not addon_utils.check("lightopt")[1]:
        addon_utils.enable("lightopt", default_set=True, handle_error=None)
    scene = bpy.context.scene
    {**SCENES, **INDIRECT_ONLY_SCENES, **TYPED_SCENES}[name](scene)
    small_office.dark_world(scene)  # the office sets its own; the others get this one
    bpy.context.view_layer.update()
    return scene


# ---- Cycles ----------------------------------------------------------------------

@dataclass
class Bake:
    radiance: np.ndarray  # (n, 3) in the order of gather_scene's vertices
    seconds: float


def configure_cycles(scene, samples: int, seed: int, bounces: int) -> None:
    """Path tracing with nothing that biases it: no light threshold, no
    clamping, no adaptive sampling, no caustic filter; bounces: diffuse
    bounces (0: direct light only)."""
    scene.render.engine = "CYCLES"
    cycles = scene.cycles
    cycles.device = "CPU"
    cycles.samples = samples
    cycles.seed = seed
    cycles.use_animated_seed = False
    cycles.use_adaptive_sampling = False
    cycles.use_denoising = False
    cycles.light_sampling_threshold = 0.0
    cycles.sample_clamp_direct = 0.0
    cycles.sample_clamp_indirect = 0.0
    cycles.blur_glossy = 0.0
    cycles.max_bounces = bounces
    cycles.diffuse_bounces = bounces
    cycles.glossy_bounces = cycles.transmission_bounces = cycles.volume_bounces = 0
    cycles.transparent_max_bounces = 0


def bake_meshes(scene, sources, passes, samples: int, seed: int, bounces: int) -> Bake:
    """Cycles' DIFFUSE bake of every mesh of sources (gather.MeshSource) to a
    FLOAT_COLOR attribute on its vertices, read back in the same order."""
    configure_cycles(scene, samples, seed, bounces)
    scene.render.bake.target = "VERTEX_COLORS"
    objects = [bpy.data.objects[s.name] for s in sources]
    bpy.ops.object.select_all(action="DESELECT")
    for obj in objects:
        mesh = obj.data
        attribute = mesh.color_attributes.get(BAKE_ATTRIBUTE) or mesh.color_attributes.new(
            BAKE_ATTRIBUTE, "FLOAT_COLOR", "POINT")
        mesh.attributes.active_color = attribute
        obj.select_set(True)
    bpy.context.view_layer.objects.active = objects[0]
    start = time.perf_counter()
    result = bpy.ops.object.bake(type="DIFFUSE", pass_filter=set(passes), target="VERTEX_COLORS")
    seconds = time.perf_counter() - start
    if result != {"FINISHED"}:
        raise RuntimeError(f"Cycles bake failed: {result}")
    parts = []
    for obj in objects:
        data = obj.data.color_attributes[BAKE_ATTRIBUTE].data
        rgba = np.empty(len(data) * 4, np.float32)
        data.foreach_get("color", rgba)
        parts.append(rgba.reshape(-1, 4)[:, :3])
    return Bake(np.concatenate(parts), seconds)


# ---- lightopt --------------------------------------------------------------------

def lightopt_radiance(arrays, scene, values: dict[str, str]) -> np.ndarray:
    """lo_scene_create + lo_scene_evaluate through the add-on's bridge, for
    the Blender scene's lamps (the add-on's conversion), with the given
    options over the defaults and the ones the add-on sets for this Blender
    (its IES interpolation)."""
    context = session.library().context()
    values = {**fixed_values(session.registry(), bpy.app.version), **values}
    with context.scene(arrays) as native_scene, context.options(values) as options:
        lights = lamps.lights_of(lamps.user_lamps(scene), 0, native_scene)
        return native_scene.evaluate(lights, options, radiance=True).radiance


def legacy_factor(scene, positions: np.ndarray) -> np.ndarray:
    """Cycles before 4.0 multiplies a spot lamp's light by the cosine of the
    angle to its axis as well (measured under a spot 1 m over a white plane:
    0.768 at 39.8 degrees, where 4.5 gives 1); lightopt models 4.0's spot.
    Per vertex (a column to multiply lightopt's radiance by): that cosine for
    a light-type scene's spot on 3.x, else 1. (Area lamps differ between
    3.x and 4.x by a constant, which the add-on's conversion takes:
    core/lamp_types.area_energy_factor.)"""
    spots = [o for o in lamps.user_lamps(scene) if o.data.type == "SPOT"]
    if bpy.app.version >= (4, 0, 0) or not spots:
        return np.ones((len(positions), 1))
    (spot,) = spots
    axis = np.array(spot.matrix_world.to_quaternion() @ Vector((0.0, 0.0, -1.0)))
    to_vertex = positions.astype(np.float64) - np.array(spot.matrix_world.translation)
    cosine = to_vertex @ axis / np.linalg.norm(to_vertex, axis=1)
    return np.clip(cosine, 0.0, 1.0)[:, None]


def direct_only_options() -> dict[str, str]:
    """Options that leave only direct light (none while the library models
    only direct light)."""
    names = {name for name, _, _ in session.library().options_registry()}
    return {"indirect": "off"} if "indirect" in names else {}


def has_indirect_light() -> bool:
    return bool(direct_only_options())


# ---- measures --------------------------------------------------------------------

def vertex_areas(positions: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """A third of the area of the triangles around each vertex."""
    corners = positions[triangles].astype(np.float64)
    area = 0.5 * np.linalg.norm(np.cross(corners[:, 1] - corners[:, 0],
                                         corners[:, 2] - corners[:, 0]), axis=1)
    return np.bincount(triangles.ravel(), weights=np.repeat(area / 3.0, 3),
                       minlength=len(positions))


def relative_error(value: np.ndarray, reference: np.ndarray, area: np.ndarray) -> float:
    """sum_v A_v sum_k |value - reference| / sum_v A_v sum_k reference."""
    difference = np.abs(value.astype(np.float64) - reference).sum(axis=1)
    return float(area @ difference / (area @ reference.astype(np.float64).sum(axis=1)))


def noise(first: np.ndarray, second: np.ndarray, measure, *args) -> float:
    """The error of one bake under measure, estimated from two with
    different seeds: E|X1 - X2| = sqrt(2) E|X - mean| for independent,
    normal errors."""
    return measure(first, 0.5 * (first + second), *args) * math.sqrt(2.0)


def planar_faces(arrays, sources) -> np.ndarray:
    """A label per vertex: which planar face of which object it lies on (same
    object, normal and plane)."""
    owner = np.repeat(np.arange(len(sources)), [s.count for s in sources])
    plane = (arrays.normals * arrays.positions).sum(axis=1)
    key = np.round(np.column_stack([owner, arrays.normals, plane]), 3)
    return np.unique(key, axis=0, return_inverse=True)[1].ravel()


def face_error(value: np.ndarray, reference: np.ndarray, area: np.ndarray,
               faces: np.ndarray) -> float:
    """The relative error of the light each planar face reflects in all:
    sum_f |sum_(v in f) A_v (value - reference)|_1 / sum_v A_v |reference|_1.
    Per-vertex noise averages out over a face's vertices; a bias (a factor,
    missing bounces, light leaking) does not."""
    weighted = area[:, None] * (value.astype(np.float64) - reference)
    per_face = np.stack([np.bincount(faces, weights=weighted[:, k]) for k in range(3)], axis=1)
    return float(np.abs(per_face).sum() / (area @ reference.astype(np.float64).sum(axis=1)))


@dataclass
class Comparison:
    scene: str
    vertices: int
    samples: int
    bake_seconds: float  # of one bake
    radiance: np.ndarray  # lightopt's
    reference: np.ndarray  # the mean of the two bakes
    area: np.ndarray
    faces: np.ndarray
    noise: float  # per-vertex error of one bake
    face_noise: float  # face error of one bake
    first_bake: np.ndarray  # the bake of seed 1 (for per-vertex noise)

    def error(self, scale: float = 1.0) -> float:
        """lightopt's per-vertex error (its radiance times scale)."""
        return relative_error(scale * self.radiance, self.reference, self.area)

    def face_error(self, scale: float = 1.0) -> float:
        return face_error(scale * self.radiance, self.reference, self.area, self.faces)


def compare(name: str, passes, samples: int, bounces: int, options: dict[str, str],
            seeds=(1, 2)) -> Comparison:
    """Builds the scene, bakes it with two seeds and evaluates lightopt with
    the given options."""
    scene = load_scene(name)
    gathered = gather.gather_scene(bpy.context.evaluated_depsgraph_get(), 1.0, "RADIANCE")
    arrays = gathered.arrays
    first, second = (bake_meshes(scene, gathered.sources, passes, samples, seed, bounces)
                     for seed in seeds)
    area = vertex_areas(arrays.positions, arrays.triangles)
    faces = planar_faces(arrays, gathered.sources)
    return Comparison(
        name, arrays.vertex_count, samples, 0.5 * (first.seconds + second.seconds),
        lightopt_radiance(arrays, scene, options) * legacy_factor(scene, arrays.positions),
        0.5 * (first.radiance + second.radiance), area, faces,
        noise(first.radiance, second.radiance, relative_error, area),
        noise(first.radiance, second.radiance, face_error, area, faces), first.radiance)


# ---- results file ----------------------------------------------------------------

def _cells(row: Comparison | None) -> str:
    if row is None:
        return "| - | - | - | - | - |"
    return (f"| {row.samples} | {row.bake_seconds:.1f} | {100 * row.error():.2f}% "
            f"| {100 * row.noise:.2f}% | {100 * row.face_error():.2f}% |")


def results_section(rows, bounces: int) -> str:
    """rows: (label, vertices, direct Comparison or None, all-light one or None)."""
    lines = [
        MARK_BEGIN, "## lightopt against Cycles (issue 6)", "",
        f"Written by `blender_scenes/compare_cycles.py` (Blender {bpy.app.version_string}, "
        f"Cycles on the CPU of a shared {os.cpu_count()}-core machine, load average "
        f"{os.getloadavg()[0]:.1f} at the end: bake times are upper bounds; fixed seeds 1 "
        "and 2). Per vertex, Cycles' DIFFUSE bake to a "
        "FLOAT_COLOR attribute (scene-linear radiance, W/(m^2 sr)) against lightopt's "
        "radiance for the same meshes and point lamps (radius 0), lightopt at its default "
        "settings (direct: `indirect off`). Direct: pass_filter DIRECT+COLOR, no bounces; "
        f"all light: DIRECT+INDIRECT+COLOR, {bounces} diffuse bounces. Box and partition "
        f"room: {ROOM_CELL} m cells, {OBJECT_CELL} m on the block and partition; a scene "
        "marked 'cells / 2' is the same with room cells halved (all light only: lightopt's "
        "indirect light is carried between vertices, so its error shrinks with the mesh).",
        "",
        "- error: area-weighted mean relative error sum_v A_v |L_v - C_v|_1 / "
        "sum_v A_v |C_v|_1 of lightopt (L) against the mean of the two bakes (C);",
        "- noise: the same error of one bake, estimated from the two "
        "(sqrt(2) times the error of one against their mean); the mean of two is "
        "noise / sqrt(2) off, which bounds what the error can show;",
        "- face error: the same with the sums taken per planar face first "
        "(sum_f |sum_(v in f) A_v (L_v - C_v)|_1 / sum_v A_v |C_v|_1): noise averages "
        "out, a bias does not.", "",
        "| scene | vertices | direct samples | bake s | error | noise | face error "
        "| all-light samples | bake s | error | noise | face error |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for label, vertices, direct, everything in rows:
        lines.append(f"| {label} | {vertices} {_cells(direct)}{_cells(everything)[1:]}")
    lines.append(MARK_END)
    return "\n".join(lines) + "\n"


def vertex_errors(value: np.ndarray, reference: np.ndarray, area: np.ndarray) -> np.ndarray:
    """|value - reference|_1 / |reference|_1 at each vertex the reference
    lights (more than LIT_FRACTION of its area-weighted mean)."""
    total = reference.astype(np.float64).sum(axis=1)
    lit = total > LIT_FRACTION * (area @ total) / area.sum()
    return np.abs(value[lit].astype(np.float64) - reference[lit]).sum(axis=1) / total[lit]


def error_statistics(errors: np.ndarray) -> tuple[float, float, float, float]:
    """Mean, RMS, 95th and 99th percentile of per-vertex relative errors."""
    return (float(errors.mean()), float(np.sqrt((errors ** 2).mean())),
            float(np.percentile(errors, 95)), float(np.percentile(errors, 99)))


def without_noise(ours: tuple, noise: tuple) -> tuple:
    """Each statistic with the reference's noise taken out in quadrature,
    sqrt(max(0, x^2 - n^2)): exact for the RMS of independent errors, an
    approximation (normal errors) for the mean and the percentiles."""
    return tuple(math.sqrt(max(0.0, a * a - b * b)) for a, b in zip(ours, noise))


def typed_row(row: Comparison) -> str:
    """A row of the per-type table (typed_section)."""
    ours = error_statistics(vertex_errors(row.radiance, row.reference, row.area))
    noise = error_statistics(math.sqrt(2.0) * vertex_errors(row.first_bake, row.reference,
                                                             row.area))
    cells = " | ".join(f"{100 * a:.2f}% ({100 * b:.2f}%)" for a, b in zip(ours, noise))
    return (f"| {row.scene} | {row.vertices} | {row.samples} | {row.bake_seconds:.1f} "
            f"| {100 * row.error():.2f}% | {100 * row.noise:.2f}% | {100 * row.face_error():.2f}% "
            f"| {cells} |")


def typed_section(rows: list[str]) -> str:
    lines = [
        TYPES_BEGIN, "## lightopt against Cycles per light type (issue 14)", "",
        f"Written by `blender_scenes/compare_cycles.py --types` (Blender "
        f"{bpy.app.version_string}, Cycles on the CPU of a shared {os.cpu_count()}-core "
        f"machine, load average {os.getloadavg()[0]:.1f} at the end; seeds 1 and 2). The "
        "box of the section above (0.25 m cells, the block 0.1 m) with one lamp each, turned "
        "so that the block shadows part of its light: a spot (75 degrees, blend 0.35), a "
        "1.2 x 0.5 m rectangle and a 0.8 m disk area lamp, and a point lamp with the IES "
        "profile `scenes/ies/asymmetric_downlight.ies` (tilted, so that its turn matters), "
        "all of radius 0 where they have one. Direct light (DIRECT+COLOR against lightopt "
        "with `indirect off`), lightopt at its default settings otherwise, the lamps read "
        "by the add-on (`core/lamp_types.py`: on 4.x an area lamp's energy is 4 / pi "
        "solver watts, as Cycles 4.0 gives it 4 / pi of 3.x's light). lightopt's spot is "
        "Cycles 4.0's (the point light's intensity inside the cone, times the blend's "
        "smoothstep); Cycles 3.x multiplies it by the cosine to the spot's axis as well, so "
        "on 3.x the spot row compares lightopt's radiance times that cosine "
        "(`legacy_factor`).", "",
        "- error, noise, face error: as above (area-weighted, over every vertex);",
        "- mean, RMS, p95, p99: of the per-vertex relative error |L_v - C_v|_1 / |C_v|_1 over "
        f"the vertices Cycles lights with more than {LIT_FRACTION:g} of the mean radiance; "
        "in brackets the same of one bake against the mean of two, times sqrt(2) (the "
        "noise of one bake: what the mean of two adds is that over sqrt(2)).", "",
        "| light | vertices | samples | bake s | error | noise | face error | mean (noise) "
        "| RMS (noise) | p95 (noise) | p99 (noise) |",
        "|---|---|---|---|---|---|---|---|---|---|---|"] + rows + [TYPES_END]
    return "\n".join(lines) + "\n"


# ---- indirect light alone (issue 16) ----------------------------------------------

INDIRECT_BEGIN, INDIRECT_END = "<!-- cycles_indirect:begin -->", "<!-- cycles_indirect:end -->"
# lightopt's indirect light at the defaults, with the settings of the
# defaults before issue 16 (128 gather samples, the direct light at the
# vertices as the bounces' source, 16 directions at concave edges as
# everywhere), without each of
# issue 16's changes in turn, with
# the bounce's directions raised everywhere (what the edge rows buy at the
# edges only), with gather points (radiance/transport.h) and on a refined
# mesh (target_samples.h: the transport on points 0.125 m apart), each
# named by its options.
DEFAULTS = "defaults (indirect.samples 512, indirect.source_average on, indirect.edge_samples 128)"
# The old defaults' settings (the covered corners of radiance/transport.h
# have no setting: they are in every model).
BEFORE = "the defaults' settings before issue 16 (indirect.samples 128, indirect.source_average off, " \
         "indirect.edge_samples 16)"
INDIRECT_MODELS = {DEFAULTS: {},
                   BEFORE: {"indirect.samples": "128", "indirect.source_average": "off",
                            "indirect.edge_samples": "16"},
                   "indirect.samples 128": {"indirect.samples": "128"},
                   "indirect.source_average off": {"indirect.source_average": "off"},
                   "indirect.edge_samples 16": {"indirect.edge_samples": "16"},
                   "indirect.bounce_samples 128": {"indirect.bounce_samples": "128"},
                   "indirect.gather_cuts 2, indirect.samples 1024":
                       {"indirect.gather_cuts": "2", "indirect.samples": "1024"},
                   "targets.spacing 0.125": {"targets.spacing": "0.125"}}


@dataclass
class IndirectComparison:
    scene: str
    vertices: int
    samples: int
    bake_seconds: float
    reference: np.ndarray  # Cycles' indirect light, the mean of two bakes
    noise: np.ndarray  # per vertex: sum_k (first bake - second) / 2, the mean's own noise
    lit: np.ndarray  # the vertices the relative errors count
    models: dict  # label -> lightopt's indirect light (all light less direct)
    owner: np.ndarray  # per vertex, its object's name
    normal_z: np.ndarray  # per vertex, the z of its normal

    def errors(self, label: str) -> np.ndarray:
        """Per-vertex relative error of the labelled model's indirect light."""
        return np.abs(signed_errors(self.models[label], self.reference, self.lit))

    def statistics(self, label: str) -> tuple[tuple, tuple, tuple]:
        """(ours, the reference's noise, ours without the noise): mean, RMS,
        p95, p99."""
        ours = error_statistics(self.errors(label))
        noise = error_statistics(np.abs(self.noise[self.lit]) / self.reference[self.lit].sum(axis=1))
        return ours, noise, without_noise(ours, noise)


def signed_errors(value: np.ndarray, reference: np.ndarray, lit: np.ndarray) -> np.ndarray:
    """sum_k (value - reference) / sum_k reference at the flagged vertices:
    the relative error of the light summed over the channels, signed, so that
    a reference's independent noise adds to its square exactly."""
    total = reference[lit].astype(np.float64).sum(axis=1)
    return (value[lit].astype(np.float64) - reference[lit]).sum(axis=1) / total


def cached_bake(cache: Path | None, key: str, bake) -> Bake:
    """bake(), or what an earlier run with the same key stored in cache (a
    folder; None: no cache): the bakes of a scene take minutes, the models
    compared against them seconds."""
    path = cache / f"{key}.npz" if cache else None
    if path and path.exists():
        kept = np.load(path)
        return Bake(kept["radiance"], float(kept["seconds"]))
    result = bake()
    if path:
        cache.mkdir(parents=True, exist_ok=True)
        np.savez(path, radiance=result.radiance, seconds=result.seconds)
    return result


def compare_indirect(name: str, samples: int, bounces: int, models=INDIRECT_MODELS,
                     seeds=(1, 2), cache: Path | None = None) -> IndirectComparison:
    """Cycles' indirect light alone against lightopt's (all light less direct
    light, for both) under each option set of models, at the vertices whose
    indirect light is above LIT_FRACTION of the area-weighted mean (in a
    closed room: nearly all). Cycles 3.4 bakes nothing with pass_filter
    INDIRECT+COLOR, so its indirect light is the mean of two all-light bakes
    less a direct-light bake (whose noise, 0.1% of the direct light, is small
    beside the indirect light's)."""
    scene = load_scene(name)
    gathered = gather.gather_scene(bpy.context.evaluated_depsgraph_get(), 1.0, "RADIANCE")
    arrays = gathered.arrays
    key = f"{name}_{CEILING_LAMP_DROP:g}_{samples}_{bounces}" if name in CEILING_LAMP_SCENES \
        else f"{name}_{samples}_{bounces}"
    first, second = (cached_bake(cache, f"{key}_all_{seed}",
                                 lambda seed=seed: bake_meshes(scene, gathered.sources, ALL_LIGHT, samples,
                                                               seed, bounces))
                     for seed in seeds)
    cycles_direct = cached_bake(cache, f"{key}_direct_{seeds[0]}",
                                lambda: bake_meshes(scene, gathered.sources, DIRECT, samples, seeds[0],
                                                    0)).radiance
    reference = 0.5 * (first.radiance + second.radiance).astype(np.float64) - cycles_direct
    area = vertex_areas(arrays.positions, arrays.triangles)
    total = reference.sum(axis=1)
    lit = total > LIT_FRACTION * (area @ total) / area.sum()
    direct = lightopt_radiance(arrays, scene, direct_only_options()).astype(np.float64)
    models = {label: lightopt_radiance(arrays, scene, values).astype(np.float64) - direct
              for label, values in models.items()}
    label = f"{name}, lamps {CEILING_LAMP_DROP:g} m under the ceiling" if name in CEILING_LAMP_SCENES else name
    return IndirectComparison(label, arrays.vertex_count, samples,
                              0.5 * (first.seconds + second.seconds), reference,
                              0.5 * (first.radiance - second.radiance).astype(np.float64).sum(axis=1), lit,
                              models,
                              np.repeat([s.name for s in gathered.sources],
                                        [s.count for s in gathered.sources]),
                              arrays.normals[:, 2].astype(np.float64))


def where_indirect_errs(row: IndirectComparison, label: str) -> list[str]:
    """Per object and facing (up, down, side): the lit vertices, their mean
    signed relative error and the 99th percentile of its size."""
    owner = row.owner[row.lit]
    normal_z = row.normal_z[row.lit]
    facing = np.where(normal_z > 0.5, "up", np.where(normal_z < -0.5, "down", "side"))
    signed = signed_errors(row.models[label], row.reference, row.lit)
    lines = []
    for key in sorted(set(zip(owner, facing))):
        mask = (owner == key[0]) & (facing == key[1])
        lines.append(f"{key[0]} {key[1]}: {mask.sum()} vertices, mean {100 * signed[mask].mean():+.2f}%, "
                     f"p99 |e| {100 * np.percentile(np.abs(signed[mask]), 99):.2f}%")
    return lines


def indirect_row(row: IndirectComparison, label: str) -> str:
    ours, noise, clean = row.statistics(label)
    cells = " | ".join(f"{100 * c:.2f}% ({100 * a:.2f}%; {100 * b:.2f}%)"
                       for c, a, b in zip(clean, ours, noise))
    return (f"| {row.scene} | {label} | {row.vertices} | {int(row.lit.sum())} | {row.samples} "
            f"| {row.bake_seconds:.1f} | {cells} |")


def indirect_section(rows: list[str], bounces: int) -> str:
    lines = [
        INDIRECT_BEGIN, "## lightopt's indirect light against Cycles (issue 16)", "",
        f"Written by `blender_scenes/compare_cycles.py --indirect` (Blender "
        f"{bpy.app.version_string}, Cycles on the CPU of a shared {os.cpu_count()}-core "
        f"machine, load average {os.getloadavg()[0]:.1f} at the end; seeds 1 and 2). Indirect "
        "light alone: the mean of two of Cycles' DIFFUSE bakes with pass_filter "
        f"DIRECT+INDIRECT+COLOR ({bounces} diffuse bounces) less one with DIRECT+COLOR, against "
        "lightopt's radiance less its direct light (`indirect off`), for each "
        "model in one run against the same bakes. Scenes: `furnished`, an L-shaped room (6 x 5 m "
        "less a 3 x 2.5 m corner, 2.7 m high, 0.25 m cells) with a pillar and a table on four "
        "legs (0.1 m cells) and three point lamps, one under the ceiling; `office_floor`, one "
        "floor of the multi-floor office (16 x 10 x 3 m, six desks, 0.25 m cells) with a lamp "
        "over each desk under the ceiling (the scene column says how far).", "",
        "- per-vertex relative error |sum_k (L_vk - C_vk)| / sum_k C_vk of the indirect light "
        "(RGB summed) over the "
        f"vertices whose indirect light is above {LIT_FRACTION:g} of the area-weighted mean "
        "(lit);",
        "- each cell: the statistic with Cycles' noise taken out in quadrature, "
        "sqrt(x^2 - n^2) (exact for the RMS, an approximation for the mean and percentiles); "
        "in brackets x, the error against the mean of the two bakes, and n, the mean's own "
        "noise (|sum_k (first bake - second) / 2| / sum_k C_vk per vertex: the mean of two "
        "bakes is that far off).", "",
        "| scene | lightopt | vertices | lit | samples | bake s | mean | RMS | p95 | p99 |",
        "|---|---|---|---|---|---|---|---|---|---|"] + rows + [INDIRECT_END]
    return "\n".join(lines) + "\n"


def indirect_rows_of_other_scenes(text: str, scenes) -> list[str]:
    """The rows of the indirect section in text whose scene is not among
    scenes: a run of some scenes keeps the others' rows."""
    if INDIRECT_BEGIN not in text or INDIRECT_END not in text:
        return []
    section = text.split(INDIRECT_BEGIN, 1)[1].split(INDIRECT_END, 1)[0]
    rows = [line for line in section.splitlines() if line.startswith("| ") and not line.startswith("| scene ")]
    return [row for row in rows if row[2:].split(" |")[0].split(",")[0] not in scenes]


def replace_section(text: str, section: str, begin: str = MARK_BEGIN,
                    end: str = MARK_END) -> str:
    """text with the section between the markers replaced (or appended), the
    rest kept."""
    if begin in text and end in text:
        head, rest = text.split(begin, 1)
        return head + section + rest.split(end, 1)[1].lstrip("\n")
    return text + ("\n" if text and not text.endswith("\n\n") else "") + section


def describe(row: Comparison) -> str:
    return (f"{row.scene}: {row.vertices} vertices, {row.samples} samples, bake "
            f"{row.bake_seconds:.1f} s, error {100 * row.error():.2f}%, noise "
            f"{100 * row.noise:.2f}%, face error {100 * row.face_error():.2f}%")


def main(argv: list[str]) -> None:
    global ROOM_CELL, CEILING_LAMP_DROP
    parser = argparse.ArgumentParser(prog="compare_cycles.py",
                                     description=__doc__.split("\n")[0])
    parser.add_argument("--samples", type=int, default=1024,
                        help="Cycles samples per vertex for direct light")
    parser.add_argument("--samples-all", type=int, default=1024,
                        help="Cycles samples per vertex with indirect light")
    parser.add_argument("--bounces", type=int, default=64,
                        help="Cycles' diffuse bounces with indirect light (lightopt's most)")
    parser.add_argument("--scenes", nargs="*", default=list(SCENES), choices=list(SCENES))
    parser.add_argument("--types", nargs="*", default=[], choices=list(TYPED_SCENES),
                        help="light-type scenes compared (direct light) into their own section")
    parser.add_argument("--samples-types", type=int, default=512,
                        help="Cycles samples per vertex for the light-type scenes")
    parser.add_argument("--refined", nargs="*", default=["partition"],
                        choices=["box", "partition"],
                        help="scenes compared again (all light) with room cells halved")
    parser.add_argument("--samples-refined", type=int, default=256,
                        help="Cycles samples per vertex for the refined scenes (their face "
                             "error converges sooner than the per-vertex one)")
    parser.add_argument("--indirect", nargs="*", default=[], choices=list(SCENES) + list(INDIRECT_ONLY_SCENES),
                        help="scenes whose indirect light alone is compared, old model and "
                             "default, into their own section")
    parser.add_argument("--samples-indirect", type=int, default=256,
                        help="Cycles samples per vertex for the indirect-light comparison")
    parser.add_argument("--ceiling-lamp-drops", type=float, nargs="+", default=[CEILING_LAMP_DROP],
                        help="the indirect light of the scenes with ceiling lamps (furnished, "
                             "office_floor) compared with the lamps this far under the ceiling (m), "
                             "one comparison each")
    parser.add_argument("--indirect-models", nargs="*", default=list(INDIRECT_MODELS),
                        choices=list(INDIRECT_MODELS),
                        help="lightopt's models compared in the indirect-light section")
    parser.add_argument("--bake-cache", type=Path,
                        help="keep the indirect-light comparison's Cycles bakes in this folder and "
                             "reuse them (same scene, lamp drop, samples and bounces)")
    parser.add_argument("--results", type=Path, help="write the figures into this file")
    args = parser.parse_args(argv)
    rows = []
    for name in args.scenes:
        direct = compare(name, DIRECT, args.samples, 0, direct_only_options())
        print(f"compare_cycles: direct light: {describe(direct)}", flush=True)
        everything = None
        if has_indirect_light():
            everything = compare(name, ALL_LIGHT, args.samples_all, args.bounces, {})
            print(f"compare_cycles: all light: {describe(everything)}", flush=True)
        rows.append((name, direct.vertices, direct, everything))
    ROOM_CELL /= 2.0
    for name in args.refined if has_indirect_light() and args.scenes else []:
        everything = compare(name, ALL_LIGHT, args.samples_refined, args.bounces, {})
        print(f"compare_cycles: all light, cells / 2: {describe(everything)}", flush=True)
        rows.append((f"{name}, cells / 2", everything.vertices, None, everything))
    ROOM_CELL *= 2.0
    typed = []
    for name in args.types:
        row = compare(name, DIRECT, args.samples_types, 0, direct_only_options())
        print(f"compare_cycles: light type: {describe(row)}; {typed_row(row)}", flush=True)
        typed.append(typed_row(row))
    indirect = []
    for name in args.indirect:
        # build_furnished and build_office_floor read the global.
        for CEILING_LAMP_DROP in args.ceiling_lamp_drops if name in CEILING_LAMP_SCENES else [CEILING_LAMP_DROP]:
            models = {label: INDIRECT_MODELS[label] for label in args.indirect_models}
            row = compare_indirect(name, args.samples_indirect, args.bounces, models, cache=args.bake_cache)
            for label in row.models:
                print(f"compare_cycles: indirect light: {indirect_row(row, label)}", flush=True)
                for line in where_indirect_errs(row, label):
                    print(f"compare_cycles:   {label}: {line}", flush=True)
                indirect.append(indirect_row(row, label))
    if args.results:
        text = args.results.read_text() if args.results.exists() else ""
        if indirect:
            rows_kept = indirect_rows_of_other_scenes(text, args.indirect)
            text = replace_section(text, indirect_section(rows_kept + indirect, args.bounces),
                                   INDIRECT_BEGIN, INDIRECT_END)
        if rows:
            text = replace_section(text, results_section(rows, args.bounces))
        if typed:
            text = replace_section(text, typed_section(typed), TYPES_BEGIN, TYPES_END)
        args.results.parent.mkdir(parents=True, exist_ok=True)
        args.results.write_text(text)
        print(f"compare_cycles: wrote {args.results}")


if __name__ == "__main__":
    main(sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else [])
