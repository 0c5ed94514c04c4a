"""Full optimisations through the Optimise operator's synchronous path (the
one blender -b runs): lamps, the report, user lamps, reruns, checkpoints,
failures. Undo needs a window (ed.undo's poll fails in -b), so it is tested
in tests/addon/gui."""
import json

import bpy
import numpy as np
import pytest
from helpers import point_lamp, without_targets
from office import build

from lightopt.blender import gather, lamps, session


def lamp_state():
    return {o.name: (tuple(round(c, 6) for c in o.matrix_world.translation),
                     round(o.data.energy, 6), tuple(round(c, 6) for c in o.data.color))
            for o in bpy.data.objects if o.type == "LIGHT"}


def report(tmp_path):
    path = tmp_path / "report.json"
    session.last_run.run.write_report(path)
    return json.loads(path.read_text())


def test_optimise_creates_the_lamps_the_report_states_and_leaves_user_lamps(tmp_path):
    scene = build()
    user = point_lamp("Desk Lamp", (2.5, 1.5, 1.2), 5.0, (1.0, 0.9, 0.8))
    before = lamp_state()["Desk Lamp"]
    assert bpy.ops.lightopt.optimize() == {"FINISHED"}

    made = lamps.lightopt_lamps(scene)
    assert made, "ADAM Dynamic inserts lights into the dark office"
    assert all(o.get(gather.TAG) and lamps.COLLECTION in o.users_collection[0].name for o in made)
    result = report(tmp_path)["result"]
    kept = [l for l in result["lights"] if l["keep"]]
    new = [l for l in result["lights"] if not l["keep"]]
    assert len(kept) == 1 and len(new) == len(made)
    for obj, light in zip(made, new):
        np.testing.assert_allclose(obj.matrix_world.translation, light["position"], atol=1e-5)
        assert obj.data.energy == pytest.approx(light["power_watts"], rel=1e-6)
        np.testing.assert_allclose(obj.data.color, light["color"], atol=1e-6)
    np.testing.assert_allclose(kept[0]["position"], (2.5, 1.5, 1.2), atol=1e-6)
    assert lamp_state()["Desk Lamp"] == before and user.name in scene.objects
    assert result["normalized_objective"] < 0.1
    assert f"{len(made)} lamps" in scene.lightopt.result_text
    # The panel shows the plan the run followed.
    assert session.last_run.effects == report(tmp_path)["effects_plan"]["lines"]


def test_a_second_run_replaces_only_lightopt_lamps():
    scene = build()
    point_lamp("Desk Lamp", (2.5, 1.5, 1.2), 5.0)
    # A short first run, so that the second lights the target better (a
    # worse one keeps the lamps: test_results.py).
    scene.lightopt_solver.dynamic_iterations = 1
    bpy.ops.lightopt.optimize()
    first = {o.name: lamp_state()[o.name] for o in lamps.lightopt_lamps(scene)}
    scene.lightopt_solver.seed = "2"
    scene.lightopt_solver.property_unset("dynamic_iterations")  # the default
    bpy.ops.lightopt.optimize()
    second = {o.name: lamp_state()[o.name] for o in lamps.lightopt_lamps(scene)}
    assert first != second  # another seed, other lights
    lights = [o for o in bpy.data.objects if o.type == "LIGHT"]
    assert sorted(o.name for o in lights) == sorted(["Desk Lamp", *second])
    assert len(bpy.data.lights) == len(lights)  # the old lamps' data went too
    assert scene.objects["Desk Lamp"].data.energy == 5.0


def test_user_lamps_are_optimised_and_kept_when_asked(tmp_path):
    scene = build()
    point_lamp("Desk Lamp", (1.5, -0.5, 2.0), 1.0)  # dim: ADAM Dynamic would remove it
    scene.lightopt.user_lamps = "OPTIMISE"
    bpy.ops.lightopt.optimize()
    lamp = scene.objects["Desk Lamp"]
    kept = [l for l in report(tmp_path)["result"]["lights"] if l["keep"]]
    assert len(kept) == 1
    np.testing.assert_allclose(lamp.matrix_world.translation, kept[0]["position"], atol=1e-5)
    assert lamp.data.energy == pytest.approx(kept[0]["power_watts"], rel=1e-6)
    assert (tuple(lamp.matrix_world.translation), lamp.data.energy) != ((1.5, -0.5, 2.0), 1.0)


