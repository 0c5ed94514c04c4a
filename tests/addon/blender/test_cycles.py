"""lightopt's radiance against Cycles' (issue 6): what Cycles' vertex bake
writes, and lightopt agreeing with it on the scenes of
blender_scenes/compare_cycles.py.

Tolerances. Cycles' bake is noisy; each comparison bakes twice (seeds 1 and
2) and measures the noise of one bake from the two (compare_cycles.noise).
The reference is their mean, noise / sqrt(2) off, so lightopt's measured
error is at most its own error plus that: a check "error <= model tolerance
+ noise / sqrt(2)" fails only when lightopt's own error exceeds the model
tolerance. The model tolerances:
- direct light, per vertex 0.5%: lightopt's direct light is exact up to
  float rounding (tighter than the issue's 2% target); per planar face 0.5%;
- all light, per vertex 5% (the issue's target): lightopt's indirect light
  is an approximation (radiance carried between vertices over a finite set of
  directions, bounces cut off by effects.tolerance); per planar face 2%,
  where the documented run measures about 0.6%.
Each test also shows that it resolves a small error: lightopt's radiance
scaled by a few per cent fails the measures that the noise leaves sharp
(per face always, per vertex for direct light).

Indirect light alone on the furnished L-shaped room (issue 16): the RMS of
the per-vertex relative error with Cycles' noise taken out (exact for an RMS:
the bakes' noise adds to its square). The documented run (compare_cycles.py
--indirect, 4096 samples, docs/RESULTS.md) measured 2.8% at the defaults and
6.1% with the library before issue 16; at this test's 512 samples the noise
correction leaves more (4.2% at the defaults, 5.9% with the old defaults'
settings, on this commit). The test holds the defaults to INDIRECT_RMS and
checks that the old defaults' settings fail the same limit in the same run.
"""
import math

import bpy
import numpy as np
import pytest

import compare_cycles as cc
import small_office
from lightopt.blender import gather

# lightopt's own error that each measure allows (see the module docstring).
DIRECT_ERROR, DIRECT_FACE_ERROR = 0.005, 0.005
ALL_LIGHT_ERROR, ALL_LIGHT_FACE_ERROR = 0.05, 0.02
# Samples for a CI run of a few seconds per bake; the documented run
# (compare_cycles.py) uses more.
DIRECT_SAMPLES, ALL_LIGHT_SAMPLES, ALL_LIGHT_BOUNCES = 256, 128, 64
# The furnished room's indirect light: its bakes' noise must stay well below
# the error told apart (about 7% per vertex at 512 samples).
INDIRECT_SAMPLES, INDIRECT_RMS = 512, 0.048


def allowance(model_tolerance: float, noise: float) -> float:
    return model_tolerance + noise / math.sqrt(2.0)


def plane_under_lamp(albedo):
    """A flat 4 x 4 m grid of the given albedo, a lamp of 4 pi^2 W 1 m over
    its centre: Lambertian radiance rho * cos(theta) / r^2 (reference.md)."""
    scene = bpy.context.scene
    bpy.ops.mesh.primitive_grid_add(x_subdivisions=10, y_subdivisions=10, size=4.0)
    obj = bpy.context.object
    obj.data.materials.append(cc.material("Plane", albedo))
    cc.add_lamp(scene, "Lamp", (0.0, 0.0, 1.0), 4.0 * math.pi ** 2)
    small_office.dark_world(scene)
    bpy.context.view_layer.update()
    return scene


