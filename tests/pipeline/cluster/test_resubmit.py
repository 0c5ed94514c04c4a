"""A second submission of the same manifest runs nothing; a changed setting
or scene reruns only the jobs it changes."""
import shutil

from conftest import OFFICE_GLB, submit, summary, write_manifest


def test_a_second_submission_runs_nothing_and_a_change_reruns_its_jobs(tmp_path, office_blend):
    scene = tmp_path / "office.glb"
    shutil.copy(OFFICE_GLB, scene)
    jobs = [{"scene": "office.glb", "seeds": [1, 2]}, {"scene": str(office_blend), "name": "blend"}]
    manifest = write_manifest(tmp_path, jobs)
    first = submit(manifest, "--workers", "2")
    assert first.returncode == 0 and "3 jobs, 0 finished before, 3 to run" in first.stdout
    before = summary(manifest)
    logs = {name: (tmp_path / "out" / name / "job.log").stat().st_mtime_ns for name in before}
    second = submit(manifest, "--workers", "2")
    assert second.returncode == 0 and "3 jobs, 3 finished before, 0 to run" in second.stdout
    after = summary(manifest)
    assert {row["status"] for row in after.values()} == {"cached"}
    for name, row in after.items():
        assert {k: v for k, v in row.items() if k != "status"} == \
            {k: v for k, v in before[name].items() if k != "status"}
        assert (tmp_path / "out" / name / "job.log").stat().st_mtime_ns == logs[name]
    jobs[1]["settings"] = {"adam.iterations": 10}
    write_manifest(tmp_path, jobs)
    third = submit(manifest, "--workers", "2")
    assert third.returncode == 0 and "3 jobs, 2 finished before, 1 to run" in third.stdout
    assert summary(manifest)["blend-seed1"]["status"] == "ok"
    scene.write_bytes(scene.read_bytes() + b"\0" * 4)  # trailing bytes: new contents, the same scene
    fourth = submit(manifest, "--workers", "2")
    assert fourth.returncode == 0 and "3 jobs, 1 finished before, 2 to run" in fourth.stdout
