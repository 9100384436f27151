# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""The surroundings of a circular orbit: exact parts, interpolated parts and their error."""

import math

from attitude_sim.environment import magnetic, sun, time_frames
from attitude_sim.environment.model import Environment, EnvironmentConfig
from attitude_sim.orbit.circular import CircularOrbit
import numpy as np
import pytest

EPOCH = '2026-03-20T12:00:00Z'
SSO = CircularOrbit.from_altitude(500e3, inclination=math.radians(97.4), raan=0.3,
                                  arg_latitude=0.2)


def env(model='igrf', h=10.0, **kw):
    """Return the environment of the 500 km sun-synchronous orbit."""
    return Environment(EnvironmentConfig(epoch=EPOCH, magnetic_field=model,
                                         interpolation_step=h, drag=True, **kw), SSO)


def test_position_and_velocity_are_the_orbits():
    """r_N, v_N are CircularOrbit.position/velocity (1e-9 m: the same closed form)."""
    e = env()
    for t in np.linspace(0.0, 3 * SSO.period, 37):
        r, v = e.position_velocity(t)
        assert np.allclose(r, SSO.position(t), rtol=0, atol=1e-8)
        assert np.allclose(v, SSO.velocity(t), rtol=0, atol=1e-11)


def test_nodes_are_exact_and_the_field_is_the_model_rotated():
    """At a node the interpolated values are the model's: IGRF in ECEF rotated by GMST."""
    e = env(h=10.0)
    for t in (0.0, 10.0, 1230.0):
        s = e.at(t)
        days = time_frames.epoch_days(EPOCH) + t / 86400.0
        theta = time_frames.gmst(days)
        r_E = time_frames.eci_to_ecef(s.r_N, theta)
        b_E = magnetic.igrf_ecef(r_E, time_frames.decimal_year(days))
        assert np.allclose(time_frames.eci_to_ecef(s.B_N, theta), b_E, rtol=0, atol=1e-15)
        assert np.allclose(s.sun_N, sun.sun_position(days), rtol=1e-15, atol=0)


@pytest.mark.parametrize('model, bound_nt', [('igrf', 5.0), ('dipole', 3.0)])
def test_interpolation_error_of_the_field(model, bound_nt):
    """
    Linear interpolation on 10 s nodes is within h^2/8 max|B''| of the exact field.

    The bound is computed here from the exact field's second differences along the orbit
    (a 2 s step: |B''| is resolved), and the measured error must be inside it; the figures
    docs/environment.md states (4.0 nT IGRF, 2.2 nT dipole) are below the bounds given.
    """
    e, exact = env(model, 10.0), env(model, 0.0)
    ts = np.sort(np.random.default_rng(1).uniform(0.0, SSO.period, 2000))
    err = max(np.linalg.norm(np.subtract(e.at(t).B_N, exact.at(t).B_N)) for t in ts)
    grid = np.arange(0.0, SSO.period, 2.0)
    b = np.array([exact.at(t).B_N for t in grid])
    b2 = np.max(np.linalg.norm(b[2:] - 2 * b[1:-1] + b[:-2], axis=1)) / 4.0
    bound = 10.0 ** 2 / 8.0 * b2
    assert err <= bound * 1.05 + 1e-15, (err, bound)   # 5 %: the second difference's estimate
    assert err < bound_nt * magnetic.NT


def test_dipole_field_has_the_closed_form_magnitude():
    """|B| of the dipole is B0 (a/r)^3 sqrt(1 + 3 sin^2 lambda_m) (geomagnetic latitude)."""
    e = env('dipole', 0.0)
    for t in np.linspace(0.0, SSO.period, 13):
        s = e.at(t)
        year = time_frames.decimal_year(time_frames.epoch_days(EPOCH) + t / 86400.0)
        d = np.array(magnetic.dipole_vector(year))
        b0 = np.linalg.norm(d)
        r_E = np.array(s.r_E)
        sin_lat = -float(np.dot(r_E, d)) / (np.linalg.norm(r_E) * b0)
        want = b0 * (magnetic.A_REF / SSO.radius) ** 3 * math.sqrt(1 + 3 * sin_lat ** 2)
        assert abs(np.linalg.norm(s.B_N) - want) <= 1e-12 * want


def test_decimal_year_counts_calendar_years():
    """2026.0 is 2026-01-01T00:00Z; 2026-07-02T12:00Z is 2026.5 (a 365-day year)."""
    assert time_frames.decimal_year(time_frames.epoch_days('2026-01-01T00:00:00Z')) == 2026.0
    half = time_frames.decimal_year(time_frames.epoch_days('2026-07-02T12:00:00Z'))
    assert abs(half - 2026.5) < 1e-12
    leap = time_frames.decimal_year(time_frames.epoch_days('2024-12-31T12:00:00Z'))
    assert abs(leap - (2024 + 365.5 / 366)) < 1e-12


def test_shadow_along_the_orbit_is_the_model():
    """The shadow fraction at t is shadow_fraction of the exact r_N and the Sun (lit side: 0)."""
    e = env(h=0.0)
    fr = [e.at(t).shadow for t in np.linspace(0.0, SSO.period, 600)]
    assert min(fr) == 0.0
    for t in np.linspace(0.0, SSO.period, 50):
        s = e.at(t)
        assert s.shadow == sun.shadow_fraction(s.r_N, s.sun_N)


def test_no_epoch_is_refused():
    """An Environment needs an epoch: ValueError naming orbit.epoch."""
    with pytest.raises(ValueError, match='orbit.epoch'):
        Environment(EnvironmentConfig(), SSO)
