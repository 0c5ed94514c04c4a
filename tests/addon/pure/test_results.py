"""The per-object table, unreachable targets, the false colour and the run's story."""
import math
from types import SimpleNamespace

import numpy as np
import pytest
from scenes import box_room, plane

from lightopt.core import native, packing, results, units


def one_light_above(height=1.0, power=4 * math.pi ** 2):
    return packing.make_lights([(0.0, 0.0, height)], [power])


def test_the_table_holds_mean_minimum_and_uniformity_of_a_lit_plane(context):
    arrays = plane(size=2.0, cells=8, albedo=1.0, target=1.0)
    scene = context.scene(arrays)
    radiance = scene.evaluate(one_light_above(), radiance=True).radiance
    source = SimpleNamespace(name="Floor", start=0, count=arrays.vertex_count)
    [row] = results.object_table([source], arrays, radiance, units.RADIANCE)
    # 4 pi^2 W one metre above a white plane: radiance 1 straight below,
    # cos^3 falling off to (1 + 2) ^ -1.5 at the corners (1, 1, 0).
    assert row.achieved_min == pytest.approx(3 ** -1.5, rel=1e-4)
    assert row.target_mean == pytest.approx(1.0) and row.target_min == pytest.approx(1.0)
    assert row.achieved_min < row.achieved_mean < 1.0
    assert row.uniformity == pytest.approx(row.achieved_min / row.achieved_mean)
    assert row.vertices == arrays.vertex_count and row.unlit == 0 and row.unit == "W/(m² sr)"
    lux = results.object_table([source], arrays, radiance, units.ILLUMINANCE)[0]
    # E = 683 pi L / albedo on a white surface.
    assert lux.achieved_min == pytest.approx(683 * math.pi * row.achieved_min, rel=1e-5)
    assert lux.uniformity == pytest.approx(row.uniformity) and lux.unit == "lx"


def test_the_table_means_are_area_weighted_and_skip_unweighted_objects():
    arrays = packing.scene_arrays(
        np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [5, 5, 0], [6, 5, 0], [5, 7, 0]], float),
        np.array([[0, 1, 2], [3, 4, 5]]), np.full((6, 3), 0.5), np.full((6, 3), 0.2),
        np.array([1, 1, 1, 0, 0, 0], float))
    radiance = np.array([[1] * 3, [2] * 3, [3] * 3, [9] * 3, [9] * 3, [9] * 3], np.float32)
    sources = [SimpleNamespace(name="A", start=0, count=3), SimpleNamespace(name="B", start=3,
                                                                            count=3)]
    [row] = results.object_table(sources, arrays, radiance, units.RADIANCE)
    assert row.name == "A" and row.achieved_mean == pytest.approx(2.0)
    assert row.achieved_min == 1.0 and row.uniformity == pytest.approx(0.5)


def test_unreachable_targets_are_left_out_of_the_table_and_named_per_object(context):
    arrays = box_room(cells=4)
    # A box lying on the floor between its vertices: its bottom faces the
    # floor 0 mm away.
    n = arrays.vertex_count
    positions = np.array([[1.2, 0.9, 0], [1.8, 0.9, 0], [1.2, 1.4, 0], [1.8, 1.4, 0]])
    box = packing.scene_arrays(positions, np.array([[0, 2, 1], [1, 2, 3]]), np.full((4, 3), 0.5),
                               np.full((4, 3), 0.1), np.ones(4), np.tile([0, 0, -1.0], (4, 1)))
    whole = packing.concatenate([arrays, box])
    reason, gap = context.scene(whole).unlit_targets()
    assert (reason[n:] != results.LIGHTABLE).all() and (gap[n:] < 0.01).all()
    assert (reason[:n][whole.weight[:n] > 0] == results.LIGHTABLE).all()
    sources = [SimpleNamespace(name="Room", start=0, count=n),
               SimpleNamespace(name="Sofa", start=n, count=4)]
    [line] = results.unlit_lines(sources, whole.weight, reason, gap)
    assert line.startswith("Sofa: 4 of 4 target vertices cannot be lit: 4 ")
    # Both reasons, in words.
    alone = [SimpleNamespace(name="Sofa", start=0, count=4)]
    assert results.unlit_lines(alone, box.weight, np.array([1, 1, 2, 0], np.uint8),
                               np.array([0.0, 0.012, 0, 0], np.float32)) == [
        "Sofa: 3 of 4 target vertices cannot be lit: 2 face a surface 12 mm away or less; "
        "1 lie inside a closed mesh"]
    radiance = np.ones((whole.vertex_count, 3), np.float32)
    rows = results.object_table(sources, whole, radiance, units.RADIANCE, reason)
    assert [(r.name, r.vertices, r.unlit) for r in rows] == [
        ("Room", int((arrays.weight > 0).sum()), 0), ("Sofa", 0, 4)]


