# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The equations of motion of the gyrostat and the fuel slug, each written once.

Every function here is plain arithmetic (``+ - * /`` and the cos, sin, tanh, sign of
:mod:`dispatch`) on whatever numbers it is given:

- Python floats: ``Gyrostat.rhs`` and ``FuelSlug.rhs`` of :mod:`models` (the generic RK4 path,
  DOP853, the checker's reference);
- symbols of :mod:`codegen`, which record the operations and write them out as source: the
  fused RK4 step (the engine's hot path), model constants as literals, and the numpy
  right-hand sides of the vectorised batch (:mod:`batch`), per-spacecraft inertias as
  variables;
- numpy arrays, elementwise, the same operations in the same order: one entry per spacecraft,
  or one entry per recorded sample in the checker's law checks (:mod:`attitude_sim.check.laws`).

The laws used from elsewhere are called, not copied: quaternion kinematics
:func:`attitude_sim.kinematics.quaternion.derivative`, the nadir vector in body axes
:func:`attitude_sim.kinematics.quaternion.rotate_inverse`, gravity-gradient torque (6.146)
:func:`attitude_sim.dynamics.torques.gravity_gradient`, wheel friction
:func:`attitude_sim.dynamics.torques.friction_torque`. SI units: rad, s, kg m^2, N m, N m s.
"""

from dataclasses import dataclass
from typing import Any, Sequence

from attitude_sim.dynamics import torques
from attitude_sim.dynamics.dispatch import cos, sin
from attitude_sim.kinematics import quaternion as quat


def dot(a, b):
    """Return ``a . b`` of two 3-vectors, summed left to right."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def matvec(m, v):
    """Return ``M v`` for a 3x3 matrix given as rows."""
    return (m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
            m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
            m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2])


@dataclass(frozen=True)
class OrbitPlane:
    """A circular orbit as the laws need it: ``u = u0 + n t`` and the plane vectors P, Q (ECI)."""

    rate: float
    arg_latitude: float
    p: tuple
    q: tuple

    @classmethod
    def of(cls, orbit):
        """From :class:`attitude_sim.orbit.circular.CircularOrbit` (None: a placeholder)."""
        if orbit is None:
            return cls(0.0, 0.0, (1.0, 0.0, 0.0), (0.0, 1.0, 0.0))
        p, q, _ = orbit.plane_axes()
        return cls(orbit.rate, orbit.arg_latitude, tuple(p), tuple(q))


def nadir_N(orbit, t):
    """Return LVLH a3 (nadir) in ECI at time t: ``-(cos u P + sin u Q)``, u = u0 + n t."""
    ang = orbit.arg_latitude + orbit.rate * t
    c = cos(ang)
    s = sin(ang)
    p, q = orbit.p, orbit.q
    return (-(c * p[0] + s * q[0]), -(c * p[1] + s * q[1]), -(c * p[2] + s * q[2]))


def nadir_B(orbit, t, q_NB):
    """Return LVLH a3 in body components, ``R(q_NB)^T a3_N``."""
    return quat.rotate_inverse(q_NB, nadir_N(orbit, t))


@dataclass(frozen=True)
class GyrostatParameters:
    """
    The public description of a gyrostat that the laws (and the code generator) read.

    ``J_B`` whole-spacecraft inertia (rows, kg m^2); ``J_rate`` = J - sum Js g g^T and its
    inverse ``J_rate_inv``; per wheel the unit ``axes`` g_i (body), ``inv_js`` 1/Js_i and
    ``friction`` (coulomb N m, viscous N m s, coulomb_speed rad/s); ``orbit`` an
    :class:`OrbitPlane`; ``gravity_gradient`` whether (6.146) acts.
    """

    J_B: tuple
    J_rate: tuple
    J_rate_inv: tuple
    axes: tuple
    inv_js: tuple
    friction: tuple
    orbit: OrbitPlane
    gravity_gradient: bool

    @property
    def n_wheels(self):
        """Return the number of wheels."""
        return len(self.axes)

    @property
    def has_friction(self):
        """Tell whether any wheel has Coulomb or viscous friction."""
        return any(c > 0.0 or b > 0.0 for c, b, _ in self.friction)


def wheel_speed(p, i, h_i, w):
    """Return wheel i's speed relative to the body ``Omega_i = h_i / Js_i - g_i . w`` (rad/s)."""
    return h_i * p.inv_js[i] - dot(p.axes[i], w)


def friction_torques(p: 'GyrostatParameters', speeds: Sequence[Any]) -> list:
    """
    Return the friction torque f_i of every wheel (N m; ``dh_i/dt = u_i - f_i``).

    ``speeds``: the wheels' speeds relative to the body (rad/s, one per wheel: floats, numpy
    columns or symbols); :func:`attitude_sim.dynamics.torques.friction_torque` with each
    wheel's ``p.friction``.
    """
    return [torques.friction_torque(om, *p.friction[i]) for i, om in enumerate(speeds)]


def gyrostat_momentum_B(p, w, h):
    """Return the total angular momentum ``H = J' w + sum h_i g_i`` (6.169), body, N m s."""
    hx, hy, hz = matvec(p.J_rate, w)
    for i in range(p.n_wheels):
        g = p.axes[i]
        hx = hx + h[i] * g[0]
        hy = hy + h[i] * g[1]
        hz = hz + h[i] * g[2]
    return hx, hy, hz


def rotational_energy(J, w):
    """Return ``1/2 w . J w`` (J) for a 3x3 inertia J given as rows, kg m^2; w in rad/s."""
    return 0.5 * sum(w[i] * J[i][k] * w[k] for i in range(3) for k in range(3))


def gyrostat_kinetic_energy(p, w, h):
    """Return ``T = 1/2 w.J'w + sum h_i^2 / (2 Js_i)`` (J): body and wheels, Wie (6.169)."""
    t = rotational_energy(p.J_rate, w)
    for i in range(p.n_wheels):
        t = t + 0.5 * h[i] ** 2 * p.inv_js[i]
    return t


def gyrostat(p, t, q, w, h, u, tau_B):
    """
    Return the derivatives of a gyrostat in a circular orbit, Wie (6.169)-(6.170).

    Returns ``(dq, dw, dh, dphi)``. ``q`` = q_NB, ``w`` = omega_BN_B, ``h`` the wheel momenta,
    ``u`` the motor torques (one per wheel, may be empty: none), ``tau_B`` the external body
    torque. With the net wheel torque
    ``v_i = u_i - f_i(Omega_i)`` (friction, when a wheel has any):

        J' dw/dt = tau_B + M_gg - sum v_i g_i - w x (J' w + sum h_i g_i)
        dq/dt = 1/2 q * (w, 0),  dh_i/dt = v_i,  dphi_i/dt = Omega_i

    ``M_gg = 3 n^2 a3 x J a3`` (6.146) with the whole J, when ``p.gravity_gradient``.
    """
    nw = p.n_wheels
    hx, hy, hz = gyrostat_momentum_B(p, w, h)
    mx, my, mz = tau_B
    speeds = [wheel_speed(p, i, h[i], w) for i in range(nw)]
    if p.has_friction:
        f = friction_torques(p, speeds)
        u = [(u[i] if u else 0.0) - f[i] for i in range(nw)]
    if u:
        for i in range(nw):
            g = p.axes[i]
            mx = mx - u[i] * g[0]
            my = my - u[i] * g[1]
            mz = mz - u[i] * g[2]
    if p.gravity_gradient:
        gx, gy, gz = torques.gravity_gradient(p.orbit.rate, nadir_B(p.orbit, t, q), p.J_B)
        mx = mx + gx
        my = my + gy
        mz = mz + gz
    r = (mx - (w[1] * hz - w[2] * hy), my - (w[2] * hx - w[0] * hz),
         mz - (w[0] * hy - w[1] * hx))
    dh = list(u) if u else [0.0] * nw
    return quat.derivative(q, w), matvec(p.J_rate_inv, r), dh, speeds


def fuel_slug(J_B, J_rate_inv, slug_inertia, damping, q, w, sigma, tau_B):
    """
    Return ``(dq, dw, dsigma)``, the derivatives of Problem 6.8 (:class:`models.FuelSlug`).

        (J_B - J I) dw = -w x J_B w + mu sigma + tau_B
        dsigma = -dw - (mu/J) sigma - w x sigma

    ``J_rate_inv`` = (J_B - J I)^-1 (rows), ``slug_inertia`` J, ``damping`` mu (N m s).
    """
    hx, hy, hz = matvec(J_B, w)
    mu = damping
    r = (tau_B[0] - (w[1] * hz - w[2] * hy) + mu * sigma[0],
         tau_B[1] - (w[2] * hx - w[0] * hz) + mu * sigma[1],
         tau_B[2] - (w[0] * hy - w[1] * hx) + mu * sigma[2])
    dw = matvec(J_rate_inv, r)
    c = mu / slug_inertia
    sx, sy, sz = sigma
    wx, wy, wz = w
    ds = (-dw[0] - c * sx - (wy * sz - wz * sy),
          -dw[1] - c * sy - (wz * sx - wx * sz),
          -dw[2] - c * sz - (wx * sy - wy * sx))
    return quat.derivative(q, w), dw, ds
