"""pytest inside Blender:

    blender -b --factory-startup --python-exit-code 1 \
        --python tests/addon/run_pytest.py -- [pytest arguments]

The add-on is imported from this checkout (addon/ goes first on sys.path);
a failing test makes Blender exit with pytest's status."""
import sys
from pathlib import Path

import addon_utils
import pytest

REPO = Path(__file__).resolve().parent.parent.parent
sys.path.insert(0, str(REPO / "addon"))
# Enabled before the tests import its modules, so both see the same ones.
addon_utils.enable("lightopt", default_set=True, handle_error=None)
arguments = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else [str(REPO / "tests/addon/blender")]
status = pytest.main(["-p", "no:cacheprovider", *arguments])
if status != 0:
    raise SystemExit(int(status))
