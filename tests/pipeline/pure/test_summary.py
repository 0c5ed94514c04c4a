"""The summary's rows, CSV and Markdown."""
import csv
from pathlib import Path

from lightopt_pipeline.manifest import Job
from lightopt_pipeline.summary import COLUMNS, markdown, row, write


def test_rows_of_every_status_in_csv_and_markdown(tmp_path):
    scene = tmp_path / "scenes" / "room.glb"
    job = Job(name="room-seed1", scene=scene, settings=(("adam.step", "0.1"), ("method", "adam")),
              seed=1, folder=tmp_path / "out" / "room-seed1", runner="cli")
    ok = row(job, {"status": "ok", "objective": 0.00123456789, "normalized_objective": 0.5,
                   "lights": 3, "seconds": 1.234, "attempts": 2, "message": ""}, tmp_path)
    lost = row(job, {"status": "lost", "message": "KilledWorker: a | b"}, tmp_path)
    assert ok == {"job": "room-seed1", "scene": "scenes/room.glb", "settings": "adam.step=0.1 method=adam",
                  "seed": "1", "objective": "0.00123457", "normalized_objective": "0.5", "lights": "3",
                  "seconds": "1.23", "attempts": "2", "status": "ok", "message": ""}
    assert lost["objective"] == lost["lights"] == "" and lost["status"] == "lost"
    table, text = write([ok, lost], tmp_path / "out")
    with open(table, newline="") as stream:
        assert list(csv.DictReader(stream)) == [ok, lost]
    lines = text.read_text().splitlines()
    assert lines[0] == "| " + " | ".join(COLUMNS) + " |" and len(lines) == 4
    assert lines[3].endswith("| lost | KilledWorker: a \\| b |")
    assert markdown([ok]).count("\n") == 3
