"""An artist's first run (issue 12): the living room of
blender_scenes/living_room.py, painted in lux on whole objects, optimised
through the batch with the default settings. Lamps are placed, none outside
free space. (Whether Cycles then gives the table its 300 lx within 20% is
not asserted: it does not hold on every Blender yet, see docs/RESULTS.md.)"""
import json

import bpy
import numpy as np
from helpers import batch

import living_room as lr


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
