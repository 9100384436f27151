# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The balance laws that hold for every session, commanded or not (checker family ``law``).

From the recorded samples, the recorded commands and the recorded parameters only:

- angular momentum balance ``H_N(t) - H_N(0) = int R(q_NB) (M_gg + M_body) dt`` (Wie (6.7); the
  wheel torques are internal, (6.169)-(6.170)), with ``H_N = R(q_NB) (J' w + sum h_i g_i)``
  recomputed from the recorded state;
- work-energy ``T(t) - T(0) = int (w . (M_gg + M_body) + sum u_i Omega_i) dt`` with
  ``T = 1/2 w.J'w + sum h_i^2 / (2 Js_i)`` (body and wheels) and ``u_i Omega_i`` the motor power;
- applied torque = the last valid command received, through the limits of SPEC section 1;
  ``dh_i/dt = u_i``; no limit exceeded.

The integrals are trapezoid sums over the publish intervals, each interval with the inputs
held over it (a zero-order hold, as the engine applies them). The trapezoid's error on an
interval is ``-dt^3 / 12 f''`` (Euler-Maclaurin); ``f''`` is estimated from second differences
of the sampled integrand with that interval's inputs held, and the sum of ``dt/12 |d2 f|`` over
the run is stated as the quadrature error. Tolerance = 2 x that (the second difference is an
estimate of ``f''``, within a factor 2 while the samples resolve the motion) plus a round-off
floor of ``ROUNDOFF_ULPS`` ulps per integrator step, growing as a random walk, on the
momentum / energy scale of the run, plus (same factor) the integrator's own error: the balance
holds for the exact flow from every state, so the run's defect is the sum of RK4's local
defects, estimated per interval by Richardson (re-integrating each interval at dt and dt/2).
"""

import dataclasses
import math

from attitude_sim.dynamics import torques
import numpy as np

EPS = np.finfo(float).eps
ROUNDOFF_ULPS = 100.0
"""Round-off floor: ulps of the momentum / energy scale per integrator step (random walk)."""
QUADRATURE_SAFETY = 2.0
"""Tolerance / stated quadrature error (second differences estimate f'' to a factor 2)."""


class Inputs:
    """
    The inputs held over each publish interval ``[t_i, t_i+1]`` (arrays of length n - 1).

    ``tau_B``: mean external torque over the interval's integrator steps (parameter + held
    ``body_torque_cmd``), N m; ``u_held``: the wheel command held at the interval's last step
    (what ``wheel_state.effort`` at ``t_i+1`` results from), N m; ``u_expected``: that command
    through the limits; ``uniform``: the wheel inputs are the same at every step of the
    interval (no command timeout and no momentum limit acting inside it).
    """

    def __init__(self, ctx):
        s, c = ctx.s, ctx.config
        n = len(s.t)
        self.n = n
        self.k = 1 if c.method == 'dop853' else c.steps_per_publish
        self.step_dt = c.dt * c.steps_per_publish / self.k
        self.dt = np.diff(s.t)
        t_ns = np.round(s.t * 1e9).astype(np.int64)
        body_mean, _, self.cmd_body, self.frac_body = self._schedule(
            ctx.rec.topic('body_torque_cmd'), t_ns, s.t, 3,
            lambda m: (m.vector.x, m.vector.y, m.vector.z), c)
        self.tau_B = body_mean + np.array(c.body_torque)
        nw = ctx.sim.n_wheels if ctx.sim.kind == 'gyrostat' else 0
        self.nw = nw
        if nw:
            u_mean, u_last, _, self._frac_w = self._schedule(
                ctx.rec.topic('wheel_torque_cmd'), t_ns, s.t, nw, lambda m: tuple(m.data), c)
        else:
            u_mean = u_last = np.zeros((max(n - 1, 0), 0))
            self._frac_w = np.ones(max(n - 1, 0))
        self.u_held = u_last
        k = self.k
        # the engine's limits replayed step by step on h (dh/dt = u is integrated exactly)
        self.u_steps = np.zeros((max(n - 1, 0), k, nw))
        self.momentum_limited = np.zeros(u_last.shape, bool)
        wheels = c.wheels if nw and np.any(u_last) else ()   # idle wheels: all zero
        for i in range(n - 1):
            for j, w in enumerate(wheels):
                h = s.h[i, j]
                for m in range(k):
                    cmd = u_last[i, j] if (m == k - 1 or u_mean[i, j] == u_last[i, j]) else (
                        u_mean[i, j] / max(self._frac_w[i], 1e-300)
                        if m < round(self._frac_w[i] * k) else 0.0)
                    u, sat = torques.limit_wheel_torque(cmd, h, w.max_torque, w.max_momentum,
                                                        self.step_dt)
                    self.u_steps[i, m, j] = u
                    self.momentum_limited[i, j] |= sat
                    h += u * self.step_dt
        self.u_expected = self.u_steps[:, -1, :] if nw else u_last
        self.uniform = np.all(self.u_steps == self.u_steps[:, :1, :], axis=(1, 2)) if nw \
            else np.ones(max(n - 1, 0), bool)

    def _schedule(self, msgs, t_ns, t, width, get, c):
        """
        Return a held command over each interval: mean, last-step value, start value, fraction.

        The timeout is applied per integrator step; the fraction is that of the interval's
        steps over which the command is held (a prefix).
        """
        n = len(t)
        mean = np.zeros((max(n - 1, 0), width))
        last = np.zeros((max(n - 1, 0), width))
        held = np.zeros((max(n - 1, 0), width))
        frac = np.zeros(max(n - 1, 0))
        j, cur, stamp = -1, None, None
        timeout = c.command_timeout
        for i in range(n - 1):
            while j + 1 < len(msgs) and msgs[j + 1][0] <= t_ns[i]:
                j += 1
                cur = np.array(get(msgs[j][1]), dtype=float)
                stamp = msgs[j][0] * 1e-9
            if cur is None or cur.shape != (width,):
                continue
            if timeout > 0.0:
                # the engine holds a command while t_step - stamp < timeout (1e-9 s slack)
                active = [t[i] + m * self.step_dt - stamp < timeout - 1e-9
                          for m in range(self.k)]
            else:
                active = [True] * self.k
            held[i] = cur
            frac[i] = sum(active) / self.k
            mean[i] = cur * frac[i]
            last[i] = cur if active[-1] else 0.0
        return mean, last, held, frac


def _rotate(q, v):
    """Rotate rows of v (N, 3) by unit quaternions q (N, 4), x y z w: v_X = R(q_XY) v_Y."""
    qv, w = q[:, :3], q[:, 3:4]
    t = 2.0 * np.cross(qv, v)
    return v + w * t + np.cross(qv, t)


def _rotate_inverse(q, v):
    return _rotate(q * np.array([-1.0, -1.0, -1.0, 1.0]), v)


def _qdot(q, w):
    """Rows of dq/dt = 1/2 q * (w, 0) (the kinematics of quaternion.derivative)."""
    qx, qy, qz, qw = q.T
    wx, wy, wz = w.T
    return 0.5 * np.stack([qw * wx + qy * wz - qz * wy, qw * wy + qz * wx - qx * wz,
                           qw * wz + qx * wy - qy * wx, -(qx * wx + qy * wy + qz * wz)], axis=1)


class _Batch:
    """The gyrostat equations of :class:`attitude_sim.dynamics.models.Gyrostat`, row-wise."""

    def __init__(self, ctx):
        c, m = ctx.config, ctx.model
        self.gyrostat = ctx.sim.kind == 'gyrostat'
        self.gg = self.gyrostat and m.gravity_gradient
        self.nw = ctx.sim.n_wheels if self.gyrostat else 0
        self.J = np.array(c.inertia, dtype=float).reshape(3, 3)
        if self.gyrostat:
            self.Jr = np.array(m.J_rate)
            self.Jr_inv = np.array(m.J_rate_inv)
            self.G = np.array([w.axis for w in c.wheels]).reshape(self.nw, 3)
            self.inv_js = np.array([1.0 / w.spin_inertia for w in c.wheels])
        p, q, _ = ctx.orbit.plane_axes()
        self.p, self.q = np.array(p), np.array(q)
        self.n, self.u0 = ctx.orbit.rate, ctx.orbit.arg_latitude

    def gravity_gradient(self, t, q):
        """Rows of M_gg = 3 n^2 a3 x J a3 (6.146), body axes, N m (zeros when off)."""
        if not self.gg:
            return np.zeros((len(q), 3))
        ang = self.u0 + self.n * t
        a3_N = -(np.cos(ang)[:, None] * self.p + np.sin(ang)[:, None] * self.q)
        a = _rotate_inverse(q, a3_N)
        return 3.0 * self.n * self.n * np.cross(a, a @ self.J.T)

    def speeds(self, y):
        """Rows of the wheel speeds relative to the body, Omega = h / Js - g.w, rad/s."""
        return y[:, 7:7 + self.nw] * self.inv_js - y[:, 4:7] @ self.G.T

    def kinetic_energy(self, y):
        """Rows of T = 1/2 w.J'w + sum h^2 / 2Js, J."""
        w, h = y[:, 4:7], y[:, 7:7 + self.nw]
        return 0.5 * np.einsum('ni,ij,nj->n', w, self.Jr, w) + 0.5 * np.sum(h * h * self.inv_js,
                                                                            axis=1)

    def momentum_N(self, y):
        """Rows of H_N = R(q) (J'w + sum h g), N m s."""
        return _rotate(y[:, :4], y[:, 4:7] @ self.Jr.T + y[:, 7:7 + self.nw] @ self.G)

    def rhs(self, t, y, u, tau):
        """Rows of the state derivative with wheel torques u (N, nw) and body torques tau."""
        q, w, h = y[:, :4], y[:, 4:7], y[:, 7:7 + self.nw]
        H = w @ self.Jr.T + h @ self.G
        M = tau + self.gravity_gradient(t, q) - u @ self.G
        out = np.empty_like(y)
        out[:, :4] = _qdot(q, w)
        out[:, 4:7] = (M - np.cross(w, H)) @ self.Jr_inv.T
        out[:, 7:7 + self.nw] = u
        out[:, 7 + self.nw:] = h * self.inv_js - w @ self.G.T
        return out

    def rk4_step(self, t, y, dt, u, tau):
        """Rows of one classical RK4 step, quaternions renormalised (as the engine does)."""
        h2 = 0.5 * dt
        k1 = self.rhs(t, y, u, tau)
        k2 = self.rhs(t + h2, y + h2 * k1, u, tau)
        k3 = self.rhs(t + h2, y + h2 * k2, u, tau)
        k4 = self.rhs(t + dt, y + dt * k3, u, tau)
        out = y + (dt / 6.0) * (k1 + 2.0 * (k2 + k3) + k4)
        out[:, :4] /= np.linalg.norm(out[:, :4], axis=1)[:, None]
        return out


