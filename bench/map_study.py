"""The method comparison on many OpenArena maps, with reference lines (issue 16).

Every method in the thesis's Quake set-up (bench/study_runs.py,
quake_experiments: 20 effective iterations, 1,600 baseline iterations from a
4 x 5 grid, direct light) on each map; ADAM Dynamic also with the optimiser
changes of issue 16 (insert.power_rule = fit, dynamic.polish, insert.count),
and, given a second build (--before), the solver before them. Reference
lines per map (bench/reference_lines.py): the fixed-position floor for the
median light count of ADAM Dynamic and for 20 lights, all positions at once,
and the map designer's lights where the map has any.

Runs go in priority order (every map's methods first, then the variants)
until --minutes have passed; the report shows what finished and says what
did not. A run already in the work folder is read back (study_runs.Runner).

  /usr/bin/python3 bench/map_study.py --build build [--before ../main/build] [--minutes 60]
"""
import argparse
import json
import os
import statistics
import sys
import time
import zipfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import study_runs  # noqa: E402
from results_md import machine, write_section  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
PK3 = Path("/usr/share/games/openarena/baseoa/pak1-maps.pk3")
# Small to large (docs/BSP_MAPS.md); those with light entities: oa_bases3,
# q3dm6ish, aggressor, kaos.
MAPS = ["fan", "oa_dm7", "oa_bases3", "q3dm6ish", "aggressor", "oa_dm4", "oa_dm1", "dm6ish", "kaos"]
BEGIN, END = "<!-- map_study:begin -->", "<!-- map_study:end -->"
QUAKE = study_runs.flags(adam_step=1, lbfgs_step=1, color="on", merge_enabled=False)
DYNAMIC = ["--method", "dynamic", "--dynamic-iterations", "20", "--insert-threshold", "0.05",
           "--candidates-selection", "roulette"] + QUAKE + ["--dark"]
BASELINE = ["--iterations", "1600", "--grid", "4x5"] + QUAKE
# label -> (arguments, which build[, the run's own label]): the methods, then
# issue 16's changes.
VARIANTS = {
    "ADAM Dynamic": (DYNAMIC, "after"),
    "ADAM": (["--method", "adam"] + BASELINE, "after"),
    "L-BFGS": (["--method", "lbfgs"] + BASELINE, "after"),
    "ADAM Dynamic, all changes": (DYNAMIC + ["--insert-power-rule", "fit", "--dynamic-polish", "200",
                                             "--insert-count", "2", "--insert-separation", "4"], "after"),
    "ADAM Dynamic + fit": (DYNAMIC + ["--insert-power-rule", "fit"], "after"),
    "ADAM Dynamic + polish": (DYNAMIC + ["--dynamic-polish", "200"], "after"),
    "ADAM Dynamic + 2 per iteration": (DYNAMIC + ["--insert-count", "2", "--insert-separation", "4"], "after"),
    "ADAM Dynamic (before)": (DYNAMIC, "before"),
    "L-BFGS (before)": (["--method", "lbfgs"] + BASELINE, "before"),
    "ADAM (before)": (["--method", "adam"] + BASELINE, "before", "ADAM"),
    # The default effects (indirect light where the plan asks for it), on
    # DEFAULT_EFFECTS_MAPS only: a run takes several times as long.
    "ADAM Dynamic, default effects": (DYNAMIC, "after"),
    "ADAM Dynamic, all changes, default effects": (DYNAMIC + ["--insert-power-rule", "fit", "--dynamic-polish",
                                                              "200", "--insert-count", "2",
                                                              "--insert-separation", "4"], "after"),
}
DEFAULT_EFFECTS_MAPS = ["oa_dm4"]
METHODS = ["ADAM Dynamic", "ADAM", "L-BFGS"]


def parse_args():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", type=Path, default=ROOT / "build")
    parser.add_argument("--before", type=Path, help="a build of the solver before issue 16's changes")
    parser.add_argument("--work", type=Path, help="default BUILD/map_study")
    parser.add_argument("--maps", nargs="*", default=MAPS)
    parser.add_argument("--seeds", type=int, nargs="*", default=[1])
    parser.add_argument("--variants", nargs="*", default=list(VARIANTS))
    parser.add_argument("--minutes", type=float, default=60.0, help="start no run after this")
    parser.add_argument("--results", type=Path, default=ROOT / "docs" / "RESULTS.md")
    parser.add_argument("--figures", type=Path, default=ROOT / "docs" / "img")
    parser.add_argument("--report-only", action="store_true", help="read back what ran; run nothing")
    parser.add_argument("--references-only", action="store_true", help="compute the reference lines only")
    return parser.parse_args()


class Scene:
    def __init__(self, name, path):
        self.name, self.path, self.flags = name, path, ["--indirect", "off"]


