# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""The geomagnetic field: IGRF-14 against ppigrf, the dipole against its closed form."""

import math

from attitude_sim.environment import igrf14_coefficients, magnetic as mg
import numpy as np
import ppigrf
from ppigrf import ppigrf as ppigrf_module
import pytest

DATES = (2015.5, 2020.0, 2026.3, 2029.9)
POINTS = 200


def positions(seed, count=POINTS):
    """Return seeded positions 300-1000 km up, uniform over the sphere: r, theta, phi."""
    rng = np.random.default_rng(seed)
    r = mg.A_REF + rng.uniform(300e3, 1000e3, count)
    return r, np.arccos(rng.uniform(-1.0, 1.0, count)), rng.uniform(-math.pi, math.pi, count)


def ppigrf_ned_nt(r, theta, phi, when):
    """Return B_NED (nT) of ppigrf.igrf_gc (geocentric: km, degrees in; r, theta, phi out)."""
    b_r, b_theta, b_phi = (b[0] for b in ppigrf.igrf_gc(r / 1e3, np.degrees(theta),
                                                        np.degrees(phi), when))
    return np.stack((-b_theta, b_phi, -b_r), axis=-1)


def ours_ned_nt(r, theta, phi, year, max_degree=mg.MAX_DEGREE):
    """Return B_NED (nT) of the plain-float igrf, point by point."""
    return np.array([mg.igrf(*p, year, max_degree) for p in zip(r, theta, phi)]) / mg.NT


def ppigrf_equivalent_year(when):
    """
    Return the decimal year at which linear-in-year interpolation equals ppigrf's at ``when``.

    ppigrf interpolates the coefficients linearly in calendar time between the epochs' dates
    (pandas), IGRF linearly in the decimal year; the two differ by up to about a day.
    """
    epochs = ppigrf_module.yearfrac_to_datetime(list(igrf14_coefficients.EPOCHS))
    i = max(j for j in range(len(epochs) - 1) if epochs[j] <= when)
    f = (when - epochs[i]) / (epochs[i + 1] - epochs[i])
    return igrf14_coefficients.EPOCHS[i] + f * 5.0


def test_the_shipped_table_is_ppigrfs_igrf14_file():
    """igrf14_coefficients.py equals ppigrf's IGRF14.shc as ppigrf reads it, number for number."""
    g, h = ppigrf_module.read_shc(ppigrf_module.shc_fn_igrf14)
    assert [t.year for t in g.index] == [int(e) for e in igrf14_coefficients.EPOCHS]
    rows = {(n, m): v for n, m, v in igrf14_coefficients.ROWS}
    assert len(rows) == 195 == g.shape[1] + h.shape[1] - 13   # h_n^0 are ppigrf's zeros
    for (n, m) in g.columns:
        assert rows[n, m] == tuple(g[n, m]), (n, m)
        if m:
            assert rows[n, -m] == tuple(h[n, m]), (n, -m)


@pytest.mark.parametrize('year', DATES)
def test_igrf_against_ppigrf_within_1_nt(year):
    """
    IGRF-14 at 200 seeded positions (300-1000 km, all latitudes, longitudes) within 1 nT.

    1 nT (2e-5 of the field at these heights) bounds the one known difference: ppigrf
    interpolates in calendar time, IGRF in decimal years (about 0.1 nT here, 0 at an epoch);
    the arithmetic itself agrees to round-off (the next test).
    """
    when = ppigrf_module.yearfrac_to_datetime([year])[0]
    r, theta, phi = positions(int(year * 10))
    d = ours_ned_nt(r, theta, phi, year) - ppigrf_ned_nt(r, theta, phi, when)
    assert np.abs(d).max() < 1.0


@pytest.mark.parametrize('year', DATES)
def test_igrf_equals_ppigrf_at_the_same_coefficients(year):
    """At ppigrf's own interpolation in time the two agree to round-off (1e-7 nT)."""
    when = ppigrf_module.yearfrac_to_datetime([year])[0]
    r, theta, phi = positions(int(year * 10) + 1)
    d = (ours_ned_nt(r, theta, phi, ppigrf_equivalent_year(when))
         - ppigrf_ned_nt(r, theta, phi, when))
    assert np.abs(d).max() < 1e-7


def test_batch_form_equals_the_scalar_form():
    """igrf_batch (numpy) and igrf (floats) give the same field, to round-off."""
    r, theta, phi = positions(7)
    gauss = mg.gauss(2026.3)
    scalar = np.array([mg.igrf(*p, gauss) for p in zip(r, theta, phi)])
    batch = mg.igrf_batch(r, theta, phi, gauss)
    assert batch.shape == (POINTS, 3)
    assert np.abs(batch - scalar).max() < 1e-12 * np.abs(scalar).max()
    assert np.abs(mg.igrf_batch(r, theta, phi, 2026.3, 1) - np.array(
        [mg.dipole(*p, 2026.3) for p in zip(r, theta, phi)])).max() < 1e-12 * 6e-5


