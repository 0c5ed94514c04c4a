"""The experiments of the study and the runner that executes them.

A run is one or more `lightopt optimize` stages; a later stage starts from the
lights the stage before it wrote (the CLI's chaining, used for "grid first,
then ADAM Dynamic"). Every stage runs under /usr/bin/time -v for its peak
memory. A run whose command and scene are unchanged is read back from its
folder instead of being run again (delete the work folder for a fresh study).
"""
import copy
import csv
import hashlib
import json
import re
import subprocess
from dataclasses import dataclass, field
from pathlib import Path

METHODS = {"dynamic": "ADAM Dynamic", "adam": "ADAM", "lbfgs": "L-BFGS"}


@dataclass
class Run:
    scene: object  # study_scenes.Scene
    label: str
    seed: int
    stages: list  # list of argument lists, one per `lightopt optimize`


@dataclass
class Experiment:
    group: str  # one figure per group
    name: str
    title: str
    runs: list = field(default_factory=list)


def flags(**options):
    """lightopt optimize flags from keyword arguments: adam_step=0.15 -> --adam-step 0.15."""
    out = []
    for name, value in options.items():
        out += ["--" + name.replace("_", "-"), str(value).lower() if isinstance(value, bool) else str(value)]
    return out


def office_threshold(scene):
    """The thesis's insertion threshold 0.15 was meant for its own target
    levels; an office target of 500 lx is about 0.16 W/(m^2 sr), where 0.15
    would stop after the first light. We keep the thesis's ratio instead:
    15% of the largest target radiance."""
    return round(0.15 * scene.target_max, 6) if scene.target_max < 1.0 else 0.15


def small_office_experiments(scene, seeds):
    threshold = office_threshold(scene)
    dyn = flags(method="dynamic", dynamic_iterations=6, adam_step=0.15, lbfgs_step=0.15, insert_threshold=threshold)
    base = lambda method: flags(method=method, iterations=160, adam_step=0.15, lbfgs_step=0.15)
    groups = []
    for merge, grid, group, title in ((False, "2x2", "office_nomerge", "Small office, no merging (Fig. 5.2)"),
                                      (True, "5x5", "office_merge", "Small office, merging, from 25 lights (Fig. 5.3)")):
        m = flags(merge_enabled=merge)
        dynamic_start = ["--grid", grid] if merge else ["--dark"]
        e = Experiment(group, "methods", title)
        for s in seeds:
            e.runs.append(Run(scene, "ADAM Dynamic", s, [dyn + m + dynamic_start]))
            e.runs.append(Run(scene, "ADAM", s, [base("adam") + m + ["--grid", grid]]))
            e.runs.append(Run(scene, "L-BFGS", s, [base("lbfgs") + m + ["--grid", grid]]))
        groups.append(e)
    groups.append(extension_experiment(scene, seeds[:3], dyn + flags(merge_enabled=False), "office_ext",
                                       "Small office: extensions of ADAM Dynamic (no merging)"))
    return groups


def extension_experiment(scene, seeds, dyn, group, title, grid="2x2", grid_iterations=40, step=0.15, chain=True):
    """Thesis 4.2.2 and chapter 6, each against the plain method."""
    variants = {
        "ADAM Dynamic": [],
        "+ keep moments": flags(adam_keep_moments=True),
        "+ cosine (SGDR)": flags(adam_schedule="cosine"),
        "+ settle": flags(dynamic_settle=True),
        "best selection": flags(candidates_selection="best"),
    }
    e = Experiment(group, "extensions", title)
    for s in seeds:
        for label, extra in variants.items():
            e.runs.append(Run(scene, label, s, [dyn + extra + ["--dark"]]))
        if not chain:
            continue
        # Chapter 6: a grid and a plain optimiser first, ADAM Dynamic (which
        # reads the lights of the first stage's result) once it slows down.
        # ADAM for a fixed count; L-BFGS until it stalls by itself (its
        # line search or lbfgs.delta: "when convergence slows").
        first = flags(method="adam", iterations=grid_iterations, adam_step=step, merge_enabled=False) + ["--grid", grid]
        e.runs.append(Run(scene, f"grid+ADAM {grid_iterations} -> Dynamic", s, [first, dyn]))
        first = flags(method="lbfgs", iterations=160, lbfgs_step=step, merge_enabled=False) + ["--grid", grid]
        e.runs.append(Run(scene, "grid+L-BFGS (stalls) -> Dynamic", s, [first, dyn]))
    return e


