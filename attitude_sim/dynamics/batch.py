# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Vectorised RK4 over M spacecraft at once (numpy), for sweeps and Monte Carlo runs.

The same equations and the same RK4 as the scalar models of :mod:`models`, on states stored
component-major, shape ``(n_state, M)``, so that each component is one contiguous numpy row.
Principal-axis (diagonal) inertia per spacecraft, SI units. Tested against the scalar models.

- :class:`BatchRigid`: rigid bodies (6.48) in a circular orbit with optional gravity gradient
  (6.146); state ``[q_NB (4), omega (3)]``.
- :class:`BatchFuelSlug`: Problem 6.8; state ``[q_NB (4), omega (3), sigma (3)]``.
"""

import numpy as np


def _qdot(q, w):
    qx, qy, qz, qw = q
    wx, wy, wz = w
    return (0.5 * (qw * wx + qy * wz - qz * wy), 0.5 * (qw * wy + qz * wx - qx * wz),
            0.5 * (qw * wz + qx * wy - qy * wx), -0.5 * (qx * wx + qy * wy + qz * wz))


class BatchRigid:
    """M rigid bodies with principal moments ``J`` (shape (M, 3)) in one circular orbit."""

    def __init__(self, J, orbit=None, gravity_gradient=False):
        self.J = np.asarray(J, dtype=float).T.copy()  # (3, M)
        if self.J.ndim != 2 or self.J.shape[0] != 3:
            raise ValueError(f'J must have shape (M, 3), got {np.shape(J)}')
        self.orbit = orbit
        self.gravity_gradient = bool(gravity_gradient) and orbit is not None
        if orbit is not None:
            p, q, _ = orbit.plane_axes()
            self._p, self._q = np.array(p), np.array(q)
            self._n, self._u0 = orbit.rate, orbit.arg_latitude

    def rhs(self, t, y):
        """Return the time derivative of the (7, M) state."""
        q = y[0:4]
        w = y[4:7]
        J1, J2, J3 = self.J
        w1, w2, w3 = w
        m1 = (J2 - J3) * w2 * w3
        m2 = (J3 - J1) * w3 * w1
        m3 = (J1 - J2) * w1 * w2
        if self.gravity_gradient:
            ang = self._u0 + self._n * t
            a3_N = -(np.cos(ang) * self._p + np.sin(ang) * self._q)
            qx, qy, qz, qw = q
            nx, ny, nz = a3_N
            tx = 2.0 * (qz * ny - qy * nz)
            ty = 2.0 * (qx * nz - qz * nx)
            tz = 2.0 * (qy * nx - qx * ny)
            ax = nx + qw * tx - qy * tz + qz * ty
            ay = ny + qw * ty - qz * tx + qx * tz
            az = nz + qw * tz - qx * ty + qy * tx
            k = 3.0 * self._n ** 2
            m1 = m1 + k * (J3 - J2) * ay * az
            m2 = m2 + k * (J1 - J3) * az * ax
            m3 = m3 + k * (J2 - J1) * ax * ay
        out = np.empty_like(y)
        out[0:4] = _qdot(q, w)
        out[4] = m1 / J1
        out[5] = m2 / J2
        out[6] = m3 / J3
        return out


class BatchFuelSlug:
    """M copies of Problem 6.8 (same J, slug J and mu; each its own initial state)."""

    def __init__(self, J_principal, slug_inertia, damping):
        self.J = np.asarray(J_principal, dtype=float)
        self.Js = float(slug_inertia)
        self.mu = float(damping)

    def rhs(self, t, y):
        """Return the time derivative of the (10, M) state."""
        J1, J2, J3 = self.J
        J, mu = self.Js, self.mu
        w1, w2, w3 = y[4:7]
        s1, s2, s3 = y[7:10]
        d1 = ((J2 - J3) * w2 * w3 + mu * s1) / (J1 - J)
        d2 = ((J3 - J1) * w3 * w1 + mu * s2) / (J2 - J)
        d3 = ((J1 - J2) * w1 * w2 + mu * s3) / (J3 - J)
        c = mu / J
        out = np.empty_like(y)
        out[0:4] = _qdot(y[0:4], y[4:7])
        out[4], out[5], out[6] = d1, d2, d3
        out[7] = -d1 - c * s1 - (w2 * s3 - w3 * s2)
        out[8] = -d2 - c * s2 - (w3 * s1 - w1 * s3)
        out[9] = -d3 - c * s3 - (w1 * s2 - w2 * s1)
        return out


def rk4_step(model, t, y, dt):
    """One classical RK4 step of all M states; quaternions (rows 0-3) renormalised."""
    h2 = 0.5 * dt
    k1 = model.rhs(t, y)
    k2 = model.rhs(t + h2, y + h2 * k1)
    k3 = model.rhs(t + h2, y + h2 * k2)
    k4 = model.rhs(t + dt, y + dt * k3)
    out = y + (dt / 6.0) * (k1 + 2.0 * (k2 + k3) + k4)
    out[0:4] /= np.sqrt(np.sum(out[0:4] ** 2, axis=0))
    return out


def rk4(model, t0, y0, dt, steps, callback=None, every=1):
    """Take ``steps`` RK4 steps; ``callback(t, y)`` every ``every`` steps; return (t, y)."""
    y = np.array(y0, dtype=float)
    for k in range(steps):
        y = rk4_step(model, t0 + k * dt, y, dt)
        if callback is not None and (k + 1) % every == 0:
            callback(t0 + (k + 1) * dt, y)
    return t0 + steps * dt, y
