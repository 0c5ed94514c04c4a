"""Debian's Blender and the Python that launches it.

Debian's `blender` links the system libpython and takes its Python prefix
from the first `python3` on PATH. Started from a virtual environment or a
pyenv Python, Blender's `sys.prefix` points there, and `import numpy` fails
inside the add-on when that prefix has no numpy. `explain_missing_numpy`
says so and how to fix it; `blender_environment` is the environment in
which a launcher (a pipeline, a test) starts `blender` to avoid it, and
`python3 launch.py COMMAND ARGS...` runs a command in it (ctest does, for
every test that starts Blender: a pyenv shim of ctest puts pyenv's Python
first on PATH).

No bpy, no numpy here: this runs where numpy is the thing missing.
"""
from __future__ import annotations

import os
import shutil
import sys
from pathlib import Path

SYSTEM_PYTHON = Path("/usr/bin/python3")
SYSTEM_PREFIX = "/usr"


def explain_missing_numpy(error: ImportError, prefix: str = sys.prefix,
                          python3: str | None = None) -> str:
    """What a failed `import numpy` inside Blender means, and its fix."""
    python3 = python3 if python3 is not None else shutil.which("python3") or "none"
    text = f"numpy cannot be imported into Blender's Python ({error})."
    if prefix != SYSTEM_PREFIX:
        return (f"{text} Blender's Python runs from {prefix}, not {SYSTEM_PREFIX}: Debian's "
                f"Blender takes its Python prefix from the first python3 on PATH ({python3}), "
                "here a virtual environment or another Python without numpy. Start Blender "
                f"with {SYSTEM_PYTHON} first on PATH (deactivate the environment, or run "
                "env PATH=/usr/bin:$PATH blender ...), or start it through "
                "lightopt.core.launch.blender_environment().")
    return f"{text} Install numpy for it (Debian: apt-get install python3-numpy)."


def check_numpy() -> None:
    """Raises ImportError with explain_missing_numpy's text when numpy is missing."""
    try:
        import numpy  # noqa: F401
    except ImportError as error:
        raise ImportError(explain_missing_numpy(error)) from error


# Variables that point a Python at another installation's prefix or modules.
PYTHON_VARIABLES = ("PYTHONHOME", "PYTHONPATH", "VIRTUAL_ENV", "PYTHONEXECUTABLE")


def _foreign_python(folder: str) -> bool:
    """Whether folder is another Python's: a virtual environment's or conda's
    bin, or one whose python3 is not Debian's (pyenv's versions and shims,
    /usr/local/bin)."""
    path = Path(folder or ".")
    if (path.parent / "pyvenv.cfg").exists() or (path.parent / "conda-meta").exists():
        return True
    candidate = path / "python3"
    return candidate.exists() and not (SYSTEM_PYTHON.exists()
                                       and candidate.resolve() == SYSTEM_PYTHON.resolve())


def blender_environment(environ: dict[str, str] | None = None) -> dict[str, str]:
    """A copy of environ (default os.environ) without another Python: no
    PYTHONHOME, PYTHONPATH, VIRTUAL_ENV or PYTHONEXECUTABLE, and no folder of
    another Python on PATH, so that Debian's Blender runs on its own Python."""
    env = {k: v for k, v in (os.environ if environ is None else environ).items()
           if k not in PYTHON_VARIABLES}
    folders = env.get("PATH", "").split(os.pathsep)
    env["PATH"] = os.pathsep.join(f for f in folders if not _foreign_python(f))
    return env


def batch_module_environment(addon: str | Path, environ: dict[str, str] | None = None
                             ) -> dict[str, str]:
    """blender_environment(environ) with addon, the folder holding the
    lightopt package, as PYTHONPATH: where `python -m lightopt.batch` runs on
    a bpy wheel's Python (started by its path, so PATH does not matter)."""
    return blender_environment(environ) | {"PYTHONPATH": str(addon)}


if __name__ == "__main__":
    # python3 launch.py COMMAND ARGS...: runs COMMAND (blender, or anything
    # that starts it) in blender_environment(), e.g. from a pyenv shim's PATH.
    if len(sys.argv) < 2:
        raise SystemExit("usage: python3 launch.py COMMAND [ARGS...]")
    os.execvpe(sys.argv[1], sys.argv[1:], blender_environment())