def multi_floor_experiments(scene, seeds):
    dyn = flags(method="dynamic", dynamic_iterations=20, adam_step=0.15, lbfgs_step=0.15,
                insert_threshold=office_threshold(scene))
    e = Experiment("multi_floor", "height", "Multi-floor office: same-height penalty (Fig. 3.8)")
    for s in seeds:
        for alpha in (0, 1e-5, 3.0, 10.0):
            e.runs.append(Run(scene, f"alpha={alpha:g}", s, [dyn + flags(penalty_height=alpha) + ["--dark"]]))
        e.runs.append(Run(scene, "alpha=3, falloff 4 m", s,
                          [dyn + flags(penalty_height=3.0, penalty_falloff=4.0) + ["--dark"]]))
    # The grid start of lo_scene_grid_lights lies on one plane (three quarters
    # up the building): no baseline and no grid-first chain for this scene.
    ext = extension_experiment(scene, seeds, dyn + flags(merge_enabled=False), "multi_floor_ext",
                               "Multi-floor office: extensions of ADAM Dynamic (no merging)", chain=False)
    return [e, ext]


def quake_experiments(scene, seeds, quick):
    effective = 6 if quick else 20
    iterations = 300 if quick else 1600
    dyn = flags(method="dynamic", dynamic_iterations=effective, adam_step=1, lbfgs_step=1, insert_threshold=0.05,
                color="on", candidates_selection="roulette", merge_enabled=False)
    base = lambda method: flags(method=method, iterations=iterations, adam_step=1, lbfgs_step=1, color="on",
                                merge_enabled=False) + ["--grid", "4x5"]  # grid.power's default
    e = Experiment("quake", "methods", f"Quake {scene.title.split()[-1]}: {effective} effective iterations (Fig. 5.7, 5.8)")
    for s in seeds:
        e.runs.append(Run(scene, "ADAM Dynamic", s, [dyn + ["--dark"]]))
        e.runs.append(Run(scene, "ADAM", s, [base("adam")]))
        e.runs.append(Run(scene, "L-BFGS", s, [base("lbfgs")]))
    # Fig. 5.6: one longer run, the time each effective iteration takes.
    long = Experiment("quake_long", "long", "Quake: 26 effective iterations (Fig. 5.6)")
    long.runs.append(Run(scene, "ADAM Dynamic", 1, [flags(method="dynamic", dynamic_iterations=10 if quick else 26,
                                                          adam_step=1, lbfgs_step=1, insert_threshold=0.05, color="on",
                                                          merge_enabled=False) + ["--dark"]]))
    # Is the removal of dim and stuck lights what keeps the objective high?
    keep = Experiment("quake_ext", "no_removal", "Quake: ADAM Dynamic without removing any light, and with indirect light")
    keep.runs.append(Run(scene, "ADAM Dynamic, no removal", 1,
                         [dyn + flags(remove_dim=False, remove_stuck=False, remove_out_of_bounds=False) + ["--dark"]]))
    # The same run with the solver's default effects (indirect light on where
    # the plan asks for it): what the direct-only comparison leaves out.
    with_indirect = copy.copy(scene)
    with_indirect.flags = []
    keep.runs.append(Run(with_indirect, "ADAM Dynamic, default effects (indirect light)", 1, [dyn + ["--dark"]]))
    return [e, long, keep]


def experiments(scenes, quick):
    seeds5 = [1, 2] if quick else [1, 2, 3, 4, 5]
    seeds3 = [1] if quick else [1, 2, 3]
    out = []
    if scenes["small_office"].path:
        out += small_office_experiments(scenes["small_office"], seeds5)
    if scenes["multi_floor"].path:
        out += multi_floor_experiments(scenes["multi_floor"], seeds3)
    if scenes["quake"].path:
        out += quake_experiments(scenes["quake"], seeds3, quick)
    return out


