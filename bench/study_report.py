"""Figures (docs/study/*.png) and the study section of docs/RESULTS.md, from
the runs' reports and logs only."""
import os
import platform
import statistics
import subprocess
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from results_md import machine, write_section  # noqa: E402

BEGIN, END = "<!-- study:begin -->", "<!-- study:end -->"
ROOT = Path(__file__).resolve().parent.parent

# What the thesis reports (chapter 5), set beside ours.
THESIS = {
    ("office_nomerge", "ADAM Dynamic"): "about 3% with 4 lights (Fig. 5.9); 1-4 lights",
    ("office_merge", "ADAM"): "3.1% from 25 lights, every run (Fig. 5.3)",
    ("office_merge", "ADAM Dynamic"): "lowest; 25 -> 6 (sometimes 11) lights",
    ("quake", "ADAM Dynamic"): "about 30% after 20 effective iterations (Fig. 5.10), ~20 lights; "
                               "64 min for 26 effective iterations (Fig. 5.6)",
    ("quake", "ADAM"): "> 30 min per run",
    ("quake", "L-BFGS"): "< 2 min per run, slightly above ADAM Dynamic",
    ("multi_floor", "alpha=1e-05"): "low enough to keep the lights on separate floors (Fig. 3.8c)",
    ("multi_floor", "alpha=10"): "may find no stable light constellation (Fig. 3.8f)",
    ("quake_long", "ADAM Dynamic"): "64 min for 26 effective iterations; 1.3% gained after the 20th (Fig. 5.6)",
}


CAPTIONS = {
    "best_objective": "Best normalised objective per method and seed (thesis Figs. 5.2, 5.3, 5.7a/5.8) and "
                      "ADAM Dynamic with and without merging (Fig. 5.4); dashed: the thesis's figures.",
    "time_and_lights": "Wall time per run (Fig. 5.7b) and final light count per method.",
    "convergence_office": "Normalised objective of every evaluation of one ADAM Dynamic run on the small office, "
                          "coloured by effective iteration (Fig. 5.9).",
    "convergence_quake": "The same for the Quake map (Fig. 5.10).",
    "quake_effective": "Normalised objective after each effective iteration and the seconds each took, 26 effective "
             "iterations on the Quake map (Fig. 5.6).",
    "extensions": "ADAM Dynamic against its extensions: moments kept across effective iterations, cosine (SGDR) "
                  "steps, settling after a clean-up, best instead of roulette selection, a grid first.",
    "multi_floor": "The same-height penalty on the multi-floor office (Fig. 3.8): objective, and the lights' heights "
             "against the floors' rooms.",
    "accuracy": "Accuracy against time for every setting that trades one for the other: error of radiance and "
                "gradient against the reference per ms of evaluation, and the result of a full run (measured "
                "at reference accuracy) against its time.",
}


def pct(x):
    return f"{100 * x:.2f}%"


def median(values):
    return statistics.median(values) if values else float("nan")


def by_label(runs):
    out = {}
    for r in runs:
        out.setdefault(r["label"], []).append(r)
    return out


# Thesis values drawn beside ours: (group, label) -> (normalised objective, text).
THESIS_LINES = {
    "office_nomerge": [(0.03, "thesis: ADAM Dynamic ~3%")],
    "office_merge": [(0.031, "thesis: ADAM 3.1%")],
    "quake": [(0.30, "thesis: ADAM Dynamic ~30%")],
}


def thesis_lines(ax, group):
    for value, text in THESIS_LINES.get(group, []):
        ax.axhline(100 * value, ls="--", lw=0.8, color="tab:red")
        ax.annotate(text, (0.02, 100 * value), xycoords=("axes fraction", "data"), fontsize=6, color="tab:red",
                    va="bottom")


