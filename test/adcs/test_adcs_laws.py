# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""The reference ADCS's laws against their closed forms."""

import math

from attitude_sim.adcs import laws
import numpy as np
import pytest

RNG = np.random.default_rng(7)


def test_bdot_is_minus_k_over_b_squared_times_the_field_rate():
    """B-dot is m = -(k / |B|^2) dB/dt: numbers written out; no reading interval: no dipole."""
    B, B0 = (2e-5, -1e-5, 3e-5), (2.1e-5, -1.2e-5, 2.9e-5)
    m = laws.bdot_dipole(B, B0, 0.5, 3e-4)
    b2 = sum(x * x for x in B)
    want = [-3e-4 / b2 * (a - b) / 0.5 for a, b in zip(B, B0)]
    assert np.allclose(m, want, rtol=1e-15, atol=0)
    assert laws.bdot_dipole(B, B0, 0.0, 3e-4) == (0.0, 0.0, 0.0)


def test_bdot_dissipates_a_rotating_field_s_energy():
    """For B fixed in ECI, dB_B/dt = -w x B: the B-dot torque m x B does work w.(m x B) <= 0."""
    for _ in range(100):
        w, B = RNG.normal(size=3) * 0.05, RNG.normal(size=3) * 3e-5
        dt = 0.01
        B_next = B - dt * np.cross(w, B)
        m = laws.bdot_dipole(tuple(B_next), tuple(B), dt, 1e-3)
        assert float(np.dot(w, np.cross(m, B_next))) <= 1e-18


def test_cross_product_dumping_removes_the_momentum_across_the_field():
    """Dumping m = k (h x B)/|B|^2 gives m x B = -k (h - (h.b) b): h across B decays."""
    for _ in range(50):
        h, B = RNG.normal(size=3) * 1e-3, RNG.normal(size=3) * 3e-5
        m = laws.dump_dipole(tuple(h), tuple(B), 0.01)
        b = B / np.linalg.norm(B)
        want = -0.01 * (h - np.dot(h, b) * b)
        assert np.allclose(np.cross(m, B), want, rtol=1e-12, atol=1e-20)


def test_sun_pointing_turns_the_axis_toward_the_sun():
    """T = kp (a x s) - kd w: zero when pointed and still; along a x s; damping without Sun."""
    kp, kd = (1.0, 2.0, 3.0), (0.5, 0.5, 0.5)
    a = (1.0, 0.0, 0.0)
    assert laws.sun_pointing_torque(a, a, (0.0, 0.0, 0.0), kp, kd) == (0.0, 0.0, 0.0)
    s = (0.0, 1.0, 0.0)
    assert laws.sun_pointing_torque(s, a, (0.0, 0.0, 0.0), kp, kd) == (0.0, 0.0, 3.0)
    w = (0.1, -0.2, 0.3)
    assert laws.sun_pointing_torque((0.0, 0.0, 0.0), a, w, kp, kd) == (-0.05, 0.1, -0.15)


def test_quaternion_feedback_at_the_target_is_the_gyroscopic_term():
    """At q_AB = identity, omega_BA = 0 the torque is omega x H (the feed-forward)."""
    w, H = (0.0, -0.0011, 0.0), (0.001, -0.002, 0.0003)
    T = laws.quaternion_feedback_torque((0.0, 0.0, 0.0, 1.0), (0.0, 0.0, 0.0), w, H,
                                        (1.0,) * 3, (1.0,) * 3)
    assert T == laws.cross(w, H)
    # a small error about x: restoring, -2 kp q_x
    q = (math.sin(0.01), 0.0, 0.0, math.cos(0.01))
    T = laws.quaternion_feedback_torque(q, (0.0, 0.0, 0.0), (0.0,) * 3, (0.0,) * 3,
                                        (2.0, 2.0, 2.0), (1.0,) * 3)
    assert T == (-4.0 * math.sin(0.01), 0.0, 0.0)


@pytest.mark.parametrize('limit', [0.2, 0.05])
def test_rod_allocation_keeps_the_direction_under_the_limits(limit):
    """Orthogonal rods: m_rods = m scaled by min(1, limit / max|m_i|), direction unchanged."""
    pinv = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
    for _ in range(50):
        m = RNG.normal(size=3) * 0.1
        out = np.array(laws.allocate_rods(tuple(m), pinv, (limit,) * 3))
        assert np.max(np.abs(out)) <= limit * (1 + 1e-15)
        scale = min(1.0, limit / np.max(np.abs(m)))
        assert np.allclose(out, m * scale, rtol=1e-15, atol=0)


def test_wheel_allocation_is_minus_pinv_g_clipped():
    """Wheel torques are -pinv(G) T, clipped (the wheels' reaction on the body is -G u)."""
    G = np.array([[1.0, 0.0, 0.0, 1 / math.sqrt(3)], [0.0, 1.0, 0.0, 1 / math.sqrt(3)],
                  [0.0, 0.0, 1.0, 1 / math.sqrt(3)]])
    pinv = tuple(tuple(r) for r in np.linalg.pinv(G))
    T = (1e-4, -2e-4, 5e-5)
    u = np.array(laws.allocate_wheels(T, pinv, 1.0))
    assert np.allclose(-G @ u, T, rtol=1e-12, atol=1e-20)
    assert max(abs(x) for x in laws.allocate_wheels((1.0, 0.0, 0.0), pinv, 0.01)) == 0.01


def test_a_large_error_is_slewed_at_the_rate_limit():
    """The proportional term scaled so that none exceeds kd max_rate; small errors untouched."""
    kp, kd, lim = (2.0, 3.0, 1.0), (4.0, 4.0, 4.0), 0.01
    q = (0.5, -0.5, 0.1, math.sqrt(1 - 0.51))      # a large error
    T = laws.quaternion_feedback_torque(q, (0.0,) * 3, (0.0,) * 3, (0.0,) * 3, kp, kd, lim)
    assert max(abs(x) / k for x, k in zip(T, kd)) == pytest.approx(lim, rel=1e-12)
    plain = laws.quaternion_feedback_torque(q, (0.0,) * 3, (0.0,) * 3, (0.0,) * 3, kp, kd)
    assert np.allclose(np.cross(T, plain), 0.0, atol=1e-15)      # the same direction
    small = (1e-4, 0.0, 0.0, math.sqrt(1 - 1e-8))
    assert laws.quaternion_feedback_torque(small, (0.0,) * 3, (0.0,) * 3, (0.0,) * 3, kp, kd,
                                           lim) == laws.quaternion_feedback_torque(
        small, (0.0,) * 3, (0.0,) * 3, (0.0,) * 3, kp, kd)
