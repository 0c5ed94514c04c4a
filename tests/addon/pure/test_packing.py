"""Array packing: shapes, offsets, transforms, per-vertex albedo."""
import numpy as np
import pytest
from scenes import plane

from lightopt.core import native, packing


def test_flat_buffers_become_rows_of_the_right_types():
    arrays = packing.scene_arrays(np.arange(9, dtype=np.float64), np.array([0, 1, 2], np.int32),
                                  np.full(9, 0.5), np.zeros(9), np.ones(3))
    assert arrays.positions.shape == (3, 3) and arrays.positions.dtype == np.float32
    assert arrays.triangles.shape == (1, 3) and arrays.triangles.dtype == np.uint32
    assert arrays.normals is None
    assert arrays.positions.flags["C_CONTIGUOUS"]


@pytest.mark.parametrize("name, change, message", [
    ("albedo", lambda a: a["albedo"][:-1], r"albedo has shape \(2, 3\); expected \(3, 3\)"),
    ("weight", lambda a: np.ones((3, 2)), r"weight has shape \(3, 2\); expected \(3\)"),
    ("triangles", lambda a: np.array([[0, 1]]), r"triangles have shape \(1, 2\)"),
    ("triangles", lambda a: np.array([[0, -1, 2]]), r"triangles\[0\]\[1\] = -1 is negative"),
    ("positions", lambda a: np.array(["a", "b", "c"]), "positions holds <U1, not numbers"),
])
def test_wrong_shapes_are_named(name, change, message):
    arrays = dict(positions=np.zeros((3, 3)), triangles=np.array([[0, 1, 2]]),
                  albedo=np.zeros((3, 3)), target=np.zeros((3, 3)), weight=np.zeros(3))
    arrays[name] = change(arrays)
    with pytest.raises(packing.PackingError, match=message):
        packing.scene_arrays(**arrays)


def test_a_negative_target_is_refused_naming_the_object_and_vertex():
    target = np.full((4, 3), 0.2, np.float32)
    packing.require_target_not_negative("Table", target)
    target[2, 1] = -0.163
    with pytest.raises(packing.PackingError, match=r"object 'Table', vertex 2: target g = -0.163 is negative"):
        packing.require_target_not_negative("Table", target)


def test_concatenate_shifts_the_indices_of_later_meshes():
    a, b = plane(cells=1), plane(cells=2, height=1.0)
    both = packing.concatenate([a, b])
    assert both.vertex_count == a.vertex_count + b.vertex_count
    np.testing.assert_array_equal(both.triangles[:a.triangle_count], a.triangles)
    np.testing.assert_array_equal(both.triangles[a.triangle_count:], b.triangles + a.vertex_count)
    np.testing.assert_array_equal(both.positions[both.triangles[-1]],
                                  b.positions[b.triangles[-1]])


def test_concatenated_scene_is_accepted_by_the_library(context):
    scene = context.scene(packing.concatenate([plane(cells=1), plane(cells=2, height=1.0)]))
    assert scene.counts()[:2] == (4 + 9, 2 + 8)


def test_points_and_normals_follow_a_non_uniform_scale_and_rotation():
    matrix = np.array([[0.0, -3.0, 0.0, 1.0],  # rotate 90 degrees about z, scale y by 3
                       [1.0, 0.0, 0.0, 2.0],
                       [0.0, 0.0, 1.0, 3.0],
                       [0.0, 0.0, 0.0, 1.0]])
    points = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], np.float32)
    np.testing.assert_allclose(packing.transform_points(matrix, points),
                               [[1.0, 3.0, 3.0], [-2.0, 2.0, 3.0]])
    # A plane through those two directions, tilted: its normal must stay
    # perpendicular to the transformed tangents, and of unit length.
    tangent_a, tangent_b = np.array([1.0, 1.0, 0.0]), np.array([0.0, 0.0, 1.0])
    normal = np.cross(tangent_a, tangent_b)[None].astype(np.float32)
    out = packing.transform_normals(matrix, normal)[0]
    linear = matrix[:3, :3]
    assert abs(out @ (linear @ tangent_a)) < 1e-6 and abs(out @ (linear @ tangent_b)) < 1e-6
    assert np.linalg.norm(out) == pytest.approx(1.0)


def test_vertex_albedo_weighs_the_materials_around_a_vertex_by_area():
    # Vertex 0 is shared by a triangle of area 1 (albedo 0.2) and one of
    # area 3 (albedo 0.6): (0.2 * 1 + 0.6 * 3) / 4 = 0.5.
    triangles = np.array([[0, 1, 2], [0, 3, 4]])
    albedo = packing.vertex_albedo(6, triangles, np.array([1.0, 3.0]),
                                   np.array([[0.2, 0.2, 0.2], [0.6, 0.6, 0.6]]))
    np.testing.assert_allclose(albedo[0], 0.5, rtol=1e-6)
    np.testing.assert_allclose(albedo[1], 0.2, rtol=1e-6)
    np.testing.assert_allclose(albedo[3], 0.6, rtol=1e-6)
    np.testing.assert_array_equal(albedo[5], 0.0)  # in no triangle


def test_vertex_albedo_of_degenerate_triangles_is_the_plain_mean():
    albedo = packing.vertex_albedo(3, np.array([[0, 1, 2], [0, 1, 2]]), np.zeros(2),
                                   np.array([[0.2, 0.4, 0.6], [0.4, 0.6, 0.8]]))
    np.testing.assert_allclose(albedo[0], [0.3, 0.5, 0.7], rtol=1e-6)


def test_corner_values_average_per_vertex():
    out = packing.corner_to_point(3, np.array([0, 1, 0, 2]),
                                  np.array([[1.0, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1]]))
    np.testing.assert_allclose(out, [[0.5, 0, 0.5], [0, 1, 0], [1, 1, 1]])


def test_make_lights_fills_every_field():
    lights = packing.make_lights([[1, 2, 3]], [4.0], [[0.5, 0.25, 1.0]], [native.LIGHT_KEEP])
    assert lights.dtype == native.LIGHT_DTYPE
    assert tuple(lights[0]["position"]) == (1, 2, 3) and lights[0]["power"] == 4.0
    assert tuple(lights[0]["color"]) == (0.5, 0.25, 1.0) and lights[0]["flags"] == 8
    assert tuple(packing.make_lights([[0, 0, 0]], [1.0])[0]["color"]) == (1.0, 1.0, 1.0)
