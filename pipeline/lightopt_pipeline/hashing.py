"""A job's identity: a hash of its input files' contents and its settings.

A finished job whose folder holds a result with the same hash is not run
again. The inputs of a .gltf are the file and the buffers and images it
names (data: URIs are inside the file already); of any other scene, the file.
"""
from __future__ import annotations

import hashlib
import json
from pathlib import Path
from urllib.parse import unquote

from .manifest import Job

CHUNK = 1 << 20


def file_digest(path: Path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as stream:
        for chunk in iter(lambda: stream.read(CHUNK), b""):
            digest.update(chunk)
    return digest.hexdigest()


def input_files(scene: Path) -> list[Path]:
    """The scene and, for a .gltf, the files its buffers and images name."""
    if scene.suffix.lower() != ".gltf":
        return [scene]
    try:
        document = json.loads(scene.read_text())
        uris = [item.get("uri", "") for kind in ("buffers", "images") for item in document.get(kind, [])]
    except (ValueError, AttributeError, TypeError):  # not glTF: the job's run will say so
        return [scene]
    named = [scene.parent / unquote(uri) for uri in uris if isinstance(uri, str) and uri
             and not uri.startswith("data:")]
    return [scene] + [path for path in named if path.is_file()]


def job_hash(job: Job) -> str:
    """sha256 of the runner, the inputs' contents (by their names relative
    to the scene's folder), the settings and the seed."""
    files = {str(path.relative_to(job.scene.parent)): file_digest(path)
             for path in input_files(job.scene)}
    identity = {"runner": job.runner, "inputs": files, "settings": dict(job.settings), "seed": job.seed}
    return hashlib.sha256(json.dumps(identity, sort_keys=True).encode()).hexdigest()