def read_log(path):
    with open(path, newline="") as f:
        return [{"evaluation": int(r["evaluation"]), "effective_iteration": int(r["effective_iteration"]),
                 "phase": r["phase"], "normalized": float(r["normalized_objective"]),
                 "lights": int(r["light_count"]), "elapsed": float(r["elapsed_seconds"])}
                for r in csv.DictReader(f)]


class Runner:
    def __init__(self, cli, folder):
        self.cli = Path(cli)
        self.folder = Path(folder)
        self.ran = 0     # stages run now
        self.reused = 0  # stages read back from an earlier study

    def stage(self, scene_path, args, seed, folder):
        folder.mkdir(parents=True, exist_ok=True)
        out, report, log = folder / "result.glb", folder / "report.json", folder / "log.csv"
        # The study measures the thesis's method with the thesis's absolute
        # numbers (and the thresholds chosen for them above), ending, as the
        # thesis does, at the best checkpoint: without the product's last
        # step (level: one factor on every lamp so that the targets get their
        # painted light in all), which can take a Quake map's least-squares
        # optimum above the dark scene's objective.
        command = [str(self.cli), "optimize", str(scene_path), "--out", str(out), "--report", str(report),
                   "--log", str(log), "--seed", str(seed), "--preset", "thesis", "--level", "off"] + args
        stamp = folder / "command.json"
        key = {"command": command, "scene_mtime": Path(scene_path).stat().st_mtime,
               "cli_mtime": self.cli.stat().st_mtime}
        if stamp.exists() and report.exists() and json.loads(stamp.read_text()).get("key") == key:
            self.reused += 1
            return json.loads(stamp.read_text())["measured"], report, log, out
        self.ran += 1
        done = subprocess.run(["/usr/bin/time", "-v"] + command, capture_output=True, text=True)
        if done.returncode != 0:
            raise RuntimeError(f"lightopt failed ({done.returncode}): {' '.join(command)}\n{done.stderr[-3000:]}")
        rss = re.search(r"Maximum resident set size \(kbytes\): (\d+)", done.stderr)
        wall = re.search(r"Elapsed \(wall clock\) time.*: (?:(\d+):)?(\d+):([\d.]+)", done.stderr)
        h, m, s = (float(g or 0) for g in wall.groups())
        measured = {"peak_rss_kb": int(rss.group(1)), "process_seconds": 3600 * h + 60 * m + s}
        stamp.write_text(json.dumps({"key": key, "measured": measured}, indent=1))
        return measured, report, log, out

    @staticmethod
    def folder_name(run):
        digest = hashlib.sha1(repr(run.stages).encode()).hexdigest()[:8]
        return re.sub(r"[^A-Za-z0-9.]+", "_", f"{run.scene.name}_{run.label}_{digest}_s{run.seed}")

    def run(self, run):
        name = self.folder_name(run)
        scene_path = run.scene.path
        result = {"label": run.label, "seed": run.seed, "scene": run.scene.name, "wall": 0.0, "process": 0.0,
                  "peak_rss_kb": 0, "evaluations": 0, "log": [], "stages": len(run.stages)}
        offset = 0.0
        for index, args in enumerate(run.stages):
            measured, report_path, log_path, out = self.stage(scene_path, args + run.scene.flags, run.seed,
                                                              self.folder / name / f"stage{index}")
            report = json.loads(report_path.read_text())
            log = read_log(log_path)
            for row in log:  # one time line and one evaluation count across the stages
                row["evaluation"] += result["evaluations"]
                row["elapsed"] += offset
            offset += report["wall_seconds"]
            result["log"] += log
            result["evaluations"] += report["evaluations"]
            result["wall"] += report["wall_seconds"]
            result["process"] += measured["process_seconds"]
            result["peak_rss_kb"] = max(result["peak_rss_kb"], measured["peak_rss_kb"])
            result["vertices"] = report["scene"]["vertices"]
            result["normalized"] = report["result"]["normalized_objective"]
            result["lights"] = report["result"]["light_count"]
            result["effective_iterations"] = report["effective_iterations"]
            result["start_lights"] = report["checkpoints"][0]["light_count"] if index == 0 else result["start_lights"]
            result["heights"] = sorted(l["position"][1] for l in report["result"]["lights"])
            scene_path = out
        # phi_0 is the same in every stage (the dark scene), so the normalised
        # objective of the last stage is comparable with a one-stage run's.
        return result
