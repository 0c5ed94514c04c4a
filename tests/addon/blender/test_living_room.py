"""An artist's first run (issue 12): the living room of
blender_scenes/living_room.py, painted in lux on whole objects, optimised
through the batch with the default settings. Lamps are placed, none outside
free space, and Cycles (a DIFFUSE bake of all light) gives the coffee
table's top its 300 lx within 20%."""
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
    baked = cc.bake_meshes(scene, [table], cc.ALL_LIGHT, BAKE_SAMPLES, 1, BAKE_BOUNCES).radiance
    positions = np.array([v.co for v in table.data.vertices])
    normals = np.array([v.normal for v in table.data.vertices])
    top = (positions[:, 2] > lr.TABLE[0][1][2] - 1e-4) & (normals[:, 2] > 0.999)
    albedo = np.asarray(lr.COLOURS["Wood"])
    lux = units.illuminance_from_radiance(baked[top], albedo).mean(axis=1)
    print(f"coffee table top: Cycles {lux.mean():.1f} lx over {top.sum()} vertices "
          f"(min {lux.min():.1f}); target {lr.TABLE_LUX} lx")
    assert math.isclose(lux.mean(), lr.TABLE_LUX, rel_tol=TOLERANCE)
