"""The interactive path in a real Blender window (Xvfb), where timers and
modal operators run:

    xvfb-run -a -s "-screen 0 1600x900x24" blender --factory-startup \
        --enable-event-simulate --python tests/addon/gui/window_check.py -- [--screenshots DIR]

Steps, driven by a timer: build the small office, open the lightopt tab,
press Optimise with a million-vertex plane added and stop its BVH build
with Cancel (nothing changes), Evaluate Lamps there (built, then evaluated)
and, with a lamp added, stop its trace of indirect light with Cancel; then,
without the plane, Optimise (modal: worker thread, progress, lights drawn while they move),
check that one Undo removes the whole result and Redo brings it back, then a
long run stopped with a simulated Esc, which keeps the best lamps so far.
Then Find Candidates draws the arrows for the lamps the stopped run kept;
then the false-colour view shows achieved / target; last, a run that may
insert spot lamps only makes spot lamps. With --screenshots, the
window is saved as panel.png (a finished run with its effects plan),
running.png (a run in progress), candidates.png (the arrows),
false_colour.png (achieved / target and the table per object) and spots.png
(a result of spot lamps, their cones drawn).

Blender's exit status does not follow exceptions raised in timers, so the
script ends the process itself: 0 when every check held, 1 otherwise.
"""
import os
import sys
import time
import traceback
from pathlib import Path

import addon_utils
import bpy
from mathutils import Euler

REPO = Path(__file__).resolve().parents[3]
sys.path.insert(0, str(REPO / "addon"))
sys.path.insert(0, str(REPO / "blender_scenes"))
arguments = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
SCREENSHOTS = Path(arguments[arguments.index("--screenshots") + 1]) if "--screenshots" in arguments else None

bpy.context.preferences.view.show_splash = False
addon_utils.enable("lightopt", default_set=True, handle_error=None)

import small_office  # noqa: E402
from lightopt.blender import lamps, panel, results, session  # noqa: E402
from lightopt.core import results as core_results  # noqa: E402
from lightopt.core import job as jobs  # noqa: E402
from lightopt.core import native, settings  # noqa: E402

TIMEOUT = 360.0
started = time.monotonic()
panel_draws = [0]
_draw = panel.LIGHTOPT_PT_main.draw


def counting_draw(self, context):  # tells the tab search when the panel shows
    panel_draws[0] += 1
    _draw(self, context)


panel.LIGHTOPT_PT_main.draw = counting_draw


def log(*parts):
    print("window_check:", *parts, flush=True)


def finish(status: int) -> None:
    log("PASSED" if status == 0 else "FAILED")
    sys.stdout.flush()
    os._exit(status)


def window_area():
    window = bpy.context.window_manager.windows[0]
    area = max((a for a in window.screen.areas if a.type == "VIEW_3D"),
               key=lambda a: a.width * a.height)
    return window, area


def override():
    window, area = window_area()
    region = next(r for r in area.regions if r.type == "WINDOW")
    return bpy.context.temp_override(window=window, area=area, region=region)


def screenshot(name: str) -> None:
    if SCREENSHOTS is None:
        return
    SCREENSHOTS.mkdir(parents=True, exist_ok=True)
    window, area = window_area()
    with bpy.context.temp_override(window=window, area=area):
        bpy.ops.screen.screenshot(filepath=str(SCREENSHOTS / name))
    log("saved", SCREENSHOTS / name)


def lightopt_lamp_names():
    return sorted(o.name for o in lamps.lightopt_lamps(bpy.context.scene))


def build_office():
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    scene = bpy.context.scene
    small_office.build(scene)
    window, area = window_area()
    space = area.spaces.active
    space.show_region_ui = True
    space.shading.type = "SOLID"
    space.shading.color_type = "VERTEX"  # the painted target and the arrows' colours
    space.shading.show_backface_culling = True  # see into the room over its near walls
    space.show_object_viewport_camera = False
    view = space.region_3d
    view.view_perspective = "PERSP"
    view.view_location = (0.0, 0.0, 0.8)
    view.view_rotation = Euler((0.95, 0.0, -0.45)).to_quaternion()
    view.view_distance = 8.5
    bpy.ops.ed.undo_push(message="Small office")


def widen_sidebar():
    """Drags the sidebar's left edge to make it wider; the resize zone starts
    a few pixels in, and each event needs a tick of its own. A screenshot
    nicety only: the test goes on with a narrow sidebar."""
    window, area = window_area()
    region = next(r for r in area.regions if r.type == "UI")
    while region.width < 100:  # laid out at the next redraw
        yield 0.2
    start = region.width
    for offset in (4, 3, 5, 2, 6):
        x, y = region.x + offset, region.y + region.height // 2
        for event, value, dx in (("MOUSEMOVE", "NOTHING", 0), ("LEFTMOUSE", "PRESS", 0),
                                 ("MOUSEMOVE", "NOTHING", -150), ("LEFTMOUSE", "RELEASE", -150)):
            window.event_simulate(type=event, value=value, x=x + dx, y=y)
            yield 0.2
        if region.width > start:
            return
    log("could not widen the sidebar")


