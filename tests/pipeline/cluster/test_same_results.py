"""Six jobs (four glTF, two .blend) on a local cluster of two worker
processes give the results of the same jobs run one by one."""
from conftest import OFFICE_GLB, QUICK, one_by_one, result_of, submit, summary, write_manifest


def test_six_jobs_on_two_workers_match_the_jobs_run_one_by_one(tmp_path, office_blend):
    manifest = write_manifest(tmp_path, [
        {"scene": str(OFFICE_GLB), "name": "glb", "seeds": [1, 2], "sweep": {"adam.step": [0.1, 0.2]}},
        {"scene": str(office_blend), "name": "blend", "seeds": [1, 2]}])
    done = submit(manifest, "--workers", "2")
    assert done.returncode == 0, done.stderr
    assert "6 jobs, 0 finished before, 6 to run" in done.stdout
    rows = summary(manifest)
    expected = {f"glb-adam.step={step}-seed{seed}": (OFFICE_GLB, {"adam.step": step}, seed)
                for step in (0.1, 0.2) for seed in (1, 2)}
    expected |= {f"blend-seed{seed}": (office_blend, {}, seed) for seed in (1, 2)}
    assert set(rows) == set(expected)
    for name, (scene, settings, seed) in expected.items():
        row, folder = rows[name], manifest.parent / "out" / name
        assert row["status"] == "ok" and row["attempts"] == "1", row
        reference = one_by_one(scene, QUICK | settings, seed, tmp_path / "reference" / name)
        assert result_of(folder / "report.json") == reference, name
        assert int(row["lights"]) == reference["light_count"] > 0
        assert float(row["normalized_objective"]) == float(f"{reference['normalized_objective']:.6g}")
        lit = "lit.blend" if scene.suffix == ".blend" else "lit.glb"
        assert all((folder / f).stat().st_size > 0 for f in (lit, "log.csv", "job.log"))
    # Different seeds and steps are different runs: the results are not one result copied.
    assert len({rows[name]["objective"] for name in expected}) > 2
    assert (manifest.parent / "out/summary.md").read_text().count("| ok |") == 6