def _states(ctx):
    """Rows of the recorded model state (gyrostat: q, w, h, wheel angles; others: q, w)."""
    s = ctx.s
    parts = [s.q_NB, s.omega]
    if ctx.sim.kind == 'gyrostat':
        parts += [s.h, s.wheel_angle]
    return np.hstack([np.asarray(x, dtype=float).reshape(len(s.t), -1) for x in parts])


def _balance(ctx, inputs, value, ydot, partial=None, extra=None):
    """
    Cumulative integral of an integrand along the recorded trajectory, with its stated error.

    ``value(t, Y, rows)``: the integrand at the states Y (rows) with the inputs of intervals
    ``rows`` held; ``ydot(t, Y, rows)``: the states' rates with those inputs, for the
    derivative ``f'`` (central differences along the trajectory, step ``1e-3 dt``).
    The sum is the corrected trapezoid ``dt/2 (f_a + f_b) + dt^2/12 (f'_a - f'_b)``
    (Euler-Maclaurin with one-sided derivatives, each interval's inputs held); the stated
    quadrature error is the sum of the correction's magnitudes: the plain trapezoid's error,
    which bounds that of the corrected sum (higher order) while the samples resolve the motion.
    ``partial(t, Y, rows)``: a part held only over the first ``frac`` of an interval (a command
    timing out inside a period), integrated with the integrand interpolated linearly
    (first-order bound ``frac dt |g_b - g_a|`` added); ``extra(i)``: a further (increment,
    error bound) for interval i. Returns (cumulative integral per sample, stated quadrature
    error, integral of |f|).
    """
    n = inputs.n
    t = ctx.s.t
    Y = ctx.states
    rows = np.arange(n - 1)
    dt = inputs.dt
    ta, tb, ya, yb = t[:-1], t[1:], Y[:-1], Y[1:]
    e = 1e-3 * dt

    def ev(fun, tt, yy):
        return np.asarray(fun(tt, yy, rows), dtype=float).reshape(n - 1, -1)

    def deriv(fun, tt, yy):
        d = ydot(tt, yy, rows)
        return (ev(fun, tt + e, yy + e[:, None] * d) - ev(fun, tt - e, yy - e[:, None] * d)) \
            / (2.0 * e)[:, None]
    fa, fb = ev(value, ta, ya), ev(value, tb, yb)
    corr = (dt * dt / 12.0)[:, None] * (deriv(value, ta, ya) - deriv(value, tb, yb))
    inc = 0.5 * dt[:, None] * (fa + fb) + corr
    err = np.linalg.norm(corr, axis=1)
    mag = float(np.sum(0.5 * dt * (np.linalg.norm(fa, axis=1) + np.linalg.norm(fb, axis=1))))
    if partial is not None and np.any(inputs.frac_body > 0.0):
        a = inputs.frac_body
        ga, gb = ev(partial, ta, ya), ev(partial, tb, yb)
        full = a >= 1.0
        pc = (dt * dt / 12.0)[:, None] * (deriv(partial, ta, ya) - deriv(partial, tb, yb))
        inc = inc + (a * dt)[:, None] * (ga + 0.5 * a[:, None] * (gb - ga)) \
            + np.where(full[:, None], pc, 0.0)
        err = err + np.where(full, np.linalg.norm(pc, axis=1),
                             a * dt * np.linalg.norm(gb - ga, axis=1))
        mag += float(np.sum(a * dt * np.linalg.norm(ga, axis=1)))
    if extra is not None:
        for i in range(n - 1):
            e_inc, e_err = extra(i)
            if e_err or np.any(e_inc):
                inc[i] += e_inc
                err[i] += e_err
    cum = np.vstack([np.zeros((1, inc.shape[1])), np.cumsum(inc, axis=0)])
    return cum, float(np.sum(err)), mag