def extract(maps, folder):
    folder.mkdir(parents=True, exist_ok=True)
    out = {}
    with zipfile.ZipFile(PK3) as pk3:
        for name in maps:
            path = folder / f"{name}.bsp"
            if not path.exists():
                path.write_bytes(pk3.read(f"maps/{name}.bsp"))
            out[name] = Scene(name, path)
    return out


def runs_in_order(scenes, args):
    """(variant, scene, seed): every map's methods before any variant."""
    order = []
    for variant in args.variants:
        if VARIANTS[variant][1] == "before" and not args.before:
            continue
        for name in args.maps:
            scene = scenes[name]
            if "default effects" in variant:
                if name not in DEFAULT_EFFECTS_MAPS:
                    continue
                scene = Scene(name, scene.path)
                scene.flags = []
            for seed in args.seeds:
                order.append((variant, scene, seed))
    return order


def execute(order, runners, deadline, report_only):
    done, skipped = {}, []
    for variant, scene, seed in order:
        arguments, build, *label = VARIANTS[variant]
        run = study_runs.Run(scene, label[0] if label else variant, seed, [arguments])
        runner = runners[build]
        if report_only or time.monotonic() > deadline:
            folder = runner.folder / runner.folder_name(run) / "stage0"
            if not (folder / "report.json").exists():
                skipped.append((variant, scene.name, seed))
                continue
        print(f"map_study: {variant} on {scene.name}, seed {seed}", flush=True)
        done.setdefault((variant, scene.name), []).append(runner.run(run))
    return done, skipped


MOST_LIGHTS = 25  # the floor's light counts: 1 to this


def at_own_positions(m, report):
    """NNLS of powers and colours at the positions of a run's result: what
    better powers and colours alone would gain there."""
    import reference_lines
    positions = [light["position"] for light in json.loads(Path(report).read_text())["result"]["lights"]]
    if not positions:
        return None
    positions = __import__("numpy").array(positions)
    return reference_lines.floor(m, m.columns(positions), positions, 0)["all"]


def references(scenes, done, folder, runner=None):
    """The reference lines of each map (cached in the work folder), and the
    light count each compares at: ADAM Dynamic's median where it ran; with
    a runner, the NNLS optimum at the positions of its first ADAM Dynamic
    result."""
    import reference_lines
    out = {}
    for name, scene in scenes.items():
        cache = folder / f"{name}_references.json"
        if not cache.exists():
            print(f"map_study: reference lines of {name}", flush=True)
            m = reference_lines.Map(scene.path, {"preset": "thesis", "color": "on", "indirect": "off", "up": "z"})
            positions = m.positions()
            cached = {"positions": len(positions),
                      "floor": reference_lines.floor(m, m.columns(positions), positions, MOST_LIGHTS),
                      "designer": reference_lines.designer(m, scene.path)}
            if name in DEFAULT_EFFECTS_MAPS:  # the same positions with the default effects
                m = reference_lines.Map(scene.path, {"preset": "thesis", "color": "on", "up": "z"})
                cached["floor_default_effects"] = reference_lines.floor(m, m.columns(positions), positions,
                                                                        MOST_LIGHTS)
            cache.write_text(json.dumps(cached, indent=1))
        cached = json.loads(cache.read_text())
        dynamic = done.get(("ADAM Dynamic", name))
        count = round(statistics.median(r["lights"] for r in dynamic)) if dynamic else 20
        cached["counts"] = [min(max(count, 1), MOST_LIGHTS), 20]
        if dynamic and runner:
            run = study_runs.Run(scene, "ADAM Dynamic", dynamic[0]["seed"], [VARIANTS["ADAM Dynamic"][0]])
            m = reference_lines.Map(scene.path, {"preset": "thesis", "color": "on", "indirect": "off", "up": "z"})
            cached["own_positions"] = at_own_positions(
                m, runner.folder / runner.folder_name(run) / "stage0" / "report.json")
        out[name] = cached
    return out


def median(runs, key="normalized"):
    return statistics.median(r[key] for r in runs)


def pct(x):
    return f"{100 * x:.1f}%"


