# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Invariants of the models: inertial angular momentum, energy, rotating-frame (Jacobi) energy.

Every model provides ``angular_momentum_B(y)`` and ``kinetic_energy(y)``; the state starts with
``q_NB``. Units N m s and J.
"""

import math

from attitude_sim.dynamics import equations
from attitude_sim.dynamics.state import OMEGA_BN_B, Q_NB
from attitude_sim.kinematics import quaternion as quat


def angular_momentum_N(model, y):
    """Total angular momentum in ECI, ``H_N = R(q_NB) H_B``, N m s."""
    return quat.rotate(y[Q_NB], model.angular_momentum_B(y))


def jacobi_energy(model, orbit, t, y):
    """
    Rotating-frame energy ``E = T + V + n a2.H`` of a gyrostat in a circular orbit, J.

    ``V = 3/2 n^2 a3.J a3`` (the potential of (6.146)); constant when the wheels are idle and
    no other torque acts (the frame rotates at ``-n a2``, (6.138)).
    """
    a1, a2_N, a3 = orbit.lvlh_axes(t)
    h_N = angular_momentum_N(model, y)
    return (model.kinetic_energy(y) + model.potential_energy(t, y)
            + orbit.rate * sum(a * b for a, b in zip(a2_N, h_N)))


def norm3(v):
    """Euclidean norm of a 3-vector."""
    return math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])


def jacobi_energy_scale(model, orbit, t, y):
    """
    Scale for the relative drift of the Jacobi energy: ``T_body + |V| + |n a2.H|``, J.

    ``T_body = 1/2 w.J'w`` leaves out the idle wheels' spin energy sum h^2/2Js, which is
    constant by itself and would otherwise dilute the drift by orders of magnitude.
    """
    t_body = equations.rotational_energy(model.J_rate, y[OMEGA_BN_B])
    _, a2_N, _ = orbit.lvlh_axes(t)
    h_N = angular_momentum_N(model, y)
    return (t_body + abs(model.potential_energy(t, y))
            + orbit.rate * abs(sum(a * b for a, b in zip(a2_N, h_N))))
