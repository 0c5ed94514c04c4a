"""Accuracy against time: every setting that trades one for the other.

Per scene, one light set (the ADAM Dynamic result of the scene's standard
run) is evaluated under each setting and under a high-accuracy reference:
  - evaluation error: relative RMS error of the radiance of the weighted
    vertices, and relative error of the gradient, against the reference;
  - time per evaluation (with gradient), median of repeats, through the C ABI;
  - full runs: the ADAM Dynamic run under the setting, its wall time, and the
    normalised objective of its lights measured under the reference settings
    (what the setting costs in the final result).
Target resolution is a property of the mesh: runs on the multi-floor office
built with coarser and finer cells, their lights measured on the finest mesh.
Peak memory per vertex and per light: straight-line fits of the peak RSS of
runs over meshes of several sizes and over grids of several light counts.
"""
import copy
import statistics
import subprocess
import time
from dataclasses import dataclass

import numpy as np

import study_runs
from study_bridge import native


@dataclass
class Setting:
    name: str      # shown in the table and the legend
    values: list   # (label, {option: value}) pairs, each applied over the defaults
    default: str   # the label of the default
    why: str       # why the default is what it is


def available_options(cli):
    listing = subprocess.run([str(cli), "options"], capture_output=True, text=True, check=True).stdout
    return {line.split()[0]: line.split()[1] for line in listing.splitlines() if line.strip()}


def one_option(option, values):
    return [(str(v), {option: v}) for v in values]


def settings_to_measure(options, quick):
    """Each setting's values, one at a time over the defaults (so the
    default's own error shows), against one high-accuracy reference."""
    tolerances = [0.0, 1e-3, 1e-2, 3e-2, 1e-1] if not quick else [0.0, 1e-3, 1e-1]
    samples = [16, 32, 64, 128, 256] if not quick else [16, 128]
    bounces = [(f"on, {n}", {"indirect": "on", "indirect.bounces": n}) for n in (0, 1, 2, 4)]
    return [
        Setting("accumulate", one_option("accumulate", ["double", "float"]), options["accumulate"],
                "the shadow rays, not the sums, take the time, so float saves little; double keeps the "
                "gradient exact to the model, which L-BFGS's line search and the tests rely on"),
        Setting("shadow-ray culling (effects.tolerance)", one_option("effects.tolerance", tolerances),
                str(float(options["effects.tolerance"])),
                "a shadow ray is skipped only where the light it could block is below 1% of the brightest "
                "target, finer than a painted target means; 0 traces every pair at 2-3x the time with no "
                "better run, while 0.1 starts to bend the gradient"),
        Setting("indirect bounces", [("auto", {})] + bounces, "auto",
                "auto simulates bounces until the next one's energy bound is below effects.tolerance: "
                "a fixed count below that leaves a large share of the light out (rows on, 0-2), and more "
                "bounces add less than the tolerance"),
        Setting("indirect samples", one_option("indirect.samples", samples), options["indirect.samples"],
                "the sampling error falls as one over the square root of the samples while the "
                "transport's time and memory grow with them; 128 keeps the radiance error near the "
                "Cycles comparison's, and doubling it buys little"),
        Setting("indirect bounce samples", one_option("indirect.bounce_samples", [4, 16, 64]),
                options["indirect.bounce_samples"],
                "the light of the earlier bounces is smooth, so few directions carry it: 16 gives about "
                "the radiance of 64 at less time, 4 starts to show in the gradient"),
    ]


def reference_options():
    """The most accurate the solver can be: double sums, every shadow ray,
    many bounces and samples."""
    # 32 bounces: what is left after them is below 0.8^32 ~ 1e-3 of the
    # direct light even under the brightest (ceiling) albedo.
    return {"accumulate": "double", "effects.tolerance": 0.0, "shadows": "on", "indirect": "on",
            "indirect.bounces": 32, "indirect.samples": 512, "indirect.bounce_samples": 128}