def box(ax, runs, title, key="normalized", scale=100.0, ylabel="best normalised objective (%)"):
    groups = by_label(runs)
    labels = list(groups)
    data = [[scale * r[key] for r in groups[l]] for l in labels]
    ax.boxplot(data, labels=[l.replace(" -> ", "\n-> ") for l in labels], showmeans=False)
    for i, values in enumerate(data, start=1):
        ax.scatter(np.full(len(values), i) + np.linspace(-0.08, 0.08, len(values)), values, s=10, c="k", zorder=3)
    flat = [v for values in data for v in values if v > 0]
    if key == "normalized" and flat and max(flat) / min(flat) > 30:  # spans decades: log scale
        ax.set_yscale("log")
    ax.set_title(title, fontsize=9)
    ax.set_ylabel(ylabel)
    ax.tick_params(axis="x", labelsize=7)
    plt.setp(ax.get_xticklabels(), rotation=20, ha="right")
    ax.grid(axis="y", alpha=0.3)


def save(fig, folder, name):
    path = folder / name
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def convergence(ax, run, title):
    """Normalised objective of every evaluation, coloured by effective
    iteration (thesis Figs. 5.9, 5.10)."""
    log = run["log"]
    its = np.array([r["effective_iteration"] for r in log])
    x = np.array([r["evaluation"] for r in log])
    y = 100 * np.array([r["normalized"] for r in log])
    cmap = plt.get_cmap("tab20")
    for k in np.unique(its):
        m = its == k
        ax.plot(x[m], y[m], ".", ms=2.5, color=cmap(int(k) % 20), label=f"{k}" if k <= 20 else None)
    if y.max() / max(y.min(), 1e-12) > 20:  # many decades (the office): log scale
        ax.set_yscale("log")
    ax.set_xlabel("evaluation")
    ax.set_ylabel("normalised objective (%)")
    ax.set_title(title, fontsize=9)
    ax.grid(alpha=0.3, which="both")
    ax.legend(title="eff. it.", fontsize=6, ncol=2, markerscale=3, loc="upper right")


def effective_iteration_times(run, folder, title):
    """Thesis Fig. 5.6: normalised objective at the end of each effective
    iteration, and how long each took."""
    ends = {}
    for row in run["log"]:
        ends[row["effective_iteration"]] = row
    its = sorted(k for k in ends if k > 0)
    end_time = [ends[k]["elapsed"] for k in its]
    durations = np.diff([0.0] + end_time)
    fig, ax = plt.subplots(figsize=(7, 3.8))
    ax.plot(its, [100 * ends[k]["normalized"] for k in its], "o-", color="tab:blue", label="normalised objective")
    ax.set_xlabel("effective iteration")
    ax.set_ylabel("normalised objective (%)", color="tab:blue")
    ax2 = ax.twinx()
    ax2.plot(its, durations, "o", color="0.5", label="duration")
    ax2.set_ylabel("seconds per effective iteration", color="0.4")
    if len(its) >= 20:
        ax.axvline(20, ls="--", color="0.3")
    ax.set_title(f"{title}: {end_time[-1]:.1f} s in all (thesis: 64 min)", fontsize=9)
    ax.grid(alpha=0.3)
    return save(fig, folder, "quake_effective_iterations.png")