def table(maps, done, refs):
    lines = ["| map | vertices | " + " | ".join(METHODS) + " | floor, same count | floor, 20 | floor, all | "
             "NNLS at ADAM Dynamic's positions | designer's lights |", "|---|---:|" + "---:|" * (len(METHODS) + 5)]
    for name in maps:
        if ("ADAM Dynamic", name) not in done:
            continue
        cells = []
        for method in METHODS:
            runs = done.get((method, name))
            cells.append(f"{pct(median(runs))} ({round(median(runs, 'lights'))})" if runs else "not run")
        ref = refs.get(name)
        if ref:
            count = str(ref["counts"][0])
            cells += [f"{pct(ref['floor'][count]['normalized'])} ({ref['floor'][count]['lights']})",
                      f"{pct(ref['floor']['20']['normalized'])}",
                      f"{pct(ref['floor']['all']['normalized'])} ({ref['floor']['all']['lights']} of "
                      f"{ref['positions']})",
                      pct(ref["own_positions"]["normalized"]) if ref.get("own_positions") else "-",
                      f"{pct(ref['designer']['normalized'])} ({ref['designer']['lights']})" if ref["designer"]
                      else "none in the map"]
        else:
            cells += ["-"] * 5
        vertices = done[("ADAM Dynamic", name)][0]["vertices"]
        lines.append(f"| {name} | {vertices} | " + " | ".join(cells) + " |")
    overall = []
    for method in METHODS:
        values = [median(done[(method, n)]) for n in maps if (method, n) in done]
        overall.append(f"{pct(statistics.median(values))} ({len(values)} maps)" if values else "-")
    lines.append("| **median over maps** | | " + " | ".join(overall) + " | | | | | |")
    return lines


def variant_table(maps, done):
    shown = [v for v in VARIANTS if "default effects" not in v and any((v, n) in done for n in maps)]
    lines = ["| map | " + " | ".join(shown) + " |", "|---|" + "---:|" * len(shown)]
    for name in maps:
        if not any((v, name) in done for v in shown):
            continue
        cells = []
        for v in shown:
            runs = done.get((v, name))
            cells.append(f"{pct(median(runs))} ({round(median(runs, 'lights'))}, {median(runs, 'wall'):.0f} s)"
                         if runs else "not run")
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    return lines


def goals(maps, done, refs):
    lines = []
    for dynamic in ("ADAM Dynamic", "ADAM Dynamic, all changes"):
        below, near = [], []
        for name in maps:
            dyn, adam, lbfgs = done.get((dynamic, name)), done.get(("ADAM", name)), done.get(("L-BFGS", name))
            if dyn and adam and lbfgs:
                below.append((name, median(dyn) < min(median(adam), median(lbfgs))))
            if dyn and name in refs:
                count = str(min(round(median(dyn, "lights")), MOST_LIGHTS))
                near.append((name, median(dyn) - refs[name]["floor"][count]["normalized"]))
        if not below and not near:
            continue
        met = below and all(ok for _, ok in below)
        lines.append(f"- {dynamic}: median below both baselines on every map: **{'met' if met else 'not met'}** "
                     f"({sum(ok for _, ok in below)} of {len(below)} maps with all three methods; missed on "
                     f"{', '.join(n for n, ok in below if not ok) or 'none'}).")
        within = [n for n, gap in near if gap <= 0.05]
        lines.append(f"- {dynamic}: within 5 points of the fixed-position floor at its light count (at most "
                     f"{MOST_LIGHTS}): **{'met' if near and len(within) == len(near) else 'not met'}** "
                     f"({len(within)} of {len(near)} maps; ADAM Dynamic minus floor: "
                     + ", ".join(f"{n} {100 * g:+.1f}" for n, g in near) + " points).")
    for name in DEFAULT_EFFECTS_MAPS:
        runs = [r for v in ("ADAM Dynamic, default effects", "ADAM Dynamic, all changes, default effects")
                for r in done.get((v, name), [])]
        if runs:
            best = min(median(done[(v, name)]) for v in ("ADAM Dynamic, default effects",
                                                          "ADAM Dynamic, all changes, default effects")
                       if (v, name) in done)
            lines.append(f"- {name} below 50% with the default effects: **{'met' if best < 0.5 else 'not met'}** "
                         f"(best median {pct(best)}).")
    return lines


def effects_lines(done, refs):
    lines = []
    for name in DEFAULT_EFFECTS_MAPS:
        for variant in ("ADAM Dynamic, default effects", "ADAM Dynamic, all changes, default effects"):
            runs = done.get((variant, name))
            if runs:
                lines.append(f"- {name}, {variant}: {pct(median(runs))} ({round(median(runs, 'lights'))} lights, "
                             f"{median(runs, 'wall'):.0f} s)")
        floor = refs.get(name, {}).get("floor_default_effects")
        if floor:
            count = str(refs[name]["counts"][0])
            lines.append(f"- {name}, fixed-position floor with the default effects: {pct(floor[count]['normalized'])} "
                         f"at {count} lights, {pct(floor['20']['normalized'])} at 20, "
                         f"{pct(floor['all']['normalized'])} with every position")
    return lines or ["Not run in the time given."]


