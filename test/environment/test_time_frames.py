# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Epoch, sidereal time, ECI -> ECEF and geodetic coordinates against astropy (ERFA), offline.

astropy runs with its bundled IERS tables only (no download); its IERS-based values (UT1 -
UTC, polar motion) are the neglected terms this module bounds.
"""

import math
import warnings

from astropy import units as u
from astropy.coordinates import CartesianRepresentation, EarthLocation
from astropy.coordinates import ITRS, PrecessedGeocentric, TEME
from astropy.time import Time
from astropy.utils import iers
from attitude_sim.environment import time_frames as tf
import numpy as np
import pytest

iers.conf.auto_download = False  # offline: the bundled tables only
iers.conf.iers_degraded_accuracy = 'warn'
ARCSEC = math.pi / (180.0 * 3600.0)
# 2020..2026 (the bundled IERS tables cover it), 40 dates at varied times of day
DAYS = np.linspace(tf.epoch_days('2020-01-01T00:00:00Z'),
                   tf.epoch_days('2026-11-30T00:00:00Z'), 40) + np.linspace(0.0, 0.97, 40)
V_N = (7000e3, 1000e3, 2000e3)


@pytest.fixture(scope='module', autouse=True)
def _iers_tables():
    """Load astropy's bundled IERS tables once (1.5 s), not inside the first test."""
    iers.earth_orientation_table.get()


def _wrap(x):
    return (np.asarray(x) + math.pi) % (2.0 * math.pi) - math.pi


@pytest.mark.parametrize('epoch, jd', [
    ('2000-01-01T12:00:00Z', 2451545.0),
    ('2026-03-20T12:00:00Z', 2461120.0),
    ('1999-12-31T00:00:00Z', 2451543.5),
    ('2026-03-20T18:00:00.5+00:00', 2461120.25 + 0.5 / 86400.0),
    ('2024-02-29T00:00:00Z', 2460369.5),
])
def test_epoch_to_julian_date(epoch, jd):
    """ISO 8601 UTC to Julian date; the values from astropy's Time (scale utc)."""
    assert tf.julian_date(epoch) == pytest.approx(jd, abs=1e-9)
    assert Time(epoch.replace('Z', '').replace('+00:00', ''), scale='utc').jd == \
        pytest.approx(jd, abs=1e-9)


@pytest.mark.parametrize('epoch', [
    '2026-03-20 12:00:00Z', '2026-03-20T12:00:00', '2026-03-20T12:00:00+01:00',
    '2026-02-30T00:00:00Z', '2026-03-20T24:00:00Z', '2016-12-31T23:59:60Z', '26-03-20T12:00Z',
    '2026-03-20T12:00:00Z ', '', 2026,
])
def test_a_bad_epoch_is_a_value_error_naming_the_rule(epoch):
    """Not UTC, no time zone, a date that does not exist, a leap second: the rule is named."""
    with pytest.raises(ValueError, match='ISO 8601 UTC time YYYY-MM-DDTHH:MM:SS'):
        tf.epoch_days(epoch)


def test_gmst_is_erfa_s_iau_1982():
    """GMST against astropy's IAU 1982 sidereal time (ERFA gmst82), the same UT1: 1e-12 rad."""
    days = np.linspace(-18000.0, 18000.0, 101) + 0.123
    t = Time(tf.J2000_JD, days, format='jd', scale='ut1')  # two parts: exact
    ref = t.sidereal_time('mean', 'greenwich', model='IAU1982').radian
    ours = np.array([tf.gmst(d) for d in days])
    assert np.all((ours >= 0.0) & (ours < 2.0 * math.pi))
    assert np.max(np.abs(_wrap(ours - ref))) < 1e-12


def _ecef_reference(frame):
    """Return V_N transformed from ``frame`` (at the test dates) to ITRS, and ours (m)."""
    t = Time(tf.J2000_JD, DAYS, format='jd', scale='utc')
    rep = CartesianRepresentation(np.tile(V_N, (len(DAYS), 1)).T * u.m)
    with warnings.catch_warnings():
        warnings.simplefilter('ignore')  # dubious-year / degraded-accuracy notes of IERS
        ref = frame(t).realize_frame(rep).transform_to(ITRS(obstime=t))
    ref = ref.cartesian.xyz.to_value(u.m).T
    ours = np.array([tf.eci_to_ecef(V_N, tf.gmst(d)) for d in DAYS])
    assert np.allclose(np.linalg.norm(ours, axis=1), np.linalg.norm(V_N), rtol=1e-14)
    cos = np.sum(ref * ours, axis=1) / np.linalg.norm(ref, axis=1) / np.linalg.norm(ours, axis=1)
    return np.arccos(np.clip(cos, -1.0, 1.0))


