"""lightopt's radiance against Cycles' per light type (issue 14): a spot, a
rectangle and a disk area lamp and an IES point lamp in the box of
blender_scenes/compare_cycles.py, direct light, through the add-on's own
lamp conversion (blender/lamps.py) and bridge.

Tolerances, as test_cycles.py's (lightopt's own error plus the noise of the
mean of two bakes, noise / sqrt(2)): 0.5% per vertex and per planar face for
every type. A spot's cone and blend and an IES profile are evaluated in
closed form; a rectangle's unshadowed light is too (Lambert's formula), its
shadow the visible fraction of a fixed stratified set of points on it, and a
disk's light is the quadrature of those points (measured: 0.1% per vertex at
the default plan). On Cycles 3.x the spot is compared times the cosine to its
axis (compare_cycles.legacy_factor). Cycles 4.0 and 5.0 changed how an IES
profile is interpolated at the ends of its angles; the add-on sets lightopt's
ies.interpolation to the running Blender's (measured at 128 samples: 0.00%
per vertex on 3.4, 4.5 and 5.0, p95 0.02%; with 3.x's on 4.5 1.52%, p95 5%).
Each also resolves a small error: lightopt's radiance scaled by 1 + 2% fails
the face measure and the per-vertex one.
"""
import pytest

import compare_cycles as cc
from test_cycles import check

# lightopt's own error that each measure allows, per vertex and per face, and
# the scaling each must resolve (the module docstring).
EXACT = (0.005, 0.005, 0.02)
# Samples for a CI run of a few seconds per bake; the documented run
# (compare_cycles.py --types) uses more.
SAMPLES = 128


@pytest.mark.parametrize("name", list(cc.TYPED_SCENES))
def test_light_type_matches_cycles(name):
    error, face_error, power_error = EXACT
    comparison = cc.compare(name, cc.DIRECT, SAMPLES, 0, cc.direct_only_options())
    print(cc.typed_row(comparison))
    check(comparison, error, face_error, power_error, per_vertex_resolves=error < 0.01)
