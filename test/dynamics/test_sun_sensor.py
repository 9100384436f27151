# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""The coarse sun sensor and the star tracker's exclusion geometry: closed forms (no ROS)."""

import math

from attitude_sim.dynamics import exclusion, sensors, sun_sensor
from attitude_sim.dynamics.sun_sensor import SunSensor
import numpy as np
import pytest
from scipy import stats

ALPHA = 1e-4
"""Two-sided false-alarm probability of each statistical bound below (seeded: deterministic)."""
EPS = np.finfo(float).eps
SIX = ((1.0, 0.0, 0.0), (-1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, -1.0, 0.0), (0.0, 0.0, 1.0),
       (0.0, 0.0, -1.0))
HALF_PI = (math.pi / 2,) * 6


def unit(*v):
    """Return v normalised, as a tuple."""
    n = math.sqrt(sum(x * x for x in v))
    return tuple(x / n for x in v)


def quiet(normals=SIX, fov=HALF_PI, noise=0.0, q=0.0, seed=0):
    """Return a sun sensor of these heads (noise-free by default)."""
    return SunSensor(normals, fov, noise, q, sensors.stream(seed, 'sensors.sun'))


def chi2_bounds(df):
    """Two-sided ALPHA bounds of chi^2_df / df."""
    return stats.chi2.ppf(ALPHA / 2, df) / df, stats.chi2.ppf(1 - ALPHA / 2, df) / df


# --- closed forms ----------------------------------------------------------------------------

def test_six_axis_heads_read_the_cosines_and_solve_the_sun_exactly():
    """
    Six heads along +-x, +-y, +-z, fov 90 deg, lit: readings max(0, +-s_i), vector = s.

    The normals are the unit axes, so n.s is a component of s without rounding: the readings
    equal the cosines bit for bit. N^T N is the identity, so the solution is those components;
    it is normalised by |s| = 1 +- 1 ulp: the vector equals s to 2 ulp.
    """
    s = unit(0.3, -0.5, 0.8)
    r = quiet().measure(s, 1.0)
    assert r.readings == (s[0], 0.0, 0.0, -s[1], s[2], 0.0)
    np.testing.assert_allclose(r.s_B, s, rtol=0, atol=2 * EPS)
    # the difference of opposite heads is the same vector (a fov of 90 deg: one head each)
    diff = np.array(r.readings[0::2]) - np.array(r.readings[1::2])
    np.testing.assert_allclose(r.s_B, diff, rtol=0, atol=2 * EPS)


