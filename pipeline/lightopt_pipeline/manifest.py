"""The manifest: a TOML file of jobs, expanded into one Job per run.

    output = "out/farm"                      # folder of every job's results
    [defaults]                               # optional, under every job
    settings = { "insert.threshold" = 0.02 }
    seeds = [1]
    [tools]                                  # optional: where the programs are
    lightopt = "build/native/lightopt"
    blender = "blender"
    bpy_python = "build/venv-bpy-5.0/bin/python"   # for runner = "bpy"
    [[jobs]]
    scene = "scenes/small_office.glb"        # .glb, .gltf, .bsp or .blend
    name = "office"                          # optional: the scene's stem
    settings = { "adam.iterations" = 20 }
    seeds = [1, 2]
    sweep = { "adam.step" = [0.1, 0.2] }     # every combination of values
    [[jobs]]
    scene = "levels/level1.blend"
    runner = "bpy"                           # optional, also in [defaults]

A .blend job's runner is "blender" (`blender -b` with the batch script, the
default) or "bpy" (`python -m lightopt.batch` on tools.bpy_python, a Python
with the bpy wheel); a glTF or BSP job runs through the lightopt CLI.

A job's settings are its defaults' settings and sweep, then its own on top;
one run per combination of the sweep's values and seed. Relative paths are
relative to the manifest's folder. A mistake names the file and the key.
"""
from __future__ import annotations

import itertools
import os
import re
import tomllib
from dataclasses import dataclass
from pathlib import Path

CLI_SCENES = (".glb", ".gltf", ".bsp")
BLENDER_SCENES = (".blend",)
# Options of the run itself rather than of the solver, which both the CLI and
# the batch script take as flags.
RUN_OPTIONS = {"grid": "--grid", "grid_power": "--grid-power"}
TOP_KEYS = {"output", "defaults", "tools", "jobs"}
JOB_KEYS = {"scene", "name", "settings", "seeds", "sweep", "runner"}
DEFAULT_KEYS = {"settings", "seeds", "sweep", "runner"}
TOOL_KEYS = {"lightopt", "blender", "batch", "bpy_python"}
BLEND_RUNNERS = ("blender", "bpy")


class ManifestError(ValueError):
    def __init__(self, path: Path, key: str, message: str):
        super().__init__(f"{path}: {key}: {message}")


@dataclass(frozen=True)
class Job:
    """One run: a scene, its settings (name -> text, sorted) and seed, and
    what runs it: "cli", or for a .blend "blender" or "bpy"."""
    name: str
    scene: Path
    settings: tuple[tuple[str, str], ...]
    seed: int
    folder: Path
    runner: str

    def describe_settings(self) -> str:
        return " ".join(f"{name}={value}" for name, value in self.settings)


@dataclass(frozen=True)
class Manifest:
    path: Path
    output: Path
    jobs: tuple[Job, ...]
    tools: dict[str, str]


def setting_text(value) -> str:
    """A TOML value as the CLI's and the batch script's option text."""
    if isinstance(value, bool):
        return "true" if value else "false"
    return str(value)


