"""The library's file name per platform, in one place (no bpy, no numpy: the
extension build script imports it too).

Only Linux is built and tested here; the other names are what CMake gives a
shared library there."""
from __future__ import annotations

import platform
import sys

# sys.platform prefix: (library file name, extension platform without the CPU)
_PLATFORMS = {"linux": ("liblightopt.so", "linux"), "darwin": ("liblightopt.dylib", "macos"),
              "win32": ("lightopt.dll", "windows")}
# platform.machine(): the CPU as blender_manifest.toml names it
_MACHINES = {"x86_64": "x64", "amd64": "x64", "aarch64": "arm64", "arm64": "arm64"}


def _entry(system: str) -> tuple[str, str]:
    for prefix, entry in _PLATFORMS.items():
        if system.startswith(prefix):
            return entry
    raise OSError(f"lightopt has no library name for the platform {system!r}")


def library_file_name(system: str = sys.platform) -> str:
    """liblightopt.so on Linux, liblightopt.dylib on macOS, lightopt.dll on Windows."""
    return _entry(system)[0]


def extension_platform(system: str = sys.platform, machine: str = platform.machine()) -> str:
    """The manifest's platform tag of this machine, e.g. linux-x64."""
    cpu = _MACHINES.get(machine.lower())
    if cpu is None:
        raise OSError(f"lightopt has no extension platform for the CPU {machine!r}")
    return f"{_entry(system)[1]}-{cpu}"
