"""An artist's first run (issue 12): the living room of
blender_scenes/living_room.py, painted in lux on whole objects, optimised
through the batch with the default settings. Lamps are placed, none outside
free space and each at least lights.clearance from every surface (none in
the 5 cm slot behind the sofa), and Cycles (a DIFFUSE bake of all light, 16
bounces) gives the coffee table as painted (legs and underside too, every
vertex by its area: what the artist asked for, and the measure the run's
level step meets) its 300 lx within 20%: the default run (no --seed) and,
for the spread of the roulette, seeds 2 and 3, each on its own
(docs/RESULTS.md, "The living room at the default settings", has seeds
1-5). The top, EN 12464-1's task area, is printed beside it."""
import json
import math

import bpy
import numpy as np
from helpers import batch

import compare_cycles as cc
import living_room as lr
from lightopt.core import units

BAKE_SAMPLES, BAKE_BOUNCES = 64, 16
TOLERANCE = 0.20


def inside(point, box) -> bool:
    lo, hi = (np.asarray(c) for c in box)
    return bool(np.all(point > lo) and np.all(point < hi))


def distance_to_box(point, box) -> float:
    """Euclidean distance from a point outside the box to it."""
    lo, hi = (np.asarray(c) for c in box)
    return float(np.linalg.norm(np.maximum(0.0, np.maximum(lo - point, point - hi))))


def distance_to_room(point) -> float:
    """From a point inside the room to its nearest wall, floor or ceiling."""
    return float(min(np.min(point), np.min(np.asarray(lr.ROOM) - point)))


def baked_table_lux(scene, table):
    """Cycles' illuminance on each vertex of the table, and each vertex's area."""
    baked = cc.bake_meshes(scene, [table], cc.ALL_LIGHT, BAKE_SAMPLES, 1, BAKE_BOUNCES).radiance
    lux = units.illuminance_from_radiance(baked, lr.COLOURS["Wood"]).mean(axis=1)
    mesh = table.data
    mesh.calc_loop_triangles()
    triangles = np.array([t.vertices[:] for t in mesh.loop_triangles])
    positions = np.array([v.co for v in mesh.vertices])
    return lux, cc.vertex_areas(positions, triangles)


def model_lux(table):
    """The solver's illuminance on each vertex of the table, as the batch
    wrote it (lightopt_result, per channel)."""
    data = table.data.color_attributes["lightopt_result"].data
    rgba = np.empty(len(data) * 4, np.float32)
    data.foreach_get("color", rgba)
    return rgba.reshape(-1, 4)[:, :3].mean(axis=1)


# None: the default seed, as an artist's first run has it.
SEEDS = (None, 2, 3)
# The clearance is kept along each step and checked by 26 probe rays
# (free_space.h), which see a box's edge or corner at up to 13% more than
# its distance.
PROBE_SLACK = 0.87


def check_lamps(data) -> list:
    """The run's lamps: inside the room, outside the furniture, lit, and at
    least the clearance (lights.clearance in the run's length unit) from
    every surface."""
    lights = [light for light in data["result"]["lights"] if not light["keep"]]
    assert lights, "no lamp was placed: " + " ".join(data["messages"])
    clearance = float(data["settings"]["lights.clearance"]) * data["setting_units"]["length_m"]
    assert clearance > 0.025, "the 5 cm slot behind the sofa must be too narrow for a lamp"
    for light in lights:
        position = np.asarray(light["position"])
        assert inside(position, ((0, 0, 0), lr.ROOM)), f"outside the room: {light}"
        assert distance_to_room(position) >= PROBE_SLACK * clearance, f"against the room: {light}"
        for name, boxes in lr.FURNITURE.items():
            assert not any(inside(position, box) for box in boxes), f"inside the {name}: {light}"
            near = min(distance_to_box(position, box) for box in boxes)
            assert near >= PROBE_SLACK * clearance, f"{near:.3f} m from the {name}: {light}"
        assert light["power_watts"] > 0
    return lights


def lit_table(repo, tmp_path, seed) -> tuple[float, float]:
    """One run of the batch at the default settings (but for the seed, if
    given), its lamps checked; Cycles' mean on the table as painted and on
    its top."""
    bpy.ops.wm.read_homefile(use_empty=True)
    lr.build(bpy.context.scene)
    blend, lit, report = (tmp_path / f"{name}-{seed}" for name in ("room.blend", "lit.blend", "report.json"))
    bpy.ops.wm.save_as_mainfile(filepath=str(blend))
    seeded = ("--seed", str(seed)) if seed is not None else ()
    result = batch(repo, blend, "--out", lit, "--report", report, *seeded)
    print(result.stdout, result.stderr)
    assert result.returncode == 0, result.stdout + result.stderr
    data = json.loads(report.read_text())
    lights = check_lamps(data)

    bpy.ops.wm.open_mainfile(filepath=str(lit))
    scene = bpy.context.scene
    table = scene.objects["Coffee Table"]
    model = model_lux(table)
    lux, area = baked_table_lux(scene, table)
    positions = np.array([v.co for v in table.data.vertices])
    normals = np.array([v.normal for v in table.data.vertices])
    top = (positions[:, 2] > lr.TABLE[0][1][2] - 1e-4) & (normals[:, 2] > 0.999)
    painted = float(area @ lux / area.sum())
    task = float(area[top] @ lux[top] / area[top].sum())
    (reported,) = [row["achieved_mean"] for row in data["objects"] if row["name"] == "Coffee Table"]
    print(f"seed {seed or 'default'}: {len(lights)} lamps, normalized objective "
          f"{100 * data['result']['normalized_objective']:.2f}%; coffee table as painted: Cycles "
          f"{painted:.1f} lx over {len(lux)} vertices, model {float(area @ model / area.sum()):.1f} lx "
          f"(the report: {reported:.1f} lx); top: Cycles {task:.1f} lx over {top.sum()} vertices "
          f"(min {lux[top].min():.1f}), model {float(area[top] @ model[top] / area[top].sum()):.1f} lx")
    return painted, task


def test_default_settings_light_the_living_room(repo, tmp_path):
    painted, task = zip(*(lit_table(repo, tmp_path, seed) for seed in SEEDS))
    print(f"coffee table, seeds {SEEDS}: as painted {[round(p, 1) for p in painted]} lx, top "
          f"{[round(t, 1) for t in task]} lx; target {lr.TABLE_LUX} lx")
    for seed, lux in zip(SEEDS, painted):
        assert math.isclose(lux, lr.TABLE_LUX, rel_tol=TOLERANCE), f"seed {seed or 'default'}: {lux:.1f} lx"
