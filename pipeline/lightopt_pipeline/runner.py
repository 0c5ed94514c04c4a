"""What a worker does with one job: run it as a separate process.

A .glb, .gltf or .bsp runs through `lightopt optimize`, a .blend through
`blender -b` and the add-on's batch script, or with runner = "bpy" through
`python -m lightopt.batch` on a Python with the bpy wheel (Blender is not
thread-safe: one process per job), in the add-on's blender_environment
(Debian's Blender must not start on another Python). The process's output goes to the job's own log, job.log in
its folder, after a header per attempt; the result (the report's objective
and lights, or the error) is written to result.json last, so a folder with a
result.json of the job's hash holds a finished job.

The process gets SIGKILL when the worker dies (setpriv --pdeathsig), so a
job rerun elsewhere after a worker was killed never races an orphan.
"""
from __future__ import annotations

import json
import os
import shlex
import shutil
import socket
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from .manifest import RUN_OPTIONS, Job

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "addon"))  # lightopt.core.launch: neither bpy nor numpy
from lightopt.core.launch import batch_module_environment, blender_environment  # noqa: E402

RESULT = "result.json"
LOG = "job.log"
ATTEMPT = "== attempt"


@dataclass(frozen=True)
class Tools:
    lightopt: str
    blender: str
    batch: str
    bpy_python: str = ""

    @classmethod
    def resolve(cls, overrides: dict[str, str]) -> "Tools":
        """The manifest's [tools], else $LIGHTOPT_CLI / $LIGHTOPT_BLENDER,
        else this checkout's build and Blender on PATH."""
        defaults = {"lightopt": os.environ.get("LIGHTOPT_CLI", str(ROOT / "build/native/lightopt")),
                    "blender": os.environ.get("LIGHTOPT_BLENDER", "blender"),
                    "batch": str(ROOT / "addon/lightopt/batch.py")}
        return cls(**(defaults | overrides))


def outputs(job: Job) -> dict[str, Path]:
    lit = "lit.glb" if job.runner == "cli" else "lit.blend"
    return {"out": job.folder / lit, "report": job.folder / "report.json", "log": job.folder / "log.csv"}


def command(job: Job, tools: Tools) -> list[str]:
    """The job's command line: the CLI's, Blender's or the bpy wheel's."""
    files = outputs(job)
    run_flags = [flag for name, value in job.settings if name in RUN_OPTIONS
                 for flag in (RUN_OPTIONS[name], value)]
    solver = [(name, value) for name, value in job.settings if name not in RUN_OPTIONS]
    written = [flag for name, path in files.items() for flag in (f"--{name}", str(path))]
    if job.runner == "cli":
        options = [flag for name, value in solver
                   for flag in ("--" + name.replace(".", "-").replace("_", "-"), value)]
        return [tools.lightopt, "optimize", str(job.scene), *written, "--seed", str(job.seed),
                *run_flags, *options]
    options = [flag for name, value in solver for flag in ("--set", f"{name}={value}")]
    batch = [*written, "--seed", str(job.seed), *run_flags, *options]
    if job.runner == "bpy":
        script = Path(tools.batch)
        return [tools.bpy_python, "-m", f"{script.parent.name}.{script.stem}", str(job.scene), *batch]
    return [tools.blender, "-b", str(job.scene), "--factory-startup", "--python-exit-code", "1",
            "--python", tools.batch, "--", *batch]


def environment(job: Job, tools: Tools) -> dict[str, str]:
    """The worker's environment without another Python (Debian's Blender
    takes its Python prefix from the first python3 on PATH); on the bpy
    wheel with the batch script's add-on folder as PYTHONPATH."""
    if job.runner == "bpy":
        return batch_module_environment(Path(tools.batch).parents[1])
    return blender_environment()


def _dies_with_worker(argv: list[str]) -> list[str]:
    setpriv = shutil.which("setpriv")
    return [setpriv, "--pdeathsig", "KILL", "--", *argv] if setpriv else argv


def _attempts(log: Path) -> int:
    if not log.exists():
        return 0
    return sum(line.startswith(ATTEMPT) for line in log.read_text(errors="replace").splitlines())


def _last_line(text: str) -> str:
    """The last line that says error, else the last line."""
    lines = [line.strip() for line in text.splitlines() if line.strip()]
    errors = [line for line in lines if "error" in line.lower()]
    return (errors or lines or ["no output"])[-1]


def _from_report(path: Path) -> dict:
    result = json.loads(path.read_text())["result"]
    return {"objective": result["objective"], "normalized_objective": result["normalized_objective"],
            "lights": result["light_count"]}


def read_result(folder: Path) -> dict | None:
    try:
        return json.loads((folder / RESULT).read_text())
    except (OSError, ValueError):
        return None


def _run_logged(argv: list[str], env: dict[str, str], log: Path,
                attempt: int) -> tuple[int | None, float, str]:
    """Runs argv with its output appended to log after a header; returns the
    exit code (None when it could not start), the seconds and its output."""
    with open(log, "ab") as stream:
        stream.write(f"{ATTEMPT} {attempt} on {socket.gethostname()} (worker pid {os.getpid()}) "
                     f"at {time.strftime('%Y-%m-%d %H:%M:%S')}\n$ {shlex.join(argv)}\n".encode())
        stream.flush()
        offset = stream.tell()
        start = time.perf_counter()
        try:
            code = subprocess.run(_dies_with_worker(argv), stdout=stream, stderr=subprocess.STDOUT,
                                  env=env, cwd=log.parent).returncode
        except OSError as error:
            code = None
            stream.write(f"error: cannot start {argv[0]}: {error.strerror or error}\n".encode())
        seconds = time.perf_counter() - start
        stream.flush()
        output = log.read_bytes()[offset:].decode(errors="replace")
        stream.write(f"== exit {code} after {seconds:.2f} s\n".encode())
    return code, seconds, output


def run_job(job: Job, digest: str, tools: Tools) -> dict:
    """Runs the job in a process of its own; returns (and writes) its result."""
    job.folder.mkdir(parents=True, exist_ok=True)
    attempt = _attempts(job.folder / LOG) + 1
    code, seconds, output = _run_logged(command(job, tools), environment(job, tools),
                                        job.folder / LOG, attempt)
    result = {"job": job.name, "hash": digest, "seconds": seconds, "attempts": attempt}
    report = outputs(job)["report"]
    if code == 0 and report.exists():
        result |= {"status": "ok", "message": ""} | _from_report(report)
    else:
        result |= {"status": "failed", "message": f"exit {code}: {_last_line(output)}"}
    temporary = job.folder / (RESULT + ".tmp")
    temporary.write_text(json.dumps(result, indent=1) + "\n")
    os.replace(temporary, job.folder / RESULT)
    return result
