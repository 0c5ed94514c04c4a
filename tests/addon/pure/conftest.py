"""The Blender-independent part of the add-on, in the system python:
    /usr/bin/python3 -m pytest tests/addon/pure
ctest points LIGHTOPT_LIBRARY at the liblightopt.so it built."""
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[3] / "addon"))

from lightopt.core import native  # noqa: E402


@pytest.fixture(scope="session")
def library():
    return native.load()


@pytest.fixture
def context(library):
    return library.context()
