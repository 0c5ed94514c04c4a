"""lightopt batch: optimise the lighting of a .blend without a window.

    blender -b SCENE.blend --factory-startup --python-exit-code 1 \\
        --python addon/lightopt/batch.py -- OPTIONS
    python -m lightopt.batch SCENE.blend OPTIONS     (the bpy wheel, addon/ on
                                                      PYTHONPATH or the cwd)
    OPTIONS: [--method dynamic|adam|lbfgs] [--seed N] [--set NAME=VALUE ...] \\
        [--user-lamps fixed|optimize] [--continue] [--grid NXxNY [--grid-power POWER]] [--task PRESET] \
        [--mount OBJECT=ceiling|wall|region|none ...] [--lock LAMP=position|power|all ...] \
        [--out LIT.blend] [--report REPORT.json] [--log LOG.csv] \\
        [--render RENDER.png [--samples N] [--resolution W H]]

Both take the same options and print the same lines; the scene is Blender's
command line's .blend, or the SCENE.blend given first (which python -m needs).

It runs the same synchronous path as the Optimise button in `blender -b`
(timers and modal operators never run there): the panel's settings saved in
the file, then --method, --seed and every --set NAME=VALUE (any option that
`lightopt options` lists) on top. --mount and --lock set what the panel's
Mounting and Limits sets per object (Object.lightopt_mount, the lamp's Lock
Position / Lock Power), saved with --out. The result's lamps go into the scene; the
report JSON (lo_run_write_report, with the add-on's per-object table), the
log CSV (lo_run_write_log), the lit .blend and a Cycles render are written
where asked.

Exit status: 0 on success; 1 with a message naming the problem (no target,
no mesh, a bad setting, a native error, a Blender whose Python cannot import
numpy); 2 for a bad command line. Pass --python-exit-code 1 to Blender so
that an unexpected Python error also exits 1 (python -m does that anyway).

As a script, the add-on is imported from the folder this script lives in, so
it works from a checkout and from an installed copy alike.
"""
from __future__ import annotations

import argparse
import importlib
import sys
from pathlib import Path

if not __package__:  # blender --python batch.py: the add-on is this file's folder
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import bpy  # noqa: E402  (first: the bpy wheel puts addon_utils on sys.path)

import addon_utils  # noqa: E402

PROGRAM = "lightopt-batch"
ADDON = __package__ or "lightopt"
# The bpy wheel has no Blender binary: python -m passes the options directly.
BPY_MODULE = not bpy.app.binary_path


def grid_size(text: str) -> tuple[int, int]:
    """'5x5' -> (5, 5), as the lightopt CLI's --grid."""
    nx, x, ny = text.lower().partition("x")
    if not (x and nx.isdigit() and ny.isdigit() and int(nx) > 0 and int(ny) > 0):
        raise argparse.ArgumentTypeError(f"{text!r} is not a grid like 5x5")
    return int(nx), int(ny)


MOUNTS = ("ceiling", "wall", "region", "none")
LOCKS = ("position", "power", "all")


def object_setting(choices):
    """'NAME=VALUE' with VALUE one of choices, as (NAME, VALUE)."""
    def parse(text: str) -> tuple[str, str]:
        name, equals, value = text.rpartition("=")
        if not equals or not name or value not in choices:
            raise argparse.ArgumentTypeError(f"{text!r} is not NAME={'|'.join(choices)}")
        return name, value
    return parse


def mark_objects(scene, mounts, locks) -> None:
    """--mount and --lock on the scene's objects; a name that is no mesh
    (or no lamp) is an error naming it."""
    for name, kind in mounts:
        obj = scene.objects.get(name)
        if obj is None or obj.type != "MESH":
            raise RuntimeError(f"--mount {name}={kind}: the scene has no mesh object {name!r}")
        obj.lightopt_mount = kind.upper()
    for name, what in locks:
        obj = scene.objects.get(name)
        if obj is None or obj.type != "LIGHT":
            raise RuntimeError(f"--lock {name}={what}: the scene has no lamp {name!r}")
        obj.lightopt_lock_position = obj.lightopt_lock_position or what in ("position", "all")
        obj.lightopt_lock_power = obj.lightopt_lock_power or what in ("power", "all")


def option_registry():
    """The library's typed options, or None when it does not load (the run
    then fails with the load error and its fix)."""
    native, settings = (importlib.import_module(f"{ADDON}.core.{name}")
                        for name in ("native", "settings"))
    try:
        return settings.registry_from(native.load().options_json())
    except native.LibraryNotFound:
        return None


