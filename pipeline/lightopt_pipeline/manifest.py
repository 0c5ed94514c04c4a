"""The manifest: a TOML file of jobs, expanded into one Job per run.

    output = "out/farm"                      # folder of every job's results
    [defaults]                               # optional, under every job
    settings = { "insert.threshold" = 0.02 }
    seeds = [1]
    [tools]                                  # optional: where the programs are
    lightopt = "build/native/lightopt"
    blender = "blender"
    [[jobs]]
    scene = "scenes/small_office.glb"        # .glb, .gltf, .bsp or .blend
    name = "office"                          # optional: the scene's stem
    settings = { "adam.iterations" = 20 }
    seeds = [1, 2]
    sweep = { "adam.step" = [0.1, 0.2] }     # every combination of values

A job's settings are its defaults' settings and sweep, then its own on top;
one run per combination of the sweep's values and seed. Relative paths are
relative to the manifest's folder. A mistake names the file and the key.
"""
from __future__ import annotations

import itertools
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
JOB_KEYS = {"scene", "name", "settings", "seeds", "sweep"}
DEFAULT_KEYS = {"settings", "seeds", "sweep"}
TOOL_KEYS = {"lightopt", "blender", "batch"}


class ManifestError(ValueError):
    def __init__(self, path: Path, key: str, message: str):
        super().__init__(f"{path}: {key}: {message}")


@dataclass(frozen=True)
class Job:
    """One run: a scene, its settings (name -> text, sorted) and seed."""
    name: str
    scene: Path
    settings: tuple[tuple[str, str], ...]
    seed: int
    folder: Path

    @property
    def runner(self) -> str:
        return "blender" if self.scene.suffix.lower() in BLENDER_SCENES else "cli"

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

    def level(self, table: dict, key: str) -> tuple[dict, dict, list[int] | None]:
        settings = self.settings(table.get("settings", {}), f"{key}settings")
        sweep = self.sweep(table.get("sweep", {}), f"{key}sweep")
        if "seed" in settings or "seed" in sweep:
            self.fail(f"{key}{'settings' if 'seed' in settings else 'sweep'}.seed",
                      "give seeds as seeds = [...]")
        for name in settings.keys() & sweep.keys():
            self.fail(f"{key}sweep.{name}", "is in both settings and sweep")
        seeds = self.seeds(table["seeds"], f"{key}seeds") if "seeds" in table else None
        return settings, sweep, seeds

    def path(self, value, key: str) -> Path:
        if not isinstance(value, str) or not value:
            self.fail(key, "must be a path")
        return (self.file.parent / value).resolve()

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


def _expand(reader: _Reader, index: int, table: dict, defaults, output: Path) -> list[Job]:
    key = f"jobs[{index}]."
    reader.table(table, f"jobs[{index}]", JOB_KEYS)
    scene = reader.scene(table.get("scene"), f"{key}scene")
    name = table.get("name", scene.stem)
    if not isinstance(name, str) or not name:
        reader.fail(f"{key}name", "must be a non-empty string")
    settings, sweep, seeds = reader.level(table, key)
    base_settings, base_sweep, base_seeds = defaults
    fixed = {k: v for k, v in base_settings.items() if k not in sweep} | settings
    sweep = {k: v for k, v in base_sweep.items() if k not in settings} | sweep
    jobs = []
    for values in itertools.product(*sweep.values()):
        swept = dict(zip(sweep, values))
        for seed in seeds or base_seeds or [1]:
            label = "-".join([name, *(f"{k}={v}" for k, v in swept.items()), f"seed{seed}"])
            jobs.append(Job(name=label, scene=scene, settings=tuple(sorted((fixed | swept).items())),
                            seed=seed, folder=output / _folder_name(label)))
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
    for name, value in tools.items():
        if not isinstance(value, str) or not value:
            reader.fail(f"tools.{name}", "must be a path or a program name")
    tools = {name: str(reader.path(v, f"tools.{name}")) if "/" in v else v for name, v in tools.items()}
    jobs_table = data.get("jobs")
    if not isinstance(jobs_table, list) or not jobs_table:
        reader.fail("jobs", "missing: at least one [[jobs]] table with a scene")
    jobs = [job for index, table in enumerate(jobs_table)
            for job in _expand(reader, index, table, defaults, output)]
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
