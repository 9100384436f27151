# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The Sun's direction and distance against astropy's get_sun (offline); the conical shadow.

get_sun gives the apparent geocentric Sun in the GCRS (J2000 equator, aberration and light
deflection included). The Almanac's formula gives apparent coordinates of date, so get_sun is
rotated to the true equator and equinox of date (ERFA's IAU 2006/2000A bias-precession-nutation
matrix pnm06a, the classical NPB) for the formula's own
claim (0.01 deg in right ascension and in declination), and to the mean equator and equinox
of date (PrecessedGeocentric), our ECI, for the direction we use (0.01 deg plus the nutation,
0.005 deg). The GCRS itself differs by the precession since J2000.0 (0.36 deg in 2026).
"""

import math
import warnings

from astropy import units as u
from astropy.coordinates import get_sun, PrecessedGeocentric
from astropy.time import Time
from astropy.utils import iers
from attitude_sim.environment import sun
from attitude_sim.environment import time_frames as tf
from attitude_sim.orbit.circular import R_EARTH
import erfa  # astropy's ERFA (pyerfa)
import numpy as np
import pytest

iers.conf.auto_download = False  # offline: the bundled tables only (none needed here)
iers.conf.iers_degraded_accuracy = 'warn'


def _reference(year):
    """Return days, get_sun true and mean of date (AU), GCRS, ours (unit, AU), 100 dates."""
    days = tf.epoch_days(f'{year}-01-01T00:00:00Z') + np.arange(100) * 3.65 + 0.37
    t = Time(tf.J2000_JD, days, format='jd', scale='utc')
    with warnings.catch_warnings():
        warnings.simplefilter('ignore')  # ERFA's dubious-year note for 1950 and 2049 (UTC)
        s = get_sun(t)
        npb = erfa.pnm06a(t.tt.jd1, t.tt.jd2)  # GCRS -> true equator and equinox of date
        mod = s.transform_to(PrecessedGeocentric(equinox=t, obstime=t))
    tod = np.einsum('nij,nj->ni', npb, s.cartesian.xyz.to_value(u.AU).T)
    ours = [sun.sun_direction(d) for d in days]
    u_N = np.array([o[0] for o in ours])
    dist = np.array([o[1] for o in ours])
    return days, tod, mod.cartesian.xyz.to_value(u.AU).T, s, u_N, dist


def _angle_deg(a, b):
    cos = np.sum(a * b, axis=1) / np.linalg.norm(a, axis=1) / np.linalg.norm(b, axis=1)
    return np.degrees(np.arccos(np.clip(cos, -1.0, 1.0)))


@pytest.mark.parametrize('year', [1950, 2026, 2049])
def test_sun_against_get_sun(year):
    """
    The Almanac's 0.01 deg, over a year of 100 dates at the ends and the middle of 1950-2050.

    True of date: right ascension and declination each within 0.01 deg (measured: 0.0093 and
    0.0041 deg). Mean of date (our ECI): the direction within 0.015 deg, the formula's 0.01 deg
    plus the nutation it neglects (0.005 deg) (measured: 0.0102 deg). Distance: 1.2e-4 AU
    (measured: 8.6e-5 AU; no lunar term: the Earth moves 4700 km = 3e-5 AU about the barycentre).
    The GCRS is not our frame: the precession since 2000 separates them (0.36 deg in 2026).
    """
    days, tod, mod, gcrs, u_N, dist = _reference(year)
    assert np.allclose(np.linalg.norm(u_N, axis=1), 1.0, atol=1e-15)
    ra = np.degrees(np.arctan2(u_N[:, 1], u_N[:, 0]))
    dec = np.degrees(np.arcsin(u_N[:, 2]))
    ra_tod = np.degrees(np.arctan2(tod[:, 1], tod[:, 0]))
    dec_tod = np.degrees(np.arcsin(tod[:, 2] / np.linalg.norm(tod, axis=1)))
    assert np.max(np.abs((ra - ra_tod + 180.0) % 360.0 - 180.0)) < 0.01
    assert np.max(np.abs(dec - dec_tod)) < 0.01
    assert np.max(_angle_deg(u_N, mod)) < 0.015
    assert np.max(np.abs(dist - np.linalg.norm(mod, axis=1))) < 1.2e-4
    if year == 2026:
        g = gcrs.cartesian.xyz.to_value(u.AU).T
        assert 0.3 < np.min(_angle_deg(u_N, g))
    s_N = np.array([sun.sun_position(d) for d in days])
    assert np.allclose(s_N, u_N * dist[:, None] * sun.AU, rtol=1e-15, atol=0.0)


R = R_EARTH + 500e3
S_N = (sun.AU, 0.0, 0.0)


def test_shadow_on_the_sun_side_behind_the_earth_and_in_the_penumbra():
    """0 on the Sun side and at the terminator's sunlit side, 1 at the anti-Sun point."""
    assert sun.shadow_fraction((R, 0.0, 0.0), S_N) == 0.0
    assert sun.shadow_fraction((0.0, R, 0.0), S_N) == 0.0  # above the terminator, lit
    assert sun.shadow_fraction((-R, 0.0, 0.0), S_N) == 1.0
    assert sun.shadow_fraction((0.0, 0.0, 0.0), S_N) == 1.0
    assert sun.shadow_fraction((0.5 * R_EARTH, 0.0, 0.0), S_N) == 1.0  # inside the Earth
    # the Sun's apparent radius at 1 AU, 959.63 arcsec (IAU 2015 nominal radius 695700 km)
    assert math.degrees(math.asin(sun.R_SUN / sun.AU)) * 3600.0 == pytest.approx(959.63, abs=1.0)
    # behind the Earth at R_EARTH from the Sun line: the Sun's centre on the Earth's limb
    edge = sun.shadow_fraction((-2.0e6, R_EARTH, 0.0), S_N)
    assert 0.45 < edge < 0.55
    # across the penumbra the fraction falls monotonically from 1 to 0
    ys = np.linspace(R_EARTH - 30e3, R_EARTH + 30e3, 61)
    f = [sun.shadow_fraction((-2.0e6, y, 0.0), S_N) for y in ys]
    assert f[0] == 1.0 and f[-1] == 0.0
    assert all(a >= b for a, b in zip(f, f[1:]))
    assert sum(0.0 < x < 1.0 for x in f) > 10