def _integrator_part(ctx, inputs, which, scale):
    """Return the integrator's error (momentum: which 0, energy: 1) for the tolerance."""
    if not hasattr(ctx, '_integrator_error'):
        ctx._integrator_error = integrator_error(ctx, inputs)
    est = ctx._integrator_error
    if est == 'dop853':
        return 1e-11 * scale * (inputs.n - 1)
    if est is None:
        # state not recorded (fuel slug, dual spinner): the model's measured invariant drift
        return getattr(ctx, 'invariant_tol', 1e-9) * scale
    return est[which]


def _roundoff(scale, ctx, inputs):
    steps = max(1, (inputs.n - 1) * ctx.config.steps_per_publish)
    return ROUNDOFF_ULPS * EPS * math.sqrt(steps) * scale


def _interval_inputs(ctx, inputs, m=None):
    """Rows of (u, tau) over the intervals: at step m, or their means over the steps."""
    tau0 = np.array(ctx.config.body_torque, dtype=float)
    if m is None:
        tau = tau0 + inputs.frac_body[:, None] * inputs.cmd_body
        u = np.mean(inputs.u_steps, axis=1) if inputs.nw else np.zeros((inputs.n - 1, 0))
    else:
        active = (inputs.frac_body * inputs.k > m)[:, None]
        tau = tau0 + np.where(active, inputs.cmd_body, 0.0)
        u = inputs.u_steps[:, m, :]
    return u, tau


