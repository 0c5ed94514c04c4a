"""The viewport preview of a run's lights (blender/preview.py), drawn with
the gpu module into an offscreen buffer: the bpy wheels only (the Blender
binary's -b has no GPU; on 3.4 the Xvfb window test draws it in a real
viewport). Checks the pixels: a dot in each light's colour at its place, a
ring whose size follows its power, nothing elsewhere."""
import bpy
import gpu
import numpy as np
from mathutils import Matrix

from lightopt.blender import preview
from lightopt.core import native

SIZE = 64


def start_gpu():
    """The bpy module brings its GPU up with the first render."""
    scene = bpy.context.scene
    scene.render.engine = "BLENDER_WORKBENCH"
    scene.render.resolution_x = scene.render.resolution_y = 8
    camera = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    scene.collection.objects.link(camera)
    scene.camera = camera
    bpy.ops.render.render()


def draw_offscreen() -> np.ndarray:
    """preview's draw callback into a SIZE x SIZE buffer, identity view and
    projection (x, y in [-1, 1]); RGBA rows, bottom row first."""
    offscreen = gpu.types.GPUOffScreen(SIZE, SIZE)
    try:
        with offscreen.bind():
            framebuffer = gpu.state.active_framebuffer_get()
            framebuffer.clear(color=(0.0, 0.0, 0.0, 0.0))
            with gpu.matrix.push_pop(), gpu.matrix.push_pop_projection():
                gpu.matrix.load_matrix(Matrix.Identity(4))
                gpu.matrix.load_projection_matrix(Matrix.Identity(4))
                preview._draw()
            buffer = framebuffer.read_color(0, 0, SIZE, SIZE, 4, 0, "FLOAT")
    finally:
        offscreen.free()
    buffer.dimensions = SIZE * SIZE * 4
    return np.array(buffer, np.float32).reshape(SIZE, SIZE, 4)


def save_png(pixels, path):
    image = bpy.data.images.new("lightopt preview", SIZE, SIZE, alpha=True)
    image.pixels.foreach_set(pixels.ravel())
    image.filepath_raw = str(path)
    image.file_format = "PNG"
    image.save()
    print(f"preview drawn offscreen: {path}")


def test_the_preview_draws_each_light_in_its_colour(tmp_path):
    start_gpu()
    lights = np.zeros(2, native.LIGHT_DTYPE)
    lights["position"] = [(-0.5, 0.0, 0.0), (0.5, 0.0, 0.0)]
    lights["power"] = 125.0  # ring radius 0.05 * 125^(1/3) = 0.25: 8 pixels
    lights["color"] = [(1.0, 0.0, 0.0), (0.0, 1.0, 0.0)]
    preview.set_lights(lights)
    try:
        pixels = draw_offscreen()
    finally:
        preview.disable()
    save_png(pixels, tmp_path / "preview.png")
    row = SIZE // 2
    for column, colour in ((16, (1, 0, 0)), (48, (0, 1, 0))):
        np.testing.assert_allclose(pixels[row, column], (*colour, 1), atol=0.01)  # the dot
        # The ring, 8 pixels out (the dot is 10 pixels wide): lit within a
        # pixel of each of its four ends, and nothing between dot and ring.
        for dx, dy in ((8, 0), (-8, 0), (0, 8), (0, -8)):
            near = pixels[row + dy - 1:row + dy + 2, column + dx - 1:column + dx + 2].reshape(-1, 4)
            lit = near[near[:, 3] > 0.5]
            assert len(lit), (dx, dy)
            np.testing.assert_allclose(lit[:, :3], np.tile(colour, (len(lit), 1)), atol=0.01)
        assert pixels[row, column + 6, 3] == 0 and pixels[row + 11, column, 3] == 0
    assert pixels[2, 2, 3] == 0 and pixels[SIZE - 3, SIZE // 2, 3] == 0


def test_no_lights_draws_nothing():
    start_gpu()
    preview.set_lights(np.zeros(0, native.LIGHT_DTYPE))
    pixels = draw_offscreen()
    assert not pixels[..., 3].any()
