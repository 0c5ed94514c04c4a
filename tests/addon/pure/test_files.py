"""core/files.py: the batch's .blend and render replace the previous file
whole or not at all, like the library's writers (issue 15)."""
import os
import resource
import stat
import subprocess
import sys
from pathlib import Path

import pytest

from lightopt.core import files


def listing(folder):
    return sorted(p.name for p in folder.iterdir())


def test_a_good_write_replaces_the_file(tmp_path):
    out = tmp_path / "render.png"
    out.write_bytes(b"old")
    files.replace_whole(out, lambda p: p.write_bytes(b"data" + files.PNG_END), files.ends_with(files.PNG_END))
    assert out.read_bytes() == b"data" + files.PNG_END
    assert listing(tmp_path) == ["render.png"]
    assert stat.S_IMODE(out.stat().st_mode) == 0o644


def test_a_writer_that_backs_up_what_it_overwrites_leaves_no_backup(tmp_path):
    """As Blender's save_as_mainfile keeps FILE.blend1 of a file it replaces."""
    out = tmp_path / "lit.blend"
    out.write_bytes(b"previous")

    def save_with_backup(path):
        if path.exists():
            path.rename(path.with_name(path.name + "1"))
        path.write_bytes(b"BLENDER")
    files.replace_whole(out, save_with_backup)
    assert out.read_bytes() == b"BLENDER"
    assert listing(tmp_path) == ["lit.blend"]


@pytest.mark.parametrize("failure", ["raises", "incomplete", "empty"])
def test_a_failed_write_keeps_the_previous_file(tmp_path, failure):
    out = tmp_path / "render.png"
    out.write_bytes(b"previous")

    def write(path):
        path.write_bytes(b"" if failure == "empty" else b"half a PNG")
        if failure == "raises":
            raise OSError("disk full")
    complete = files.ends_with(files.PNG_END) if failure == "incomplete" else (lambda p: p.stat().st_size > 0)
    with pytest.raises(OSError):
        files.replace_whole(out, write, complete)
    assert out.read_bytes() == b"previous"
    assert listing(tmp_path) == ["render.png"]


def test_a_write_past_the_file_size_limit_keeps_the_previous_file(tmp_path):
    out = tmp_path / "lit.blend"
    out.write_bytes(b"previous")
    script = ("import signal, sys; from pathlib import Path; from lightopt.core import files;"
              "signal.signal(signal.SIGXFSZ, signal.SIG_IGN);"
              "files.replace_whole(Path(sys.argv[1]), lambda p: p.write_bytes(bytes(100000)))")
    result = subprocess.run([sys.executable, "-c", script, str(out)], capture_output=True, text=True,
                            env={**os.environ, "PYTHONPATH": str(Path(files.__file__).parents[2])},
                            preexec_fn=lambda: resource.setrlimit(resource.RLIMIT_FSIZE, (4096, 4096)))
    assert result.returncode != 0
    assert "File too large" in result.stderr
    assert out.read_bytes() == b"previous"
    assert listing(tmp_path) == ["lit.blend"]


def test_a_symlink_is_written_through_and_a_device_refused(tmp_path):
    target = tmp_path / "real.png"
    target.write_bytes(b"old")
    link = tmp_path / "link.png"
    link.symlink_to(target)
    files.replace_whole(link, lambda p: p.write_bytes(b"new"))
    assert link.is_symlink() and target.read_bytes() == b"new"
    with pytest.raises(OSError, match="is not a regular file"):
        files.replace_whole(Path("/dev/null"), lambda p: p.write_bytes(b"new"))
    assert stat.S_ISCHR(os.stat("/dev/null").st_mode)