def test_diffuse_bake_writes_scene_linear_lambertian_radiance():
    albedo = np.array([0.5, 0.25, 0.125])
    scene = plane_under_lamp(albedo)
    gathered = gather.gather_scene(bpy.context.evaluated_depsgraph_get(), 1.0, "RADIANCE")
    positions = gathered.arrays.positions.astype(np.float64)
    to_lamp = np.array([0.0, 0.0, 1.0]) - positions
    distance = np.linalg.norm(to_lamp, axis=1)
    irradiance_over_pi = to_lamp[:, 2] / distance ** 3  # cos(theta) / r^2
    centre = int(np.argmin(distance))
    assert distance[centre] == pytest.approx(1.0)

    def bake(passes):
        return cc.bake_meshes(scene, gathered.sources, passes, 4, 1, 0).radiance

    radiance = bake(cc.DIRECT)
    np.testing.assert_allclose(radiance[centre], albedo, rtol=1e-5)
    np.testing.assert_allclose(radiance, irradiance_over_pi[:, None] * albedo, rtol=1e-3)
    # Without COLOR the albedo is divided out.
    np.testing.assert_allclose(bake({"DIRECT"}), np.repeat(irradiance_over_pi[:, None], 3, 1),
                               rtol=1e-3)
    # Scene-linear: the view transform, look and exposure do not touch it.
    scene.view_settings.view_transform = "Filmic"
    scene.view_settings.look = "High Contrast"
    scene.view_settings.exposure = 2.0
    np.testing.assert_array_equal(bake(cc.DIRECT), radiance)
    # And lightopt's radiance is the same number.
    lightopt = cc.lightopt_radiance(gathered.arrays, scene, cc.direct_only_options())
    np.testing.assert_allclose(lightopt, radiance, rtol=2e-4)


def check(comparison, error: float, face_error: float, power_error: float,
          per_vertex_resolves: bool) -> None:
    """lightopt within the tolerances, and its radiance times 1 + power_error
    outside them (per face; per vertex too where per_vertex_resolves)."""
    per_vertex = allowance(error, comparison.noise)
    per_face = allowance(face_error, comparison.face_noise)
    scaled = 1.0 + power_error
    summary = (f"{comparison.scene}: error {comparison.error():.4f} (allowed {per_vertex:.4f}; "
               f"{comparison.error(scaled):.4f} scaled by {scaled}), face error "
               f"{comparison.face_error():.4f} (allowed {per_face:.4f}; "
               f"{comparison.face_error(scaled):.4f} scaled)")
    print(summary)
    assert comparison.error() <= per_vertex, summary
    assert comparison.face_error() <= per_face, summary
    assert comparison.face_error(scaled) > per_face, summary
    if per_vertex_resolves:
        assert comparison.error(scaled) > per_vertex, summary


@pytest.mark.parametrize("name", list(cc.SCENES))
def test_direct_light_matches_cycles(name):
    comparison = cc.compare(name, cc.DIRECT, DIRECT_SAMPLES, 0, cc.direct_only_options())
    check(comparison, DIRECT_ERROR, DIRECT_FACE_ERROR, power_error=0.02, per_vertex_resolves=True)


@pytest.mark.skipif(not cc.has_indirect_light(), reason="this liblightopt has no indirect light")
def test_all_light_matches_cycles_at_default_settings():
    comparison = cc.compare("box", cc.ALL_LIGHT, ALL_LIGHT_SAMPLES, ALL_LIGHT_BOUNCES, {})
    check(comparison, ALL_LIGHT_ERROR, ALL_LIGHT_FACE_ERROR, power_error=0.05,
          per_vertex_resolves=False)


@pytest.mark.skipif(not cc.has_indirect_light(), reason="this liblightopt has no indirect light")
def test_indirect_light_of_the_furnished_room_matches_cycles():
    models = {label: cc.INDIRECT_MODELS[label] for label in (cc.DEFAULTS, cc.BEFORE)}
    comparison = cc.compare_indirect("furnished", INDIRECT_SAMPLES, ALL_LIGHT_BOUNCES, models)
    rms = {label: comparison.statistics(label)[2][1] for label in models}
    print(f"furnished: indirect light, RMS without noise {rms} (limit {INDIRECT_RMS})")
    assert rms[cc.DEFAULTS] <= INDIRECT_RMS, rms
    assert rms[cc.BEFORE] > INDIRECT_RMS, rms  # the limit tells the old defaults' error apart
