# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Wie's elementary rotations and the Euler sequences of Chapter 6, both ways.

A sequence is named as the book writes it, left to right: ``(1, 2, 3)`` is
``C1(theta1) <- C2(theta2) <- C3(theta3)`` of Section 6.10.1, whose direction-cosine matrix is
``C^{B/A} = C1(theta1) C2(theta2) C3(theta3)`` (the rotation ``C3`` is applied first). Supported:

- ``(1, 2, 3)``: roll/pitch/yaw of B relative to LVLH (6.10.1), the ``attitude_rpy`` topic;
- ``(3, 1, 3)``: ``C3(psi) <- C1(theta) <- C3(phi)`` of Section 6.5 (precession phi, nutation
  theta, spin psi), angles given as ``(psi, theta, phi)`` in the written order;
- ``(3, 2, 1)``: ``C3(theta3) <- C2(theta2) <- C1(theta1)`` of Section 6.8, angles
  ``(theta3, theta2, theta1)`` in the written order.

Angles in rad. Matrices are tuples of rows. Quaternions go through
:mod:`attitude_sim.kinematics.quaternion` only. :func:`euler_from_dcm` and
:func:`roll_pitch_yaw` use :mod:`attitude_sim.kinematics.scalar` for their inverse
trigonometric functions and the clamping, so that they also run on the code generator's
symbols: the node's state packer computes ``attitude_rpy`` with these very functions.
"""

import math

from attitude_sim.kinematics import quaternion as quat, scalar


def elementary(axis, angle):
    """Wie's elementary rotation (frame-rotation) matrix ``C_axis(angle)`` (Chapter 5)."""
    c = math.cos(angle)
    s = math.sin(angle)
    if axis == 1:
        return ((1.0, 0.0, 0.0), (0.0, c, s), (0.0, -s, c))
    if axis == 2:
        return ((c, 0.0, -s), (0.0, 1.0, 0.0), (s, 0.0, c))
    if axis == 3:
        return ((c, s, 0.0), (-s, c, 0.0), (0.0, 0.0, 1.0))
    raise ValueError(f'axis must be 1, 2 or 3, got {axis!r}')


def matmul(a, b):
    """Product of two 3x3 matrices given as tuples of rows."""
    return tuple(tuple(a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j]
                       for j in range(3)) for i in range(3))


def dcm_from_euler(sequence, angles):
    """``C = C_{s1}(a1) C_{s2}(a2) C_{s3}(a3)`` for the sequence and angles as written."""
    s1, s2, s3 = sequence
    a1, a2, a3 = angles
    return matmul(elementary(s1, a1), matmul(elementary(s2, a2), elementary(s3, a3)))


def euler_from_dcm(sequence, dcm):
    """
    Inverse of :func:`dcm_from_euler` for the sequences (1,2,3), (3,1,3) and (3,2,1).

    Returns the angles in the written order. The middle angle is in [-pi/2, pi/2] for the
    Tait-Bryan sequences and in [0, pi] for (3, 1, 3).
    """
    c = dcm
    sequence = tuple(sequence)
    if sequence == (1, 2, 3):
        # C13 = -s2, C23 = s1 c2, C33 = c1 c2, C12 = c2 s3, C11 = c2 c3 (6.10.1)
        theta2 = scalar.asin(scalar.clamp(-c[0][2], -1.0, 1.0))
        theta1 = scalar.atan2(c[1][2], c[2][2])
        theta3 = scalar.atan2(c[0][1], c[0][0])
        return (theta1, theta2, theta3)
    if sequence == (3, 2, 1):
        # C = C3(a) C2(b) C1(g): C31 = s(b), C32 = -c(b) s(g)... written order (a, b, g)
        b = scalar.asin(scalar.clamp(c[2][0], -1.0, 1.0))
        g = scalar.atan2(-c[2][1], c[2][2])
        a = scalar.atan2(-c[1][0], c[0][0])
        return (a, b, g)
    if sequence == (3, 1, 3):
        # C = C3(psi) C1(theta) C3(phi): C33 = c(theta), C31 = s(theta) s(phi),
        # C32 = -s(theta) c(phi), C13 = s(psi) s(theta), C23 = c(psi) s(theta)
        theta = scalar.acos(scalar.clamp(c[2][2], -1.0, 1.0))
        phi = scalar.atan2(c[2][0], -c[2][1])
        psi = scalar.atan2(c[0][2], c[1][2])
        return (psi, theta, phi)
    raise ValueError(f'unsupported Euler sequence {sequence}; use (1,2,3), (3,1,3) or (3,2,1)')


def quaternion_from_euler(sequence, angles):
    """``q_AB`` (w >= 0) of the frame B reached from A by the sequence (see module doc)."""
    return quat.quaternion_from_dcm(dcm_from_euler(sequence, angles))


def euler_from_quaternion(sequence, q_AB):
    """Angles of the sequence (written order) of B relative to A from ``q_AB``."""
    return euler_from_dcm(sequence, quat.dcm_from_quaternion(q_AB))


def roll_pitch_yaw(q_AB):
    """Return the book's (theta1, theta2, theta3) of B relative to LVLH A, sequence (1, 2, 3)."""
    return euler_from_quaternion((1, 2, 3), q_AB)


def rates_123(angles, omega_BA_B):
    """Euler-angle rates of the (1, 2, 3) sequence from omega^{B/A} in B (inverse of 6.150)."""
    t1, t2, _ = angles
    w1, w2, w3 = omega_BA_B
    c1, s1, c2 = math.cos(t1), math.sin(t1), math.cos(t2)
    t2d = c1 * w2 - s1 * w3
    t3d = (s1 * w2 + c1 * w3) / c2
    t1d = w1 + math.sin(t2) * t3d
    return (t1d, t2d, t3d)


def rates_321(angles, omega_BN_B):
    """
    Rates of ``C3(theta3) <- C2(theta2) <- C1(theta1)`` (6.96), angles (theta3, theta2, theta1).

    Returns ``(theta3_dot, theta2_dot, theta1_dot)`` in the same written order. Note the OCR
    of (6.96b) reads ``w1 sin + w1 cos``; re-derived: ``w1 sin(theta3) + w2 cos(theta3)``.
    """
    t3, t2, _ = angles
    w1, w2, w3 = omega_BN_B
    c3, s3 = math.cos(t3), math.sin(t3)
    t1d = (w1 * c3 - w2 * s3) / math.cos(t2)
    t2d = w1 * s3 + w2 * c3
    t3d = (-w1 * c3 + w2 * s3) * math.tan(t2) + w3
    return (t3d, t2d, t1d)