def timings(scene, option_sets, lights, repeats):
    """Median seconds per evaluation (with gradient) of each option set,
    after one evaluation that builds what the set needs once per scene (the
    indirect light's transport operator, cached by the scene for its
    sample counts)."""
    out = []
    for options in option_sets:
        scene.evaluate(lights, options, gradient=True)
        times = []
        for _ in range(repeats):
            start = time.perf_counter()
            scene.evaluate(lights, options, gradient=True)
            times.append(time.perf_counter() - start)
        out.append(statistics.median(times))
    return out


def gradient_probe(lights):
    """Where the gradient is compared: the result's lights at half their
    power. At the optimum the gradient is near zero and its relative error
    means nothing; at half power every lit vertex misses part of its light,
    so the gradient is large, and the lights still stand where the scene is
    lit (a grid can put them inside walls or outside a game level, where
    only faint light reaches the target and the gradient is mostly noise)."""
    probe = lights.copy()
    probe["power"] *= 0.5
    return probe


def evaluation_error(scene, options, lights, probe, reference):
    """Relative RMS error of the weighted vertices' radiance at the result's
    lights, and relative error of the gradient at the probe lights, against
    the reference evaluations."""
    at_result = scene.evaluate(lights, options, radiance=True)
    at_probe = scene.evaluate(probe, options, gradient=True)
    w = scene.arrays()["weight"][:, None]
    radiance_error = np.sqrt(np.sum(w * (at_result.radiance - reference[0].radiance) ** 2) /
                             np.sum(w * reference[0].radiance ** 2))
    gradient_error = np.linalg.norm(at_probe.gradient - reference[1].gradient) / np.linalg.norm(reference[1].gradient)
    return float(radiance_error), float(gradient_error)


def dynamic_run(scene):
    """The scene's standard ADAM Dynamic run (as in study_runs)."""
    if scene.name == "quake":
        return study_runs.flags(method="dynamic", dynamic_iterations=20, adam_step=1, lbfgs_step=1,
                                insert_threshold=0.05, color="on", merge_enabled=False) + ["--dark"]
    iterations = 20 if scene.name == "multi_floor" else 6
    return study_runs.flags(method="dynamic", dynamic_iterations=iterations, adam_step=0.15, lbfgs_step=0.15,
                            insert_threshold=study_runs.office_threshold(scene), merge_enabled=False) + ["--dark"]


def quality(context, scene_path, result_glb, reference):
    """Normalised objective of a result's lights under the reference settings."""
    lights = context.load_scene(result_glb).file_lights()
    scene = context.load_scene(scene_path)
    return scene.evaluate(lights, context.options(reference)).normalized_objective


def as_flag(option, value):
    return ["--" + option.replace(".", "-").replace("_", "-"), str(value)]


def measure_scene(context, scene, settings, ref, runner, quick):
    base = dynamic_run(scene)
    standard = runner.run(study_runs.Run(scene, "accuracy-standard", 1, [base]))
    handle = context.load_scene(scene.path)
    lights = context.load_scene(runner_result(runner, scene, base)).file_lights()
    probe = gradient_probe(lights)
    reference = (handle.evaluate(lights, context.options(ref), radiance=True),
                 handle.evaluate(probe, context.options(ref), gradient=True))
    repeats = 3 if quick else 7
    cases = [(setting, label, options) for setting in settings for label, options in setting.values]
    handles = [context.options(options) for _, _, options in cases]
    seconds = timings(handle, handles, lights, repeats)
    rows = []
    # A full run per setting fits the study's time on the small office only.
    full_runs = scene.name == "small_office"
    for (setting, value, options), handle_options, per_evaluation in zip(cases, handles, seconds):
        radiance_error, gradient_error = evaluation_error(handle, handle_options, lights, probe, reference)
        row = {"setting": setting.name, "value": value, "default": value == setting.default,
               "radiance_error": radiance_error, "gradient_error": gradient_error,
               "seconds_per_evaluation": per_evaluation}
        if full_runs:
            flags = base + sum((as_flag(k, v) for k, v in options.items()), [])
            label = "acc-" + "-".join(f"{k}={v}" for k, v in options.items())
            run = runner.run(study_runs.Run(scene, label, 1, [flags]))
            row.update(run_seconds=run["wall"], run_lights=run["lights"],
                       run_quality=quality(context, scene.path, runner_result(runner, scene, flags, label), ref))
        rows.append(row)
    return {"lights": len(lights), "standard_seconds": standard["wall"], "rows": rows}


