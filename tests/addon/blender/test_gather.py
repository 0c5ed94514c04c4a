"""The arrays sent to the solver equal the rendered mesh."""
import math

import bpy
import mathutils
import numpy as np
import pytest
from helpers import (diffuse_bsdf, gathered, grid_object, paint_target, point_lamp,
                     principled)

from lightopt.blender import gather
from lightopt.core import units


def modified_object():
    """A grid with a subdivision and an array modifier, two materials, moved,
    rotated and scaled unevenly, with a target and a partial weight group."""
    obj = grid_object(cells=4)
    obj.data.materials.append(principled("Dark", (0.2, 0.3, 0.4)))
    obj.data.materials.append(principled("Light", (0.9, 0.8, 0.7)))
    material_index = np.array([i % 2 for i in range(len(obj.data.polygons))], np.int32)
    obj.data.polygons.foreach_set("material_index", material_index)
    rng = np.random.default_rng(3)
    paint_target(obj, rng.uniform(0, 1, (len(obj.data.vertices), 3)))
    group = obj.vertex_groups.new(name=gather.WEIGHT_GROUP)
    for index in range(0, len(obj.data.vertices), 3):
        group.add([index], float(rng.uniform(0.1, 1.0)), "REPLACE")
    obj.modifiers.new("Subdivision", "SUBSURF").levels = 1
    array = obj.modifiers.new("Array", "ARRAY")
    array.count = 2
    obj.location = (1.0, -2.0, 0.5)
    obj.rotation_euler = (0.3, -0.2, 1.1)
    obj.scale = (1.0, 2.0, 0.5)
    bpy.context.view_layer.update()
    return obj


def reference_arrays(obj, strength, target_units):
    """The same arrays computed the slow, obvious way from the evaluated mesh."""
    depsgraph = bpy.context.evaluated_depsgraph_get()
    evaluated = obj.evaluated_get(depsgraph)
    mesh = evaluated.to_mesh()
    mesh.calc_loop_triangles()
    world = obj.matrix_world
    normal_matrix = world.to_3x3().inverted_safe().transposed()
    positions = [tuple(world @ v.co) for v in mesh.vertices]
    normals = [tuple((normal_matrix @ v.normal).normalized()) for v in mesh.vertices]
    triangles = [tuple(t.vertices) for t in mesh.loop_triangles]
    bases = [tuple(s.material.node_tree.nodes["Principled BSDF"].inputs["Base Color"]
                   .default_value[:3]) for s in obj.material_slots]
    sums = [[0.0, 0.0, 0.0] for _ in mesh.vertices]
    areas = [0.0 for _ in mesh.vertices]
    for t in mesh.loop_triangles:
        a, b, c = (mathutils.Vector(positions[i]) for i in t.vertices)
        area = mathutils.geometry.area_tri(a, b, c)
        for i in t.vertices:
            areas[i] += area
            for k in range(3):
                sums[i][k] += area * bases[t.material_index][k]
    albedo = [[s / a for s in row] for row, a in zip(sums, areas)]
    attribute = mesh.color_attributes[gather.TARGET_ATTRIBUTE]
    colour = [tuple(d.color[:3]) for d in attribute.data]
    group = obj.vertex_groups[gather.WEIGHT_GROUP].index
    weight = [next((g.weight for g in v.groups if g.group == group), 0.0) for v in mesh.vertices]
    evaluated.to_mesh_clear()
    target = units.target_radiance(np.array(colour), strength, target_units, np.array(albedo))
    return {"positions": positions, "normals": normals, "triangles": triangles,
            "albedo": albedo, "target": target, "weight": weight}


@pytest.mark.parametrize("target_units", units.UNITS)
def test_arrays_equal_the_modified_transformed_mesh(target_units):
    obj = modified_object()
    original_vertices = len(obj.data.vertices)
    result = gathered(strength=3.0, units=target_units)
    expected = reference_arrays(obj, 3.0, target_units)
    arrays = result.arrays
    assert arrays.vertex_count == len(expected["positions"]) > 2 * original_vertices
    np.testing.assert_allclose(arrays.positions, expected["positions"], atol=1e-5)
    np.testing.assert_array_equal(arrays.triangles, expected["triangles"])
    np.testing.assert_allclose(arrays.normals, expected["normals"], atol=1e-5)
    np.testing.assert_allclose(arrays.albedo, expected["albedo"], atol=1e-5)
    np.testing.assert_allclose(arrays.target, expected["target"], rtol=1e-5, atol=1e-7)
    np.testing.assert_allclose(arrays.weight, expected["weight"], atol=1e-6)
    assert 0 < np.count_nonzero(arrays.weight) < arrays.vertex_count
    assert [s.name for s in result.sources] == [obj.name]