def integrator_error(ctx, inputs):
    """
    Estimate the integrator's defect in H_N (N m s) and T (J) over the run.

    Both balances hold for the exact flow from any state, so the run's defect is the sum of
    the integrator's local defects, interval by interval. RK4 (gyrostat, full state recorded):
    every interval is re-integrated from its recorded state with its inputs step by step, once
    at dt and once at dt/2; Richardson's 16/15 (y_dt - y_dt/2) estimates the local error at dt.
    Returns the largest running sum of the defects plus ``max|w| dt`` times the sum of their
    magnitudes (each estimate is good to a relative O(|w| dt)). DOP853 (engine tolerances
    rtol 1e-11, atol 1e-12): 'dop853'. Other models (their state is not recorded): None.
    """
    c = ctx.config
    if ctx.sim.kind != 'gyrostat':
        return None
    if c.method == 'dop853':
        return 'dop853'
    b = ctx.batch
    k, dt = inputs.k, inputs.step_dt
    ya = ctx.states[:-1].copy()
    yb = ya.copy()
    t0 = ctx.s.t[:-1]
    for m in range(k):
        u, tau = _interval_inputs(ctx, inputs, m)
        tm = t0 + m * dt
        ya = b.rk4_step(tm, ya, dt, u, tau)
        yb = b.rk4_step(tm, yb, 0.5 * dt, u, tau)
        yb = b.rk4_step(tm + 0.5 * dt, yb, 0.5 * dt, u, tau)
    d_h = 16.0 / 15.0 * (b.momentum_N(ya) - b.momentum_N(yb))
    d_t = 16.0 / 15.0 * (b.kinetic_energy(ya) - b.kinetic_energy(yb))
    rel = float(np.max(np.linalg.norm(ctx.s.omega, axis=1))) * dt
    worst_h = float(np.max(np.linalg.norm(np.cumsum(d_h, axis=0), axis=1)))
    worst_t = float(np.max(np.abs(np.cumsum(d_t))))
    return (worst_h + rel * float(np.sum(np.linalg.norm(d_h, axis=1))),
            worst_t + rel * float(np.sum(np.abs(d_t))))


