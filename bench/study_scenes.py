"""The study's scenes: where each comes from, or why it is missing.

- small office (thesis 5.1.1): scenes/small_office.glb, made by
  blender_scenes/small_office.py (one room, two tables with a 500 lx target).
- multi-floor office (thesis 3.5, Fig. 3.8): blender_scenes/multi_floor_office.py,
  generated into the work folder (not committed); also at several target
  resolutions for the accuracy study.
- Quake map oa_dm4 (thesis 5.1.2): Debian's openarena-081-maps, installed here
  when missing, converted by `lightopt convert` (the BSP reader).
"""
import shutil
import subprocess
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Optional

import numpy as np

from study_bridge import native

ROOT = Path(__file__).resolve().parent.parent
PK3 = Path("/usr/share/games/openarena/baseoa/pak1-maps.pk3")
QUAKE_PACKAGE = "openarena-081-maps"
QUAKE_MAP = "oa_dm4"


@dataclass
class Scene:
    name: str
    title: str
    path: Optional[Path] = None
    missing: Optional[str] = None  # why there is no path
    note: str = ""
    target_max: float = 0.0
    vertices: int = 0
    weighted: int = 0
    variants: dict = field(default_factory=dict)  # cell size -> path (accuracy study)
    # Solver flags every run on this scene gets (said in the results).
    flags: list = field(default_factory=list)
    effects: list = field(default_factory=list)  # the effects plan at the default settings, a line each


def blender_scene(out, cell=0.25, blend=None):
    if out.exists():
        return out
    command = ["blender", "-b", "--factory-startup", "--python-exit-code", "1",
               "--python", str(ROOT / "blender_scenes" / "multi_floor_office.py"), "--",
               "--gltf", str(out), "--cell", str(cell)]
    if blend:
        command += ["--blend", str(blend)]
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode != 0 or not out.exists():
        raise RuntimeError(f"Blender failed to build {out.name}:\n{done.stdout[-2000:]}\n{done.stderr[-2000:]}")
    print("  " + next((l for l in done.stdout.splitlines() if l.startswith("multi_floor_office")), out.name))
    return out


def describe(scene):
    """Target statistics and the default effects plan, through the library's
    own reader."""
    handle = native.load().context().load_scene(scene.path)
    arrays = handle.arrays()
    scene.effects = handle.plan()["lines"]
    weighted = arrays["weight"] > 0
    scene.vertices = len(arrays["weight"])
    scene.weighted = int(np.count_nonzero(weighted))
    scene.target_max = float(arrays["target"][weighted].max()) if scene.weighted else 0.0
    return scene


def small_office():
    return Scene("small_office", "Small office", ROOT / "scenes" / "small_office.glb",
                 note="scenes/small_office.glb (blender_scenes/small_office.py)")


def multi_floor(folder, quick):
    path = blender_scene(folder / "multi_floor_office.glb", 0.25, blend=folder / "multi_floor_office.blend")
    # With indirect light a run here takes minutes (26k vertices, ~2000
    # evaluations): too long for the study's many runs.
    scene = Scene("multi_floor", "Multi-floor office", path, flags=["--indirect", "off"],
                  note="blender_scenes/multi_floor_office.py, 3 floors of 16x10 m, 0.25 m cells (generated); "
                       "direct light only, to keep its many runs within the study's time")
    cells = (0.5, 0.25) if quick else (1.0, 0.5, 0.25, 0.125)
    scene.variants = {c: blender_scene(folder / f"multi_floor_office_cell{c}.glb", c)
                      if c != 0.25 else path for c in cells}
    return scene


def install_quake_maps():
    """The maps are installed when the benchmark runs (not a build dependency)."""
    if PK3.exists():
        return None
    sudo = [] if shutil.which("id") and subprocess.run(["id", "-u"], capture_output=True, text=True).stdout.strip() == "0" else ["sudo"]
    print(f"  installing {QUAKE_PACKAGE} (apt-get)")
    for step in (["apt-get", "update"], ["apt-get", "install", "-y", "--no-install-recommends", QUAKE_PACKAGE]):
        done = subprocess.run(sudo + step, capture_output=True, text=True)
        if done.returncode != 0:
            return f"apt-get could not install {QUAKE_PACKAGE}: {done.stderr.strip()[-300:]}"
    return None if PK3.exists() else f"{QUAKE_PACKAGE} is installed but {PK3} is not there"


def quake(cli, folder):
    scene = Scene("quake", f"Quake map {QUAKE_MAP}")
    problem = install_quake_maps()
    if problem:
        scene.missing = problem
        return scene
    out = folder / f"{QUAKE_MAP}.glb"
    if not out.exists():
        bsp = folder / f"{QUAKE_MAP}.bsp"
        with zipfile.ZipFile(PK3) as pk3:
            bsp.write_bytes(pk3.read(f"maps/{QUAKE_MAP}.bsp"))
        done = subprocess.run([str(cli), "convert", str(bsp), str(out)], capture_output=True, text=True)
        if done.returncode != 0:
            scene.missing = f"lightopt convert failed: {done.stderr.strip()[-300:]}"
            return scene
    scene.path = out
    scene.flags = ["--indirect", "off"]
    scene.note = (f"{PK3.name}:maps/{QUAKE_MAP}.bsp converted by lightopt convert (baked vertex light as target); "
                  "direct light only for the method comparison (a run with indirect light takes about 5x as "
                  "long), plus one ADAM Dynamic run with the default indirect light")
    return scene


def prepare(cli, folder, quick):
    folder.mkdir(parents=True, exist_ok=True)
    scenes = {"small_office": small_office(), "multi_floor": multi_floor(folder, quick),
              "quake": quake(cli, folder)}
    for scene in scenes.values():
        if scene.path:
            describe(scene)
            print(f"  scene {scene.name}: {scene.vertices} vertices, {scene.weighted} weighted, "
                  f"target max {scene.target_max:.4f}")
        else:
            print(f"  scene {scene.name}: MISSING: {scene.missing}")
    return scenes
