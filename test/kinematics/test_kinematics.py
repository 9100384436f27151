# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""Quaternions, DCMs and Euler sequences as docs/conventions.md defines them (Wie Chapter 5/6)."""

import math
import random

from attitude_sim.kinematics import euler
from attitude_sim.kinematics import quaternion as quat
import numpy as np
import pytest

RNG = random.Random(20261214)


def random_quaternion(rng=RNG):
    """Uniform random unit quaternion (seeded)."""
    return quat.normalize(tuple(rng.gauss(0.0, 1.0) for _ in range(4)))


QUATS = [random_quaternion() for _ in range(8)]


@pytest.mark.parametrize('q', QUATS)
def test_rotation_matrix_round_trip(q):
    """R(q) -> q gives back q up to sign; 1e-12 is a few ulps of the arithmetic."""
    q2 = quat.from_rotation_matrix(quat.to_rotation_matrix(q))
    assert quat.angle_between(q, q2) < 1e-7  # acos near 1 loses half the digits
    assert max(abs(a - b) for a, b in zip(quat.canonical(q), q2)) < 1e-12


@pytest.mark.parametrize('q', QUATS[:4])
def test_rotate_matches_matrix(q):
    """rotate() is R(q) v and rotate_inverse() is R(q)^T v (1e-14: rounding only)."""
    v = (0.3, -1.2, 2.5)
    r = np.array(quat.to_rotation_matrix(q))
    np.testing.assert_allclose(quat.rotate(q, v), r @ v, atol=1e-14)
    np.testing.assert_allclose(quat.rotate_inverse(q, v), r.T @ v, atol=1e-14)


def test_hamilton_product_composes_frames():
    """q_XZ = q_XY q_YZ: rotating through Y equals rotating with the product."""
    q_xy, q_yz = QUATS[0], QUATS[1]
    v_z = (1.0, 2.0, -0.5)
    direct = quat.rotate(quat.multiply(q_xy, q_yz), v_z)
    through = quat.rotate(q_xy, quat.rotate(q_yz, v_z))
    np.testing.assert_allclose(direct, through, atol=1e-14)


def test_hamilton_i_j_k():
    """Hamilton's rules i j = k, j k = i, k i = j, i^2 = -1 in (x, y, z, w) order."""
    i, j, k = (1.0, 0, 0, 0), (0, 1.0, 0, 0), (0, 0, 1.0, 0)
    assert quat.multiply(i, j) == (0.0, 0.0, 1.0, 0.0)
    assert quat.multiply(j, k) == (1.0, 0.0, 0.0, 0.0)
    assert quat.multiply(k, i) == (0.0, 1.0, 0.0, 0.0)
    assert quat.multiply(i, i) == (0.0, 0.0, 0.0, -1.0)


def test_axis_angle_active_rotation():
    """A quaternion of +90 deg about z maps x to y: the orientation of Y in X (v_X = R v_Y)."""
    q = quat.from_axis_angle((0.0, 0.0, 1.0), math.pi / 2)
    np.testing.assert_allclose(quat.rotate(q, (1.0, 0.0, 0.0)), (0.0, 1.0, 0.0), atol=1e-15)


def test_book_dcm_is_transpose_and_problem_6_11_matrix():
    """C^{B/A} = R(q_AB)^T equals the matrix of Problem 6.11 with (q1..q4) = (x, y, z, w)."""
    q1, q2, q3, q4 = QUATS[2]
    book = np.array([
        [1 - 2 * (q2 ** 2 + q3 ** 2), 2 * (q1 * q2 + q3 * q4), 2 * (q1 * q3 - q2 * q4)],
        [2 * (q1 * q2 - q3 * q4), 1 - 2 * (q1 ** 2 + q3 ** 2), 2 * (q2 * q3 + q1 * q4)],
        [2 * (q1 * q3 + q2 * q4), 2 * (q2 * q3 - q1 * q4), 1 - 2 * (q1 ** 2 + q2 ** 2)]])
    np.testing.assert_allclose(quat.dcm_from_quaternion(QUATS[2]), book, atol=1e-15)
    back = quat.quaternion_from_dcm(book)
    assert quat.angle_between(back, QUATS[2]) < 1e-7


def test_canonical_sign_and_norm():
    """Published form: w >= 0 and norm 1 to 1e-12 (docs/conventions.md#quaternions)."""
    q = quat.canonical((0.1, -0.2, 0.3, -0.9))
    assert q[3] >= 0.0 and abs(quat.norm(q) - 1.0) < 1e-12


def test_normalize_rejects_zero():
    """A zero quaternion has no orientation: a clear error."""
    with pytest.raises(ValueError, match='no direction'):
        quat.normalize((0.0, 0.0, 0.0, 0.0))


@pytest.mark.parametrize('seq,angles', [
    ((1, 2, 3), (0.3, -0.4, 1.2)),
    ((1, 2, 3), (-2.9, 1.1, -0.2)),
    ((3, 1, 3), (0.7, 0.5, -2.0)),
    ((3, 1, 3), (-1.3, 2.8, 0.4)),
    ((3, 2, 1), (0.2, 0.6, -0.9)),
    ((3, 2, 1), (2.5, -1.2, 3.0)),
])
def test_euler_round_trip(seq, angles):
    """Angles -> DCM -> angles (1e-12: well away from the gimbal-lock singularities)."""
    c = euler.dcm_from_euler(seq, angles)
    np.testing.assert_allclose(euler.euler_from_dcm(seq, c), angles, atol=1e-12)
    q = euler.quaternion_from_euler(seq, angles)
    np.testing.assert_allclose(euler.euler_from_quaternion(seq, q), angles, atol=1e-10)