def figure(maps, done, refs, folder):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    shown = [n for n in maps if ("ADAM Dynamic", n) in done]
    fig, ax = plt.subplots(figsize=(max(6, 1.3 * len(shown)), 4.5))
    colours = {"ADAM Dynamic": "tab:blue", "ADAM": "tab:orange", "L-BFGS": "tab:green",
               "ADAM Dynamic, all changes": "tab:purple"}
    for i, name in enumerate(shown):
        for k, (method, colour) in enumerate(colours.items()):
            runs = done.get((method, name))
            if runs:
                ax.scatter([i + 0.12 * (k - 1.5)] * len(runs), [100 * r["normalized"] for r in runs], color=colour,
                           label=method if i == 0 else None, s=18)
        ref = refs.get(name)
        if ref:
            count = str(ref["counts"][0])
            ax.hlines(100 * ref["floor"][count]["normalized"], i - 0.4, i + 0.4, colors="black",
                      label="floor at ADAM Dynamic's light count" if i == 0 else None)
            ax.hlines(100 * ref["floor"]["all"]["normalized"], i - 0.4, i + 0.4, colors="grey", linestyles=":",
                      label="floor, every fixed position" if i == 0 else None)
            if ref["designer"]:
                ax.hlines(100 * ref["designer"]["normalized"], i - 0.4, i + 0.4, colors="red", linestyles="--",
                          label="designer's lights (best scale)" if not any(
                              refs.get(n, {}).get("designer") for n in shown[:i]) else None)
    ax.set_xticks(range(len(shown)), shown, rotation=30)
    ax.set_ylabel("best normalised objective (%)")
    ax.set_title("OpenArena maps, thesis Quake set-up, direct light")
    ax.legend(fontsize=7)
    fig.tight_layout()
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "map_study.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def variants_intro(args):
    changes = ("`fit` = `insert.power_rule fit`, `polish` = `dynamic.polish 200`, `2 per iteration` = "
               "`insert.count 2, insert.separation 4` (m); `all changes` = all three.")
    before = (f"\"before\": the build in {args.before}, the solver before issue 16's changes; "
              if args.before else "")
    return before + changes + " Cells: median objective (lights, wall time)."


def write(args, done, skipped, refs, elapsed):
    maps = args.maps
    image = figure(maps, done, refs, args.figures)
    lines = [BEGIN, "## Many maps, with reference lines (issue 16)", "",
             f"Made by `bench/map_study.py`"
             f"{' (--report-only: the runs read back from its work folder)' if args.report_only else f' in {elapsed / 60:.1f} min'}"
             f" on {machine()} (a shared machine: "
             f"times are upper bounds); seeds {args.seeds}. Set-up: the thesis's Quake runs (20 effective "
             "iterations; ADAM and L-BFGS 1,600 iterations from a 4 x 5 grid; thesis preset, colour on, no "
             "merging, direct light). Cells: median normalised objective (median light count). Floors: the "
             "exact optimum of powers and colours at fixed free-space positions (a 12 x 12 grid and 200 "
             "insertion candidates; per-channel NNLS, bench/reference_lines.py), for ADAM Dynamic's light "
             "count, for 20 lights (forward selection, so an upper bound on the best subset) and for every "
             "position at once; and the NNLS optimum of powers and colours at the positions ADAM Dynamic's "
             "result holds (what better powers and colours alone would gain). Designer's lights: the map's `light` entities at the best single scale "
             "(q3map2's units have no watts).", ""]
    lines += table(maps, done, refs)
    lines += ["", f"![map study]({os.path.relpath(image, args.results.parent)})", "",
              "### The optimiser changes, measured", "", variants_intro(args), ""]
    lines += variant_table(maps, done)
    lines += ["", "### With the default effects (indirect light where the plan asks for it)", ""]
    lines += effects_lines(done, refs)
    lines += ["", "### Goals", ""] + goals(maps, done, refs)
    if skipped:
        lines += ["", "Not run in the time given: " + "; ".join(f"{v} on {m} (seed {s})" for v, m, s in skipped)
                  + "."]
    lines += ["", END]
    write_section(args.results, BEGIN, END, "\n".join(lines) + "\n")


def main():
    args = parse_args()
    work = (args.work or args.build / "map_study").resolve()
    cli = (args.build / "native" / "lightopt").resolve()
    os.environ.setdefault("LIGHTOPT_LIBRARY", str(cli.parent / "liblightopt.so"))
    scenes = extract(args.maps, work / "maps")
    runners = {"after": study_runs.Runner(cli, work / "runs")}
    if args.before:
        runners["before"] = study_runs.Runner((args.before / "native" / "lightopt").resolve(), work / "runs_before")
    started = time.monotonic()
    if args.references_only:
        references(scenes, {}, work)
        return
    done, skipped = execute(runs_in_order(scenes, args), runners, started + 60 * args.minutes, args.report_only)
    refs = references(scenes, done, work, runners["after"])
    write(args, done, skipped, refs, time.monotonic() - started)
    print(f"map_study: {sum(len(v) for v in done.values())} runs; {len(skipped)} not run")


if __name__ == "__main__":
    main()
