"""The small office (thesis 5.1.1): its build, the committed .glb, and the
CLI and the add-on agreeing on it."""
import json
import math
import os
import subprocess

import bpy
import numpy as np
import pytest
from helpers import gathered
from office import build, small_office

from lightopt.blender import lamps


def test_the_office_is_dark_with_500_lux_targets_on_the_table_tops():
    scene = build()
    assert not [o for o in scene.objects if o.type == "LIGHT"]
    assert scene.world.node_tree.nodes["Background"].inputs["Strength"].default_value == 0.0
    result = gathered(scene.lightopt.target_strength, scene.lightopt.target_units)
    arrays = result.arrays
    rows = {s.name: slice(s.start, s.start + s.count) for s in result.sources}
    # The room: no target, weight 0, and every vertex normal along an axis
    # (each wall has its own vertices, so corners are not averaged).
    room = rows["Room"]
    assert np.all(arrays.weight[room] == 0)
    normals = arrays.normals[room]
    assert np.allclose(np.abs(normals).max(axis=1), 1.0, atol=1e-6)
    for name in small_office.TABLES:
        table = rows[name]
        top = arrays.weight[table] > 0
        np.testing.assert_array_equal(arrays.weight[table][top], 1.0)
        radiance = 0.6 * 500.0 / (683.0 * math.pi)
        np.testing.assert_allclose(arrays.target[table][top], radiance, rtol=1e-5)
        np.testing.assert_array_equal(arrays.target[table][~top], 0.0)
        top_positions = arrays.positions[table][top]
        np.testing.assert_allclose(top_positions[:, 2], small_office.TABLE_HEIGHT, atol=1e-6)
        area = np.ptp(top_positions[:, 0]) * np.ptp(top_positions[:, 1])
        assert area == pytest.approx(1.6 * 0.8)
        assert top.sum() == 33 * 17  # 5 cm cells


def test_the_committed_glb_is_what_the_script_writes(repo, tmp_path):
    build()
    path = tmp_path / "office.glb"
    small_office.export_glb(bpy.context, path)
    committed = repo / "scenes" / "small_office.glb"
    assert committed.stat().st_size < 1_000_000
    assert path.read_bytes() == committed.read_bytes(), (
        "scenes/small_office.glb is stale: regenerate it with blender_scenes/small_office.py")


def test_the_cli_on_the_glb_finds_the_lights_the_add_on_finds(repo, tmp_path):
    cli = os.environ.get("LIGHTOPT_CLI", str(repo / "build" / "native" / "lightopt"))
    scene = build()
    # Direct light only: the indirect transport's sample directions are not
    # yet invariant under the glTF's turn from z-up to y-up (a known open
    # point), so with bounces the two runs differ in the third digit.
    scene.lightopt_solver.indirect = "off"
    bpy.ops.lightopt.optimize()
    ours = sorted(tuple(round(c, 4) for c in o.matrix_world.translation) + (round(o.data.energy, 3),)
                  for o in lamps.lightopt_lamps(scene))
    report = tmp_path / "report.json"
    result = subprocess.run([cli, "optimize", str(repo / "scenes" / "small_office.glb"),
                             "--out", str(tmp_path / "lit.glb"), "--report", str(report),
                             "--insert-threshold", str(small_office.INSERT_THRESHOLD),
                             "--seed", str(scene.lightopt_solver.seed), "--indirect", "off"],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stdout + result.stderr
    theirs = sorted((round(x, 4), round(-z, 4), round(y, 4), round(l["power_watts"], 3))
                    for l in json.loads(report.read_text())["result"]["lights"]
                    for x, y, z in [l["position"]])  # glTF y-up back to Blender's z-up
    assert ours == theirs and ours
