# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""The one definition of what is published at an instant: :class:`Sample`, :func:`published`."""

from dataclasses import dataclass
from typing import Any, Sequence

from attitude_sim.dynamics import invariants
from attitude_sim.kinematics import euler
from attitude_sim.kinematics import quaternion as quat


@dataclass(frozen=True)
class Sample:
    """Everything published at one instant (SI units; quaternions canonical, w >= 0)."""

    t: float
    q_NB: tuple[float, ...]
    q_AB: tuple[float, ...]
    rpy: tuple[float, ...]
    omega_BN_B: tuple[float, ...]
    h: tuple[float, ...]
    wheel_angle: tuple[float, ...]
    wheel_speed: tuple[float, ...]
    u_applied: tuple[float, ...]
    H_N: tuple[float, ...]
    saturated: tuple[bool, ...]
    # omega^{B/A}, body axes: omega^{B/N} - R(q_AB)^T omega^{A/N}_A (rad/s)
    omega_BA_B: tuple[float, ...] = (0.0, 0.0, 0.0)
    # the magnetorquers' dipoles at the last integrator step, A m^2 per rod (empty: none)
    m_applied: tuple[float, ...] = ()


def published(model: Any, orbit: Any, t: Any, y: Sequence[Any]) -> dict[str, tuple[Any, ...]]:
    """
    Return the published quantities of the state ``y`` at time t (s): the Sample's fields.

    ``{'q_NB', 'q_AB', 'rpy', 'omega_BN_B', 'omega_BA_B', 'h', 'wheel_angle', 'wheel_speed',
    'H_N'}``: ``q_NB`` canonical (w >= 0), ``q_AB = q_NA(t)^-1 q_NB`` canonical, the (1, 2, 3)
    angles of B relative to LVLH (rad), the body rates relative to N and to A (rad/s, body
    axes), the wheel momenta, angles and speeds relative to the body (empty without wheels),
    and the total angular momentum in ECI (N m s), read through ``model.layout``.

    The one definition of what is published: :meth:`attitude_sim.engine.Simulator.sample`
    evaluates it on floats, and :mod:`attitude_sim.node.fastpath` runs it once on the code
    generator's symbols to generate the node's state packer (the same operations in the same
    order).
    """
    layout = model.layout
    q_NB = quat.canonical(y[layout.q_NB])
    q_AB = quat.canonical(quat.multiply(quat.conjugate(orbit.q_NA(t)), q_NB))
    h = tuple(y[layout.h_W])
    ang = tuple(y[layout.wheel_angle])
    spd = tuple(model.wheel_speeds(y)) if layout.n_wheels else ()
    w = tuple(y[layout.omega_BN_B])
    w_AN_B = quat.rotate_inverse(q_AB, orbit.omega_AN_A())
    return {'q_NB': q_NB, 'q_AB': q_AB, 'rpy': euler.roll_pitch_yaw(q_AB), 'omega_BN_B': w,
            'omega_BA_B': (w[0] - w_AN_B[0], w[1] - w_AN_B[1], w[2] - w_AN_B[2]),
            'h': h, 'wheel_angle': ang, 'wheel_speed': spd,
            'H_N': invariants.angular_momentum_N(model, y)}