@pytest.mark.parametrize('dy', [-8e3, -4e3, 0.0, 4e3, 8e3])
def test_partial_occultation_is_the_overlap_of_two_discs(dy):
    """
    The lens area (M&G eq. 3.87) against counting a grid over the Sun's disc: 2e-3.

    2000 km behind the Earth the penumbra is about 2 * 2000 km * 4.65e-3 = 19 km wide: the
    points dy from the cylinder's edge span it from near the umbra to near full Sun.
    """
    r_N = (-2.0e6, R_EARTH + dy, 0.0)
    d = np.subtract(S_N, r_N)
    a = math.asin(sun.R_SUN / np.linalg.norm(d))
    b = math.asin(R_EARTH / np.linalg.norm(r_N))
    c = math.acos(np.dot(-np.array(r_N), d) / np.linalg.norm(r_N) / np.linalg.norm(d))
    # small Sun disc: a plane of angles; the Earth's disc, centre c away, radius b
    x, y = np.meshgrid(np.linspace(-a, a, 801), np.linspace(-a, a, 801))
    in_sun = x * x + y * y <= a * a
    # angular distance from the Earth's centre on the sphere (the Earth's disc is large)
    dist = np.arccos(np.clip(np.cos(c - x) * np.cos(y), -1.0, 1.0))
    counted = np.sum(in_sun & (dist <= b)) / np.sum(in_sun)
    f = sun.shadow_fraction(r_N, S_N)
    assert 0.0 < f < 1.0
    assert counted not in (0.0, 1.0)
    assert f == pytest.approx(counted, abs=2e-3)
    # a small occulter inside the Sun's disc (antumbra): (b / a)^2
    far = (-1.0e9, 0.0, 0.0)
    b_small = math.asin(1.0e6 / 1.0e9)
    a_far = math.asin(sun.R_SUN / (sun.AU + 1.0e9))
    assert sun.shadow_fraction(far, S_N, r_body=1.0e6) == pytest.approx((b_small / a_far) ** 2)


def _cylindrical_fraction(h, beta):
    """Fraction of a circular orbit in a cylindrical shadow (0 above the critical beta)."""
    arg = math.sqrt(h * h + 2.0 * R_EARTH * h) / ((R_EARTH + h) * math.cos(beta))
    return math.acos(arg) / math.pi if arg < 1.0 else 0.0


def _shadow_times(h, beta, samples=20000):
    """Return the period, its time step and the times with f >= 0.5, f = 1 and 0 < f < 1."""
    r = R_EARTH + h
    period = 2.0 * math.pi * math.sqrt(r ** 3 / 3.986004418e14)
    s_N = (sun.AU * math.cos(beta), 0.0, sun.AU * math.sin(beta))  # orbit plane xy
    u = np.arange(samples) * (2.0 * math.pi / samples)
    f = np.array([sun.shadow_fraction((r * math.cos(x), r * math.sin(x), 0.0), s_N) for x in u])
    dt = period / samples
    return period, dt, np.sum(f >= 0.5) * dt, np.sum(f == 1.0) * dt, np.sum((f > 0) & (f < 1)) * dt


@pytest.mark.parametrize('h, beta_deg', [
    (400e3, 0.0), (400e3, 30.0), (400e3, 60.0), (800e3, 0.0), (800e3, 45.0), (2000e3, 0.0),
    (2000e3, 35.0),
])
def test_eclipse_duration_against_the_cylindrical_closed_form(h, beta_deg):
    """
    Time in shadow (fraction >= 0.5) vs the cylindrical shadow: two time steps plus 0.5 s.

    The half-occulted edge of the conical shadow is where the Sun's centre is on the Earth's
    limb, the cylinder's edge up to the parallax of the Sun (|r| / AU = 5e-5 rad, 0.05 s) and
    the limb's curvature over the Sun's disc (measured with 100000 samples: +0.02 to +0.23 s,
    the most at beta 60 deg, where the shadow is crossed obliquely). The umbra is shorter and
    the penumbra longer than the cylinder's shadow: T_umbra < T_cyl < T_umbra + T_penumbra, the
    penumbra taking 8 to 21 s per crossing here (measured; wider at high beta and altitude).
    """
    beta = math.radians(beta_deg)
    period, dt, half, umbra, penumbra = _shadow_times(h, beta)
    cyl = _cylindrical_fraction(h, beta) * period
    assert cyl > 0.0
    assert abs(half - cyl) < 2.0 * dt + 0.5
    assert umbra < cyl < umbra + penumbra
    assert 2 * 5.0 < penumbra < 2 * 40.0


@pytest.mark.parametrize('h', [400e3, 2000e3])
def test_no_eclipse_above_the_critical_beta(h):
    """One degree above beta* = asin(R / (R + h)) (more than the Sun's 0.27 deg): no shadow."""
    beta = math.asin(R_EARTH / (R_EARTH + h)) + math.radians(1.0)
    assert _cylindrical_fraction(h, beta) == 0.0
    _, _, half, umbra, penumbra = _shadow_times(h, beta, samples=4000)
    assert half == umbra == penumbra == 0.0
