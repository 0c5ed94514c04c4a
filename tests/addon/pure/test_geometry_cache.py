"""The geometry kept across presses: reused while the meshes are the same."""
import time

import numpy as np
from scenes import box_room

from lightopt.core import geometry_cache, native
from lightopt.core import job as jobs


def test_a_second_press_on_unchanged_meshes_reuses_the_geometry(context):
    cache = geometry_cache.GeometryCache()
    first = cache.scene(context, box_room())
    again = box_room()
    again.target = again.target * 2.0  # a new goal does not make a new geometry
    second = cache.scene(context, again)
    assert second.geometry_handle() == first.geometry_handle()


def test_a_changed_mesh_gets_a_new_geometry(context):
    cache = geometry_cache.GeometryCache()
    first = cache.scene(context, box_room())
    moved = box_room()
    moved.positions = moved.positions + np.float32(0.01)
    second = cache.scene(context, moved)
    assert second.geometry_handle() != first.geometry_handle()
    # The first scene still works: it holds its own reference.
    assert first.evaluate(None).dark_objective > 0.0


def test_the_key_tells_albedo_and_triangle_changes_apart():
    arrays = box_room()
    key = geometry_cache.geometry_key(arrays)
    darker = box_room()
    darker.albedo = darker.albedo * np.float32(0.5)
    flipped = box_room()
    flipped.triangles = np.ascontiguousarray(flipped.triangles[:, ::-1])
    assert len({key, geometry_cache.geometry_key(darker), geometry_cache.geometry_key(flipped)}) == 3
    assert geometry_cache.geometry_key(box_room()) == key


def test_a_run_on_a_fresh_geometry_reports_the_build_and_can_be_cancelled_in_it(context):
    # A grid start: the first evaluation has lights, so the transport is
    # traced inside lo_run_execute, reporting the build phase.
    scene = geometry_cache.GeometryCache().scene(context, box_room(cells=48))
    options = context.options({"up": "z", "method": "adam", "indirect": "on",
                               "indirect.samples": "512"})
    job = jobs.Job(scene.run(scene.grid_lights(2, 2, 20.0, options), options)).start()
    deadline = time.monotonic() + 60
    while job.progress.phase != "build" and not job.finished and time.monotonic() < deadline:
        time.sleep(0.0005)
    assert job.progress.phase == "build", "the build was never reported"
    assert 0.0 <= job.progress.build_fraction < 1.0
    assert "tracing indirect light" in job.progress.describe()
    job.cancel()
    assert job.wait(timeout=60)
    assert job.error is None and job.summary.cancelled
    assert job.summary.evaluations == 0  # stopped inside the build, before any evaluation


def test_a_geometry_built_on_a_worker_reports_its_bvh_and_is_kept(context):
    arrays = box_room(cells=48)
    build = jobs.GeometryJob(context, arrays).start()
    assert build.wait(timeout=60)
    assert build.error is None
    assert build.progress.fraction == 1.0 and "BVH" in build.progress.describe()
    cache = geometry_cache.GeometryCache()
    assert not cache.holds(arrays)
    cache.keep(arrays, build.result)
    assert cache.holds(arrays)
    scene = cache.scene(context, arrays)  # on the worker's geometry: nothing built again
    assert scene.geometry_handle() == build.result.handle.value


def test_a_cancelled_geometry_build_keeps_nothing(context):
    build = jobs.GeometryJob(context, box_room(cells=48))
    build.cancel()  # before it starts: the build's first report stops it
    assert build.start().wait(timeout=60)
    assert isinstance(build.error, native.Cancelled), build.error
    assert "cancelled" in str(build.error) and build.result is None