def click_next_tab_candidate(state):
    """Clicks down the sidebar's tab strip until the lightopt panel draws."""
    window, area = window_area()
    region = next(r for r in area.regions if r.type == "UI")
    if state.get("tab_y") is None:
        state["tab_y"] = region.y + region.height - 10
    x = region.x + region.width - 8
    window.event_simulate(type="MOUSEMOVE", value="NOTHING", x=x, y=state["tab_y"])
    window.event_simulate(type="LEFTMOUSE", value="PRESS", x=x, y=state["tab_y"])
    window.event_simulate(type="LEFTMOUSE", value="RELEASE", x=x, y=state["tab_y"])
    state["tab_y"] -= 12
    if state["tab_y"] < region.y:
        raise AssertionError("the lightopt tab was not found in the sidebar")


def press_escape():
    window, area = window_area()
    region = next(r for r in area.regions if r.type == "WINDOW")
    x, y = region.x + region.width // 2, region.y + region.height // 2
    window.event_simulate(type="MOUSEMOVE", value="NOTHING", x=x, y=y)
    window.event_simulate(type="ESC", value="PRESS", x=x, y=y)
    window.event_simulate(type="ESC", value="RELEASE", x=x, y=y)


def press_and_cancel(press, job_kind):
    """Invokes press, which is to start a job_kind on a worker, and stops it
    with the panel's Cancel at once: an Esc reaches the modal handler only
    after the window's next redraw (here 0.5 to 1 s, which a quiet machine's
    build can beat). Esc and Cancel both end in job.cancel(); step 2 presses
    Esc. Yields while the job winds down; its last value is the job."""
    with override():
        assert press("INVOKE_DEFAULT") == {"RUNNING_MODAL"}
    job = session.job
    assert isinstance(job, job_kind), f"the press started no {job_kind.__name__}: {job}"
    with override():
        assert bpy.ops.lightopt.cancel() == {"FINISHED"}
    while session.job is not None:
        yield 0.1
    assert isinstance(job.error, native.Cancelled), f"Cancel did not stop it: {job.error}"
    assert job.progress.fraction < 1.0, job.progress.fraction
    log("Cancel stopped", job.progress.describe())
    return job


def cancel_a_geometry_build():
    """Presses with a million-vertex plane under the office: Cancel stops
    Optimise's build of the geometry; Evaluate builds it to the end; with a
    lamp, Cancel stops Evaluate's trace of indirect light. Nothing changes
    when a press is cancelled. The plane and the lamp are removed again for
    the steps after."""
    scene = bpy.context.scene
    with override():
        bpy.ops.mesh.primitive_grid_add(x_subdivisions=1000, y_subdivisions=1000, size=8.0,
                                        location=(0.0, 0.0, -0.5))
    plane = bpy.context.active_object
    # Drawn as its box: a frame of a million vertices in software OpenGL
    # would hold the event loop for seconds.
    plane.display_type = "BOUNDS"
    before = (scene.lightopt.result_text, lightopt_lamp_names())
    yield from press_and_cancel(bpy.ops.lightopt.optimize, jobs.GeometryJob)
    assert (scene.lightopt.result_text, lightopt_lamp_names()) == before, "a cancelled build changed the scene"
    # Evaluate Lamps builds it the same way, to the end, and then evaluates.
    with override():
        assert bpy.ops.lightopt.evaluate("INVOKE_DEFAULT") == {"RUNNING_MODAL"}
    assert isinstance(session.job, jobs.GeometryJob)
    while session.job is not None:
        yield 0.1
    assert results.shown is not None and len(results.shown.rows) == 2, "Evaluate did not finish"
    log("Evaluate built the geometry on a worker, then evaluated")
    # With a lamp, Evaluate first traces indirect light on a worker.
    lamp = bpy.data.objects.new("Probe lamp", bpy.data.lights.new("Probe lamp", "POINT"))
    lamp.location = (0.0, 0.0, 2.0)
    scene.collection.objects.link(lamp)
    shown = results.shown
    yield from press_and_cancel(bpy.ops.lightopt.evaluate, jobs.PrepareJob)
    assert results.shown is shown, "a cancelled trace changed what the panel shows"
    bpy.data.objects.remove(lamp)
    bpy.data.objects.remove(plane)
    bpy.ops.ed.undo_push(message="Small office")


