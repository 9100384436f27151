# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""ECSS pointing indices on synthetic signals whose indices have closed forms."""

import math

from attitude_sim.check import pointing
from attitude_sim.kinematics import quaternion as quat
import numpy as np
import pytest
from scipy import stats

T = np.arange(0.0, 6000.0, 0.1)
TARGET = np.array([quat.from_rotation_vector((0.3, -0.2, 0.1))] * len(T))


def with_error(e):
    """Return the attitudes q = q_target * exp(e): the error rotation vector e (rows)."""
    e = np.asarray(e, dtype=float)
    angle = np.linalg.norm(e, axis=1)
    k = np.where(angle > 0.0, np.sin(0.5 * angle) / np.where(angle > 0.0, angle, 1.0), 0.5)
    d = np.column_stack((e * k[:, None], np.cos(0.5 * angle)))
    tx, ty, tz, tw = TARGET[: len(e)].T
    x, y, z, w = d.T
    # Hamilton product target * d, written out (x, y, z, w order)
    return np.column_stack((tw * x + tx * w + ty * z - tz * y, tw * y - tx * z + ty * w + tz * x,
                            tw * z + tx * y - ty * x + tz * w, tw * w - tx * x - ty * y - tz * z))


def test_error_vectors_are_the_logarithm_map():
    """The vectorised error equals quaternion.to_rotation_vector sample by sample (1e-15)."""
    e = np.random.default_rng(1).normal(scale=0.5, size=(500, 3))
    q = with_error(e)
    assert np.allclose(q[7], quat.multiply(tuple(TARGET[7]), quat.from_rotation_vector(
        tuple(e[7]))), rtol=0, atol=1e-15)
    want = np.array([quat.to_rotation_vector(quat.multiply(quat.conjugate(tuple(a)), tuple(b)))
                     for a, b in zip(TARGET[:500], q)])
    assert np.allclose(pointing.error_vectors(TARGET[:500], q), want, rtol=0, atol=1e-14)
    assert np.allclose(want, e, rtol=0, atol=1e-12)


def test_a_constant_bias():
    """APE = MPE = b on every axis, RPE = 0: mean, max and quantile all equal."""
    b = np.array([1e-3, -2e-4, 5e-4])
    out = pointing.budget(T, with_error(np.tile(b, (len(T), 1))), TARGET, window=60.0)
    for axis, v in zip('xyz', np.abs(b)):
        for k in ('mean', 'max', 'quantile'):
            assert out['APE'][axis][k] == pytest.approx(v, rel=1e-9)
            assert out['MPE'][axis][k] == pytest.approx(v, rel=1e-9)
            assert out['RPE'][axis][k] < 1e-15
    assert out['APE']['total']['max'] == pytest.approx(np.linalg.norm(b), rel=1e-9)


def test_a_sinusoid_over_whole_periods():
    """A sine over windows of whole periods: MPE 0, RPE = APE, APE quantile A sin(pi p / 2)."""
    A, P = 2e-3, 20.0
    e = np.zeros((len(T), 3))
    e[:, 0] = A * np.sin(2 * math.pi * T / P)
    p = 0.95
    out = pointing.budget(T, with_error(e), TARGET, window=3 * P, confidence=p)
    assert out['MPE']['x']['max'] < 1e-12          # a whole number of periods a window
    assert out['RPE']['x']['quantile'] == pytest.approx(out['APE']['x']['quantile'], rel=1e-6)
    # |sin| has P(|sin| <= x) = (2/pi) asin(x / A): the quantile A sin(pi p / 2). The sampled
    # sine (100 samples a half period) moves the empirical CDF by up to 1/100, so the quantile
    # by up to (1/100) / f(x_p) = (pi / 200) A cos(pi p / 2)
    grid = math.pi / 200.0 * A * math.cos(math.pi * p / 2)
    assert out['APE']['x']['quantile'] == pytest.approx(A * math.sin(math.pi * p / 2),
                                                        abs=grid)
    assert out['APE']['x']['mean'] == pytest.approx(2 * A / math.pi, rel=1e-4)
    assert out['APE']['x']['max'] == pytest.approx(A, rel=1e-6)


def test_white_noise():
    """White noise: APE quantiles of the normal and of chi(3); MPE std sigma / sqrt(N)."""
    sigma, p = 1e-4, 0.95
    rng = np.random.default_rng(2026)
    e = rng.normal(scale=sigma, size=(len(T), 3))
    out = pointing.budget(T, with_error(e), TARGET, window=10.0, confidence=p)
    # the sample quantile's standard error: sqrt(p (1 - p) / n) / f(x_p), ~0.8 % here: 4 of it
    want = sigma * stats.norm.ppf((1 + p) / 2)
    assert out['APE']['x']['quantile'] == pytest.approx(want, rel=0.03)
    assert out['APE']['total']['quantile'] == pytest.approx(
        sigma * math.sqrt(stats.chi2.ppf(p, 3)), rel=0.03)
    # MPE: window means of 100 samples, each axis normal with sigma / 10 (600 windows: the
    # quantile within 10 % at 4 standard errors)
    assert out['MPE']['x']['quantile'] == pytest.approx(want / 10.0, rel=0.1)
    # RPE: sigma sqrt(1 - 1/100)
    assert out['RPE']['y']['quantile'] == pytest.approx(want * math.sqrt(0.99), rel=0.03)


def test_knowledge_error_of_an_estimate():
    """AKE: the estimate's error against the truth, independent of the target."""
    truth = with_error(np.zeros((len(T), 3)))
    est = np.array([quat.multiply(tuple(q), quat.from_rotation_vector((0.0, 0.0, 3e-4)))
                    for q in truth])
    out = pointing.budget(T, truth, TARGET, est)
    assert out['AKE']['z']['max'] == pytest.approx(3e-4, rel=1e-9)
    assert out['AKE']['x']['max'] < 1e-15
    assert 'AKE' not in pointing.budget(T, truth, TARGET)


def test_bad_window_and_confidence_are_refused():
    """A window <= 0 or a confidence outside (0, 1) is a ValueError naming it."""
    q = with_error(np.zeros((len(T), 3)))
    with pytest.raises(ValueError, match='window'):
        pointing.budget(T, q, TARGET, window=0.0)
    with pytest.raises(ValueError, match='confidence'):
        pointing.budget(T, q, TARGET, confidence=1.0)
