"""A bad scene fails its job alone: its error is in the summary, the other
jobs finish, the exit status says one failed, and a failed job is not taken
as finished by the next submission."""
from conftest import OFFICE_GLB, submit, summary, write_manifest


def test_a_bad_scene_is_reported_and_the_other_jobs_finish(tmp_path, office_blend):
    (tmp_path / "broken.glb").write_bytes(b"not a scene")
    (tmp_path / "broken.blend").write_bytes(b"not a scene")
    manifest = write_manifest(tmp_path, [{"scene": str(OFFICE_GLB), "name": "good"},
                                         {"scene": "broken.glb", "name": "bad-glb"},
                                         {"scene": "broken.blend", "name": "bad-blend"},
                                         {"scene": str(office_blend), "name": "good-blend"}])
    done = submit(manifest, "--workers", "2")
    assert done.returncode == 1
    rows = summary(manifest)
    assert rows["good-seed1"]["status"] == rows["good-blend-seed1"]["status"] == "ok"
    bad_glb, bad_blend = rows["bad-glb-seed1"], rows["bad-blend-seed1"]
    assert bad_glb["status"] == "failed" and "broken.glb" in bad_glb["message"], bad_glb
    assert bad_glb["lights"] == bad_glb["objective"] == ""
    assert bad_blend["status"] == "failed" and "File format is not supported" in bad_blend["message"]
    again = submit(manifest, "--workers", "2")
    assert again.returncode == 1 and "4 jobs, 2 finished before, 2 to run" in again.stdout


def test_an_unknown_option_stops_the_submission_before_anything_runs(tmp_path):
    manifest = write_manifest(tmp_path, [{"scene": str(OFFICE_GLB), "sweep": {"adam.stpe": [0.1]}}])
    done = submit(manifest, "--workers", "2")
    assert done.returncode == 2 and not (tmp_path / "out").exists()
    assert done.stderr.strip() == (f"lightopt-pipeline: error: {manifest}: adam.stpe: not a lightopt option "
                                   "(in small_office-adam.stpe=0.1-seed1); `lightopt options` lists them")
