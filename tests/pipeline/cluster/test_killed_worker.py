"""A worker killed in the middle of a job: the scheduler reruns the job on
another worker and its result is the one the job gives run by hand. The
cluster is started by hand as on a real one: `dask scheduler` and two
`dask worker` processes on loopback, and submit --scheduler ADDRESS."""
import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from conftest import OFFICE_GLB, QUICK, one_by_one, result_of, submit, summary, write_manifest

DASK = str(Path(sys.executable).parent / "dask")
# About 4 s alone: long enough to be killed in the middle.
LONG = {"method": "adam", "grid": "3x3", "iterations": 400}


def wait_for(condition, what: str, seconds: float = 120.0):
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        value = condition()
        if value:
            return value
        time.sleep(0.05)
    raise AssertionError(f"timed out waiting for {what}")


@pytest.fixture
def cluster(tmp_path):
    """A scheduler and two single-threaded workers (each under a nanny, which
    restarts it when it dies), all on 127.0.0.1."""
    address_file = tmp_path / "scheduler.json"
    scheduler = subprocess.Popen([DASK, "scheduler", "--host", "127.0.0.1", "--port", "0",
                                  "--no-dashboard", "--scheduler-file", str(address_file)])
    processes = [scheduler]
    try:
        address = wait_for(lambda: address_file.exists() and json.loads(address_file.read_text())["address"],
                           "the scheduler")
        processes += [subprocess.Popen([DASK, "worker", address, "--host", "127.0.0.1", "--nthreads", "1",
                                        "--no-dashboard"]) for _ in range(2)]
        yield address
    finally:
        for process in processes:
            process.terminate()
        for process in processes:
            process.wait(timeout=60)


def attempts(log: Path) -> list[str]:
    return re.split(r"^(?=== attempt)", log.read_text(), flags=re.M)[1:] if log.exists() else []


def test_a_killed_worker_has_its_job_rerun_elsewhere_with_the_same_result(tmp_path, cluster):
    manifest = write_manifest(tmp_path, [
        {"scene": str(OFFICE_GLB), "name": "long", "settings": LONG},
        {"scene": str(OFFICE_GLB), "name": "short", "seeds": [1, 2]}])
    running = submit(manifest, "--scheduler", cluster, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                     text=True)
    log = tmp_path / "out/long-seed1/job.log"
    first = wait_for(lambda: attempts(log), "the long job to start")[0]
    victim = int(re.search(r"worker pid (\d+)", first).group(1))
    time.sleep(0.5)
    os.kill(victim, signal.SIGKILL)
    output, _ = running.communicate(timeout=300)
    print(output)
    assert running.returncode == 0, output
    tries = attempts(log)
    assert len(tries) == 2 and "== exit" not in tries[0] and "== exit 0 after" in tries[1]
    assert int(re.search(r"worker pid (\d+)", tries[1]).group(1)) != victim
    rows = summary(manifest)
    assert rows["long-seed1"]["attempts"] == "2" and rows["long-seed1"]["status"] == "ok"
    assert all(rows[f"short-seed{seed}"]["status"] == "ok" for seed in (1, 2))
    reference = one_by_one(OFFICE_GLB, QUICK | LONG, 1, tmp_path / "reference")
    assert result_of(tmp_path / "out/long-seed1/report.json") == reference
