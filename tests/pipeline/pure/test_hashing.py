"""A job's hash changes with its inputs' contents and settings, and only then."""
import json
from dataclasses import replace
from pathlib import Path

from lightopt_pipeline.hashing import input_files, job_hash
from lightopt_pipeline.manifest import Job


def job(scene: Path, settings=(("adam.step", "0.1"),), seed=1, name="a") -> Job:
    return Job(name=name, scene=scene, settings=settings, seed=seed, folder=scene.parent / name,
               runner="cli")


def test_the_hash_follows_contents_settings_and_seed(tmp_path):
    scene = tmp_path / "room.glb"
    scene.write_bytes(b"one")
    first = job_hash(job(scene))
    assert job_hash(job(scene, name="other")) == first  # the name and folder are not inputs
    assert job_hash(job(scene, seed=2)) != first
    assert job_hash(job(scene, settings=(("adam.step", "0.2"),))) != first
    assert job_hash(replace(job(scene), runner="bpy")) != first  # another program's run
    scene.write_bytes(b"two")
    assert job_hash(job(scene)) != first
    scene.write_bytes(b"one")
    assert job_hash(job(scene)) == first


def test_a_gltf_hashes_the_buffers_and_images_it_names(tmp_path):
    scene = tmp_path / "room.gltf"
    (tmp_path / "mesh data.bin").write_bytes(b"vertices")
    (tmp_path / "tex.png").write_bytes(b"pixels")
    scene.write_text(json.dumps({"buffers": [{"uri": "mesh%20data.bin"}, {"uri": "data:abc"}],
                                 "images": [{"uri": "tex.png"}, {"bufferView": 0}]}))
    assert input_files(scene) == [scene, tmp_path / "mesh data.bin", tmp_path / "tex.png"]
    first = job_hash(job(scene))
    (tmp_path / "mesh data.bin").write_bytes(b"other vertices")
    assert job_hash(job(scene)) != first


def test_a_broken_gltf_is_hashed_as_a_file(tmp_path):
    scene = tmp_path / "room.gltf"
    scene.write_text("{ not json")
    assert input_files(scene) == [scene]
    assert len(job_hash(job(scene))) == 64