def figures(results, accuracy, folder, quick):
    folder.mkdir(parents=True, exist_ok=True)
    for old in folder.glob("*.png"):
        old.unlink()
    made = []
    tag = " [--quick]" if quick else ""
    get = lambda g, n: results.get((g, n), (None, []))[1]
    # Figs. 5.2-5.4, 5.7a/5.8: best normalised objective per method.
    panels = [(g, n) for g, n in (("office_nomerge", "methods"), ("office_merge", "methods"), ("quake", "methods"))
              if get(g, n)]
    if panels:
        fig, axes = plt.subplots(1, len(panels) + 1, figsize=(4 * (len(panels) + 1), 3.6), squeeze=False)
        for ax, key in zip(axes[0], panels):
            box(ax, get(*key), results[key][0].title + tag)
            thesis_lines(ax, key[0])
        if get("office_nomerge", "methods") and get("office_merge", "methods"):
            both = [dict(r, label="no merging, dark") for r in get("office_nomerge", "methods") if r["label"] == "ADAM Dynamic"]
            both += [dict(r, label="merging, 5x5") for r in get("office_merge", "methods") if r["label"] == "ADAM Dynamic"]
            box(axes[0][-1], both, "Small office: ADAM Dynamic, merging or not (Fig. 5.4)")
        else:
            axes[0][-1].axis("off")
        made.append(save(fig, folder, "best_objective.png"))
        # Fig. 5.7b: run time; and the final light counts.
        fig, axes = plt.subplots(2, len(panels), figsize=(4 * len(panels), 6.4), squeeze=False)
        for i, key in enumerate(panels):
            box(axes[0][i], get(*key), "run time: " + results[key][0].title, key="wall", scale=1.0, ylabel="wall (s)")
            box(axes[1][i], get(*key), "final light count", key="lights", scale=1.0, ylabel="lights")
        made.append(save(fig, folder, "time_and_lights.png"))
    # Figs. 5.9, 5.10: convergence of one ADAM Dynamic run.
    for g, name, title in (("office_nomerge", "convergence_office.png", "Small office (Fig. 5.9)"),
                           ("quake", "convergence_quake.png", "Quake (Fig. 5.10)")):
        runs = [r for r in get(g, "methods") if r["label"] == "ADAM Dynamic"]
        if runs:
            fig, ax = plt.subplots(figsize=(7, 3.8))
            convergence(ax, runs[0], f"{title}: ADAM Dynamic, seed {runs[0]['seed']}{tag}")
            made.append(save(fig, folder, name))
    long = get("quake_long", "long")
    if long:
        made.append(effective_iteration_times(long[0], folder, results[("quake_long", "long")][0].title + tag))
    ext_groups = [g for g in ("office_ext", "multi_floor_ext") if get(g, "extensions")]
    if ext_groups:
        fig, axes = plt.subplots(len(ext_groups), 2, figsize=(11, 3.8 * len(ext_groups)), squeeze=False)
        for row, g in zip(axes, ext_groups):
            box(row[0], get(g, "extensions"), results[(g, "extensions")][0].title + tag)
            box(row[1], get(g, "extensions"), "wall time", key="wall", scale=1.0, ylabel="wall (s)")
        made.append(save(fig, folder, "extensions.png"))
    multi = get("multi_floor", "height")
    if multi:
        fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
        box(axes[0], multi, results[("multi_floor", "height")][0].title + tag)
        groups = by_label(multi)
        for i, (label, runs) in enumerate(groups.items(), start=1):
            heights = [h for r in runs for h in r["heights"]]
            axes[1].scatter(np.full(len(heights), i) + np.random.default_rng(0).uniform(-0.15, 0.15, len(heights)),
                            heights, s=8)
        axes[1].set_xticks(range(1, len(groups) + 1), list(groups), fontsize=7)
        for floor in range(3):
            axes[1].axhspan(3.5 * floor, 3.5 * floor + 3.0, color="0.9", zorder=0)
        axes[1].set_ylabel("light height y (m); grey: the floors' rooms")
        axes[1].set_title("where the lights end up", fontsize=9)
        made.append(save(fig, folder, "multi_floor_height.png"))
    made += accuracy_figures(accuracy, folder, tag)
    return made