def test_sequence_123_matches_book_matrix_6_10_1():
    """The C1 <- C2 <- C3 matrix of Section 6.10.1 element by element."""
    t1, t2, t3 = 0.3, -0.2, 0.9
    c1, s1, c2, s2, c3, s3 = (math.cos(t1), math.sin(t1), math.cos(t2), math.sin(t2),
                              math.cos(t3), math.sin(t3))
    book = [[c2 * c3, c2 * s3, -s2],
            [s1 * s2 * c3 - c1 * s3, s1 * s2 * s3 + c1 * c3, s1 * c2],
            [c1 * s2 * c3 + s1 * s3, c1 * s2 * s3 - s1 * c3, c1 * c2]]
    np.testing.assert_allclose(euler.dcm_from_euler((1, 2, 3), (t1, t2, t3)), book, atol=1e-15)


def test_problem_6_10_sequence_and_6_11_quaternion():
    """Problem 6.11(a): the C1 <- C3 <- C2 quaternion formula equals our DCM->quaternion."""
    t1, t2, t3 = 0.25, -0.6, 0.4
    m = euler.matmul(euler.elementary(1, t1),
                     euler.matmul(euler.elementary(3, t3), euler.elementary(2, t2)))
    c = [math.cos(a / 2) for a in (t1, t2, t3)]
    s = [math.sin(a / 2) for a in (t1, t2, t3)]
    book = (c[0] * s[1] * s[2] + s[0] * c[1] * c[2],
            c[0] * s[1] * c[2] + s[0] * c[1] * s[2],
            c[0] * c[1] * s[2] - s[0] * s[1] * c[2],
            c[0] * c[1] * c[2] - s[0] * s[1] * s[2])
    np.testing.assert_allclose(quat.quaternion_from_dcm(m), quat.canonical(book), atol=1e-14)


def _finite_difference(fun, q, omega, dt=1e-6):
    """Central difference of fun(q) along the exact rotation with rate omega (body axes)."""
    w = math.sqrt(sum(x * x for x in omega))
    axis = tuple(x / w for x in omega)
    qp = quat.multiply(q, quat.from_axis_angle(axis, w * dt))
    qm = quat.multiply(q, quat.from_axis_angle(axis, -w * dt))
    return [(a - b) / (2 * dt) for a, b in zip(fun(qp), fun(qm))]


def test_quaternion_kinematics_inertial():
    """dq/dt = 1/2 q (w, 0) against a finite difference of the exact rotation (1e-9: FD error)."""
    q, w = QUATS[3], (0.2, -0.5, 0.9)
    np.testing.assert_allclose(quat.derivative(q, w), _finite_difference(lambda x: x, q, w),
                               atol=1e-9)


@pytest.mark.parametrize('fn,n_vec', [
    (quat.derivative, 3), (quat.rotate, 3), (quat.rotate_inverse, 3), (quat.multiply, 4),
])
def test_quaternion_functions_on_numpy_rows_equal_the_float_results(fn, n_vec):
    """
    The batch calls the same functions on numpy rows (one entry per spacecraft): exactly equal.

    Elementwise numpy arithmetic is the same IEEE operations in the same order: no tolerance.
    """
    qs = np.array(QUATS).T  # (4, M)
    vs = np.array([[RNG.gauss(0.0, 1.0) for _ in QUATS] for _ in range(n_vec)])
    rows = np.array(fn(tuple(qs), tuple(vs)))
    for m in range(len(QUATS)):
        q, v = tuple(qs[:, m].tolist()), tuple(vs[:, m].tolist())  # Python floats
        assert rows[:, m].tolist() == list(fn(q, v))


def test_quaternion_kinematics_lvlh_problem_6_11c():
    """Problem 6.11(c) 4x4 matrix form equals our rotating-frame kinematics."""
    q, w, n = QUATS[4], (0.01, -0.02, 0.03), 0.0011
    q1, q2, q3, q4 = q
    w1, w2, w3 = w
    mat = np.array([[0, w3, -w2 + n, w1], [-w3, 0, w1, w2 + n], [w2 - n, -w1, 0, w3],
                    [-w1, -w2 - n, -w3, 0]])
    book = 0.5 * mat @ np.array([q1, q2, q3, q4])
    ours = quat.derivative_in_rotating_frame(q, w, (0.0, -n, 0.0))
    np.testing.assert_allclose(ours, book, atol=1e-16)


def test_euler_rates_123_against_finite_difference():
    """Inverse of (6.150) against differentiating the extracted angles (1e-8: FD error)."""
    q, w = QUATS[5], (0.3, -0.1, 0.2)
    angles = euler.roll_pitch_yaw(q)
    fd = _finite_difference(euler.roll_pitch_yaw, q, w)
    np.testing.assert_allclose(euler.rates_123(angles, w), fd, atol=1e-8)


def test_euler_rates_321_eq_6_96_against_finite_difference():
    """(6.96) with the re-derived (6.96b) against differentiating the extracted angles."""
    q = euler.quaternion_from_euler((3, 2, 1), (0.4, 0.3, -0.2))
    w = (0.1, 0.25, 1.5)
    angles = euler.euler_from_quaternion((3, 2, 1), q)
    fd = _finite_difference(lambda x: euler.euler_from_quaternion((3, 2, 1), x), q, w)
    np.testing.assert_allclose(euler.rates_321(angles, w), fd, atol=1e-8)
