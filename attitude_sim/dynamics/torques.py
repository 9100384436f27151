# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
External and internal torques: gravity gradient (6.146), wheel motor limits, wheel friction.

Torques in N m, body axes; momenta in N m s.

Wheel friction on wheel i (N m, opposing its speed ``Omega_i`` relative to the body): viscous
``b Omega`` plus Coulomb ``c sign(Omega)``, the sign smoothed as ``tanh(Omega / Omega_s)`` so
that a fixed-step integrator brings a wheel to rest without chattering about zero speed and
without a kink that would cost RK4 its order (the same role as the "limit cycle" speed of
Basilisk's reactionWheelStateEffector).
"""

import math

from attitude_sim.dynamics import dispatch


def gravity_gradient(n, a3_B, J_B):
    """
    Gravity-gradient torque ``M = 3 n^2 a3 x (J a3)`` (Wie 6.146), body axes, N m.

    ``n`` orbital rate (rad/s); ``a3_B`` the unit nadir vector (LVLH a3 = -r/|r|) in body
    components; ``J_B`` the whole-spacecraft inertia (3x3 rows, kg m^2).
    """
    ax, ay, az = a3_B
    jx = J_B[0][0] * ax + J_B[0][1] * ay + J_B[0][2] * az
    jy = J_B[1][0] * ax + J_B[1][1] * ay + J_B[1][2] * az
    jz = J_B[2][0] * ax + J_B[2][1] * ay + J_B[2][2] * az
    k = 3.0 * n * n
    return (k * (ay * jz - az * jy), k * (az * jx - ax * jz), k * (ax * jy - ay * jx))


def limit_wheel_torque(u_cmd, h, max_torque, max_momentum, dt):
    """
    Return the applied wheel motor torque for a command, under the wheel limits.

    ``|u| <= max_torque``; a wheel at ``|h| >= max_momentum`` accepts no torque that would
    increase ``|h|``, and a torque that would carry ``|h|`` past the limit within the step
    ``dt`` (s) is reduced to reach it exactly. Returns ``(u_applied, saturated)`` where
    ``saturated`` is True if the momentum limit cut the command. A limit <= 0 means none
    (docs/conventions.md#limits).
    """
    u = u_cmd
    if max_torque > 0.0:
        u = max(-max_torque, min(max_torque, u))
    saturated = False
    if max_momentum > 0.0 and u != 0.0:
        if u > 0.0:
            room = max_momentum - h
            if u * dt > room:
                u = max(0.0, room / dt)
                saturated = True
        else:
            room = -max_momentum - h
            if u * dt < room:
                u = min(0.0, room / dt)
                saturated = True
    if not math.isfinite(u):
        raise ValueError(f'wheel torque {u_cmd!r} is not finite')
    return u, saturated


def limit_wheel_speed(u, omega, max_speed, spin_inertia, dt):
    """
    Apply the speed limit ``|Omega| <= max_speed`` (rad/s, relative to the body) to a torque.

    A wheel at the limit accepts no torque that would increase ``|Omega|``; a torque that would
    carry it past the limit within the step ``dt`` is reduced to ``Js (max_speed - |Omega|) /
    dt`` (the body's reaction on ``Omega`` neglected: ``Js`` is small against the body).
    Returns ``(u, limited)``; ``max_speed`` <= 0 means none.
    """
    if max_speed <= 0.0 or u == 0.0:
        return u, False
    if u > 0.0:
        room = spin_inertia * (max_speed - omega) / dt
        if u > room:
            return max(0.0, room), True
    else:
        room = spin_inertia * (-max_speed - omega) / dt
        if u < room:
            return min(0.0, room), True
    return u, False


def friction_torque(omega, coulomb, viscous, coulomb_speed):
    """
    Friction torque magnitude with the sign of ``omega`` (N m); it acts as ``-f`` on the wheel.

    ``f = viscous omega + coulomb tanh(omega / coulomb_speed)`` (``sign`` if coulomb_speed <=
    0). ``omega`` is the wheel speed relative to the body, rad/s: a float, a numpy array or a
    :mod:`codegen` symbol (written once: :func:`equations.friction_torques` applies it to
    every wheel, for the model, the code generator and the checker).
    """
    f = viscous * omega
    if coulomb > 0.0:
        if coulomb_speed > 0.0:
            f += coulomb * dispatch.tanh(omega / coulomb_speed)
        else:
            f += dispatch.sign(omega) * coulomb
    return f


def coulomb_speed(coulomb, spin_inertia, dt):
    """
    Speed ``Omega_s = 10 c dt / Js`` (rad/s) of the smoothed Coulomb friction's sign.

    Its slope at rest, ``c / Omega_s``, gives the wheel's relative speed a decay rate of about
    ``1 / (10 dt)``: RK4's error per step on it is ~1e-7 relative, and a wheel at rest stays
    at rest. Above ``10 Omega_s`` the friction is ``c`` to 4e-9 relative.
    """
    return 10.0 * coulomb * dt / spin_inertia if coulomb > 0.0 else 0.0