def test_dipole_closed_form():
    """
    The dipole: 2 B0 (a/r)^3 down at the geomagnetic poles, B0 (a/r)^3 north at the equator.

    And |B| = B0 (a/r)^3 sqrt(1 + 3 sin^2 lat_m) everywhere, B0 = sqrt(g10^2 + g11^2 + h11^2)
    from the IGRF-14 table by hand (epoch 2025.0: the table's column 25).
    """
    year = 2025.0
    (g10,), (g11,), (h11,) = ([v[25] for n, m, v in igrf14_coefficients.ROWS if (n, m) == k]
                              for k in ((1, 0), (1, 1), (1, -1)))
    b0 = math.sqrt(g10 ** 2 + g11 ** 2 + h11 ** 2) * mg.NT
    pole = np.array([-g11, -h11, -g10]) * mg.NT / b0       # geomagnetic north pole, ECEF
    assert mg.dipole_pole(year)[0] == pytest.approx(b0, rel=1e-15)
    _, th0, ph0 = mg.dipole_pole(year)
    assert np.allclose([math.sin(th0) * math.cos(ph0), math.sin(th0) * math.sin(ph0),
                        math.cos(th0)], pole, rtol=0, atol=1e-15)
    assert 9.0 < math.degrees(th0) < 10.0 and -74.0 < math.degrees(ph0) < -72.0  # 80.8 N 72.8 W
    for r in (mg.A_REF, 7000e3, 42164e3):
        k = b0 * (mg.A_REF / r) ** 3
        north = np.array(mg.dipole_ecef(r * pole, year))
        assert np.abs(north - 2 * k * -pole).max() < 1e-12 * k          # down, 2 B0 (a/r)^3
        south = np.array(mg.dipole_ecef(-r * pole, year))
        assert np.abs(south - 2 * k * -pole).max() < 1e-12 * k          # up there, same vector
        equator = np.cross(pole, [0.0, 0.0, 1.0])
        equator *= r / np.linalg.norm(equator)
        assert np.abs(np.array(mg.dipole_ecef(equator, year)) - k * pole).max() < 1e-12 * k
        b_ned = mg.dipole(*mg.spherical(equator), year)
        assert abs(math.hypot(*b_ned) - k) < 1e-12 * k and abs(b_ned[2]) < 1e-12 * k
    r, theta, phi = positions(3)
    for p in zip(r, theta, phi):
        u = np.array([math.sin(p[1]) * math.cos(p[2]), math.sin(p[1]) * math.sin(p[2]),
                      math.cos(p[1])])
        sin_lat_m = float(u @ pole)
        expected = b0 * (mg.A_REF / p[0]) ** 3 * math.sqrt(1.0 + 3.0 * sin_lat_m ** 2)
        assert math.hypot(*mg.dipole(*p, year)) == pytest.approx(expected, rel=1e-12)
        assert math.copysign(1.0, mg.dipole(*p, year)[2]) == math.copysign(1.0, sin_lat_m)


@pytest.mark.parametrize('year', DATES)
def test_igrf_truncated_to_degree_1_is_the_dipole(year):
    """igrf(..., max_degree=1) (the Legendre recursion) equals the dipole's vector form."""
    r, theta, phi = positions(11)
    for p in zip(r, theta, phi):
        d = np.array(mg.dipole(*p, year))
        assert np.abs(np.array(mg.igrf(*p, year, 1)) - d).max() < 1e-12 * np.abs(d).max()
        x = p[0] * np.array([math.sin(p[1]) * math.cos(p[2]),
                             math.sin(p[1]) * math.sin(p[2]), math.cos(p[1])])
        e = np.array(mg.dipole_ecef(x, year))
        assert np.abs(np.array(mg.igrf_ecef(x, year, 1)) - e).max() < 1e-12 * np.abs(e).max()


def test_ecef_is_the_ned_field_rotated_and_finite_at_the_poles():
    """B_ECEF has |B_NED| and the NED components along north, east, down; poles included."""
    r, theta, phi = positions(5, 50)
    for p in zip(r, theta, phi):
        st, ct, sp, cp = math.sin(p[1]), math.cos(p[1]), math.sin(p[2]), math.cos(p[2])
        x = p[0] * np.array([st * cp, st * sp, ct])
        north, east = np.array([-ct * cp, -ct * sp, st]), np.array([-sp, cp, 0.0])
        b_ned, b_ecef = mg.igrf(*p, 2026.3), np.array(mg.igrf_ecef(x, 2026.3))
        assert np.allclose([b_ecef @ north, b_ecef @ east, b_ecef @ (-x / p[0])], b_ned,
                           rtol=0, atol=1e-12 * 6e-5)
    for z in (7000e3, -7000e3):                  # on the axis: atan2(0, 0) = 0, no 0 / 0
        on_axis = np.array(mg.igrf_ecef((0.0, 0.0, z), 2026.3))
        near = np.array(mg.igrf_ecef((1e-3, 2e-3, z), 2026.3))   # 2 mm off the axis
        assert np.all(np.isfinite(on_axis))
        assert np.abs(on_axis - near).max() < 1e-9 * np.abs(on_axis).max()


def test_secular_variation_and_range():
    """Over 2025-2030 the coefficients are the 2025 field plus SV times t - 2025; else refused."""
    g2025, g2030 = mg.gauss(2025.0), mg.gauss(2030.0)
    sv = [(b - a) / 5.0 for a, b in zip(g2025.g, g2030.g)]
    assert sv[0] == pytest.approx(12.6, abs=1e-9)      # g10 SV 2025-2030 (nT/yr), IGRF-14
    later = mg.gauss(2027.25)
    assert all(abs(c - (a + 2.25 * s)) < 1e-9 for a, s, c in zip(g2025.g, sv, later.g))
    assert mg.gauss(2020.0).g[0] == -29403.41                         # DGRF 2020 g10
    for year in (1899.99, 2030.01):
        with pytest.raises(ValueError, match='IGRF-14 covers'):
            mg.igrf(7000e3, 1.0, 1.0, year)