def test_sun_along_an_axis_is_seen_by_five_heads():
    """Sun along +x: +x reads 1, the four heads at exactly 90 deg see it and read 0, -x is dark."""
    seen = sun_sensor.sees(SIX, HALF_PI, (1.0, 0.0, 0.0))
    assert seen == (True, False, True, True, True, True)
    r = quiet().measure((1.0, 0.0, 0.0), 1.0)
    assert r.readings == (1.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    assert r.s_B == (1.0, 0.0, 0.0)


def test_heads_outside_their_field_of_view_read_zero():
    """
    Fov 60 deg: a head 54.7 deg from the Sun reads its cosine, one 78.7 deg away reads 0.

    s = (1, 1, 1)/sqrt(3): the three positive heads see it (acos(1/sqrt 3) = 54.7 deg) and the
    vector is solved exactly. s = (1, 0.2, 0.1)/|.|: +y and +z are at 78.7 and 84.4 deg, past
    60 deg: they read 0 although n.s > 0, one head is left and no vector is solved.
    """
    fov = (math.radians(60.0),) * 6
    s = unit(1.0, 1.0, 1.0)
    r = quiet(fov=fov).measure(s, 1.0)
    assert r.readings == (s[0], 0.0, s[1], 0.0, s[2], 0.0)
    np.testing.assert_allclose(r.s_B, s, rtol=0, atol=2 * EPS)
    s = unit(1.0, 0.2, 0.1)
    assert math.degrees(math.acos(s[1])) == pytest.approx(78.7, abs=0.05)
    r = quiet(fov=fov).measure(s, 1.0)
    assert r.readings == (s[0], 0.0, 0.0, 0.0, 0.0, 0.0)
    assert r.s_B == (0.0, 0.0, 0.0)


def test_per_head_fields_of_view():
    """
    Per head: +y 70 deg and +z 50 deg, the Sun 69.0 deg from +y and 53.3 deg from +z.

    +z is past its field of view and reads 0: two heads cannot fix a direction (no vector).
    Widening +z to 55 deg brings it in: three heads, the vector solved exactly.
    """
    s = unit(0.6, 0.3, 0.5)
    assert math.degrees(math.acos(s[1])) == pytest.approx(69.0, abs=0.05)
    assert math.degrees(math.acos(s[2])) == pytest.approx(53.3, abs=0.05)
    deg = math.radians
    fov = (math.pi / 2, math.pi / 2, deg(70.0), math.pi / 2, deg(50.0), math.pi / 2)
    r = quiet(fov=fov).measure(s, 1.0)
    assert r.readings == (s[0], 0.0, s[1], 0.0, 0.0, 0.0) and r.s_B == (0.0, 0.0, 0.0)
    fov = fov[:4] + (deg(55.0), math.pi / 2)
    r = quiet(fov=fov).measure(s, 1.0)
    assert r.readings == (s[0], 0.0, s[1], 0.0, s[2], 0.0)
    np.testing.assert_allclose(r.s_B, s, rtol=0, atol=2 * EPS)


def test_general_normals_solve_the_sun_exactly():
    """
    Eight heads on the diagonals of a cube (fov 90 deg): the least squares equals s.

    Four heads see any direction off their planes; N^T N of four cube diagonals of one
    half-space is well conditioned, the solution is s to rounding (8 ulp: the 3x3 solve).
    """
    normals = [unit(a, b, c) for a in (1, -1) for b in (1, -1) for c in (1, -1)]
    s = unit(0.2, 0.9, -0.4)
    r = quiet(normals, (math.pi / 2,) * 8).measure(s, 1.0)
    expected = [max(0.0, float(np.dot(n, s))) for n in normals]
    np.testing.assert_allclose(r.readings, expected, rtol=0, atol=2 * EPS)
    np.testing.assert_allclose(r.s_B, s, rtol=0, atol=8 * EPS)


def test_penumbra_scales_the_readings_not_the_direction():
    """Penumbra nu = 0.4: readings 0.4 cos, the same unit vector; nu < NU_MIN = 0.01: none."""
    s = unit(-0.2, 0.7, 0.1)
    for nu in (0.4, 0.005):
        r = quiet().measure(s, nu)
        assert r.readings == (0.0, nu * -s[0], nu * s[1], 0.0, nu * s[2], 0.0)
    np.testing.assert_allclose(quiet().measure(s, 0.4).s_B, s, rtol=0, atol=4 * EPS)
    assert sun_sensor.NU_MIN == 0.01 and r.s_B == (0.0, 0.0, 0.0)


def test_umbra_reads_zero_and_solves_nothing():
    """Umbra nu = 0: every head reads 0 (noise off), the vector is zero."""
    r = quiet().measure(unit(0.3, -0.5, 0.8), 0.0)
    assert r.readings == (0.0,) * 6 and r.s_B == (0.0, 0.0, 0.0)


# --- noise -----------------------------------------------------------------------------------

def _draws(n, s, nu, noise, q, normals=SIX):
    model = quiet(normals, (math.pi / 2,) * len(normals), noise, q, seed=21)
    out = [model.measure(s, nu) for _ in range(n)]
    return np.array([r.readings for r in out]), np.array([r.s_B for r in out])


def test_reading_noise_sigma_quantization_and_clamp():
    """
    Sigma 0.01, q 0.002 (q < 2 sigma: Sheppard's correction holds), 20000 samples.

    Lit heads (cosines 0.3..0.8, 30 sigma clear of zero): mean square residual against
    sigma^2 + q^2/12 inside chi^2 bounds of 60000 dof. Dark heads: max(0, Q(sigma N)) is 0
    exactly when sigma N < q/2, probability Phi(q/(2 sigma)); binomial bounds of 60000 draws.
    Every reading is a multiple of q (to the rounding of k q).
    """
    s = unit(0.3, -0.5, 0.8)
    sigma, q = 0.01, 0.002
    readings, _ = _draws(20000, s, 1.0, sigma, q)
    lit = readings[:, [0, 3, 4]] - np.array([s[0], -s[1], s[2]])
    lo, hi = chi2_bounds(lit.size)
    assert lo <= float(np.mean(lit * lit)) / (sigma ** 2 + q ** 2 / 12) <= hi
    dark = readings[:, [1, 2, 5]]
    p = stats.norm.cdf(q / (2 * sigma))
    k = int(np.count_nonzero(dark == 0.0))
    assert stats.binom.ppf(ALPHA / 2, dark.size, p) <= k <= stats.binom.ppf(1 - ALPHA / 2,
                                                                            dark.size, p)
    assert np.max(np.abs(readings / q - np.round(readings / q))) < 1e-9


def test_dark_heads_mean_square_is_half_the_variance():
    """Unquantized: a dark head reads max(0, sigma N): E[I^2] = sigma^2 / 2 (half a normal's)."""
    sigma = 0.02
    readings, _ = _draws(20000, unit(0.3, -0.5, 0.8), 1.0, sigma, 0.0)
    x = readings[:, [1, 2, 5]].ravel()
    # mean of n squares: variance (E[I^4] - E[I^2]^2)/n = (3/2 - 1/4) sigma^4 / n
    z = stats.norm.ppf(1 - ALPHA / 2)
    assert abs(float(np.mean(x * x)) - sigma ** 2 / 2) <= z * math.sqrt(1.25 / x.size) * sigma ** 2


def test_measured_vector_error_follows_the_first_order_covariance():
    """
    Six axis heads: N^T N = I, so C = sigma^2 / nu^2 (I - s s^T); sum e^T C^+ e ~ chi^2(2n).

    nu = 0.8, sigma = 0.005 (sigma/nu = 0.006: the second-order terms are 4e-5 of C), 20000
    samples; C^+ = nu^2 / sigma^2 (I - s s^T) in closed form. The radial error (along s) is
    second order: below 10 (sigma/nu)^2 at every sample.
    """
    s = np.array(unit(0.3, -0.5, 0.8))
    sigma, nu = 0.005, 0.8
    _, v = _draws(20000, tuple(s), nu, sigma, 0.0)
    e = v - s
    p = np.eye(3) - np.outer(s, s)
    d2 = np.einsum('ij,jk,ik->i', e, p * nu ** 2 / sigma ** 2, e)
    lo, hi = chi2_bounds(2 * len(e))
    assert lo <= float(np.mean(d2)) / 2.0 <= hi
    assert np.max(np.abs(e @ s)) < 10 * (sigma / nu) ** 2


def test_direction_covariance_of_a_pyramid_matches_the_sampled_one():
    """
    Four heads of a 45 deg pyramid about +z, Sun near +z: sampled covariance of the error.

    Each element of the sampled covariance (20000 draws) within 5 % of the first-order
    ``direction_covariance``'s largest element (the sampling error of a variance is
    sqrt(2/n) = 1 %, 5 sigma; second order: (sigma/nu)^2 ~ 1e-4).
    """
    c45 = math.sqrt(0.5)
    normals = [(c45, 0.0, c45), (-c45, 0.0, c45), (0.0, c45, c45), (0.0, -c45, c45)]
    s = unit(0.1, -0.05, 1.0)
    sigma = 0.01
    _, v = _draws(20000, s, 1.0, sigma, 0.0, normals)
    sampled = np.cov((v - np.array(s)).T)
    model = sun_sensor.direction_covariance(normals, (True,) * 4, s, 1.0, sigma ** 2)
    assert np.max(np.abs(sampled - model)) <= 0.05 * np.max(np.abs(model))
    # (N^T N)^-1 of the pyramid in closed form: diag(1, 1, 1/2): across the axis sigma^2 each
    np.testing.assert_allclose(model[0, 0], sigma ** 2 * (1 - s[0] ** 2), rtol=0.05)


def test_noise_is_drawn_at_every_sample_from_its_own_stream():
    """Stream 'sensors.sun' of the seed: one draw per head per sample, lit or dark."""
    model = quiet(noise=0.01, seed=5)
    model.measure(unit(1.0, 1.0, 1.0), 0.0)    # umbra: the draws still happen
    second = model.measure(unit(1.0, 1.0, 1.0), 1.0)
    rng = sensors.stream(5, 'sensors.sun')
    rng.standard_normal(6)
    e = rng.standard_normal(6)
    s = unit(1.0, 1.0, 1.0)
    ideal = (s[0], 0.0, s[1], 0.0, s[2], 0.0)
    assert second.readings == tuple(max(0.0, i + 0.01 * float(x)) for i, x in zip(ideal, e))


# --- star tracker exclusions -----------------------------------------------------------------

def test_exclusion_geometry_closed_forms():
    """
    Boresight +z, Sun 30 deg off it; orbit radius 2 R: the Earth's angular radius is 30 deg.

    Nadir 100 deg from the boresight: 70 deg to the limb. A Sun exclusion of 40 deg drops the
    sample while any of the Sun is seen (shadow < 1), not in umbra; an Earth exclusion of
    75 deg drops it, 65 deg does not; 0 is none.
    """
    deg = math.radians
    b = (0.0, 0.0, 1.0)
    sun = (math.sin(deg(30.0)), 0.0, math.cos(deg(30.0)))
    nadir = (0.0, math.sin(deg(100.0)), math.cos(deg(100.0)))
    g = exclusion.geometry(b, sun, nadir, 2.0, 1.0, 0.0)
    assert g.sun == pytest.approx(deg(30.0), abs=4 * EPS)
    assert g.limb == pytest.approx(deg(70.0), abs=4 * EPS)
    assert exclusion.excluded(g, deg(40.0), 0.0)
    assert not exclusion.excluded(g, deg(20.0), 0.0)
    assert exclusion.excluded(g, 0.0, deg(75.0))
    assert not exclusion.excluded(g, 0.0, deg(65.0))
    assert not exclusion.excluded(g, 0.0, 0.0)                       # 0 = none
    umbra = exclusion.geometry(b, sun, nadir, 2.0, 1.0, 1.0)
    assert not umbra.lit and not exclusion.excluded(umbra, deg(40.0), 0.0)
    penumbra = exclusion.geometry(b, sun, nadir, 2.0, 1.0, 0.999)
    assert exclusion.excluded(penumbra, deg(40.0), 0.0)   # a sliver of the Sun blinds it


def test_a_boresight_inside_the_earth_disc_is_dropped_by_any_earth_exclusion():
    """Boresight at nadir: 0 - 30 deg to the limb, negative: dropped for 1 deg as for 90."""
    g = exclusion.geometry((0.0, 0.0, 1.0), (1.0, 0.0, 0.0), (0.0, 0.0, 1.0), 2.0, 1.0, 0.0)
    assert g.limb == pytest.approx(-math.radians(30.0), abs=4 * EPS)
    assert exclusion.excluded(g, 0.0, math.radians(1.0))


def test_angles_are_exact_near_zero():
    """atan2(|a x b|, a . b): 1e-9 rad apart is 1e-9 (arccos of the dot would give 0 or 2e-8)."""
    a = (1.0, 0.0, 0.0)
    b = (math.cos(1e-9), math.sin(1e-9), 0.0)
    assert sun_sensor.angle(a, b) == pytest.approx(1e-9, rel=1e-12)