class _Reader:
    """Checks one manifest's tables, naming the file and key of a mistake."""

    def __init__(self, path: Path):
        self.file = path

    def fail(self, key: str, message: str):
        raise ManifestError(self.file, key, message)

    def table(self, value, key: str, allowed: set[str]) -> dict:
        if not isinstance(value, dict):
            self.fail(key, "must be a table")
        for name in value:
            if name not in allowed:
                self.fail(f"{key}.{name}" if key else name,
                          f"unknown key (expected one of {', '.join(sorted(allowed))})")
        return value

    def settings(self, value, key: str) -> dict[str, str]:
        if not isinstance(value, dict):
            self.fail(key, "must be a table of option = value")
        for name, item in value.items():
            if isinstance(item, (dict, list)):
                self.fail(f"{key}.{name}", "must be a single value (a string, number or boolean)")
        return {name: setting_text(item) for name, item in value.items()}

    def sweep(self, value, key: str) -> dict[str, list[str]]:
        if not isinstance(value, dict):
            self.fail(key, "must be a table of option = [values]")
        for name, items in value.items():
            if not isinstance(items, list) or not items:
                self.fail(f"{key}.{name}", "must be a non-empty list of values")
            for item in items:
                self.settings({name: item}, key)
        return {name: [setting_text(item) for item in items] for name, items in value.items()}

    def seeds(self, value, key: str) -> list[int]:
        if not (isinstance(value, list) and value
                and all(isinstance(s, int) and not isinstance(s, bool) for s in value)):
            self.fail(key, "must be a non-empty list of integers")
        return value

    def runner(self, table: dict, key: str) -> str | None:
        if "runner" in table and table["runner"] not in BLEND_RUNNERS:
            self.fail(f"{key}runner", 'must be "blender" (blender -b and the batch script) or '
                      '"bpy" (python -m lightopt.batch on tools.bpy_python)')
        return table.get("runner")

    def job_runner(self, scene: Path, key: str, runners: tuple[str | None, str | None],
                   tools: dict) -> str:
        """The job's runner: "cli" for a glTF or BSP, else its own, its
        defaults' or "blender"; "bpy" needs tools.bpy_python."""
        own, default = runners
        if scene.suffix.lower() not in BLENDER_SCENES:
            if own:
                self.fail(f"{key}runner", f"only a .blend job has a runner to choose: {scene.name} "
                          "runs through the lightopt CLI")
            return "cli"
        runner = own or default or "blender"
        if runner == "bpy" and "bpy_python" not in tools:
            self.fail(f"{key if own else 'defaults.'}runner", '"bpy" needs tools.bpy_python, a '
                      'Python with the bpy wheel (e.g. bpy_python = '
                      '"build/venv-bpy-5.0/bin/python", made by scripts/setup-bpy.sh)')
        return runner

    def level(self, table: dict, key: str) -> tuple[dict, dict, list[int] | None, str | None]:
        settings = self.settings(table.get("settings", {}), f"{key}settings")
        sweep = self.sweep(table.get("sweep", {}), f"{key}sweep")
        if "seed" in settings or "seed" in sweep:
            self.fail(f"{key}{'settings' if 'seed' in settings else 'sweep'}.seed",
                      "give seeds as seeds = [...]")
        for name in settings.keys() & sweep.keys():
            self.fail(f"{key}sweep.{name}", "is in both settings and sweep")
        seeds = self.seeds(table["seeds"], f"{key}seeds") if "seeds" in table else None
        return settings, sweep, seeds, self.runner(table, key)

    def path(self, value, key: str) -> Path:
        if not isinstance(value, str) or not value:
            self.fail(key, "must be a path")
        return (self.file.parent / value).resolve()

    def tool(self, value, key: str) -> str:
        """A program: a name, or a path relative to the manifest, its links
        kept (a venv's bin/python is a link out of the venv)."""
        if not isinstance(value, str) or not value:
            self.fail(key, "must be a path or a program name")
        return os.path.normpath(self.file.parent / value) if "/" in value else value

    def scene(self, value, key: str) -> Path:
        if value is None:
            self.fail(key, "missing")
        scene = self.path(value, key)
        if not scene.is_file():
            self.fail(key, f"{scene}: no such file")
        if scene.suffix.lower() not in CLI_SCENES + BLENDER_SCENES:
            self.fail(key, f"{scene.name}: not a scene lightopt reads ({', '.join(CLI_SCENES + BLENDER_SCENES)})")
        return scene


def _folder_name(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9._=+-]", "_", text)


def _expand(reader: _Reader, index: int, table: dict, defaults, output: Path,
            tools: dict) -> list[Job]:
    key = f"jobs[{index}]."
    reader.table(table, f"jobs[{index}]", JOB_KEYS)
    scene = reader.scene(table.get("scene"), f"{key}scene")
    name = table.get("name", scene.stem)
    if not isinstance(name, str) or not name:
        reader.fail(f"{key}name", "must be a non-empty string")
    settings, sweep, seeds, runner = reader.level(table, key)
    base_settings, base_sweep, base_seeds, base_runner = defaults
    runner = reader.job_runner(scene, key, (runner, base_runner), tools)
    fixed = {k: v for k, v in base_settings.items() if k not in sweep} | settings
    sweep = {k: v for k, v in base_sweep.items() if k not in settings} | sweep
    jobs = []
    for values in itertools.product(*sweep.values()):
        swept = dict(zip(sweep, values))
        for seed in seeds or base_seeds or [1]:
            label = "-".join([name, *(f"{k}={v}" for k, v in swept.items()), f"seed{seed}"])
            jobs.append(Job(name=label, scene=scene, settings=tuple(sorted((fixed | swept).items())),
                            seed=seed, folder=output / _folder_name(label), runner=runner))
    return jobs


def parse(text: str, path: Path) -> Manifest:
    """The manifest in text, read as if from path."""
    reader = _Reader(path)
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise ManifestError(path, "(syntax)", str(error)) from None
    reader.table(data, "", TOP_KEYS)
    if "output" not in data:
        reader.fail("output", "missing: the folder for the jobs' results")
    output = reader.path(data["output"], "output")
    defaults = reader.level(reader.table(data.get("defaults", {}), "defaults", DEFAULT_KEYS), "defaults.")
    tools = reader.table(data.get("tools", {}), "tools", TOOL_KEYS)
    tools = {name: reader.tool(value, f"tools.{name}") for name, value in tools.items()}
    jobs_table = data.get("jobs")
    if not isinstance(jobs_table, list) or not jobs_table:
        reader.fail("jobs", "missing: at least one [[jobs]] table with a scene")
    jobs = [job for index, table in enumerate(jobs_table)
            for job in _expand(reader, index, table, defaults, output, tools)]
    seen = {}
    for job in jobs:
        if job.folder in seen:
            reader.fail("jobs", f"two runs share the folder {job.folder.name} "
                        f"({seen[job.folder]} and {job.name}): give the jobs different names")
        seen[job.folder] = job.name
    return Manifest(path=path, output=output, jobs=tuple(jobs), tools=tools)


def load(path: Path) -> Manifest:
    path = Path(path).resolve()
    try:
        text = path.read_text()
    except OSError as error:
        raise ManifestError(path, "(file)", error.strerror or str(error)) from None
    return parse(text, path)
