"""The study's own parts that can be wrong without any figure showing it:
the multi-floor office that headless Blender builds, and the study section of
docs/RESULTS.md, which must replace only itself."""
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "bench"))

import study_report  # noqa: E402


def test_study_section_replaces_only_itself(tmp_path):
    results = tmp_path / "RESULTS.md"
    other = "<!-- bench_direct:begin -->\nfigures of another benchmark\n<!-- bench_direct:end -->\n"
    results.write_text("# lightopt results\n\n" + other + "\n" + study_report.BEGIN + "\nSTALE STUDY SECTION\n" + study_report.END
                       + "\n\ntail\n")
    study_report.write({}, {}, {}, tmp_path / "study", results, 1.0, quick=True)
    text = results.read_text()
    assert other in text and text.endswith("tail\n")
    assert "STALE STUDY SECTION" not in text and text.count(study_report.BEGIN) == 1
    study_report.write({}, {}, {}, tmp_path / "study", results, 2.0, quick=True)
    assert results.read_text().count(study_report.BEGIN) == 1


def test_study_section_is_appended_to_a_file_without_one(tmp_path):
    results = tmp_path / "RESULTS.md"
    results.write_text("# lightopt results\n\nkept\n")
    study_report.write({}, {}, {}, tmp_path / "study", results, 1.0, quick=True)
    text = results.read_text()
    assert text.startswith("# lightopt results\n\nkept\n") and study_report.END in text


@pytest.fixture(scope="module")
def multi_floor(tmp_path_factory):
    library = os.environ.get("LIGHTOPT_LIBRARY")
    if not library:
        pytest.skip("LIGHTOPT_LIBRARY is not set (ctest sets it)")
    out = tmp_path_factory.mktemp("office") / "office.glb"
    done = subprocess.run(["blender", "-b", "--factory-startup", "--python-exit-code", "1", "--python",
                           str(ROOT / "blender_scenes" / "multi_floor_office.py"), "--", "--gltf", str(out),
                           "--cell", "0.5"], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    from study_bridge import native
    return native.load().context().load_scene(out).arrays()


def test_multi_floor_office_has_a_desk_target_on_every_floor(multi_floor):
    weighted = multi_floor["weight"] > 0
    # glTF is y-up: the desk tops of floor k lie at 3.5 k + 0.75 m.
    heights = np.unique(np.round(multi_floor["positions"][weighted, 1], 3))
    assert heights.tolist() == [0.75, 4.25, 7.75]
    assert np.allclose(multi_floor["normals"][weighted], [0, 1, 0], atol=1e-5)
    assert np.allclose(multi_floor["target"][weighted], 0.7 * 500 / 683 / np.pi, rtol=1e-5)
    assert np.all(multi_floor["target"][~weighted] == 0)
    assert np.allclose(multi_floor["albedo"][weighted], 0.7)


def test_multi_floor_office_rooms_are_closed_and_face_inwards(multi_floor):
    positions, normals = multi_floor["positions"], multi_floor["normals"]
    inside = np.array([8.0, 1.5, -5.0])  # a point of floor 0's room (Blender's -y is glTF's z)
    on_room = (positions[:, 1] < 3.01) & ~(multi_floor["weight"] > 0)
    faces_in = np.einsum("ij,ij->i", normals[on_room], inside - positions[on_room]) > 0
    # Everything of floor 0 but the desks' sides faces the room's centre.
    assert faces_in.mean() > 0.9
