# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The one quaternion module of attitude_sim: every convention conversion happens here.

Convention (docs/conventions.md#quaternions): quaternions are tuples ``(x, y, z, w)`` in ROS
order, multiplied with the Hamilton product. A unit quaternion ``q_XY`` is the orientation of
frame Y in frame X: ``v_X = R(q_XY) v_Y``. Composition is ``q_XZ = q_XY * q_YZ``.

Wie's direction-cosine matrix of frame B relative to frame A is ``C^{B/A} = R(q_AB)^T``, and
Wie's (q1, q2, q3, q4) of Problem 6.11 are numerically ``(x, y, z, w)`` of ``q_AB``.

All functions take and return plain Python floats (the hot path); matrices are tuples of rows.
The ones the node's state packer is generated from (:func:`multiply`, :func:`conjugate`,
:func:`normalize`, :func:`canonical`, :func:`rotate`, :func:`rotate_inverse`,
:func:`to_rotation_matrix`, :func:`dcm_from_quaternion`) are written with the arithmetic
operators and :mod:`attitude_sim.kinematics.scalar` only, so that they run on the symbols of
:mod:`attitude_sim.dynamics.codegen` as well (see :mod:`attitude_sim.node.fastpath`).
"""

import math

from attitude_sim.kinematics import scalar

IDENTITY = (0.0, 0.0, 0.0, 1.0)


def multiply(p, q):
    """Hamilton product ``p * q`` of two quaternions in (x, y, z, w) order."""
    px, py, pz, pw = p
    qx, qy, qz, qw = q
    return (pw * qx + px * qw + py * qz - pz * qy,
            pw * qy - px * qz + py * qw + pz * qx,
            pw * qz + px * qy - py * qx + pz * qw,
            pw * qw - px * qx - py * qy - pz * qz)


def conjugate(q):
    """Conjugate (the inverse of a unit quaternion): ``q_YX`` from ``q_XY``."""
    return (-q[0], -q[1], -q[2], q[3])


def norm(q):
    """Euclidean norm of a quaternion."""
    return scalar.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3])


def _no_direction(q, n):
    return ValueError(f'quaternion {tuple(q)} has no direction (norm {n})')


def normalize(q):
    """Return ``q / |q|``; raise ValueError for a zero or non-finite quaternion."""
    n = norm(q)
    # 0 < n < inf: positive and finite (NaN fails both)
    scalar.require((n > 0.0) & (n < math.inf), _no_direction, q, n)
    return (q[0] / n, q[1] / n, q[2] / n, q[3] / n)


def canonical(q):
    """Normalise and choose the sign with ``w >= 0`` (the published form)."""
    q = normalize(q)
    return scalar.negate_if(q[3] < 0.0, q)


def rotate(q, v):
    """``R(q) v``: the components in frame X of a vector given in frame Y, for ``q = q_XY``."""
    x, y, z, w = q
    vx, vy, vz = v
    # t = 2 q_v x v ; v' = v + w t + q_v x t
    tx = 2.0 * (y * vz - z * vy)
    ty = 2.0 * (z * vx - x * vz)
    tz = 2.0 * (x * vy - y * vx)
    return (vx + w * tx + y * tz - z * ty,
            vy + w * ty + z * tx - x * tz,
            vz + w * tz + x * ty - y * tx)


def rotate_inverse(q, v):
    """``R(q)^T v``: the components in frame Y of a vector given in frame X, for ``q = q_XY``."""
    return rotate((-q[0], -q[1], -q[2], q[3]), v)


def to_rotation_matrix(q):
    """Rotation matrix ``R(q)`` (rows), with ``v_X = R v_Y`` for ``q = q_XY``."""
    x, y, z, w = normalize(q)
    return ((1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - z * w), 2.0 * (x * z + y * w)),
            (2.0 * (x * y + z * w), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - x * w)),
            (2.0 * (x * z - y * w), 2.0 * (y * z + x * w), 1.0 - 2.0 * (x * x + y * y)))


def from_rotation_matrix(m):
    """Return the unit quaternion (w >= 0) of a rotation matrix ``R`` (Shepperd's method)."""
    m00, m01, m02 = m[0]
    m10, m11, m12 = m[1]
    m20, m21, m22 = m[2]
    tr = m00 + m11 + m22
    if tr >= m00 and tr >= m11 and tr >= m22:
        s = 2.0 * math.sqrt(1.0 + tr)
        q = ((m21 - m12) / s, (m02 - m20) / s, (m10 - m01) / s, 0.25 * s)
    elif m00 >= m11 and m00 >= m22:
        s = 2.0 * math.sqrt(1.0 + m00 - m11 - m22)
        q = (0.25 * s, (m01 + m10) / s, (m02 + m20) / s, (m21 - m12) / s)
    elif m11 >= m22:
        s = 2.0 * math.sqrt(1.0 + m11 - m00 - m22)
        q = ((m01 + m10) / s, 0.25 * s, (m12 + m21) / s, (m02 - m20) / s)
    else:
        s = 2.0 * math.sqrt(1.0 + m22 - m00 - m11)
        q = ((m02 + m20) / s, (m12 + m21) / s, 0.25 * s, (m10 - m01) / s)
    return canonical(q)


def dcm_from_quaternion(q_AB):
    """
    Wie's direction-cosine matrix ``C^{B/A} = R(q_AB)^T`` (Problem 6.11 matrix).

    Rows of the result are the components of b1, b2, b3 in frame A: ``v_B = C v_A``.
    """
    return tuple(zip(*to_rotation_matrix(q_AB)))  # the transpose


def quaternion_from_dcm(dcm_BA):
    """Inverse of :func:`dcm_from_quaternion`: ``q_AB`` (w >= 0) from ``C^{B/A}``."""
    return from_rotation_matrix(tuple(zip(*dcm_BA)))  # R = C^T


def from_axis_angle(axis, angle):
    """Quaternion of a rotation by ``angle`` (rad) about the unit ``axis`` (right hand)."""
    ax, ay, az = axis
    n = math.sqrt(ax * ax + ay * ay + az * az)
    if not n > 0.0:
        raise ValueError(f'rotation axis {tuple(axis)} has zero length')
    s = math.sin(0.5 * angle) / n
    return (ax * s, ay * s, az * s, math.cos(0.5 * angle))


def angle_between(p, q):
    """
    Rotation angle (rad, in [0, pi]) of ``p^-1 q``; insensitive to the sign of either.

    Computed as ``2 atan2(|v|, |w|)`` of the relative quaternion, accurate to rounding also
    for tiny angles (an ``acos`` of the dot product loses half the digits there).
    """
    x, y, z, w = multiply(conjugate(p), q)
    return 2.0 * math.atan2(math.sqrt(x * x + y * y + z * z), abs(w))


def derivative(q_NB, omega_BN_B):
    """
    Kinematics relative to an inertial frame: ``dq_NB/dt = 1/2 q_NB * (omega_BN_B, 0)``.

    ``omega_BN_B`` is the angular velocity of B relative to N in B components (rad/s).
    """
    x, y, z, w = q_NB
    ox, oy, oz = omega_BN_B
    return (0.5 * (w * ox + y * oz - z * oy),
            0.5 * (w * oy + z * ox - x * oz),
            0.5 * (w * oz + x * oy - y * ox),
            -0.5 * (x * ox + y * oy + z * oz))


def derivative_in_rotating_frame(q_AB, omega_BN_B, omega_AN_A):
    """
    Kinematics relative to a rotating frame A (Wie Problem 6.11c).

    ``dq_AB/dt = 1/2 (q_AB * omega_BN_B - omega_AN_A * q_AB)``, which with
    ``omega_AN_A = (0, -n, 0)`` (6.138) is the book's 4x4 matrix form of Problem 6.11(c).
    """
    a = multiply(q_AB, (omega_BN_B[0], omega_BN_B[1], omega_BN_B[2], 0.0))
    b = multiply((omega_AN_A[0], omega_AN_A[1], omega_AN_A[2], 0.0), q_AB)
    return tuple(0.5 * (ai - bi) for ai, bi in zip(a, b))


def from_rotation_vector(v):
    """Quaternion of the rotation vector ``v`` (axis times angle, rad): the exponential map."""
    a = math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
    if a < 1e-12:
        return normalize((0.5 * v[0], 0.5 * v[1], 0.5 * v[2], 1.0))
    s = math.sin(0.5 * a) / a
    return (v[0] * s, v[1] * s, v[2] * s, math.cos(0.5 * a))


def to_rotation_vector(q):
    """Rotation vector (rad) of a unit quaternion, angle in [0, pi]: the logarithm map."""
    x, y, z, w = canonical(q)
    s = math.sqrt(x * x + y * y + z * z)
    if s < 1e-12:
        return (2.0 * x, 2.0 * y, 2.0 * z)
    a = 2.0 * math.atan2(s, w) / s
    return (x * a, y * a, z * a)