def accuracy_figures(accuracy, folder, tag):
    made = []
    for scene, data in accuracy.get("scenes", {}).items():
        rows = data["rows"]
        has_runs = any("run_seconds" in r for r in rows)
        fig, axes = plt.subplots(1, 3 if has_runs else 2, figsize=(14 if has_runs else 9.5, 3.8))
        for ax, key, label in ((axes[0], "radiance_error", "radiance error (rel. RMS)"),
                               (axes[1], "gradient_error", "gradient error (relative)")):
            for setting in dict.fromkeys(r["setting"] for r in rows):
                pts = [r for r in rows if r["setting"] == setting]
                ax.plot([1e3 * r["seconds_per_evaluation"] for r in pts], [max(r[key], 1e-12) for r in pts],
                        "o-", label=setting)
                for r in pts:
                    ax.annotate(str(r["value"]) + ("*" if r["default"] else ""),
                                (1e3 * r["seconds_per_evaluation"], max(r[key], 1e-12)), fontsize=6)
            ax.set_yscale("log")
            ax.set_xlabel("ms per evaluation (with gradient)")
            ax.set_ylabel(label)
            ax.grid(alpha=0.3, which="both")
            ax.legend(fontsize=6)
        if has_runs:
            ax = axes[2]
            for setting in dict.fromkeys(r["setting"] for r in rows):
                pts = [r for r in rows if r["setting"] == setting and "run_seconds" in r]
                ax.plot([r["run_seconds"] for r in pts], [100 * r["run_quality"] for r in pts], "o-", label=setting)
            res = accuracy.get("resolution") if scene == "multi_floor" else None
            if res:
                ax.plot([r["run_seconds"] for r in res], [100 * r["run_quality"] for r in res], "s--",
                        label="target resolution (cell m)")
                for r in res:
                    ax.annotate(f"{r['cell']}" + ("*" if r["default"] else ""),
                                (r["run_seconds"], 100 * r["run_quality"]), fontsize=6)
            ax.set_xlabel("full ADAM Dynamic run (s)")
            ax.set_ylabel("normalised objective at reference accuracy (%)")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=6)
        fig.suptitle(f"Accuracy against time: {scene}{tag} (* = default)", fontsize=10)
        made.append(save(fig, folder, f"accuracy_{scene}.png"))
    return made


def git_revision():
    done = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"], capture_output=True, text=True)
    # docs/ holds what the study writes (this file's figures and table).
    dirty = subprocess.run(["git", "-C", str(ROOT), "status", "--porcelain", "--untracked-files=no",
                            "--", ".", ":!docs"], capture_output=True, text=True).stdout.strip()
    return done.stdout.strip() + (" (with uncommitted changes)" if dirty else "")