def seed(text: str) -> str:
    """An unsigned 64-bit seed, as the library's option 'seed'."""
    settings = importlib.import_module(f"{ADDON}.core.settings")
    try:
        return str(settings.parse_seed(text))
    except ValueError as error:
        raise argparse.ArgumentTypeError(str(error)) from error


def parse_arguments(argv: list[str], registry=None) -> argparse.Namespace:
    """The command line; with the library's registry, --method's choices
    and --set's names are the registry's."""
    settings = importlib.import_module(f"{ADDON}.core.settings")
    parser = argparse.ArgumentParser(prog=PROGRAM, description="Optimize the lighting of a "
                                     ".blend (inside blender -b, or python -m with the bpy wheel).")
    parser.add_argument("scene", nargs="?", type=Path,
                        help="the .blend to open (needed with python -m; blender -b opens "
                        "the one on its own command line)")
    methods = [value for value, _ in registry["method"].choices] if registry else None
    parser.add_argument("--method", choices=methods)
    parser.add_argument("--seed", type=seed, help="0 to 2^64 - 1")
    parser.add_argument("--set", dest="settings", action="append", default=[],
                        metavar="NAME=VALUE", help="any solver option, e.g. adam.step=0.2")
    parser.add_argument("--user-lamps", choices=("fixed", "optimize", "optimise"),
                        help="your lamps: light the scene unchanged, or be optimized "
                        "(optimise: the same, as earlier releases spelled it)")
    parser.add_argument("--continue", dest="continue_previous", action="store_true",
                        help="start from the lamps lightopt made before")
    parser.add_argument("--grid", type=grid_size, metavar="NXxNY",
                        help="start with a grid of lamps, e.g. 5x5 (ADAM and L-BFGS need a start)")
    parser.add_argument("--grid-power", metavar="POWER",
                        help=f"power of each grid lamp in the setting units (the option "
                        f"{settings.GRID_POWER}; W with --set preset=thesis)")
    parser.add_argument("--task", metavar="PRESET",
                        help="Illuminance mode at an EN 12464-1 task area's maintained illuminance "
                        "(lightopt tasks lists them: office.writing is 500 lx)")
    parser.add_argument("--mount", action="append", default=[], type=object_setting(MOUNTS),
                        metavar="OBJECT=KIND", help="mark a mesh as a mounting ceiling, wall or "
                        "region (or none), as the panel does; repeatable")
    parser.add_argument("--lock", action="append", default=[], type=object_setting(LOCKS),
                        metavar="LAMP=WHAT", help="lock a lamp's position, power or all; repeatable")
    parser.add_argument("--out", type=Path, help="save the lit scene as this .blend")
    parser.add_argument("--report", type=Path, help="write the run's report (JSON)")
    parser.add_argument("--log", type=Path, help="write the run's log (CSV)")
    parser.add_argument("--render", type=Path, help="render the result with Cycles (PNG)")
    parser.add_argument("--samples", type=int, default=16)
    parser.add_argument("--resolution", type=int, nargs=2, default=(960, 540), metavar=("W", "H"))
    args = parser.parse_args(argv)
    if BPY_MODULE and args.scene is None:
        parser.error("name the .blend to optimize: python -m lightopt.batch SCENE.blend ...")
    overrides = {}
    for item in args.settings:
        name, equals, value = item.partition("=")
        if not equals or not name:
            parser.error(f"--set {item!r}: expected NAME=VALUE")
        if registry is not None and name.strip() not in registry:
            parser.error(f"--set {item!r}: no option {name.strip()!r} (see lightopt options)")
        overrides[name.strip()] = value.strip()
    if args.method:
        overrides["method"] = args.method
    if args.seed is not None:
        overrides["seed"] = args.seed
    if args.grid_power is not None:
        overrides[settings.GRID_POWER] = args.grid_power
    args.overrides = overrides
    return args


def has_denoiser() -> bool:
    """Whether this Blender's Cycles was built with OpenImageDenoise (the
    CPU denoiser; Debian's 3.4 is not)."""
    import _cycles
    return bool(getattr(_cycles, "with_openimagedenoise", False))


def render(scene, path: Path, samples: int, resolution) -> None:
    scene.render.engine = "CYCLES"
    scene.cycles.samples = samples
    scene.cycles.use_denoising = has_denoiser()
    if scene.cycles.use_denoising:
        scene.cycles.denoiser = "OPENIMAGEDENOISE"
    denoised = ("denoised (OpenImageDenoise)" if scene.cycles.use_denoising
                else "not denoised: this Blender's Cycles has no denoiser")
    print(f"{PROGRAM}: render: {samples} samples, {denoised}", flush=True)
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


