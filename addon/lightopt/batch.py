"""lightopt batch: optimise the lighting of a .blend without a window.

    blender -b SCENE.blend --factory-startup --python-exit-code 1 \\
        --python addon/lightopt/batch.py -- \\
        [--method dynamic|adam|lbfgs] [--seed N] [--set NAME=VALUE ...] \\
        [--user-lamps fixed|optimise] [--continue] [--grid NXxNY [--grid-power W]] \\
        [--out LIT.blend] [--report REPORT.json] [--log LOG.csv] \\
        [--render RENDER.png [--samples N] [--resolution W H]]

It runs the same synchronous path as the Optimise button in `blender -b`
(timers and modal operators never run there): the panel's settings saved in
the file, then --method, --seed and every --set NAME=VALUE (any option that
`lightopt options` lists) on top. The result's lamps go into the scene; the
report JSON (lo_run_write_report), the log CSV (lo_run_write_log), the lit
.blend and a Cycles render are written where asked.

Exit status: 0 on success; 1 with a message naming the problem (no target,
no mesh, a bad setting, a native error); 2 for a bad command line. Pass
--python-exit-code 1 so that an unexpected Python error also exits 1.

The add-on is imported from the folder this script lives in, so it works
from a checkout and from an installed copy alike.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import addon_utils  # noqa: E402
import bpy  # noqa: E402

PROGRAM = "lightopt-batch"


def grid_size(text: str) -> tuple[int, int]:
    """'5x5' -> (5, 5), as the lightopt CLI's --grid."""
    nx, x, ny = text.lower().partition("x")
    if not (x and nx.isdigit() and ny.isdigit() and int(nx) > 0 and int(ny) > 0):
        raise argparse.ArgumentTypeError(f"{text!r} is not a grid like 5x5")
    return int(nx), int(ny)


def parse_arguments(argv: list[str]) -> argparse.Namespace:
    parser = argparse.ArgumentParser(prog=PROGRAM, description="Optimise the lighting of the "
                                     "open .blend (run inside blender -b).")
    parser.add_argument("--method", choices=("dynamic", "adam", "lbfgs"))
    parser.add_argument("--seed", type=int)
    parser.add_argument("--set", dest="settings", action="append", default=[],
                        metavar="NAME=VALUE", help="any solver option, e.g. adam.step=0.2")
    parser.add_argument("--user-lamps", choices=("fixed", "optimise"),
                        help="your point lamps: light the scene unchanged, or be optimised")
    parser.add_argument("--continue", dest="continue_previous", action="store_true",
                        help="start from the lamps lightopt made before")
    parser.add_argument("--grid", type=grid_size, metavar="NXxNY",
                        help="start with a grid of lamps, e.g. 5x5 (ADAM and L-BFGS need a start)")
    parser.add_argument("--grid-power", type=float, metavar="W", help="power of each grid lamp")
    parser.add_argument("--out", type=Path, help="save the lit scene as this .blend")
    parser.add_argument("--report", type=Path, help="write the run's report (JSON)")
    parser.add_argument("--log", type=Path, help="write the run's log (CSV)")
    parser.add_argument("--render", type=Path, help="render the result with Cycles (PNG)")
    parser.add_argument("--samples", type=int, default=16)
    parser.add_argument("--resolution", type=int, nargs=2, default=(960, 540), metavar=("W", "H"))
    args = parser.parse_args(argv)
    overrides = {}
    for item in args.settings:
        name, equals, value = item.partition("=")
        if not equals or not name:
            parser.error(f"--set {item!r}: expected NAME=VALUE")
        overrides[name.strip()] = value.strip()
    if args.method:
        overrides["method"] = args.method
    if args.seed is not None:
        overrides["seed"] = str(args.seed)
    args.overrides = overrides
    return args


def render(scene, path: Path, samples: int, resolution) -> None:
    scene.render.engine = "CYCLES"
    scene.cycles.samples = samples
    scene.cycles.use_denoising = False  # Debian's Blender has no OpenImageDenoise
    # A preview: clamping indirect light trades a little bias for far less
    # noise at few samples.
    scene.cycles.sample_clamp_indirect = 1.0
    scene.render.resolution_x, scene.render.resolution_y = resolution
    scene.render.resolution_percentage = 100
    scene.render.image_settings.file_format = "PNG"
    scene.render.filepath = str(path.resolve())
    if scene.camera is None:
        raise RuntimeError("the scene has no camera to render with")
    bpy.ops.render.render(write_still=True)


def run(args: argparse.Namespace) -> None:
    from lightopt.blender import lamps, session, solve
    from lightopt.core import files

    context = bpy.context
    props = context.scene.lightopt
    if args.user_lamps:
        props.user_lamps = "OPTIMISE" if args.user_lamps == "optimise" else "FIXED"
    if args.continue_previous:
        props.continue_previous = True
    if args.grid:
        props.start_grid = args.grid
    if args.grid_power is not None:
        props.start_power = args.grid_power
    print(f"{PROGRAM}: optimising {bpy.data.filepath or 'the open scene'}", flush=True)
    text, prepared = solve.optimise_synchronously(
        context, args.overrides, report=lambda p: print(f"{PROGRAM}: {p.describe()}", flush=True))
    for message in prepared.messages:
        print(f"{PROGRAM}: warning: {message}")
    print(f"{PROGRAM}: {text}")
    for line in session.last_run.effects:
        print(f"{PROGRAM}: effects: {line}")
    for lamp in lamps.lightopt_lamps(context.scene):
        x, y, z = lamp.matrix_world.translation
        print(f"{PROGRAM}:   {lamp.name}: ({x:.3f}, {y:.3f}, {z:.3f}) m, "
              f"{lamp.data.energy:.3f} W, colour ({', '.join(f'{c:.3f}' for c in lamp.data.color)})")
    last = session.last_run.run
    for path, write, what in ((args.report, last.write_report, "report"),
                              (args.log, last.write_log, "log")):
        if path:
            path.parent.mkdir(parents=True, exist_ok=True)
            write(path.resolve())
            print(f"{PROGRAM}: wrote the {what} {path}")
    # Whole or not at all, as the library's report and log (core/files.py).
    if args.out:
        # Blender raises RuntimeError when its own save fails.
        files.replace_whole(args.out, lambda temporary: bpy.ops.wm.save_as_mainfile(
            filepath=str(temporary), copy=True))
        print(f"{PROGRAM}: saved {args.out}")
    if args.render:
        # Blender only prints a failed image write: the PNG's end says.
        files.replace_whole(args.render, lambda temporary: render(
            context.scene, temporary, args.samples, args.resolution), files.ends_with(files.PNG_END))
        print(f"{PROGRAM}: rendered {args.render}")


def main(argv: list[str]) -> int:
    args = parse_arguments(argv)
    if not addon_utils.check("lightopt")[1]:
        addon_utils.enable("lightopt", default_set=False, handle_error=None)
    from lightopt.blender.session import UserError
    from lightopt.core.native import LightoptError
    try:
        run(args)
    except (UserError, LightoptError, RuntimeError, OSError) as error:
        print(f"{PROGRAM}: error: {error}", file=sys.stderr, flush=True)
        return 1
    return 0


if __name__ == "__main__":
    status = main(sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else [])
    if status:
        raise SystemExit(status)
