"""Target units: radiance (what Cycles renders) and illuminance in lux.

The solver works in radiance L, W/(m^2 sr). A lighting designer thinks in
illuminance E, the light arriving at a surface. For a Lambertian surface of
albedo rho (thesis 2.5-2.6):

    L = rho * E_W / pi           E_W in W/m^2
    E_lx = 683 lm/W * E_W        so  L = rho * E_lx / (683 pi)

A target painted in lux therefore becomes, per vertex and channel, the
radiance that surface reflects when it receives that illuminance. Where the
albedo is 0 no illuminance can be seen, so the conversion back gives 0.
"""
from __future__ import annotations

import math

import numpy as np

LUMENS_PER_WATT = 683.0
RADIANCE = "RADIANCE"
ILLUMINANCE = "ILLUMINANCE"
UNITS = (RADIANCE, ILLUMINANCE)
UNIT_LABELS = {RADIANCE: "W/(m² sr)", ILLUMINANCE: "lx"}


def radiance_from_illuminance(lux, albedo):
    return np.asarray(albedo, np.float64) * np.asarray(lux, np.float64) / (
        LUMENS_PER_WATT * math.pi)


def illuminance_from_radiance(radiance, albedo):
    albedo = np.asarray(albedo, np.float64)
    radiance = np.asarray(radiance, np.float64)
    safe = np.where(albedo > 0, albedo, 1.0)
    return np.where(albedo > 0, LUMENS_PER_WATT * math.pi * radiance / safe, 0.0)


def _check(units: str) -> None:
    if units not in UNITS:
        raise ValueError(f"unknown target units {units!r}; expected one of {', '.join(UNITS)}")


def target_radiance(colour, strength: float, units: str, albedo) -> np.ndarray:
    """The solver's target from the painted colour (linear RGB, n x 3) times
    the panel's strength in the given units."""
    _check(units)
    value = np.asarray(colour, np.float64) * float(strength)
    if units == ILLUMINANCE:
        value = radiance_from_illuminance(value, albedo)
    return value.astype(np.float32)


def target_colour(radiance, strength: float, units: str, albedo) -> np.ndarray:
    """The colour to paint so that target_radiance(colour, strength, units,
    albedo) is the given radiance (the inverse, where albedo > 0). Colours
    above 1 are kept: a FLOAT_COLOR attribute holds them."""
    _check(units)
    if not strength > 0:
        raise ValueError(f"target strength {strength} must be positive")
    value = np.asarray(radiance, np.float64)
    if units == ILLUMINANCE:
        value = illuminance_from_radiance(value, albedo)
    return (value / float(strength)).astype(np.float32)
