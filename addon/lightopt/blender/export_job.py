"""Export the open scene as a job of the batch pipeline (pipeline/ in the
repository: python -m lightopt_pipeline submit MANIFEST).

Saves a copy of the scene, as it is now (saved or not), beside the manifest
and adds a [[jobs]] table for it to the manifest, made with
output = "<manifest name>-results" when it is new. The job runs the batch
script on that copy, which holds the panel's settings; the panel's seed is
the job's seed. Exporting the same scene again replaces its copy (the
pipeline sees new contents and reruns it) and adds no second table.
"""
from __future__ import annotations

import json
from pathlib import Path

import bpy
from bpy.props import StringProperty
from bpy_extras.io_utils import ExportHelper

from ..core import settings
from . import properties, session
from .operators import _Operator
from .session import UserError


def job_table(scene: str, seed: int) -> str:
    """A [[jobs]] table of the manifest (TOML; JSON strings are TOML's)."""
    return f"\n[[jobs]]\nscene = {json.dumps(scene)}\nseeds = [{seed}]\n"


def add_job(manifest: Path, scene: str, seed: int) -> bool:
    """Adds the job to the manifest unless one of that scene is there."""
    text = (manifest.read_text() if manifest.exists()
            else f"output = {json.dumps(manifest.stem + '-results')}\n")
    if f"\nscene = {json.dumps(scene)}\n" in text:
        return False
    manifest.write_text(text + job_table(scene, seed))
    return True


class LIGHTOPT_OT_export_job(_Operator, ExportHelper):
    bl_idname = "lightopt.export_job"
    bl_label = "Export as Job"
    bl_description = ("Save a copy of this scene beside a batch manifest (TOML) and add it there "
                      "as a job, with the panel's settings and seed")
    filename_ext = ".toml"
    filter_glob: StringProperty(default="*.toml", options={"HIDDEN"})

    def run(self, context):
        if not properties.solver_registered():
            raise UserError(session.library_message())
        try:  # the seed is u64 decimal text (core.settings)
            seed = settings.parse_seed(context.scene.lightopt_solver.seed)
        except ValueError as error:
            raise UserError(f"Seed: {error}") from error
        manifest = Path(self.filepath)
        name = Path(bpy.data.filepath).stem or bpy.path.clean_name(context.scene.name)
        copy = manifest.with_name(f"{name}.blend")
        try:
            manifest.parent.mkdir(parents=True, exist_ok=True)
            bpy.ops.wm.save_as_mainfile(filepath=str(copy), copy=True)
            added = add_job(manifest, copy.name, seed)
        except (OSError, RuntimeError) as error:
            raise UserError(f"Export as job: {error}") from error
        return (f"Added {copy.name} (seed {seed}) to {manifest.name}" if added
                else f"Updated {copy.name}; {manifest.name} has its job already")


CLASSES = (LIGHTOPT_OT_export_job,)
