"""Output files written whole or not at all, as the library's own writers do
(native/src/io/atomic_file.h): into a temporary file beside the destination,
checked, then renamed over it. A full disk, a file-size limit or a writer
that fails half-way leaves the previous file as it was.

A symlink as the destination is written through (the link stays); a
destination that exists but is not a regular file (a device such as
/dev/null, a FIFO, a directory) is refused.
"""
from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Callable

# The last bytes of a complete PNG: its IEND chunk and that chunk's CRC.
PNG_END = b"IEND\xaeB`\x82"


def ends_with(marker: bytes) -> Callable[[Path], bool]:
    """A completeness check: the file ends with marker."""
    def check(path: Path) -> bool:
        with open(path, "rb") as file:
            file.seek(0, os.SEEK_END)
            size = file.tell()
            file.seek(max(0, size - len(marker)))
            return size >= len(marker) and file.read() == marker
    return check


def replace_whole(path: Path, write: Callable[[Path], object],
                  complete: Callable[[Path], bool] = lambda p: p.stat().st_size > 0) -> None:
    """Calls write(temporary path), checks the result with complete(), then
    renames it over path; raises OSError naming path otherwise."""
    target = Path(os.path.realpath(path))
    if target.exists() and not target.is_file():
        raise OSError(f"cannot write '{path}': it is not a regular file (a device, a FIFO or a "
                      "directory); lightopt replaces regular files only")
    target.parent.mkdir(parents=True, exist_ok=True)
    handle, name = tempfile.mkstemp(prefix=target.name + ".partial-", suffix=target.suffix, dir=target.parent)
    os.close(handle)
    temporary = Path(name)
    # The name is reserved, the file left to the writer: a writer that keeps
    # a backup of what it overwrites (Blender's .blend1) would otherwise
    # leave an empty one beside the result.
    temporary.unlink()
    try:
        write(temporary)
        if not complete(temporary):
            raise OSError(f"cannot write '{path}': the file came out incomplete (a full disk?)")
        os.chmod(temporary, 0o644)  # mkstemp's 0600 would hide the result from others
        os.replace(temporary, target)
    except BaseException:
        temporary.unlink(missing_ok=True)
        raise