def momentum_state_N(ctx):
    """H_N (N m s) at each sample: from the recorded state for a gyrostat, else as published."""
    if ctx.sim.kind != 'gyrostat':
        return np.array(ctx.s.H_N), False
    return ctx.batch.momentum_N(ctx.states), True


def momentum_balance(ctx, inputs):
    """Angular momentum balance and (gyrostat) published H_N = H from the recorded state."""
    from attitude_sim.recording.checker import at_most, Check
    s = ctx.s
    b = ctx.batch
    H, from_state = momentum_state_N(ctx)
    tau0 = np.array(ctx.config.body_torque, dtype=float)

    def value(t, y, rows):
        return _rotate(y[:, :4], b.gravity_gradient(t, y[:, :4]) + tau0)

    def partial(t, y, rows):
        return _rotate(y[:, :4], inputs.cmd_body[rows])

    def ydot(t, y, rows):
        d = np.zeros_like(y)
        d[:, :4] = _qdot(y[:, :4], y[:, 4:7])
        return d
    cum, quad, mag = _balance(ctx, inputs, value, ydot, partial)
    resid = H - H[0] - cum
    worst = float(np.max(np.linalg.norm(resid, axis=1)))
    stored = float(np.max(np.linalg.norm(s.omega @ b.Jr.T, axis=1)
                          + (np.sum(np.abs(s.h), axis=1) if s.h.size else 0.0))) \
        if from_state else float(np.max(np.linalg.norm(H, axis=1)))
    scale = stored + mag
    floor = _roundoff(scale, ctx, inputs)
    integ = _integrator_part(ctx, inputs, 0, scale)
    tol = QUADRATURE_SAFETY * (quad + integ) + floor
    what = 'int R(q)(M_gg + M_body) dt' if mag > 0.0 else '0 (only internal torques)'
    out = [Check('angular momentum balance: H_N(t) - H_N(0) - int M_N dt (N m s)',
                 '(6.7), (6.169)-(6.170)',
                 f'{what}; quadrature err {quad:.2e}, integrator err {integ:.2e}',
                 f'{worst:.3e}', worst, tol, bool(worst <= tol), 'law')]
    ctx.law_figures['momentum'] = {'residual': worst, 'quadrature_error': quad,
                                   'integrator_error': integ, 'tolerance': tol,
                                   'scale': scale}
    if from_state:
        pub = float(np.max(np.linalg.norm(np.array(s.H_N) - H, axis=1)))
        out.append(at_most("angular_momentum = R(q)(J'w + sum h g) of the state (N m s)",
                           '(6.169)', pub, 1e3 * EPS * max(stored, 1e-300), 'law'))
    return out


