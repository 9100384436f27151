# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Integrators: fixed-step RK4 on plain Python floats (the hot path) and DOP853 via scipy.

Quaternion policy: the attitude quaternion is the first 4 entries of every state. After each
RK4 step and at the end of each DOP853 segment it is renormalised (a projection whose error is
of the order of the step's truncation error, so the method keeps order 4). Its sign is left
continuous during integration; :func:`attitude_sim.kinematics.quaternion.canonical` gives the
published w >= 0 form.
"""

import math

import numpy as np


class IntegrationError(RuntimeError):
    """The integration produced a non-finite state or the solver failed."""


def _renormalize(y):
    n = math.sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2] + y[3] * y[3])
    if not (n > 0.0 and math.isfinite(n)):
        raise IntegrationError(f'state is no longer finite: {y[:7]}')
    inv = 1.0 / n
    y[0] *= inv
    y[1] *= inv
    y[2] *= inv
    y[3] *= inv
    return y


def rk4_step(f, t, y, dt, args=()):
    """
    One classical RK4 step of ``dy/dt = f(t, y, *args)`` with the inputs held; returns a list.

    ``y`` is a list of floats; the first 4 entries (the attitude quaternion) are renormalised.
    """
    h2 = 0.5 * dt
    k1 = f(t, y, *args)
    k2 = f(t + h2, [a + h2 * b for a, b in zip(y, k1)], *args)
    k3 = f(t + h2, [a + h2 * b for a, b in zip(y, k2)], *args)
    k4 = f(t + dt, [a + dt * b for a, b in zip(y, k3)], *args)
    h6 = dt / 6.0
    out = [a + h6 * (b + 2.0 * (c + d) + e) for a, b, c, d, e in zip(y, k1, k2, k3, k4)]
    return _renormalize(out)


def rk4(f, t0, y0, dt, steps, args=(), callback=None):
    """
    Take ``steps`` RK4 steps from (t0, y0); ``callback(t, y)`` after each. Returns (t, y).

    Time is ``t0 + k dt`` (no accumulated round-off of repeated additions).
    """
    y = list(y0)
    for k in range(steps):
        y = rk4_step(f, t0 + k * dt, y, dt, args)
        if callback is not None:
            callback(t0 + (k + 1) * dt, y)
    return t0 + steps * dt, y


def dop853(f, t0, y0, t1, args=(), rtol=1e-12, atol=1e-12, t_eval=None):
    """
    Integrate with scipy's DOP853 from t0 to t1; returns the scipy solution object.

    ``f`` is called with a list of floats. Raises IntegrationError if the solver fails.
    """
    from scipy.integrate import solve_ivp

    def fun(t, y):
        return f(t, y.tolist(), *args)

    sol = solve_ivp(fun, (t0, t1), np.asarray(y0, dtype=float), method='DOP853', rtol=rtol,
                    atol=atol, t_eval=t_eval)
    if not sol.success:
        raise IntegrationError(f'DOP853 failed: {sol.message}')
    return sol


def dop853_step(f, t, y, dt, args=(), rtol=1e-12, atol=1e-12):
    """Advance one interval ``dt`` with DOP853 (adaptive inside), renormalising at the end."""
    sol = dop853(f, t, y, t + dt, args=args, rtol=rtol, atol=atol)
    return _renormalize(sol.y[:, -1].tolist())


def rk4_trajectory(f, t0, y0, dt, steps, every=1, args=()):
    """
    Run ``steps`` RK4 steps and return ``(t, Y)`` numpy arrays sampled every ``every`` steps.

    The initial state is the first sample.
    """
    ts = [t0]
    ys = [list(y0)]
    y = list(y0)
    for k in range(steps):
        y = rk4_step(f, t0 + k * dt, y, dt, args)
        if (k + 1) % every == 0:
            ts.append(t0 + (k + 1) * dt)
            ys.append(y)
    return np.array(ts), np.array(ys)
