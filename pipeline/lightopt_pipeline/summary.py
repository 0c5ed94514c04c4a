"""The summary of a submission: one row per job, as CSV and Markdown."""
from __future__ import annotations

import csv
import os
from pathlib import Path

from .manifest import Job

COLUMNS = ("job", "scene", "settings", "seed", "objective", "normalized_objective", "lights",
           "seconds", "attempts", "status", "message")


def row(job: Job, result: dict, base: Path) -> dict[str, str]:
    """A job's row; result is run_job's (status ok or failed), a stored one
    (shown as cached) or {'status': 'lost', 'message': ...}."""
    number = lambda key, form: format(result[key], form) if key in result else ""
    scene = os.path.relpath(job.scene, base)
    return {"job": job.name, "scene": str(job.scene) if scene.startswith("..") else scene,
            "settings": job.describe_settings(), "seed": str(job.seed),
            "objective": number("objective", ".6g"),
            "normalized_objective": number("normalized_objective", ".6g"),
            "lights": str(result.get("lights", "")), "seconds": number("seconds", ".2f"),
            "attempts": str(result.get("attempts", "")), "status": result["status"],
            "message": result.get("message", "")}


def markdown(rows: list[dict[str, str]]) -> str:
    cell = lambda text: text.replace("|", "\\|") or " "
    lines = ["| " + " | ".join(COLUMNS) + " |", "|" + "---|" * len(COLUMNS)]
    lines += ["| " + " | ".join(cell(r[c]) for c in COLUMNS) + " |" for r in rows]
    return "\n".join(lines) + "\n"


def write(rows: list[dict[str, str]], folder: Path) -> tuple[Path, Path]:
    """summary.csv and summary.md in folder."""
    folder.mkdir(parents=True, exist_ok=True)
    table, text = folder / "summary.csv", folder / "summary.md"
    with open(table, "w", newline="") as stream:
        writer = csv.DictWriter(stream, fieldnames=COLUMNS)
        writer.writeheader()
        writer.writerows(rows)
    text.write_text(markdown(rows))
    return table, text
