"""Scene building blocks for the Blender tests."""

import bpy
import numpy as np

from launch import run_batch
from lightopt.blender import gather, operators
from small_office import material as diffuse_bsdf  # noqa: F401 (a Lambertian material)


def grid_object(name="Grid", size=2.0, cells=8, location=(0, 0, 0)):
    bpy.ops.mesh.primitive_grid_add(x_subdivisions=cells, y_subdivisions=cells, size=size,
                                    location=location)
    obj = bpy.context.object
    obj.name = name
    return obj


def principled(name, albedo):
    material = bpy.data.materials.new(name)
    material.use_nodes = True
    material.node_tree.nodes["Principled BSDF"].inputs["Base Color"].default_value = (*albedo, 1)
    return material


def paint_target(obj, colour):
    """colour: (n, 3) per vertex of the original mesh."""
    rgba = np.ones((len(obj.data.vertices), 4), np.float32)
    rgba[:, :3] = colour
    operators.ensure_target(obj.data).data.foreach_set("color", rgba.ravel())
    obj.data.update()


def point_lamp(name, location, energy, color=(1, 1, 1)):
    data = bpy.data.lights.new(name, "POINT")
    data.energy = energy
    data.color = color
    obj = bpy.data.objects.new(name, data)
    obj.location = location
    bpy.context.scene.collection.objects.link(obj)
    bpy.context.view_layer.update()  # matrix_world follows location
    return obj


def select_only(*objects):
    bpy.ops.object.select_all(action="DESELECT")
    for obj in objects:
        obj.select_set(True)
    bpy.context.view_layer.objects.active = objects[0]


def gathered(strength=1.0, units="RADIANCE", original=frozenset()):
    return gather.gather_scene(bpy.context.evaluated_depsgraph_get(), strength, units, original)


def without_targets(scene):
    """Removes every target attribute and weight group."""
    for obj in scene.objects:
        if obj.type == "MESH":
            attribute = obj.data.color_attributes.get(gather.TARGET_ATTRIBUTE)
            if attribute:
                obj.data.color_attributes.remove(attribute)
            group = obj.vertex_groups.get(gather.WEIGHT_GROUP)
            if group:
                obj.vertex_groups.remove(group)


BATCH_TIMEOUT = 300


def batch(repo, blend, *arguments):
    """The batch on a saved .blend, as a pipeline runs it: blender -b with a
    Blender binary, python -m lightopt.batch on the bpy wheel."""
    return run_batch(repo, blend, arguments, BATCH_TIMEOUT)