def test_weight_rules_for_meshes_with_and_without_target_and_group():
    painted = grid_object("Painted", cells=2)
    paint_target(painted, np.full((9, 3), 0.5))
    grid_object("Plain", cells=2, location=(0, 0, 1))
    dark = grid_object("Dark", cells=2, location=(0, 0, 2))
    dark.vertex_groups.new(name=gather.WEIGHT_GROUP).add([0, 1], 0.7, "REPLACE")
    result = gathered()
    parts = {s.name: slice(s.start, s.start + s.count) for s in result.sources}
    weight, target = result.arrays.weight, result.arrays.target
    np.testing.assert_array_equal(weight[parts["Painted"]], 1.0)
    np.testing.assert_allclose(target[parts["Painted"]], 0.5)
    np.testing.assert_array_equal(weight[parts["Plain"]], 0.0)
    np.testing.assert_array_equal(target[parts["Plain"]], 0.0)
    np.testing.assert_allclose(weight[parts["Dark"]], [0.7, 0.7] + [0.0] * 7)
    np.testing.assert_array_equal(target[parts["Dark"]], 0.0)
    assert result.has_target


def test_albedo_fallbacks():
    grid_object("NoMaterial", cells=1)
    no_nodes = grid_object("NoNodes", cells=1, location=(0, 0, 1))
    material = bpy.data.materials.new("Flat")
    if bpy.app.version >= (5, 0, 0):  # every material renders its node tree: one without a BSDF
        material.node_tree.nodes.clear()
    else:
        material.use_nodes = False
    material.diffuse_color = (0.1, 0.2, 0.3, 1.0)
    no_nodes.data.materials.append(material)
    bright = grid_object("Bright", cells=1, location=(0, 0, 2))
    bright.data.materials.append(principled("Bright", (2.0, 0.5, 0.5)))  # clipped to 1
    lambert = grid_object("Lambert", cells=1, location=(0, 0, 3))
    lambert.data.materials.append(diffuse_bsdf("Lambert", (0.3, 0.6, 0.9)))
    result = gathered()
    parts = {s.name: slice(s.start, s.start + s.count) for s in result.sources}
    albedo = result.arrays.albedo
    np.testing.assert_allclose(albedo[parts["NoMaterial"]], 0.8)
    np.testing.assert_allclose(albedo[parts["NoNodes"]], np.tile([0.1, 0.2, 0.3], (4, 1)),
                               rtol=1e-6)
    np.testing.assert_allclose(albedo[parts["Bright"]], np.tile([1.0, 0.5, 0.5], (4, 1)))
    np.testing.assert_allclose(albedo[parts["Lambert"]], np.tile([0.3, 0.6, 0.9], (4, 1)),
                               rtol=1e-6)


def test_corner_targets_average_per_vertex():
    obj = grid_object(cells=1)
    attribute = obj.data.color_attributes.new(gather.TARGET_ATTRIBUTE, "FLOAT_COLOR", "CORNER")
    attribute.data.foreach_set("color", np.tile([0.25, 0.5, 0.75, 1.0], 4).astype(np.float32))
    np.testing.assert_allclose(gathered().arrays.target, np.tile([0.25, 0.5, 0.75], (4, 1)))


def test_hidden_objects_lamps_and_overlay_are_not_geometry():
    grid_object("Seen", cells=1)
    hidden = grid_object("Hidden", cells=1, location=(0, 0, 1))
    hidden.hide_render = True
    point_lamp("Lamp", (0, 0, 3), 10.0)
    tagged = grid_object("Tagged", cells=1, location=(0, 0, 2))
    tagged[gather.TAG] = True
    assert [s.name for s in gathered().sources] == ["Seen"]


def test_collection_instances_are_expanded_in_world_space():
    obj = grid_object("Source", cells=1)
    collection = bpy.data.collections.new("Instanced")
    bpy.context.scene.collection.objects.unlink(obj)
    collection.objects.link(obj)
    instance = bpy.data.objects.new("Instance", None)
    instance.instance_type = "COLLECTION"
    instance.instance_collection = collection
    instance.location = (0.0, 0.0, 5.0)
    bpy.context.scene.collection.objects.link(instance)
    result = gathered()
    assert [s.instance for s in result.sources] == [True]
    np.testing.assert_allclose(result.arrays.positions[:, 2], 5.0)
    assert math.isclose(float(np.ptp(result.arrays.positions[:, 0])), 2.0, rel_tol=1e-6)
