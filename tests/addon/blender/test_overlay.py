"""Candidate arrows: one grease-pencil arrow per candidate, endpoints and
colours as the candidates say, the selected one opaque and thick. On
legacy Grease Pencil (3.x-4.2) and on Grease Pencil v3 (4.3+), whichever
the Blender running the tests has."""
import bpy
import numpy as np
import pytest

from lightopt.blender import overlay
from lightopt.core import arrows, native


def synthetic_candidates(count=12, selected=5):
    rng = np.random.default_rng(11)
    c = np.zeros(count, native.CANDIDATE_DTYPE)
    c["vertex_position"] = rng.uniform(-2, 2, (count, 3))
    c["light_position"] = c["vertex_position"] + rng.uniform(0.5, 1.5, (count, 3))
    c["delta"] = rng.uniform(0, 1, count)
    c["color"] = np.column_stack([rng.uniform(0, 1, (count, 3)), np.ones(count)])
    c["selected"][selected] = 1
    return c


V3 = bpy.app.version >= (4, 3, 0)


def strokes():
    obj = bpy.data.objects[overlay.ARROWS]
    assert obj.type == ("GREASEPENCIL" if V3 else "GPENCIL")
    frame = obj.data.layers["arrows"].frames[0]
    return list(frame.drawing.strokes if V3 else frame.strokes)


def position(point):
    return tuple(point.position if V3 else point.co)


def opacity(point):
    return point.opacity if V3 else point.strength


def check_width(stroke, selected):
    width = arrows.SELECTED_WIDTH if selected else arrows.OTHER_WIDTH
    if V3:  # a radius in metres per point
        for point in stroke.points:
            assert point.radius == pytest.approx(width * overlay.RADIUS_PER_WIDTH)
    else:
        assert stroke.line_width == width
        assert stroke.display_mode == "3DSPACE"


def arrow_pairs():
    """(shaft, head) strokes per arrow, in drawing order."""
    s = strokes()
    assert len(s) % 2 == 0
    return list(zip(s[0::2], s[1::2]))


def check_arrows_match(candidates):
    order = list(np.flatnonzero(candidates["selected"] == 0)) + list(
        np.flatnonzero(candidates["selected"] != 0))
    pairs = arrow_pairs()
    assert len(pairs) == len(candidates)
    for (shaft, head), index in zip(pairs, order):
        c = candidates[index]
        points = [position(p) for p in shaft.points]
        np.testing.assert_allclose(points, [c["vertex_position"], c["light_position"]], atol=1e-5)
        np.testing.assert_allclose(position(head.points[1]), c["light_position"], atol=1e-5)
        for stroke in (shaft, head):
            for point in stroke.points:
                np.testing.assert_allclose(point.vertex_color[:3], c["color"][:3], atol=1e-6)
                assert point.vertex_color[3] == 1.0
                expected = arrows.SELECTED_OPACITY if c["selected"] else arrows.OTHER_OPACITY
                assert opacity(point) == pytest.approx(expected)
            check_width(stroke, c["selected"])


def test_arrows_match_the_candidates():
    candidates = synthetic_candidates()
    scene = bpy.context.scene
    overlay.draw_candidates(scene, candidates)
    check_arrows_match(candidates)
    label = bpy.data.objects[overlay.LABEL]
    selected = candidates[5]
    assert label.data.body == arrows.delta_label(selected["delta"])
    assert np.linalg.norm(np.array(label.location) - selected["light_position"]) < 1.0
    assert scene.lightopt.has_selected_candidate
    assert scene.lightopt.selected_delta == pytest.approx(selected["delta"])


def test_drawing_again_replaces_the_arrows_and_frees_the_old_data():
    scene = bpy.context.scene
    overlay.draw_candidates(scene, synthetic_candidates(12))
    overlay.draw_candidates(scene, synthetic_candidates(4, selected=0))
    assert len(arrow_pairs()) == 4
    assert [g.name for g in overlay.grease_pencil_datablocks()] == [overlay.ARROWS]
    assert len([c for c in bpy.data.curves if c.name.startswith(overlay.LABEL)]) == 1


def test_no_selected_candidate_means_no_label():
    scene = bpy.context.scene
    overlay.draw_candidates(scene, synthetic_candidates())
    none_selected = synthetic_candidates()
    none_selected["selected"] = 0
    overlay.draw_candidates(scene, none_selected)
    assert overlay.LABEL not in bpy.data.objects
    assert not scene.lightopt.has_selected_candidate


def test_the_toggle_hides_and_shows_the_overlay():
    scene = bpy.context.scene
    overlay.draw_candidates(scene, synthetic_candidates())
    scene.lightopt.show_candidates = False
    for obj in overlay.overlay_objects():
        assert obj.hide_viewport and obj.hide_render
    scene.lightopt.show_candidates = True
    for obj in overlay.overlay_objects():
        assert not obj.hide_viewport and not obj.hide_render
    assert len(overlay.overlay_objects()) == 2


def test_find_candidates_draws_the_library_candidates():
    from office import build
    from lightopt.blender import session, solve

    scene = build()
    assert bpy.ops.lightopt.find_candidates() == {"FINISHED"}
    prepared = solve.prepare(bpy.context)  # the same request, answered again
    candidates = prepared.scene.find_candidates(prepared.lights, prepared.options).shown()
    assert 1 < len(candidates) <= scene.lightopt_solver.candidates_shown + 1
    assert np.count_nonzero(candidates["selected"]) == 1
    check_arrows_match(candidates)
    assert session.last_run is None  # nothing was optimised


def test_a_run_draws_its_last_candidates():
    from office import build
    from lightopt.blender import session

    scene = build()
    scene.lightopt_solver.candidates_shown = 30
    # Direct light only: with the walls' bounce the office's last search can
    # come back empty, and this test is about drawing the candidates found.
    scene.lightopt_solver.indirect = "off"
    # One light does not light the whole office: its last search finds where
    # the next would go (with the default ten the office can end met).
    scene.lightopt_solver.dynamic_iterations = 1
    bpy.ops.lightopt.optimize()
    candidates = session.last_run.run.candidates()
    assert 0 < len(candidates) <= 31
    check_arrows_match(candidates)
    greens = candidates["color"][:, 1]
    assert greens.min() < 0.5 < greens.max()  # the ramp from red to green is used


def test_a_run_that_leaves_nothing_to_insert_says_why_it_draws_no_arrows():
    from office import build
    from lightopt.blender import session

    scene = build()
    bpy.ops.lightopt.optimize()  # default effects: the walls' bounce fills in the rest
    assert len(session.last_run.run.candidates()) == 0
    assert "no arrows: no vertex misses its target" in scene.lightopt.result_text
    check_arrows_match(session.last_run.run.candidates())