def runner_result(runner, scene, flags, label="accuracy-standard", seed=1):
    """The result glTF of a run the runner has made (its last stage)."""
    run = study_runs.Run(scene, label, seed, [flags])
    return runner.folder / runner.folder_name(run) / "stage0" / "result.glb"


def measure_resolution(context, scene, ref, runner, seeds):
    """Target resolution: runs on meshes of several cell sizes, their lights
    measured on the finest mesh; medians over seeds, since which light goes
    where first depends on the seed more than on the mesh."""
    finest = min(scene.variants)
    flags = dynamic_run(scene)
    # Measured as the runs were made, with direct light only: a reference
    # with indirect light on the finest mesh would take minutes per run.
    ref = dict({k: v for k, v in ref.items() if not k.startswith("indirect")}, indirect="off")
    rows = []
    for cell, path in sorted(scene.variants.items(), reverse=True):
        variant = study_runs_scene(scene, path, cell)
        runs = [runner.run(study_runs.Run(variant, "resolution", seed, [flags])) for seed in seeds]
        qualities = [quality(context, scene.variants[finest], runner_result(runner, variant, flags, "resolution", seed), ref)
                     for seed in seeds]
        rows.append({"cell": cell, "vertices": runs[0]["vertices"], "seeds": len(seeds),
                     "run_seconds": statistics.median(r["wall"] for r in runs),
                     "seconds_per_evaluation": statistics.median(r["wall"] / max(r["evaluations"], 1) for r in runs),
                     "peak_rss_kb": max(r["peak_rss_kb"] for r in runs),
                     "run_lights": statistics.median(r["lights"] for r in runs),
                     "run_quality": statistics.median(qualities), "run_qualities": qualities,
                     "default": cell == 0.25})
    return rows


def study_runs_scene(scene, path, cell):
    """The scene at another target resolution."""
    variant = copy.copy(scene)
    variant.path = path
    variant.name = f"{scene.name}_cell{cell}"
    return variant


def measure_memory(scene, runner, resolution_rows):
    """Bytes per vertex from the resolution runs; bytes per light from
    two-iteration ADAM runs on grids of 1, 256 and 1024 lights."""
    per_vertex = None
    if len(resolution_rows) >= 2:
        v = np.array([r["vertices"] for r in resolution_rows], float)
        rss = np.array([r["peak_rss_kb"] for r in resolution_rows], float) * 1024
        per_vertex = float(np.polyfit(v, rss, 1)[0])
    points = []
    for n in (1, 16, 32):
        flags = study_runs.flags(method="adam", iterations=2, max_lights=1024) + ["--grid", f"{n}x{n}"]
        run = runner.run(study_runs.Run(scene, f"memory-{n}x{n}", 1, [flags]))
        points.append((n * n, run["peak_rss_kb"] * 1024, run["vertices"]))
    lights = np.array([p[0] for p in points], float)
    per_light = float(np.polyfit(lights, np.array([p[1] for p in points], float), 1)[0])
    return {"bytes_per_vertex": per_vertex, "bytes_per_light": per_light, "vertices": points[0][2],
            "light_points": points}


def measure(cli, scenes, folder, runner, quick):
    context = native.load().context()
    options = available_options(cli)
    settings = settings_to_measure(options, quick)
    ref = reference_options()
    out = {"reference": ref, "settings": settings, "scenes": {}}
    for name in ("small_office", "multi_floor", "quake"):
        scene = scenes[name]
        if not scene.path:
            continue
        print(f"study: accuracy / {name}", flush=True)
        out["scenes"][name] = measure_scene(context, scene, settings, ref, runner, quick)
    multi = scenes["multi_floor"]
    if multi.path:
        print("study: accuracy / target resolution, memory", flush=True)
        out["resolution"] = measure_resolution(context, multi, ref, runner, [1] if quick else [1, 2, 3, 4, 5])
        out["memory"] = measure_memory(multi, runner, out["resolution"])
    return out