def steps():
    """A generator of the test's steps; each yield waits that many seconds."""
    state = {}
    window_area()[1].spaces.active.show_region_ui = True
    yield 0.5
    yield from widen_sidebar()
    build_office()
    yield 0.5
    while panel_draws[0] == 0:
        click_next_tab_candidate(state)
        yield 0.2
    log("lightopt tab open")

    # 0. A press on new, large meshes: their BVH is built on a worker thread,
    # shown, and Esc stops it with nothing changed (issue 17).
    yield from cancel_a_geometry_build()

    # 1. A whole run in the window: modal, with progress, then one undo step.
    with override():
        assert bpy.ops.lightopt.optimize("INVOKE_DEFAULT") == {"RUNNING_MODAL"}
    assert session.job is not None
    while session.job is not None:
        yield 0.1
    made = lightopt_lamp_names()
    assert made, "the run made no lamps"
    result_text = bpy.context.scene.lightopt.result_text
    assert "lamps, objective" in result_text and "cancelled" not in result_text
    log("optimised:", result_text)
    yield 1.0
    screenshot("panel.png")

    with override():
        bpy.ops.ed.undo()
    yield 0.3
    assert lightopt_lamp_names() == [], "undo left lamps behind"
    assert "lightopt" not in bpy.data.collections and "lightopt candidates" not in bpy.data.objects
    assert "Table.Left" in bpy.data.objects  # only the run was undone
    with override():
        bpy.ops.ed.redo()
    yield 0.3
    assert lightopt_lamp_names() == made, "redo did not bring the result back"
    log("one undo step removes the result; redo restores it")

    # 2. A long run, watched and then stopped with Esc. It starts without the
    # first run's lamps: a run worse than the lamps there keeps them
    # (tests/addon/blender/test_results.py), and this one is to keep its own.
    with override():
        bpy.ops.ed.undo()
    yield 0.3
    assert lightopt_lamp_names() == []
    solver = bpy.context.scene.lightopt_solver
    solver.dynamic_iterations = 100000
    solver.adam_iterations = 2000
    before = lightopt_lamp_names()
    with override():
        assert bpy.ops.lightopt.optimize("INVOKE_DEFAULT") == {"RUNNING_MODAL"}
    job = session.job
    from lightopt.blender import preview
    # The window's event loop may be slow here (software OpenGL on a busy
    # machine): wait for what the modal timer shows, not for a fixed time.
    while job.progress.effective_iteration < 2 or len(preview._points) == 0:
        assert not job.finished, "the long run ended by itself"
        yield 0.1
    assert preview._handle is not None
    assert "lights, iteration" in session.progress_text, session.progress_text
    assert lightopt_lamp_names() == before, "the scene changed while the run went on"
    screenshot("running.png")
    press_escape()
    while session.job is not None:
        yield 0.1
    assert job.summary.cancelled == 1, "Esc did not cancel the run"
    assert "cancelled, best so far" in bpy.context.scene.lightopt.result_text
    assert lightopt_lamp_names(), "a cancelled run keeps its best lamps"
    assert preview._handle is None
    log("Esc stopped the run:", bpy.context.scene.lightopt.result_text)

    # 3. Where the next light would go, for the lamps the stopped run kept.
    with override():
        assert bpy.ops.lightopt.find_candidates() == {"FINISHED"}
    assert bpy.context.scene.lightopt.has_selected_candidate, "no candidate was drawn"
    yield 1.0
    screenshot("candidates.png")

    # 4. Achieved against target as false colour in the Solid viewport.
    scene = bpy.context.scene
    scene.lightopt.show_candidates = False  # the colours, not the arrows
    scene.lightopt.show_ratio = True
    space = window_area()[1].spaces.active
    assert (space.shading.type, space.shading.color_type) == ("SOLID", "VERTEX")
    table = scene.objects["Table.Left"].data
    assert table.color_attributes.active_color.name == "lightopt_ratio"
    assert results.shown is not None and len(results.shown.rows) == 2
    log("false colour:", "; ".join(core_results.table_lines(results.shown.rows)))
    yield 1.0
    screenshot("false_colour.png")

    # 5. A result with spot lamps (issue 14): the light types the run may
    # insert are the registry's option, shown in the panel.
    scene.lightopt.show_ratio = False
    scene.lightopt.show_candidates = True
    lamps.remove_lightopt_lamps(scene)
    for name in ("dynamic_iterations", "adam_iterations"):
        solver.property_unset(name)
    setattr(solver, settings.property_identifier(settings.LIGHT_TYPES), "spot")
    with override():
        assert bpy.ops.lightopt.optimize("INVOKE_DEFAULT") == {"RUNNING_MODAL"}
    while session.job is not None:
        yield 0.1
    made = lamps.lightopt_lamps(scene)
    assert made and all(o.data.type == "SPOT" for o in made), [o.data.type for o in made]
    assert "spot)" in scene.lightopt.result_text, scene.lightopt.result_text
    log("spots:", scene.lightopt.result_text)
    yield 1.0
    screenshot("spots.png")


def driver():
    generator = steps()

    def tick():
        if time.monotonic() - started > TIMEOUT:
            log("timed out")
            finish(1)
        try:
            return next(generator)
        except StopIteration:
            finish(0)
        except Exception:
            traceback.print_exc()
            finish(1)
        return None

    bpy.app.timers.register(tick, first_interval=1.0)


driver()