def test_eci_to_ecef_is_teme_to_itrs_up_to_ut1_and_polar_motion():
    """
    R3(GMST) is astropy's TEME -> ITRS but for UT1 - UTC and polar motion: 15 arcsec.

    astropy's TEME -> ITRS is polar motion times R3(gmst82(UT1)); we take UT1 = UTC. In
    2020-2026 |UT1 - UTC| < 0.3 s (4.5 arcsec) and polar motion < 0.5 arcsec; the test allows
    the neglect the module states, 0.9 s of rotation (13.5 arcsec) plus 1 arcsec of polar motion.
    Measured: 3.7 arcsec.
    """
    assert np.max(_ecef_reference(lambda t: TEME(obstime=t))) < (13.5 + 1.0) * ARCSEC


def test_eci_is_the_mean_equator_and_equinox_of_date():
    """
    ECI (mean of date) -> ECEF agrees with astropy's chain to ITRS up to the neglected terms.

    astropy: mean of date -> GCRS -> CIRS -> ITRS with IAU 2006/2000A precession-nutation, UT1
    and polar motion. The module neglects nutation (17 arcsec in longitude, 9 in obliquity),
    UT1 - UTC (13.5 arcsec) and polar motion (0.5 arcsec): their sum, 40 arcsec, is the bound.
    Measured: 7.8 arcsec. The GCRS (J2000) frame itself is 0.36 deg away in 2026: not ours.
    """
    assert np.max(_ecef_reference(lambda t: PrecessedGeocentric(equinox=t, obstime=t))) < \
        40.0 * ARCSEC


def test_ecef_round_trip_and_matrix():
    """C_EN is R3(theta), orthonormal, and the inverse rotation undoes the rotation."""
    theta = 1.234
    m = np.array(tf.C_EN(theta))
    assert np.allclose(m @ m.T, np.eye(3), atol=1e-15)
    assert np.allclose(m @ V_N, tf.eci_to_ecef(V_N, theta), rtol=0, atol=1e-8)
    assert np.allclose(tf.ecef_to_eci(tf.eci_to_ecef(V_N, theta), theta), V_N, atol=1e-8)
    # Greenwich on the equinox at GMST = 0; at 90 deg the equinox (x_N) is at 90 deg West
    assert np.allclose(tf.eci_to_ecef((1.0, 0.0, 0.0), math.pi / 2), (0.0, -1.0, 0.0),
                       atol=1e-15)


def test_geodetic_against_erfa_and_round_trip():
    """
    WGS-84 geodetic coordinates against ERFA's gc2gd, and through ecef_from_geodetic.

    200 positions from 6350 km (below the equator's surface, above the pole's) to 43000 km.
    ERFA's closed form is itself less accurate far out (0.7 mm at 28000 km): 1e-10 rad, 1e-6 m
    against it; the round trip holds 1e-7 m (measured: 2.6e-11 rad, 2e-8 m; 1.5e-8 m).
    """
    rng = np.random.default_rng(20261216)
    pts = rng.normal(size=(200, 3))
    pts *= (rng.uniform(6.35e6, 4.3e7, 200) / np.linalg.norm(pts, axis=1))[:, None]
    pts[:2] = [(0.0, 0.0, 6.4e6), (0.0, 0.0, -7.0e6)]  # over the poles
    lon, lat, h = EarthLocation.from_geocentric(*pts.T, unit=u.m).to_geodetic('WGS84')
    ours = np.array([tf.geodetic(tuple(p)) for p in pts])
    assert np.max(np.abs(ours[:, 0] - lat.radian)) < 1e-10
    assert np.max(np.abs(_wrap(ours[:, 1] - lon.radian)[2:])) < 1e-13
    assert np.max(np.abs(ours[:, 2] - h.to_value(u.m))) < 1e-6
    back = np.array([tf.ecef_from_geodetic(*o) for o in ours])
    assert np.max(np.abs(back - pts)) < 1e-7
    with pytest.raises(ValueError, match='centre'):
        tf.geodetic((0.0, 0.0, 0.0))
