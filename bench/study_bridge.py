"""The add-on's ctypes bridge to liblightopt (addon/lightopt/core/native.py),
which the study uses to read scenes and to evaluate lights. It honours
$LIGHTOPT_LIBRARY, which bench/study.py points at the library of the build it
runs."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "addon"))

from lightopt.core import native  # noqa: E402,F401
