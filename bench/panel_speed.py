"""The panel against the batch: the same Optimise from the lightopt panel
(modal, worker thread, progress and preview in a window) and through the
synchronous path that addon/lightopt/batch.py runs, in one Blender session,
alternating, on the small office:

    xvfb-run -a -s "-screen 0 1600x900x24" blender --factory-startup \\
        --python bench/panel_speed.py -- [docs/RESULTS.md] [--pairs N]

A first synchronous run makes the geometry that every later press keeps
(the add-on's geometry cache), so each timed run does the same work: the
same lights, seed and settings; only the path differs. Before each timed
run the window draws what the last one changed, so that no run pays for
the frames of the one before. Writes the
panel_speed section of the results file. Blender's exit status does not
follow exceptions in timers, so the script exits itself (1 on failure).
"""
import os
import statistics
import sys
import time
import traceback
from pathlib import Path

import addon_utils
import bpy

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "addon"))
sys.path.insert(0, str(REPO / "blender_scenes"))
sys.path.insert(0, str(REPO / "bench"))
arguments = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
PAIRS = int(arguments[arguments.index("--pairs") + 1]) if "--pairs" in arguments else 3
RESULTS = next((Path(a) for a in arguments if a.endswith(".md")), REPO / "docs" / "RESULTS.md")
BEGIN, END = "<!-- panel_speed:begin -->", "<!-- panel_speed:end -->"

bpy.context.preferences.view.show_splash = False
addon_utils.enable("lightopt", default_set=True, handle_error=None)

import results_md  # noqa: E402
import small_office  # noqa: E402
from lightopt.blender import session, solve  # noqa: E402


viewport_draws = [0]


def _count_draw():
    viewport_draws[0] += 1


bpy.types.SpaceView3D.draw_handler_add(_count_draw, (), "WINDOW", "POST_PIXEL")


def settle():
    """Waits until the window has drawn what the last run changed (with
    software OpenGL, the first frame of new lamps costs seconds of CPU), so
    that no run pays for the frames of the one before it."""
    for area in bpy.context.window_manager.windows[0].screen.areas:
        area.tag_redraw()
    drawn = viewport_draws[0]
    while viewport_draws[0] == drawn:
        yield 0.1
    while True:  # until no frame comes for two seconds
        drawn = viewport_draws[0]
        yield 2.0
        if viewport_draws[0] == drawn:
            return


def log(*parts):
    print("panel_speed:", *parts, flush=True)


def override():
    window = bpy.context.window_manager.windows[0]
    area = max((a for a in window.screen.areas if a.type == "VIEW_3D"),
               key=lambda a: a.width * a.height)
    region = next(r for r in area.regions if r.type == "WINDOW")
    return bpy.context.temp_override(window=window, area=area, region=region)


def load_average() -> str:
    return " ".join(Path("/proc/loadavg").read_text().split()[:3])


def synchronous_run() -> tuple[float, float]:
    """(wall seconds of the press, the run's own seconds)."""
    start = time.perf_counter()
    solve.optimise_synchronously(bpy.context)
    return time.perf_counter() - start, session.last_run.run.summary().wall_seconds


def steps():
    """Each yield waits that many seconds (the window's event loop runs)."""
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    small_office.build(bpy.context.scene)
    yield 0.5
    vertices = solve.gather_scene(bpy.context).arrays.vertex_count
    warm_up = synchronous_run()
    log(f"warm-up (new geometry): {warm_up[0]:.2f} s")
    panel, batch = [], []
    for pair in range(PAIRS):
        yield from settle()
        start = time.perf_counter()
        with override():
            assert bpy.ops.lightopt.optimize("INVOKE_DEFAULT") == {"RUNNING_MODAL"}
        while session.job is not None:
            yield 0.01
        panel.append((time.perf_counter() - start, session.last_run.run.summary().wall_seconds))
        yield from settle()
        batch.append(synchronous_run())
        log(f"pair {pair + 1}: panel {panel[-1][0]:.2f} s (run {panel[-1][1]:.2f} s), "
            f"batch {batch[-1][0]:.2f} s (run {batch[-1][1]:.2f} s)")
    p = statistics.median(t for t, _ in panel)
    b = statistics.median(t for t, _ in batch)
    ratio = p / b
    log(f"median panel {p:.2f} s, batch {b:.2f} s, ratio {ratio:.2f}")
    results_md.write_section(RESULTS, BEGIN, END, "\n".join([BEGIN,
        "## The panel against the batch (panel_speed, issue 17)", "",
        f"`bench/panel_speed.py` in Debian's Blender {bpy.app.version_string} under Xvfb (software "
        f"OpenGL), on the small office ({vertices} vertices), default settings; load average "
        f"{load_average()} at the end (a machine shared with other builds). An Optimise pressed in "
        "the panel (modal: worker thread, timer, progress, the lights drawn as they move) against "
        "the synchronous path that `addon/lightopt/batch.py` runs, alternating in one session, "
        f"both on the kept geometry; medians of {PAIRS} pairs, from the press to the lamps in the "
        "scene.", "",
        "| path | press to result | the run itself |", "|---|---|---|",
        f"| panel (modal) | {p:.2f} s | {statistics.median(r for _, r in panel):.2f} s |",
        f"| batch (synchronous) | {b:.2f} s | {statistics.median(r for _, r in batch):.2f} s |",
        f"| panel / batch | {ratio:.2f}x | |", "", END]) + "\n")
    log("written", RESULTS)


def driver():
    generator = steps()

    def tick():
        try:
            return next(generator)
        except StopIteration:
            sys.stdout.flush()
            os._exit(0)
        except Exception:
            traceback.print_exc()
            sys.stdout.flush()
            os._exit(1)

    bpy.app.timers.register(tick, first_interval=1.0)


driver()
