"""An artist's first run (issue 12): the living room of
blender_scenes/living_room.py, painted in lux on whole objects, optimised
through the batch with the default settings. Lamps are placed, none outside
free space, and Cycles (a DIFFUSE bake of all light, 16 bounces) gives the
coffee table its 300 lx within 20%: the table as painted, every vertex by
its area (what the artist asked for, and what the run's level step meets in
its model), and its top (the task area of EN 12464-1)."""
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


def baked_table_lux(scene, table):
    """Cycles' illuminance on each vertex of the table, and each vertex's area."""
    baked = cc.bake_meshes(scene, [table], cc.ALL_LIGHT, BAKE_SAMPLES, 1, BAKE_BOUNCES).radiance
    lux = units.illuminance_from_radiance(baked, lr.COLOURS["Wood"]).mean(axis=1)
    mesh = table.data
    mesh.calc_loop_triangles()
    triangles = np.array([t.vertices[:] for t in mesh.loop_triangles])
    positions = np.array([v.co for v in mesh.vertices])
    return lux, cc.vertex_areas(positions, triangles)


def test_default_settings_light_the_living_room(repo, tmp_path):
    lr.build(bpy.context.scene)
    blend, lit, report = tmp_path / "room.blend", tmp_path / "lit.blend", tmp_path / "report.json"
    bpy.ops.wm.save_as_mainfile(filepath=str(blend))
    result = batch(repo, blend, "--out", lit, "--report", report)  # the default settings
    print(result.stdout, result.stderr)
    assert result.returncode == 0, result.stdout + result.stderr
    data = json.loads(report.read_text())
    lights = [light for light in data["result"]["lights"] if not light["keep"]]
    assert lights, "no lamp was placed: " + " ".join(data["messages"])
    for light in lights:
        position = np.asarray(light["position"])
        assert inside(position, ((0, 0, 0), lr.ROOM)), f"outside the room: {light}"
        for name, boxes in lr.FURNITURE.items():
            assert not any(inside(position, box) for box in boxes), f"inside the {name}: {light}"
        assert light["power_watts"] > 0

    bpy.ops.wm.open_mainfile(filepath=str(lit))
    scene = bpy.context.scene
    table = scene.objects["Coffee Table"]
    lux, area = baked_table_lux(scene, table)
    positions = np.array([v.co for v in table.data.vertices])
    normals = np.array([v.normal for v in table.data.vertices])
    top = (positions[:, 2] > lr.TABLE[0][1][2] - 1e-4) & (normals[:, 2] > 0.999)
    painted = float(area @ lux / area.sum())
    task = float(area[top] @ lux[top] / area[top].sum())
    print(f"coffee table in Cycles: as painted {painted:.1f} lx over {len(lux)} vertices, "
          f"top {task:.1f} lx over {top.sum()} (min {lux[top].min():.1f}); target {lr.TABLE_LUX} lx")
    assert math.isclose(painted, lr.TABLE_LUX, rel_tol=TOLERANCE)
    assert math.isclose(task, lr.TABLE_LUX, rel_tol=TOLERANCE)