def work_energy(ctx, inputs):
    """Check work-energy with motor power (gyrostats: slug and rotor states are not recorded)."""
    from attitude_sim.recording.checker import Check, holds
    s = ctx.s
    if ctx.sim.kind != 'gyrostat':
        return [holds('work-energy', 'T = int P dt', 'gyrostat only',
                      f'not checked ({ctx.sim.kind}: its internal state is not recorded)',
                      True, 'law')]
    b = ctx.batch
    nw = inputs.nw
    T = b.kinetic_energy(ctx.states)
    uneven = {int(i) for i in np.nonzero(~inputs.uniform)[0]}
    # the applied torque of each interval (the published effort); an interval whose torque
    # changes between its steps gets its motor power step by step in extra() instead
    u = np.array(s.effort[1:], dtype=float).reshape(inputs.n - 1, nw)
    if uneven:
        u[sorted(uneven)] = 0.0
    tau0 = np.array(ctx.config.body_torque, dtype=float)
    u_mean, tau_mean = _interval_inputs(ctx, inputs)

    def value(t, y, rows):
        p = np.sum(y[:, 4:7] * (b.gravity_gradient(t, y[:, :4]) + tau0), axis=1)
        if nw:
            p = p + np.sum(u[rows] * b.speeds(y), axis=1)
        return p

    def partial(t, y, rows):
        return np.sum(y[:, 4:7] * inputs.cmd_body[rows], axis=1)

    def ydot(t, y, rows):
        return b.rhs(t, y, u_mean[rows], tau_mean[rows])
    sdt = inputs.step_dt

    def extra(i):
        # the torque changes between the interval's steps (a limit reached, a timeout): the
        # motor power u (h / Js - g.w) step by step, h exactly piecewise linear, w linear
        # over the interval (bound: dt |u| |g.(w_b - w_a)|)
        if i not in uneven:
            return 0.0, 0.0
        h = np.array(s.h[i], dtype=float)
        w_a, w_b = s.omega[i], s.omega[i + 1]
        inc = err = 0.0
        for m, um in enumerate(inputs.u_steps[i]):
            w_mid = w_a + (w_b - w_a) * (m + 0.5) / inputs.k
            inc += float(np.dot(um, (h + 0.5 * um * sdt) * b.inv_js - b.G @ w_mid)) * sdt
            err += float(np.sum(np.abs(um) * np.abs(b.G @ (w_b - w_a)))) * sdt
            h = h + um * sdt
        return np.array([inc]), err
    cum, quad, mag = _balance(ctx, inputs, value, ydot, partial, extra)
    resid = T - T[0] - cum[:, 0]
    worst = float(np.max(np.abs(resid)))
    scale = float(np.max(T)) + mag
    integ = _integrator_part(ctx, inputs, 1, scale)
    tol = QUADRATURE_SAFETY * (quad + integ) + _roundoff(scale, ctx, inputs)
    ctx.law_figures['energy'] = {'residual': worst, 'quadrature_error': quad,
                                 'integrator_error': integ, 'tolerance': tol, 'scale': scale}
    return [Check('work-energy: T(t) - T(0) - int (w.M + sum u Omega) dt (J)', '(6.25), (6.169)',
                  f'int P dt; quadrature err {quad:.2e}, integrator err {integ:.2e}',
                  f'{worst:.3e}', worst, tol, bool(worst <= tol), 'law')]