def test_the_false_colour_runs_blue_green_red_grey_and_magenta():
    achieved = np.array([0.25, 1.0, 4.0, 1.0, 1.0, 0.7])
    target = np.array([1.0, 1.0, 1.0, 0.0, 1.0, 1.0])
    weight = np.array([1.0, 1.0, 1.0, 1.0, 1.0, 1.0])
    reason = np.array([0, 0, 0, 0, 2, 0], np.uint8)
    colours = results.ratio_colours(achieved, target, weight, reason)
    np.testing.assert_allclose(colours[:5, :3], [results.HALF, results.EXACT, results.DOUBLE,
                                                 results.NO_TARGET, results.UNREACHABLE],
                               rtol=1e-6)
    assert colours[5, 2] > colours[5, 0]  # 70%: between green and blue
    assert (colours[:, 3] == 1.0).all()


def test_the_story_counts_what_each_iteration_inserted_merged_and_removed(library):
    phases = library.phases
    rows = [(0, "start", 0), (1, "insert", 1), (1, "adam", 1), (2, "insert", 2), (2, "adam", 2),
            (2, "merge", 1), (2, "remove", 0)]
    log = np.zeros(len(rows), native.LOG_ROW_DTYPE)
    for row, (iteration, phase, count) in zip(log, rows):
        row["effective_iteration"], row["phase"], row["light_count"] = (
            iteration, phases.index(phase), count)
    story = results.iteration_story(log, phases)
    assert results.story_summary(story, log, phases) == "2 inserted, 1 merged, 1 removed over 2 iterations"
    assert story == [
        "iteration 1: 1 inserted, 0 merged, 0 removed, 1 lights",
        "iteration 2: 1 inserted, 1 merged, 1 removed, 0 lights"]


def test_the_effects_plan_reads_as_one_line():
    plan = {"color": {"on": False}, "shadows": {"on": True},
            "indirect": {"on": True, "bounces": 14}}
    assert results.plan_line(plan) == "Simulating: shadows, 14 bounces; color off"
    plan["indirect"], plan["shadows"]["on"] = {"on": False, "bounces": 0}, False
    assert results.plan_line(plan) == ("Simulating: direct light only; shadows off, indirect "
                                       "light off, color off")


def test_a_render_is_told_when_it_needs_exposure():
    assert results.exposure_advice(0.18) is None and results.exposure_advice(0.3) is None
    advice = results.exposure_advice(0.045)
    assert "2.0 stops below mid grey" in advice and "Exposure to +2.0" in advice
    assert "Exposure to -3.0" in results.exposure_advice(1.44)
    assert "no light" in results.exposure_advice(0.0)
    arrays = plane(cells=2, target=1.0)
    radiance = np.full((arrays.vertex_count, 3), 0.5, np.float32)
    assert results.mean_radiance(arrays, radiance) == pytest.approx(0.5)


def test_an_empty_log_tells_no_story(library):
    log = np.zeros(0, native.LOG_ROW_DTYPE)
    assert results.iteration_story(log, library.phases) == []
    assert results.story_summary([], log, library.phases) == ""
    assert results.inserted(log, library.phases) == 0