def write_report(run, path: Path) -> None:
    """The run's report (lo_run_write_report) with what the add-on adds: the
    per-object table ("objects"), the unreachable targets ("unlit"), the
    effects plan in one line and the story of the iterations."""
    import json
    results, session = (importlib.import_module(f"{ADDON}.blender.{name}")
                        for name in ("results", "session"))
    core_results = importlib.import_module(f"{ADDON}.core.results")
    run.write_report(path)
    report = json.loads(path.read_text())
    report["objects"] = core_results.table_report(results.shown.rows)
    report["unlit"] = results.shown.unlit
    report["effects_line"] = session.last_run.effects_line
    report["story"] = session.last_run.story
    report["messages"] = session.last_run.messages
    files = importlib.import_module(f"{ADDON}.core.files")
    files.replace_whole(path, lambda temporary: temporary.write_text(json.dumps(report, indent=2)))


def run(args: argparse.Namespace) -> None:
    lamps, results, session, solve = (importlib.import_module(f"{ADDON}.blender.{name}")
                                      for name in ("lamps", "results", "session", "solve"))
    core_results, files = (importlib.import_module(f"{ADDON}.core.{name}") for name in ("results", "files"))
    if args.scene is not None:
        bpy.ops.wm.open_mainfile(filepath=str(args.scene))
    context = bpy.context
    props = context.scene.lightopt
    if args.user_lamps:
        props.user_lamps = "FIXED" if args.user_lamps == "fixed" else "OPTIMISE"
    if args.continue_previous:
        props.continue_previous = True
    if args.grid:
        props.start_grid = args.grid
    if args.task:
        importlib.import_module(f"{ADDON}.blender.properties").apply_task_preset(props, args.task)
        print(f"{PROGRAM}: task {args.task}: target {props.target_strength:.0f} lx", flush=True)
    mark_objects(context.scene, args.mount, args.lock)
    print(f"{PROGRAM}: optimizing {bpy.data.filepath or 'the open scene'}", flush=True)
    text, prepared = solve.optimise_synchronously(
        context, args.overrides, report=lambda p: print(f"{PROGRAM}: {p.describe()}", flush=True))
    for message in prepared.messages:
        print(f"{PROGRAM}: warning: {message}")
    print(f"{PROGRAM}: {text}")
    print(f"{PROGRAM}: {session.last_run.effects_line}")
    for line in session.last_run.effects:
        print(f"{PROGRAM}: effects: {line}")
    for line in session.last_run.story:
        print(f"{PROGRAM}:   {line}")
    for line in core_results.table_lines(results.shown.rows):
        print(f"{PROGRAM}: achieved: {line}")
    for lamp in lamps.lightopt_lamps(context.scene):
        x, y, z = lamp.matrix_world.translation
        print(f"{PROGRAM}:   {lamp.name}: {lamp.data.type.lower()} at ({x:.3f}, {y:.3f}, "
              f"{z:.3f}) m, "
              f"{lamp.data.energy:.3f} W, color ({', '.join(f'{c:.3f}' for c in lamp.data.color)})")
    last = session.last_run.run
    for path, write, what in ((args.report, lambda p: write_report(last, p), "report"),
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
        advice = core_results.exposure_advice(results.shown.mean_radiance)
        if advice:
            print(f"{PROGRAM}: render: {advice}", flush=True)
        # Blender only prints a failed image write: the PNG's end says.
        files.replace_whole(args.render, lambda temporary: render(
            context.scene, temporary, args.samples, args.resolution), files.ends_with(files.PNG_END))
        print(f"{PROGRAM}: rendered {args.render}")


def fail(error) -> int:
    print(f"{PROGRAM}: error: {error}", file=sys.stderr, flush=True)
    return 1


def main(argv: list[str]) -> int:
    launch = importlib.import_module(f"{ADDON}.core.launch")
    try:
        launch.check_numpy()  # Debian's Blender started from another Python
    except ImportError as error:
        return fail(error)
    args = parse_arguments(argv, option_registry())
    if not addon_utils.check(ADDON)[1]:
        addon_utils.enable(ADDON, default_set=False, handle_error=None)
    user_error = importlib.import_module(f"{ADDON}.blender.session").UserError
    native_error = importlib.import_module(f"{ADDON}.core.native").LightoptError
    try:
        run(args)
    except (user_error, native_error, RuntimeError, OSError) as error:
        return fail(error)
    return 0


def command_line() -> list[str]:
    """The batch's own arguments: after Blender's `--`, or python -m's."""
    if "--" in sys.argv:
        return sys.argv[sys.argv.index("--") + 1:]
    return sys.argv[1:] if BPY_MODULE else []


if __name__ == "__main__":
    status = main(command_line())
    if status:
        raise SystemExit(status)