def test_checkpoints_can_be_stepped_through_and_one_kept():
    scene = build()
    bpy.ops.lightopt.optimize()
    last = session.last_run
    assert last.checkpoint_count > 2
    bpy.ops.lightopt.checkpoint(step="FIRST")
    assert lamps.lightopt_lamps(scene) == []  # ADAM Dynamic starts dark
    assert scene.lightopt.result_text.startswith("Checkpoint 0/")
    bpy.ops.lightopt.checkpoint(step="NEXT")
    lights, _ = last.run.checkpoint(1)
    assert len(lamps.lightopt_lamps(scene)) == len(lights) == 1
    bpy.ops.lightopt.checkpoint(step="LAST")
    lights, _ = last.run.checkpoint(last.checkpoint_count - 1)
    np.testing.assert_allclose(sorted(o.data.energy for o in lamps.lightopt_lamps(scene)),
                               sorted(lights["power"]), rtol=1e-6)


def test_baselines_need_starting_lights_and_optimise_a_grid(tmp_path):
    scene = build()
    scene.lightopt_solver.method = "adam"
    scene.lightopt_solver.iterations = 40
    with pytest.raises(RuntimeError, match="ADAM and L-BFGS only move the lamps they start with"):
        bpy.ops.lightopt.optimize()
    assert lamps.lightopt_lamps(scene) == []
    scene.lightopt.start_grid = (2, 2)
    bpy.ops.lightopt.optimize()
    result = report(tmp_path)
    assert result["method"] == "adam" and len(lamps.lightopt_lamps(scene)) == 4
    assert result["result"]["normalized_objective"] < 0.5


def test_the_starting_grid_takes_its_power_from_the_registrys_grid_power():
    scene = build()
    scene.lightopt_solver.method = "adam"
    scene.lightopt_solver.iterations = 0  # the result is the starting grid itself
    scene.lightopt.start_grid = (2, 1)
    scene.lightopt_solver.preset = "thesis"  # grid.power in W (relative: the scene's power unit)
    scene.lightopt_solver.level = "off"  # the powers as the grid gave them
    default = session.registry()["grid.power"].default_value
    for power in (default, 3.0 * default):
        scene.lightopt_solver.grid_power = power
        assert bpy.ops.lightopt.optimize() == {"FINISHED"}
        assert [lamp.data.energy for lamp in lamps.lightopt_lamps(scene)] == pytest.approx([power] * 2)


@pytest.mark.parametrize("break_scene, message", [
    (without_targets, "No mesh has a lightopt target"),
    (lambda s: [bpy.data.objects.remove(o) for o in list(s.objects) if o.type == "MESH"],
     "The scene has no mesh to light"),
    (lambda s: setattr(s.lightopt_solver, "seed", "lots"),
     "Settings: seed 'lots' is not a whole number from 0 to 18446744073709551615"),
    (lambda s: setattr(s.lightopt, "start_grid", (1, 0)), None),
])
def test_a_failing_run_says_why_and_changes_nothing(break_scene, message):
    scene = build()
    point_lamp("Desk Lamp", (2.5, 1.5, 1.2), 5.0)
    bpy.ops.lightopt.optimize()  # lightopt lamps from an earlier run
    break_scene(scene)
    before = lamp_state()
    objects = sorted(o.name for o in bpy.data.objects)
    if message is None:  # a grid of 1 x 0 is no grid: the run goes on
        assert bpy.ops.lightopt.optimize() == {"FINISHED"}
        return
    with pytest.raises(RuntimeError, match=message):
        bpy.ops.lightopt.optimize()
    assert lamp_state() == before
    assert sorted(o.name for o in bpy.data.objects) == objects


def test_a_second_press_on_unchanged_meshes_keeps_the_geometry_and_a_moved_mesh_does_not():
    scene = build()
    point_lamp("Desk Lamp", (2.5, 1.5, 1.2), 5.0)
    assert bpy.ops.lightopt.find_candidates() == {"FINISHED"}
    kept = session.geometries._geometry
    assert bpy.ops.lightopt.optimize() == {"FINISHED"}  # the same meshes: the same geometry
    assert session.geometries._geometry is kept
    assert session.last_run.run.scene.geometry_handle() == kept.handle.value
    table = next(o for o in scene.objects if o.type == "MESH" and "Table" in o.name)
    table.location.x += 0.1
    assert bpy.ops.lightopt.find_candidates() == {"FINISHED"}
    assert session.geometries._geometry is not kept