def method_table(results):
    lines = ["| experiment | method | runs | best normalised objective, median (min-max) | final lights, median (range) "
             "| start lights | wall s, median | evaluations, median | peak RSS MB | thesis |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for (group, name), (experiment, runs) in results.items():
        for label, rs in by_label(runs).items():
            n = [r["normalized"] for r in rs]
            lights = [r["lights"] for r in rs]
            lines.append(
                f"| {experiment.title} | {label} | {len(rs)} | {pct(median(n))} ({pct(min(n))}-{pct(max(n))}) "
                f"| {median(lights):g} ({min(lights)}-{max(lights)}) | {rs[0]['start_lights']} "
                f"| {median([r['wall'] for r in rs]):.3f} | {median([r['evaluations'] for r in rs]):g} "
                f"| {max(r['peak_rss_kb'] for r in rs) / 1024:.0f} | {THESIS.get((group, label), '')} |")
    return lines


def measured_trade(accuracy, setting):
    """What each value of a setting changed against the default, per scene."""
    parts = []
    for scene, data in accuracy.get("scenes", {}).items():
        rows = [r for r in data["rows"] if r["setting"] == setting.name]
        default = next((r for r in rows if r["default"]), None)
        if not default:
            continue
        changes = [f"{r['value']}: {100 * (r['seconds_per_evaluation'] / default['seconds_per_evaluation'] - 1):+.0f}% "
                   f"time, gradient error {r['gradient_error']:.1e}" for r in rows if not r["default"]]
        parts.append(f"{scene} ({'; '.join(changes)})")
    return ("Against the default, per evaluation: " + ", ".join(parts) + ".") if parts else ""


def accuracy_tables(accuracy):
    lines = []
    ref = ", ".join(f"{k}={v}" for k, v in accuracy.get("reference", {}).items())
    lines.append(f"Reference: {ref}. Error = relative RMS error of the weighted vertices' radiance at the "
                 "result's lights and relative error of the gradient at the result's lights at half power (far "
                 "from the optimum, where the gradient is not near zero), both against the reference (itself a "
                 "Monte Carlo estimate: errors below its own sampling error, about 0.5% at 512 samples, are "
                 "not resolved); timings are medians of a few evaluations on a shared machine (+-20%); quality = normalised objective of the run's "
                 "lights under the reference settings. `*` marks the default.")
    lines.append("")
    lines.append("| scene | setting | value | radiance error | gradient error | ms / evaluation | full run s | "
                 "run's lights | quality at reference |")
    lines.append("|---|---|---|---|---|---|---|---|---|")
    for scene, data in accuracy.get("scenes", {}).items():
        for r in data["rows"]:
            run = (f"{r['run_seconds']:.3f} | {r['run_lights']} | {pct(r['run_quality'])}"
                   if "run_seconds" in r else "- | - | -")
            lines.append(f"| {scene} | {r['setting']} | {r['value']}{'*' if r['default'] else ''} "
                         f"| {r['radiance_error']:.2e} | {r['gradient_error']:.2e} "
                         f"| {1e3 * r['seconds_per_evaluation']:.2f} | {run} |")
    for r in accuracy.get("resolution", []):
        lines.append(f"| multi_floor | target resolution (cell, m) | {r['cell']}{'*' if r['default'] else ''} "
                     f"| - | - | {1e3 * r['seconds_per_evaluation']:.2f} ({r['vertices']} vertices) "
                     f"| {r['run_seconds']:.3f} | {r['run_lights']:g} | {pct(r['run_quality'])} "
                     f"({pct(min(r['run_qualities']))}-{pct(max(r['run_qualities']))}; on the finest mesh, "
                     f"direct light; medians of {r['seeds']} seeds) |")
    lines.append("")
    for s in accuracy.get("settings", []):
        lines.append(f"- {s.name}: default {s.default}. " + measured_trade(accuracy, s) + f" Why: {s.why}.")
    lines.append("- target resolution: default 0.25 m cells for the generated office (the finest mesh is the "
                 "reference; see the quality column for what a coarser target costs). Which light the roulette "
                 "puts where first depends on the seed more than on the mesh, so compare the ranges, not only "
                 "the medians: where they overlap, the resolution is not what decides the result.")
    mem = accuracy.get("memory")
    if mem:
        pv = f"{mem['bytes_per_vertex']:.0f} B per vertex" if mem["bytes_per_vertex"] else "per vertex: n/a"
        lines.append(f"- Peak memory (getrusage via /usr/bin/time -v, straight-line fits): {pv} (over the resolution "
                     f"runs), {mem['bytes_per_light']:.0f} B per light (grids of "
                     f"{', '.join(str(p[0]) for p in mem['light_points'])} lights on {mem['vertices']} vertices).")
    return lines


def adam_phases(log):
    """The normalised objectives of each ADAM phase of a run's log."""
    phases, current, key = [], [], None
    for row in log:
        k = (row["effective_iteration"], row["phase"])
        if k != key and current:
            phases.append(current)
            current = []
        key = k
        if row["phase"] == "adam":
            current.append(row["normalized"])
    return phases + ([current] if current else [])


def lost_for_good(phase):
    """A step from below 95% to the dark scene's 100%, and no way back."""
    return any(a < 0.95 and min(phase[i + 1:]) >= 0.999 for i, a in enumerate(phase[:-1]))


def lights_lost_in_adam(results):
    """Runs in which an ADAM phase drove the objective back to the dark
    scene's (a light pushed through a wall or ceiling: the gradient does not
    see occluders, radiance/direct.h), and those where it never came back."""
    jumped, stayed, total = 0, 0, 0
    for (_, _), (_, runs) in results.items():
        for run in runs:
            total += 1
            phases = adam_phases(run["log"])
            jumped += any(a < 0.95 and b >= 0.999 for p in phases for a, b in zip(p, p[1:]))
            stayed += any(lost_for_good(p) for p in phases)
    return jumped, stayed, total


def goals(results, accuracy):
    """The goals of issue 5, each with the figure that decides it."""
    out = []
    get = lambda g: results.get((g, "methods"), (None, []))[1]
    quake = by_label(get("quake"))
    if quake.get("ADAM Dynamic"):
        rs = quake["ADAM Dynamic"]
        wall, n = median([r["wall"] for r in rs]), median([r["normalized"] for r in rs])
        eff = median([r["effective_iterations"] for r in rs])
        out.append(f"- Quake, {eff:g} effective iterations under 10 s wall with normalised objective <= ~30%: "
                   f"median {wall:.1f} s, {pct(n)} -> {'MET' if wall < 10 and n <= 0.31 else 'MISSED'}.")
        if n > 0.31:
            extra = by_label(results.get(("quake_ext", "no_removal"), (None, []))[1])
            kept = extra.get("ADAM Dynamic, no removal")
            evidence = (f" Without removing any light it ends at {pct(kept[0]['normalized'])} with "
                        f"{kept[0]['lights']} lights, so the clean-up is not what holds it back." if kept else "")
            bounced = extra.get("ADAM Dynamic, default effects (indirect light)")
            evidence += (f" With the solver's default effects (indirect light on) one run ends at "
                         f"{pct(bounced[0]['normalized'])} in {bounced[0]['wall']:.1f} s." if bounced else "")
            out.append("  Why the objective misses: the baselines from 20 grid lights end higher still, so the "
                       "limit is the model more than ADAM Dynamic: the map's baked light holds the light of many "
                       "small and area sources and its bounces, which point lights with (here) direct light only "
                       "cannot reproduce (the thesis's framework traced two indirect bounces)." + evidence)
        if wall >= 10:
            out.append(f"  Why the time misses: measured on the 2 cores shared with the team's builds "
                       f"({machine()}); each effective iteration costs more as lights are added "
                       "(see quake_effective_iterations.png).")
    else:
        out.append("- Quake goals: NOT MEASURED (no Quake scene in this build; see the scenes list).")
    office = by_label(get("office_nomerge"))
    if office.get("ADAM Dynamic"):
        rs = office["ADAM Dynamic"]
        wall, n = max(r["wall"] for r in rs), median([r["normalized"] for r in rs])
        out.append(f"- Small office, each ADAM Dynamic run under 1 s: slowest {wall:.3f} s -> "
                   f"{'MET' if wall < 1 else 'MISSED'}; median normalised objective <= ~3%: {pct(n)} -> "
                   f"{'MET' if n <= 0.031 else 'MISSED'}.")
        direct = [r for r in accuracy.get("scenes", {}).get("small_office", {}).get("rows", [])
                  if r["setting"] == "indirect bounces" and r["value"] == "on, 0" and "run_seconds" in r]
        if wall >= 1 and direct:
            out.append(f"  Why the time misses: the solver's defaults simulate indirect light in this closed room "
                       f"(the effects plan asks for it); the same run with direct light only takes "
                       f"{direct[0]['run_seconds']:.3f} s (accuracy table, indirect bounces 'on, 0').")
    for group, name in (("office_nomerge", "small office, no merging"), ("office_merge", "small office, merging"),
                        ("quake", "Quake")):
        g = by_label(get(group))
        if not g.get("ADAM Dynamic"):
            continue
        dyn = median([r["normalized"] for r in g["ADAM Dynamic"]])
        lights = median([r["lights"] for r in g["ADAM Dynamic"]])
        others = {k: median([r["normalized"] for r in v]) for k, v in g.items() if k != "ADAM Dynamic"}
        grid = g.get("ADAM", g.get("L-BFGS", [{}]))[0].get("start_lights", 0)
        ok = all(dyn <= v for v in others.values()) and lights < grid
        out.append(f"- {name}: ADAM Dynamic median {pct(dyn)} vs " +
                   ", ".join(f"{k} {pct(v)}" for k, v in others.items()) +
                   f"; {lights:g} lights vs the grid's {grid} -> {'MET' if ok else 'MISSED'}.")
        if not ok and group.startswith("office"):
            out.append("  Why: on this office the baselines' grid (three quarters up, spread over the room) "
                       "already lies close to where the two tables want their lights, so ADAM and L-BFGS start "
                       "near a good optimum with more lights; ADAM Dynamic stops adding lights once no vertex "
                       "misses its target by more than the threshold (15% of the target) and ends with fewer "
                       "lights and a slightly higher objective. All are far below the thesis's ~3%.")
    mem = accuracy.get("memory")
    if mem:
        out.append(f"- Peak memory reported: {mem['bytes_per_vertex'] or float('nan'):.0f} B/vertex, "
                   f"{mem['bytes_per_light']:.0f} B/light.")
    return out


def write(results, accuracy, scenes, folder, results_md, elapsed, quick, stages=(0, 0)):
    made = figures(results, accuracy, folder, quick)
    rel = lambda p: os.path.relpath(p, results_md.parent)
    lines = [BEGIN, "## Benchmark study (issue 5, thesis chapter 5)", ""]
    if quick:
        lines += ["**This is a `--quick` run: fewer seeds and shorter Quake runs; not the study's figures.**", ""]
    reuse = f" ({stages[1]} of {stages[0] + stages[1]} runs read back from an earlier study)" if stages[1] else ""
    lines += [f"Made by `scripts/study.sh{' --quick' if quick else ''}` in {elapsed / 60:.1f} min{reuse} on {machine()}, "
              f"`{platform.platform()}`, revision {git_revision()}. Timings were taken on a machine shared with "
              "other builds; treat them as upper bounds.", "", "Scenes:", ""]
    for s in scenes.values():
        if s.path:
            flags = f" Every run on it adds `{' '.join(s.flags)}`." if s.flags else ""
            lines.append(f"- {s.title}: {s.vertices} vertices ({s.weighted} with a target, largest target "
                         f"{s.target_max:.4f} W/(m^2 sr)); {s.note}.{flags} Its effects plan at the default "
                         "settings (`lightopt evaluate` prints the same):")
            lines += [f"  - {line}" for line in s.effects]
        else:
            lines.append(f"- {s.title}: MISSING: {s.missing}.")
    lines += ["", "Set-up as in thesis 5.1: ADAM Dynamic from the dark scene, the baselines (ADAM, L-BFGS) from "
              "a grid of 0.5 W lights three quarters up the scene. The small office's insertion threshold is 15% "
              "of its largest target (the thesis's 0.15 was meant for a target near 1; at 500 lx the target is "
              "about 0.16, where 0.15 would stop after one light). The solver is deterministic: the baselines "
              "from a grid give the same result for every seed, ADAM Dynamic differs by seed through the "
              "roulette selection.", "", "### Methods", ""]
    lines += method_table(results)
    lines += ["", "### Goals", ""] + goals(results, accuracy)
    jumped, stayed, total = lights_lost_in_adam(results)
    lines += ["", f"Seen in the logs: in {jumped} of {total} runs an ADAM step took the objective from below 95% "
              f"straight to 100% (the dark scene), and in {stayed} of them it stayed there for the rest of the "
              "phase (the plateaus at 100% in convergence_office.png). In the case we traced, the small "
              "office's only light had reached the ceiling (y = 3.0 m) the step before: ADAM's step carried it "
              "through, where the gradient, which treats visibility as constant, cannot see the occluder and "
              "gives no way back. ADAM hands back the best point it saw, so the results above are not hurt, but those "
              "evaluations are wasted. Holding each light inside the scene's box during ADAM might avoid it; a "
              "first try (ADAM projecting positions onto the box, as it does colours) also changed which lights "
              "the clean-up removes (a light shut in a closed crate survived, and merging from 25 lights ended "
              "above ADAM), so it is not in the solver."]
    lines += ["", "### Accuracy against time", ""] + accuracy_tables(accuracy)
    lines += ["", "### Figures", ""]
    for p in made:
        caption = next((text for prefix, text in CAPTIONS.items() if p.stem.startswith(prefix)), "")
        lines += [caption, "",
                  f"![{p.stem}]({rel(p)})", ""]
    lines += ["", END]
    write_section(results_md, BEGIN, END, "\n".join(lines) + "\n")
