"""Target units: radiance and lux (thesis 2.5-2.6)."""
import math

import numpy as np
import pytest

from lightopt.core import units


def test_office_illuminance_becomes_the_radiance_a_camera_sees():
    # 500 lx on a surface of albedo 0.6: L = 0.6 * 500 / (683 pi).
    assert float(units.radiance_from_illuminance(500.0, 0.6)) == pytest.approx(0.139813, rel=1e-5)


def test_lux_and_radiance_convert_both_ways():
    albedo = np.array([[0.2, 0.5, 0.9]])
    lux = np.array([[100.0, 500.0, 750.0]])
    radiance = units.radiance_from_illuminance(lux, albedo)
    np.testing.assert_allclose(units.illuminance_from_radiance(radiance, albedo), lux)
    np.testing.assert_allclose(radiance, albedo * lux / (683.0 * math.pi))


def test_black_surfaces_show_no_illuminance():
    assert float(units.illuminance_from_radiance(0.3, 0.0)) == 0.0


@pytest.mark.parametrize("unit", units.UNITS)
def test_target_colour_inverts_target_radiance(unit):
    albedo = np.array([[0.5, 0.5, 0.5], [0.8, 0.2, 0.4]])
    radiance = np.array([[0.1, 0.2, 0.3], [0.05, 0.0, 1.0]])
    colour = units.target_colour(radiance, 250.0, unit, albedo)
    np.testing.assert_allclose(units.target_radiance(colour, 250.0, unit, albedo), radiance,
                               rtol=1e-6)


def test_radiance_target_is_colour_times_strength():
    np.testing.assert_allclose(units.target_radiance([[1.0, 0.5, 0.0]], 2.0, units.RADIANCE,
                                                     [[0.1, 0.1, 0.1]]), [[2.0, 1.0, 0.0]])


def test_unknown_units_and_zero_strength_are_refused():
    with pytest.raises(ValueError, match="unknown target units 'CANDELA'"):
        units.target_radiance([[1, 1, 1]], 1.0, "CANDELA", [[1, 1, 1]])
    with pytest.raises(ValueError, match="must be positive"):
        units.target_colour([[1, 1, 1]], 0.0, units.RADIANCE, [[1, 1, 1]])
