"""A screenshot of the false-colour view (achieved / target) of a lit .blend,
as an artist sees it after a run: the 3D View through the scene's camera in
Solid shading with the lightopt_ratio colours (green on target, blue half,
red double, magenta unreachable), in a real window under Xvfb:

    xvfb-run -a -s "-screen 0 1600x900x24" blender --factory-startup LIT.blend \\
        --python blender_scenes/false_colour_view.py -- --out docs/img/living_room_false_colour.png

LIT.blend: what the batch saved (`--out`), whose meshes hold lightopt_ratio.
The window needs a few redraws before it shows the colours, so a timer takes
the screenshot and quits (status 0 when it was saved).
"""
import argparse
import sys
from pathlib import Path

import addon_utils
import bpy

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO / "addon"))
addon_utils.enable("lightopt", default_set=True, handle_error=None)

from lightopt.blender import results  # noqa: E402

SETTLE_SECONDS = 2.0


def view_area():
    window = bpy.context.window_manager.windows[0]
    return window, max((a for a in window.screen.areas if a.type == "VIEW_3D"),
                       key=lambda a: a.width * a.height)


def show(scene) -> None:
    """The biggest 3D View, through the camera, with the ratio colours."""
    window, area = view_area()
    with bpy.context.temp_override(window=window, area=area):
        bpy.ops.screen.screen_full_area()
    window, area = view_area()
    space = area.spaces.active
    space.region_3d.view_perspective = "CAMERA"
    region = next(r for r in area.regions if r.type == "WINDOW")
    with bpy.context.temp_override(window=window, area=area, region=region):
        bpy.ops.view3d.view_center_camera()  # the camera's frame fills the view
    scene.lightopt.show_candidates = False  # the colours, not the arrows
    results.set_false_colour(scene, True)


def shoot(out: Path):
    window, area = view_area()
    out.parent.mkdir(parents=True, exist_ok=True)
    with bpy.context.temp_override(window=window, area=area):
        bpy.ops.screen.screenshot_area(filepath=str(out))
    print(f"false_colour_view: saved {out}")
    sys.stdout.flush()
    import os
    os._exit(0 if out.exists() else 1)


def main(argv) -> None:
    parser = argparse.ArgumentParser(prog="false_colour_view.py", description=__doc__.split("\n")[0])
    parser.add_argument("--out", type=Path, required=True, help="the PNG to write")
    args = parser.parse_args(argv)
    show(bpy.context.scene)
    bpy.app.timers.register(lambda: shoot(args.out.resolve()), first_interval=SETTLE_SECONDS)


main(sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else [])
