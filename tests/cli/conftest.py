import os
import subprocess

import pytest


@pytest.fixture(scope="session")
def lightopt():
    """Runs the lightopt tool; returns the CompletedProcess."""
    executable = os.environ.get("LIGHTOPT_CLI")
    if not executable:
        pytest.fail("set LIGHTOPT_CLI to the lightopt executable (ctest does)")

    def run(*args, timeout=120):
        return subprocess.run([executable, *map(str, args)], capture_output=True, text=True, timeout=timeout)

    return run
