# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The reference ADCS's control laws, each a pure function of plain floats (SI units, body axes).

- B-dot (Stickler and Alfriend, "Elementary magnetic attitude control system", J. Spacecraft
  13 (5), 1976; the gain of Avanzini and Giulietti, "Magnetic detumbling of a rigid spacecraft",
  JGCD 35 (4), 2012): ``m = -(k / |B|^2) dB/dt`` with ``dB/dt`` the measured field's change
  in body axes between two readings, ``k = 2 n (1 + sin xi) J_min`` (n the orbital rate, xi
  the orbit's inclination to the geomagnetic equator, J_min the smallest principal moment).
- Cross-product momentum dumping (Camillo and Markley, "Orbit-averaged behaviour of magnetic
  control laws for momentum unloading", JGC 3 (6), 1980): ``m = k (h x B) / |B|^2`` with h
  the wheels' momentum in body axes: the torque ``m x B`` is then ``-k h_perp``, the component
  of h across B decaying at rate k.
- Sun pointing: ``T = kp (a x s) - kd omega`` turns the body axis a toward the measured Sun
  direction s (the eigen-axis of the shortest rotation), rate damped.
- Quaternion feedback (Wie, Weiss and Arapostathis, "Quaternion feedback regulator for
  spacecraft eigenaxis rotations", JGCD 12 (3), 1989; the example controller's law):
  ``T = -2 kp sign(w) q_v - kd omega_BA + omega x H``, the proportional term limited so that a
  large error is slewed at a bounded rate.
- Allocation: rods by least squares on their axes (``m_rods = pinv(A) m_B``) scaled together so
  that none exceeds its limit (the direction kept); wheels ``u = -pinv(G) T`` clipped.
"""

from __future__ import annotations

import math
from typing import Sequence

Vector3 = tuple[float, float, float]


def cross(a: Sequence[float], b: Sequence[float]) -> Vector3:
    """Return ``a x b``."""
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def dot(a: Sequence[float], b: Sequence[float]) -> float:
    """Return ``a . b``."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def norm(a: Sequence[float]) -> float:
    """Return ``|a|``."""
    return math.sqrt(dot(a, a))


def bdot_gain(orbit_rate: float, inclination: float, j_min: float) -> float:
    """Return Avanzini and Giulietti's B-dot gain ``2 n (1 + sin xi) J_min`` (N m s)."""
    return 2.0 * orbit_rate * (1.0 + abs(math.sin(inclination))) * j_min


def bdot_dipole(B_B: Sequence[float], B_prev_B: Sequence[float], dt: float,
                gain: float) -> Vector3:
    """Return the B-dot dipole ``-(k / |B|^2) (B - B_prev) / dt`` (A m^2, body)."""
    b2 = dot(B_B, B_B)
    if not (dt > 0.0 and b2 > 0.0):
        return (0.0, 0.0, 0.0)
    c = -gain / (b2 * dt)
    return (c * (B_B[0] - B_prev_B[0]), c * (B_B[1] - B_prev_B[1]), c * (B_B[2] - B_prev_B[2]))


def dump_dipole(h_B: Sequence[float], B_B: Sequence[float], gain: float) -> Vector3:
    """Return the cross-product dumping dipole ``k (h x B) / |B|^2`` (A m^2, body)."""
    b2 = dot(B_B, B_B)
    if not b2 > 0.0:
        return (0.0, 0.0, 0.0)
    c = cross(h_B, B_B)
    return (gain * c[0] / b2, gain * c[1] / b2, gain * c[2] / b2)


def sun_pointing_torque(s_B: Sequence[float], axis_B: Sequence[float],
                        omega: Sequence[float], kp: Sequence[float],
                        kd: Sequence[float]) -> Vector3:
    """Return ``kp (a x s) - kd omega`` per axis (N m); s zero (no Sun seen): damping only."""
    e = cross(axis_B, s_B) if norm(s_B) > 0.0 else (0.0, 0.0, 0.0)
    return tuple(kp[k] * e[k] - kd[k] * omega[k] for k in range(3))  # type: ignore[return-value]


def quaternion_feedback_torque(q_AB: Sequence[float], omega_BA_B: Sequence[float],
                               omega_BN_B: Sequence[float], H_B: Sequence[float],
                               kp: Sequence[float], kd: Sequence[float],
                               max_rate: float = 0.0) -> Vector3:
    """
    Return ``-2 kp sign(w) q_v - kd omega_BA + omega x H`` (N m): hold q_AB = identity.

    ``max_rate`` > 0 (rad/s): the proportional term is scaled down (all axes together) so that
    none exceeds ``kd_k max_rate``: a large error is slewed at about ``max_rate`` (the rate at
    which the damping balances it), a small one as the plain law (Wie, Weiss and Arapostathis's
    saturated form).
    """
    sign = 1.0 if q_AB[3] >= 0.0 else -1.0
    g = cross(omega_BN_B, H_B)
    p = [-2.0 * kp[k] * sign * q_AB[k] for k in range(3)]
    if max_rate > 0.0:
        scale = min([1.0] + [kd[k] * max_rate / abs(p[k]) for k in range(3) if p[k] != 0.0])
        p = [x * scale for x in p]
    return tuple(p[k] - kd[k] * omega_BA_B[k] + g[k]
                 for k in range(3))  # type: ignore[return-value]


def allocate_rods(m_B: Sequence[float], pinv_A: Sequence[Sequence[float]],
                  max_dipole: Sequence[float]) -> tuple[float, ...]:
    """Return the rods' dipoles for a body dipole, scaled together under each rod's limit."""
    m = [row[0] * m_B[0] + row[1] * m_B[1] + row[2] * m_B[2] for row in pinv_A]
    scale = 1.0
    for mi, lim in zip(m, max_dipole):
        if lim > 0.0 and abs(mi) > lim:
            scale = min(scale, lim / abs(mi))
    return tuple(mi * scale for mi in m)


def allocate_wheels(T_B: Sequence[float], pinv_G: Sequence[Sequence[float]],
                    max_torque: float) -> tuple[float, ...]:
    """Return the wheel torques ``u = -pinv(G) T`` (the wheels' reaction is -G u), clipped."""
    out = []
    for row in pinv_G:
        u = -(row[0] * T_B[0] + row[1] * T_B[1] + row[2] * T_B[2])
        out.append(max(-max_torque, min(max_torque, u)) if max_torque > 0.0 else u)
    return tuple(out)