def applied_torque(ctx, inputs):
    """Check applied = last valid command through the limits; dh/dt = u; no limit exceeded."""
    from attitude_sim.recording.checker import at_most, holds
    s, c = ctx.s, ctx.config
    if not inputs.nw or len(s.t) < 2:
        return []
    eff = np.array(s.effort[1:])
    err = float(np.max(np.abs(eff - inputs.u_expected)))
    umax = max([w.max_torque for w in c.wheels] + [float(np.max(np.abs(inputs.u_held)))])
    # k == 1: the limit is re-evaluated on the recorded h, bit for bit; k > 1: on h rebuilt
    # from the last step (rounding of h - u dt)
    tol_u = 0.0 if inputs.k == 1 else 64 * EPS * max(umax, 1e-300) * (
        1.0 + float(np.max(np.abs(s.h))) / max(umax * c.dt, 1e-300))
    out = [at_most('applied u = last valid command through the limits (N m)', 'SPEC 1',
                   err, tol_u, 'law')]
    dh = np.diff(s.h, axis=0) - np.sum(inputs.u_steps, axis=1) * inputs.step_dt
    dh_err = float(np.max(np.abs(dh)))
    # RK4 on dh/dt = u: h + dt u per step, a few ulps of |h| each step
    tol_h = 4.0 * EPS * inputs.k * max(float(np.max(np.abs(s.h))) + umax * c.dt, 1e-300)
    out.append(at_most('wheel momentum dh = sum u dt over the steps (N m s)',
                       '(6.170): dh_i/dt = u_i', dh_err, tol_h, 'law'))
    over_u = over_h = 0.0
    for j, w in enumerate(c.wheels):
        if w.max_torque > 0.0:
            over_u = max(over_u, float(np.max(np.abs(eff[:, j]))) - w.max_torque)
        if w.max_momentum > 0.0:
            over_h = max(over_h, (float(np.max(np.abs(s.h[:, j]))) - w.max_momentum)
                         / w.max_momentum)
    # reaching the momentum limit "exactly" leaves the rounding of h + (room / dt) dt
    out.append(holds('no limit exceeded (largest u - max_torque, h / max_momentum - 1)', 'SPEC 1',
                     '<= 0, <= 1e-12', f'{over_u:.3g}, {over_h:.3g}',
                     over_u <= 0.0 and over_h <= 1e-12, 'law'))
    return out


def commanded(rec):
    """Tell whether the session received any valid wheel or body torque command."""
    return bool(rec.topic('wheel_torque_cmd') or rec.topic('body_torque_cmd'))


def first_reset(rec):
    """
    Return the simulated time (s) of the first ``~/reset`` of a session, or None.

    A reset republishes a sample at the stamp of the last one with the initial state: two
    ``attitude_inertial`` or ``body_rate`` messages of one stamp that differ (a lockstep
    heartbeat repeats one unchanged).
    """
    for topic in ('attitude_inertial', 'body_rate'):
        prev = None
        for _, m in rec.topic(topic):
            stamp = (m.header.stamp.sec, m.header.stamp.nanosec)
            v = (m.quaternion.x, m.quaternion.y, m.quaternion.z, m.quaternion.w) \
                if hasattr(m, 'quaternion') else (m.vector.x, m.vector.y, m.vector.z)
            if prev is not None and prev[0] == stamp and prev[1] != v:
                return stamp[0] + 1e-9 * stamp[1]
            prev = (stamp, v)
    return None


def truncate(ctx):
    """
    Limit ``ctx.s`` to the samples up to the session's first reset; return its time or None.

    The balances do not hold across a reset; a note is added to ``ctx.notes``.
    """
    t_reset = first_reset(ctx.rec)
    if t_reset is None:
        return None
    keep = ctx.s.t <= t_reset + 1e-9
    fields = {f.name: (getattr(ctx.s, f.name)[keep] if f.name != 'log_t'
                       else ctx.s.log_t) for f in dataclasses.fields(ctx.s)}
    ctx.s = type(ctx.s)(**fields)
    ctx.notes = getattr(ctx, 'notes', []) + [
        f'session reset (~/reset) at t = {t_reset:g} s: law and reference checks on '
        f'[{ctx.s.t[0]:g}, {t_reset:g}] s']
    return t_reset


def law_checks(ctx):
    """All law checks of a recording (family ``law``), up to its first reset."""
    full = ctx.s
    truncate(ctx)
    try:
        if len(ctx.s.t) < 2:
            return []
        inputs = Inputs(ctx)
        ctx.inputs = inputs
        ctx.law_figures = {}
        ctx.states = _states(ctx)
        ctx.batch = _Batch(ctx)
        return momentum_balance(ctx, inputs) + work_energy(ctx, inputs) + applied_torque(
            ctx, inputs)
    finally:
        ctx.law_series = ctx.s
        ctx.s = full
