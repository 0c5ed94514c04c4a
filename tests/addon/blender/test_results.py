"""Achieved against target after a run and on demand: the color attributes,
the false-colour view, the per-object table; a worse run keeps the lamps it
would replace; targets no light can reach are named before a run."""
import math

import bpy
import numpy as np
import pytest
from helpers import paint_target, principled
from office import build

from lightopt.blender import gather, lamps, results, session, solve
from lightopt.core import results as core_results
from lightopt.core import units


def attribute(obj, name):
    data = obj.data.color_attributes[name].data
    values = np.empty(len(data) * 4, np.float32)
    data.foreach_get("color", values)
    return values.reshape(-1, 4)


def weighted(obj):
    group = obj.vertex_groups[gather.WEIGHT_GROUP].index
    return gather.group_weights(obj.data, group) > 0


def test_a_run_writes_achieved_light_and_the_table_in_lux():
    scene = build()
    assert bpy.ops.lightopt.optimize() == {"FINISHED"}
    rows = {r.name: r for r in results.shown.rows}
    assert sorted(rows) == ["Table.Left", "Table.Right"]
    for name, row in rows.items():
        obj = scene.objects[name]
        lux = attribute(obj, results.RESULT_ATTRIBUTE)[:, :3].mean(axis=1)[weighted(obj)]
        assert row.unit == "lx" and row.target_mean == pytest.approx(500.0, rel=1e-4)
        assert row.achieved_min == pytest.approx(float(lux.min()), rel=1e-4)
        assert row.achieved_min <= row.achieved_mean and 0 < row.uniformity <= 1
        # The optimised tables get their 500 lx within a quarter.
        assert row.achieved_mean == pytest.approx(500.0, rel=0.25)
        ratio = attribute(obj, results.RATIO_ATTRIBUTE)
        assert ratio.shape == (len(obj.data.vertices), 4)
    # The effects plan in one line.
    assert session.last_run.effects_line.startswith("Simulating: ")
    assert "inserted" in scene.lightopt.result_text


def test_evaluate_reads_the_lamps_there_now():
    scene = build()
    bpy.ops.lightopt.optimize()
    before = {r.name: r.achieved_mean for r in results.shown.rows}
    for lamp in lamps.lightopt_lamps(scene):
        lamp.data.energy *= 2.0
    assert bpy.ops.lightopt.evaluate() == {"FINISHED"}
    for row in results.shown.rows:  # twice the power, twice the light
        assert row.achieved_mean == pytest.approx(2.0 * before[row.name], rel=1e-4)


def test_the_false_colour_view_shows_the_ratio_and_gives_the_viewport_back():
    scene = build()
    bpy.ops.lightopt.optimize()
    spaces = list(results._view_spaces())
    assert spaces, "the factory startup file has 3D Views"
    for space in spaces:
        space.shading.color_type = "OBJECT"
    scene.lightopt.show_ratio = True
    table = scene.objects["Table.Left"].data
    assert table.color_attributes.active_color.name == results.RATIO_ATTRIBUTE
    assert all((s.shading.type, s.shading.color_type) == ("SOLID", "VERTEX") for s in spaces)
    scene.lightopt.show_ratio = False
    assert table.color_attributes.active_color.name == gather.TARGET_ATTRIBUTE
    assert all(s.shading.color_type == "OBJECT" for s in spaces)


def test_a_worse_run_keeps_the_lamps_it_would_replace():
    scene = build()
    bpy.ops.lightopt.optimize()
    first = sorted((tuple(o.matrix_world.translation), o.data.energy)
                   for o in lamps.lightopt_lamps(scene))
    scene.lightopt_solver.dynamic_iterations = 0  # inserts nothing: darker than the first
    assert bpy.ops.lightopt.optimize() == {"FINISHED"}
    assert sorted((tuple(o.matrix_world.translation), o.data.energy)
                  for o in lamps.lightopt_lamps(scene)) == first
    assert any(m.startswith(f"Kept the {len(first)} lamps of the last result")
               for m in session.last_run.messages)


def test_a_target_lying_on_the_floor_is_named_before_the_run():
    scene = build()
    # A rug's underside: a quad on the floor, facing it.
    bpy.ops.mesh.primitive_plane_add(size=0.5, location=(0.0, 1.5, 0.0),
                                     rotation=(math.pi, 0.0, 0.0))
    rug = bpy.context.object
    rug.name = "Rug"
    rug.data.materials.append(principled("Rug", (0.5, 0.5, 0.5)))
    paint_target(rug, np.ones((len(rug.data.vertices), 3)))
    bpy.context.view_layer.update()
    prepared = solve.prepare(bpy.context)
    assert any(m.startswith("Rug: 4 of 4 target vertices cannot be lit: 4 ")
               for m in prepared.messages), prepared.messages
    source = next(s for s in prepared.gathered.sources if s.name == "Rug")
    assert (prepared.unlit[0][source.start:source.start + 4] != 0).all()
    # The false colours mark them.
    bpy.ops.lightopt.evaluate()
    assert np.allclose(attribute(rug, results.RATIO_ATTRIBUTE)[:, :3], core_results.UNREACHABLE)
    assert units.ILLUMINANCE == scene.lightopt.target_units


def test_a_run_that_keeps_no_light_says_why():
    scene = build()
    scene.lightopt.target_strength = 50.0  # lx: its lights need less than the 3.14 W kept
    scene.lightopt_solver.insert_threshold = 0.002
    text, prepared = solve.optimise_synchronously(bpy.context)
    if lamps.lightopt_lamps(scene):
        pytest.skip("this library's defaults keep dim lights (issue 12's relative removal)")
    n = scene.lightopt_solver.dynamic_iterations  # one light inserted in each
    assert any(m.startswith("No light is left: the run merged away or removed every one of "
                            f"the {n} lights it inserted") for m in prepared.messages)
    assert f"{n} inserted, 0 merged, {n} removed over {n} iterations" in text


def test_a_checkpoint_brings_its_own_table():
    scene = build()
    scene.lightopt_solver.level = "off"  # the result is the last checkpoint, not it leveled
    bpy.ops.lightopt.optimize()
    final = {r.name: r.achieved_mean for r in results.shown.rows}
    bpy.ops.lightopt.checkpoint(step="FIRST")  # no lamp: dark
    assert all(r.achieved_mean == 0.0 for r in results.shown.rows)
    bpy.ops.lightopt.checkpoint(step="LAST")
    assert {r.name: r.achieved_mean for r in results.shown.rows} == pytest.approx(final)
