# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""The dark heads' model of the checker: the clamped, quantised noise's moments (no ROS)."""

from attitude_sim.check import sun_checks
import numpy as np
import pytest
from scipy import integrate, stats


def test_unquantized_moments_are_half_the_normal_s():
    """E[max(0, sigma N)^2] = sigma^2/2, E[.^4] = 3 sigma^4/2 (to rounding of the products)."""
    m2, m4 = sun_checks.clamped_moments(0.01, 0.0)
    assert m2 == pytest.approx(0.5e-4, rel=1e-15) and m4 == pytest.approx(1.5e-8, rel=1e-15)


def test_fine_quantization_tends_to_the_unquantized_moments():
    """Quantum 1e-4 sigma: the binned sums within 1e-6 of sigma^2/2 and 3 sigma^4/2."""
    m2, m4 = sun_checks.clamped_moments(0.01, 1e-6)
    assert m2 == pytest.approx(0.5e-4, rel=1e-6) and m4 == pytest.approx(1.5e-8, rel=1e-6)


def test_coarse_quantization_against_quadrature():
    """
    Quantum q = sigma: each bin's probability by quadrature of the normal density, not by Phi.

    E[I^2] = sum_k (k q)^2 int_{(k-1/2) q}^{(k+1/2) q} phi; quad to 1e-13 a bin, 40 bins
    (the rest below 1e-300): 1e-11 relative.
    """
    m2, m4 = sun_checks.clamped_moments(1.0, 1.0)
    p = [integrate.quad(stats.norm.pdf, k - 0.5, k + 0.5, epsabs=1e-14)[0] for k in range(1, 41)]
    k = np.arange(1, 41, dtype=float)
    assert m2 == pytest.approx(float(np.sum(k ** 2 * p)), rel=1e-11)
    assert m4 == pytest.approx(float(np.sum(k ** 4 * p)), rel=1e-11)
