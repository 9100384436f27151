# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The Sun: its direction and distance in ECI, and the Earth's shadow (conical, umbra/penumbra).

Sun position: the low-precision formula of the *Astronomical Almanac* (section C, "Low
precision formulas for the Sun"; also Vallado, *Fundamentals of Astrodynamics and
Applications*, Algorithm 29), stated to 0.01 deg in right ascension and declination for
1950-2050. With n = days since J2000.0::

    L = 280.460 deg + 0.9856474 deg n        (mean longitude, aberration included)
    g = 357.528 deg + 0.9856003 deg n        (mean anomaly)
    lambda = L + 1.915 deg sin g + 0.020 deg sin 2g,  beta = 0   (ecliptic longitude, latitude)
    eps = 23.439 deg - 0.0000004 deg n       (obliquity of the ecliptic)
    R = 1.00014 - 0.01671 cos g - 0.00014 cos 2g   AU
    u_N = (cos lambda, cos eps sin lambda, sin eps sin lambda)

The formula gives apparent coordinates (true equator and equinox of date, aberration
included); they are taken as the ECI of :mod:`attitude_sim.environment.time_frames`, the mean
equator and equinox of date, which differs by the nutation (up to 17 arcsec, 0.005 deg). n is
strictly of TT; UTC is used (TT - UTC = 69.184 s since 2017: the Sun moves 7.9e-4 deg in that
time, well inside 0.01 deg). Measured against astropy's ``get_sun`` (test/environment/):
right ascension within 0.0093 deg, declination within 0.0041 deg of true-of-date coordinates,
the direction within 0.0102 deg of the mean of date, and the distance within 8.6e-5 AU, over
a year of 100 dates each in 1950, 2026 and 2049.

Shadow: Montenbruck and Gill, *Satellite Orbits* (2000), Section 3.4.2, the conical model: the
Sun and the Earth seen from the spacecraft as discs of apparent radii ``a = asin(R_sun / |s -
r|)``, ``b = asin(R_earth / |r|)`` whose centres are ``c`` apart; the occulted fraction of the
Sun's disc is the area of their overlap over ``pi a^2`` (eqs. 3.85-3.87). The Earth is a sphere
of the equatorial radius (its flattening, up to 21 km at the poles, is neglected: a shift of the
shadow's edge of up to about 3 s of a low orbit); no atmosphere (refraction and absorption
blur the edge by some seconds of a low orbit); the Sun's disc uniformly bright (no limb
darkening).
"""

import math

from attitude_sim.orbit.circular import R_EARTH

AU = 149597870700.0
"""Astronomical unit, m (IAU 2012)."""
R_SUN = 6.96e8
"""Radius of the Sun, m (696000 km, the value Montenbruck and Gill use in Section 3.4.2)."""

_DEG = math.pi / 180.0


def sun_direction(days: float) -> tuple[tuple[float, ...], float]:
    """
    Return the unit vector to the Sun in ECI and the Sun's distance (AU), ``(u_N, R)``.

    ``days``: days since J2000.0 (UTC, or TT). The Astronomical Almanac's low-precision
    formula (module docstring), 0.01 deg for 1950-2050.
    """
    mean_long = (280.460 + 0.9856474 * days) % 360.0
    g = ((357.528 + 0.9856003 * days) % 360.0) * _DEG
    lam = (mean_long + 1.915 * math.sin(g) + 0.020 * math.sin(2.0 * g)) * _DEG
    eps = (23.439 - 0.0000004 * days) * _DEG
    dist = 1.00014 - 0.01671 * math.cos(g) - 0.00014 * math.cos(2.0 * g)
    cl, sl = math.cos(lam), math.sin(lam)
    return (cl, math.cos(eps) * sl, math.sin(eps) * sl), dist


def sun_position(days: float) -> tuple[float, ...]:
    """Return the Sun's position from the Earth's centre in ECI, ``s_N`` (m)."""
    u_N, dist = sun_direction(days)
    return tuple(dist * AU * ui for ui in u_N)


def shadow_fraction(r_N: tuple[float, ...], s_N: tuple[float, ...], r_body: float = R_EARTH,
                    r_sun: float = R_SUN) -> float:
    """
    Return the fraction of the Sun's disc the Earth hides from position r_N: 0 lit, 1 umbra.

    ``r_N``: the spacecraft's position from the Earth's centre, ``s_N`` the Sun's (m, ECI).
    Montenbruck and Gill Section 3.4.2 (module docstring); ``1 - nu`` of their eq. (3.87). Inside
    the body (|r| <= r_body) the result is 1.
    """
    rx, ry, rz = r_N
    dx, dy, dz = s_N[0] - rx, s_N[1] - ry, s_N[2] - rz  # spacecraft to Sun
    rn = math.sqrt(rx * rx + ry * ry + rz * rz)
    if rn <= r_body:
        return 1.0
    r_dot_d = rx * dx + ry * dy + rz * dz
    if r_dot_d >= 0.0:
        # the Sun is above the spacecraft's horizon plane through the Earth's centre: the
        # angle between the discs' centres is >= 90 deg > a + b (the Earth hides nothing)
        return 0.0
    dn = math.sqrt(dx * dx + dy * dy + dz * dz)
    a = math.asin(r_sun / dn)
    b = math.asin(r_body / rn)
    cos_c = -r_dot_d / (rn * dn)
    c = math.acos(max(-1.0, min(1.0, cos_c)))
    if c >= a + b:
        return 0.0
    if c <= b - a:
        return 1.0  # umbra: the Earth's disc covers the Sun's
    if c <= a - b:
        return (b * b) / (a * a)  # antumbra: the Earth's disc inside the Sun's
    x = (c * c + a * a - b * b) / (2.0 * c)
    y = math.sqrt(max(0.0, a * a - x * x))
    area = (a * a * math.acos(max(-1.0, min(1.0, x / a)))
            + b * b * math.acos(max(-1.0, min(1.0, (c - x) / b))) - c * y)
    return min(1.0, max(0.0, area / (math.pi * a * a)))
