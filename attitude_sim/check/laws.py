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

from attitude_sim import contract
from attitude_sim.check import sensor_checks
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
    ``body_torque_cmd``), N m; ``u_held``: the wheel command held at the interval's last step,
    N m; ``u_cmd_steps``: the command held at each step (n - 1, k, wheels); ``u_steps``: that
    command through the limits, replayed step by step (``wheels.max_torque``,
    ``wheels.max_momentum``, ``wheels.max_speed``; noise-free); ``u_expected``: what
    ``wheel_state.effort`` at ``t_i+1`` is from the replay (the mean over the steps where the
    engine publishes it, the last step otherwise); ``u_acting``: the best estimate of each
    step's applied torque (``u_steps`` shifted by the recorded effort minus ``u_expected``: exact
    without torque noise); ``uniform``: the wheel inputs are the same at every step of the
    interval (no command timeout, no latency switch and no limit acting inside it).

    ``command_latency`` L: a command received at t (its log time) acts from the first
    integrator step at ``t + L`` and its timeout counts from then (the engine's pending
    queue); with DOP853 it is taken at the first period start at or after ``t + L``.
    """

    def __init__(self, ctx):
        s, c = ctx.s, ctx.config
        n = len(s.t)
        self.n = n
        ni = max(n - 1, 0)
        self.k = 1 if c.method == 'dop853' else c.steps_per_publish
        self.step_dt = c.dt * c.steps_per_publish / self.k
        self.dt = np.diff(s.t)
        self.latency_steps = int(round(c.command_latency / c.dt))
        self._receipt, self._due = [], []     # integrator steps of every valid command
        body = self._steps_schedule(ctx.rec.topic('body_torque_cmd'), s.t, 3,
                                    lambda m: (m.vector.x, m.vector.y, m.vector.z), c)
        self.cmd_body, self.frac_body = self._prefix_form(body)
        self.tau_B = np.mean(body, axis=1) + np.array(c.body_torque)
        nw = ctx.sim.n_wheels if ctx.sim.kind == 'gyrostat' else 0
        self.nw = nw
        k = self.k
        if nw:
            ucmd = self._steps_schedule(ctx.rec.topic('wheel_torque_cmd'), s.t, nw,
                                        lambda m: tuple(m.data), c)
        else:
            ucmd = np.zeros((ni, k, 0))
        self.u_cmd_steps = ucmd
        self.u_held = ucmd[:, -1, :] if ni else np.zeros((0, nw))
        self.sigma = np.array([w.torque_noise for w in c.wheels[:nw]], dtype=float)
        # the engine publishes the period mean with torque noise or a command pending at the
        # period start, the last step's torque otherwise
        self.published_mean = np.full(ni, bool(np.any(self.sigma > 0.0)))
        if self.latency_steps and ni:
            due = np.array(sorted(self._due), dtype=np.int64)
            got = np.array(sorted(self._receipt), dtype=np.int64)
            n0 = np.round(s.t[:-1] / c.dt).astype(np.int64)
            # pending at n0: received at or before n0 and due at or after n0
            pend = (np.searchsorted(got, n0, side='right')
                    - np.searchsorted(due, n0, side='left')) > 0
            self.published_mean |= pend
        if nw and ni:
            self.friction, self.friction_bound = sensor_checks.friction_integral(ctx)
        else:
            self.friction = self.friction_bound = np.zeros((ni, nw))
        # the engine's limits replayed step by step on h and Omega
        self.u_steps = np.zeros((ni, k, nw))
        self.momentum_limited = np.zeros((ni, nw), bool)
        self.limited_late = np.zeros((ni, nw), bool)
        rows = np.nonzero(np.any(ucmd != 0.0, axis=(1, 2)))[0] if nw and ni else []
        sdt = self.step_dt
        for i in rows:
            w_a, w_b = np.asarray(s.omega[i]), np.asarray(s.omega[i + 1])
            for j, w in enumerate(c.wheels):
                h = h0 = float(s.h[i, j])
                om0 = float(s.wheel_speed[i, j])
                g = np.array(w.axis)
                dgw = float(g @ (w_b - w_a))
                fr = self.friction[i, j] / k       # the friction's integral, spread evenly
                for m in range(k):
                    om = om0 + (h - h0) / w.spin_inertia - dgw * m / k
                    u, sat = torques.limit_wheel_torque(ucmd[i, m, j], h, w.max_torque,
                                                        w.max_momentum, sdt)
                    if w.max_speed > 0.0:
                        u, s2 = torques.limit_wheel_speed(u, om, w.max_speed, w.spin_inertia,
                                                          sdt)
                        sat = sat or s2
                    self.u_steps[i, m, j] = u
                    self.momentum_limited[i, j] |= sat
                    self.limited_late[i, j] |= sat and m > 0
                    h += u * sdt - fr
        if ni:
            mean = np.sum(self.u_steps, axis=1) / k
            self.u_expected = np.where(self.published_mean[:, None], mean, self.u_steps[:, -1, :])
        else:
            self.u_expected = np.zeros((0, nw))
        eff = np.asarray(s.effort[1:], dtype=float).reshape(ni, nw)
        self.u_acting = self.u_steps + np.where(self.published_mean[:, None],
                                                eff - self.u_expected, 0.0)[:, None, :]
        self.uniform = np.all(self.u_acting == self.u_acting[:, :1, :], axis=(1, 2)) if nw \
            else np.ones(ni, bool)

    def _steps_schedule(self, msgs, t, width, get, c):
        """
        Return the command held at each integrator step of each interval, (n - 1, k, width).

        A command received at step r acts from step ``r + L`` (L = command_latency / dt;
        DOP853: from the first period start at or after it), the last received one winning;
        it is held while ``t_step - t_act < command_timeout`` (1e-9 s slack, as the engine).
        """
        n = len(t)
        k = self.k
        out = np.zeros((max(n - 1, 0), k, width))
        cmds = []
        for ns, m in msgs:
            v = np.array(get(m), dtype=float)
            if v.shape == (width,):
                cmds.append((int(round(ns * 1e-9 / c.dt)), v))
        lat = self.latency_steps
        self._receipt += [r for r, _ in cmds]
        self._due += [r + lat for r, _ in cmds]
        if not cmds:
            return out
        steps_per_period = c.steps_per_publish
        step = c.dt * steps_per_period / k
        timeout = c.command_timeout
        j, cur, t_act = -1, None, None
        for i in range(n - 1):
            n0 = int(round(t[i] / c.dt))
            for m in range(k):
                now = n0 + m * (steps_per_period // k)
                while j + 1 < len(cmds) and cmds[j + 1][0] + lat <= now:
                    j += 1
                    cur = cmds[j][1]
                    t_act = now * c.dt if lat else cmds[j][0] * c.dt
                if cur is None:
                    continue
                if timeout > 0.0 and t[i] + m * step - t_act >= timeout - 1e-9:
                    continue
                out[i, m] = cur
        return out

    def _prefix_form(self, steps):
        """
        Return (held command, fraction of the steps) with the command held over a prefix.

        An interval whose command changes between two non-zero values inside it (a latency
        not a multiple of the publish period) is given its mean over the whole interval.
        """
        ni, k = steps.shape[:2]
        cmd = steps[:, 0, :].copy() if ni else np.zeros((0, steps.shape[2]))
        frac = np.zeros(ni)
        for i in range(ni):
            on = np.any(steps[i] != 0.0, axis=1)
            cnt = int(np.sum(on))
            if cnt and np.all(on[:cnt]) and np.all(steps[i, :cnt] == steps[i, 0]):
                frac[i] = cnt / k
                cmd[i] = steps[i, 0]
            elif cnt:
                frac[i] = 1.0
                cmd[i] = np.mean(steps[i], axis=0)
        return cmd, frac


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
            # friction f = b Omega + c tanh(Omega / Omega_s) (sensors.friction_torque)
            self.f_c = np.array([w.coulomb_friction for w in m.wheels])
            self.f_b = np.array([w.viscous_friction for w in m.wheels])
            self.f_s = np.array([w.coulomb_speed for w in m.wheels])
            self.has_friction = bool(np.any(self.f_c > 0.0) or np.any(self.f_b > 0.0))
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

    def friction(self, y):
        """Rows of the wheel friction torques f (N m; dh/dt = u - f), zeros without friction."""
        om = self.speeds(y)
        if not self.gyrostat or not self.has_friction:
            return np.zeros_like(om)
        safe = np.where(self.f_s > 0.0, self.f_s, 1.0)
        sign = np.where(self.f_s > 0.0, np.tanh(om / safe), np.sign(om))
        return self.f_b * om + self.f_c * sign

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
        if self.nw and self.has_friction:
            u = u - self.friction(y)      # the net torque acts on wheel and body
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
        u = np.mean(inputs.u_acting, axis=1) if inputs.nw else np.zeros((inputs.n - 1, 0))
    else:
        active = (inputs.frac_body * inputs.k > m)[:, None]
        tau = tau0 + np.where(active, inputs.cmd_body, 0.0)
        u = inputs.u_acting[:, m, :]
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
    from attitude_sim.check.checker import at_most, Check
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
    from attitude_sim.check.checker import Check, holds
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
            # motor power u Omega less the friction's dissipation f Omega (net torque u - f)
            p = p + np.sum((u[rows] - b.friction(y)) * b.speeds(y), axis=1)
        return p

    def partial(t, y, rows):
        return np.sum(y[:, 4:7] * inputs.cmd_body[rows], axis=1)

    def ydot(t, y, rows):
        return b.rhs(t, y, u_mean[rows], tau_mean[rows])
    sdt = inputs.step_dt

    fric = inputs.friction / inputs.k          # the friction's integral per step, spread evenly
    f_rec = sensor_checks.friction_torques(ctx) if nw else np.zeros((inputs.n, 0))
    df = np.abs(np.diff(f_rec, axis=0))

    def extra(i):
        # the torque changes between the interval's steps (a limit reached, a timeout, a
        # latency switch): the motor power u (h / Js - g.w) step by step, h piecewise linear
        # with the friction's integral spread evenly over the steps (bound: its deviation from
        # even, P |f_b - f_a| / 4, times |u| / Js), w linear over the interval (bound:
        # dt |u| |g.(w_b - w_a)|)
        if i not in uneven:
            return 0.0, 0.0
        h = np.array(s.h[i], dtype=float)
        w_a, w_b = s.omega[i], s.omega[i + 1]
        inc = err = 0.0
        for m, um in enumerate(inputs.u_acting[i]):
            w_mid = w_a + (w_b - w_a) * (m + 0.5) / inputs.k
            h_mid = h + 0.5 * (um * sdt - fric[i])
            inc += float(np.dot(um, h_mid * b.inv_js - b.G @ w_mid)) * sdt
            err += float(np.sum(np.abs(um) * (np.abs(b.G @ (w_b - w_a))
                                              + inputs.dt[i] * df[i] * b.inv_js / 4.0))) * sdt
            h = h + um * sdt - fric[i]
        return np.array([inc]), err
    cum, quad, mag = _balance(ctx, inputs, value, ydot, partial, extra)
    resid = T - T[0] - cum[:, 0]
    worst = float(np.max(np.abs(resid)))
    scale = float(np.max(T)) + mag
    integ = _integrator_part(ctx, inputs, 1, scale)
    noise = _noise_power_bound(ctx, inputs)
    tol = QUADRATURE_SAFETY * (quad + integ) + noise + _roundoff(scale, ctx, inputs)
    ctx.law_figures['energy'] = {'residual': worst, 'quadrature_error': quad,
                                 'integrator_error': integ, 'noise_bound': noise,
                                 'tolerance': tol, 'scale': scale}
    what = 'int P dt, P = w.M + sum (u - f) Omega' if b.has_friction and nw else 'int P dt'
    more = f', torque-noise bound {noise:.2e}' if noise else ''
    return [Check('work-energy: T(t) - T(0) - int (w.M + sum (u - f) Omega) dt (J)',
                  '(6.25), (6.169)',
                  f'{what}; quadrature err {quad:.2e}, integrator err {integ:.2e}{more}',
                  f'{worst:.3e}', worst, tol, bool(worst <= tol), 'law')]


def _z_step(inputs):
    """Return the normal quantile that no step's torque noise exceeds (false alarm ALPHA)."""
    from scipy import stats
    steps = max(1, (inputs.n - 1) * inputs.k * max(int(np.sum(inputs.sigma > 0.0)), 1))
    return float(stats.norm.isf(sensor_checks.ALPHA / (2.0 * steps)))


def _noise_power_bound(ctx, inputs):
    """
    Bound (J) on the motor work the period-mean torque misses with torque noise, k > 1 steps.

    The steps' torques u_m differ from their published mean by at most 2 Z sigma (Z:
    :func:`_z_step`) and sum to it, so per interval the missed work is
    ``sum_m (u_m - mean)(Omega_m - mean Omega) dt <= 2 Z sigma P (|dOmega| + 2 Z sigma P / Js')``
    (``Js' = Js / (1 + Js g.J'^-1 g)``: the noise's own effect on Omega), summed over the run.
    Zero with one step per period (the published torque is the step's).
    """
    if not inputs.nw or inputs.k == 1 or not np.any(inputs.sigma > 0.0):
        return 0.0
    b = ctx.batch
    z = _z_step(inputs)
    js_eff = np.array([1.0 / (b.inv_js[j] + float(b.G[j] @ b.Jr_inv @ b.G[j]))
                       for j in range(inputs.nw)])
    d_om = np.abs(np.diff(np.asarray(ctx.s.wheel_speed, dtype=float), axis=0))
    a = 2.0 * z * inputs.sigma
    P = inputs.dt[:, None]
    return float(np.sum(a * P * (d_om + a * P / js_eff)))


def applied_torque(ctx, inputs):
    """
    Check applied = last valid command through the limits; dh/dt = u - f; no limit exceeded.

    Without torque noise the replay is exact (round-off). With ``wheels.torque_noise`` sigma
    the published torque is the mean of ``limit(command + sigma N_m)`` over the period's k
    draws: where no limit can act (the replayed command +- Z sigma passes every limit, Z of
    :func:`_z_step`) the residual is exactly ``sigma mean(N)``, so ``z = (effort - expected)
    sqrt(k) / sigma`` is standard normal and independent between periods and wheels: the row
    asks ``max |z| <= isf(ALPHA / 2N)`` over the N (period, wheel) pairs and a second row asks
    ``sum z^2`` inside the chi-square(N) bounds at ALPHA (false alarm ALPHA each). Where a limit
    can act the limits are 1-Lipschitz clamps, so ``|effort - expected| <= Z sigma``.
    """
    from attitude_sim.check.checker import Check, holds
    from scipy import stats
    s, c = ctx.s, ctx.config
    if not inputs.nw or len(s.t) < 2:
        return []
    nw = inputs.nw
    eff = np.array(s.effort[1:])
    resid = eff - inputs.u_expected
    umax = max([w.max_torque for w in c.wheels] + [float(np.max(np.abs(inputs.u_held)))])
    # k == 1: the limit is re-evaluated on the recorded h, bit for bit; k > 1: on h rebuilt
    # from the last step (rounding of h - u dt); a period mean: rounding of the sum of k
    tol_u = 0.0 if inputs.k == 1 else 64 * EPS * max(umax, 1e-300) * (
        1.0 + float(np.max(np.abs(s.h))) / max(umax * c.dt, 1e-300))
    # a momentum or speed limit acting after the first step of a period is replayed on h
    # rebuilt with the friction's integral spread evenly over the steps: its deviation from
    # even, P |f_b - f_a| / 4, over the step dt (and the speed limit's Js / dt scale)
    df = np.abs(np.diff(sensor_checks.friction_torques(ctx), axis=0)) if nw else 0.0
    tol_late = np.where(inputs.limited_late, df * inputs.k / 4.0, 0.0)
    noisy = inputs.sigma > 0.0
    out = []
    exact = ~noisy
    if np.any(exact):
        err = np.abs(resid[:, exact]) - tol_late[:, exact]
        worst = float(np.max(np.abs(resid[:, exact])))
        ok = bool(np.all(err <= tol_u))
        out.append(Check('applied u = last valid command through the limits (N m)', 'SPEC 1',
                         '0', f'{worst:.3e}', worst, tol_u, ok, 'law'))
    if np.any(noisy):
        sig = inputs.sigma[noisy]
        r = resid[:, noisy]
        z_step = _z_step(inputs)
        lim = _near_limit(ctx, inputs, z_step)[:, noisy]
        k_eff = np.where(inputs.published_mean, inputs.k, 1)[:, None]
        z = r * np.sqrt(k_eff) / sig
        zf = z[~lim]
        nfree = int(zf.size)
        z_run = float(stats.norm.isf(sensor_checks.ALPHA / (2.0 * max(nfree, 1))))
        worst_z = float(np.max(np.abs(zf))) if nfree else 0.0
        # near a limit: |residual| <= Z sigma, reported on the same |z| scale
        near = (np.abs(r) - tol_late[:, noisy]) / (z_step * sig) if np.any(lim) else 0.0
        worst_near = float(np.max(np.where(lim, near, 0.0))) * z_run if np.any(lim) else 0.0
        score = max(worst_z, worst_near)
        out.append(Check('applied u = last valid command through the limits (|z|, torque '
                         'noise)', 'SPEC 1, SPEC 7',
                         f'N(0, 1): max |z| over {nfree} periods x wheels <= isf(ALPHA/2N); '
                         f'{int(np.sum(lim))} near a limit: |du| <= {z_step:.2f} sigma',
                         f'{score:.3f} (max |du| {float(np.max(np.abs(r))):.2e} N m)', score,
                         z_run, bool(score <= z_run), 'law'))
        if nfree >= 2:
            lo, hi = stats.chi2.ppf(sensor_checks.ALPHA / 2, nfree), stats.chi2.ppf(
                1 - sensor_checks.ALPHA / 2, nfree)
            chi = float(np.sum(zf * zf))
            ratio = chi / nfree
            out.append(Check('applied u - command: torque noise sum z^2 / N (chi-square)',
                             'SPEC 7 (wheels.torque_noise)',
                             f'[{lo / nfree:.4f}, {hi / nfree:.4f}] ({nfree} dof, '
                             f'{1 - sensor_checks.ALPHA:.4f})', f'{ratio:.4f}',
                             abs(ratio - 1.0), max(hi / nfree - 1.0, 1.0 - lo / nfree),
                             bool(lo <= chi <= hi), 'law'))
    sum_u = np.where(inputs.published_mean[:, None], eff * inputs.k,
                     np.sum(inputs.u_steps, axis=1)) * inputs.step_dt
    dh = np.diff(s.h, axis=0) - (sum_u - inputs.friction)
    # RK4 on dh/dt = u - f: h + dt (u - f) per step, a few ulps of |h| each step; the
    # trapezoid's bound on the friction's integral (sensor_checks.friction_integral)
    tol_h = 4.0 * EPS * inputs.k * max(float(np.max(np.abs(s.h))) + umax * c.dt, 1e-300) \
        + inputs.friction_bound
    ratio = np.abs(dh) / tol_h
    at = np.unravel_index(int(np.argmax(ratio)), ratio.shape)
    fr = ' - int f dt (trapezoid, with its bound)' if np.any(inputs.friction) else ''
    out.append(Check('wheel momentum dh = sum u dt over the steps (N m s)',
                     '(6.170): dh_i/dt = u_i' + (' - f_i' if fr else ''), f'sum u dt{fr}',
                     f'{float(np.max(np.abs(dh))):.3e}', float(np.abs(dh[at])),
                     float(tol_h[at]), bool(np.all(ratio <= 1.0)), 'law'))
    over_u = over_h = over_w = 0.0
    for j, w in enumerate(c.wheels):
        if w.max_torque > 0.0:
            over_u = max(over_u, float(np.max(np.abs(eff[:, j]))) - w.max_torque)
        if w.max_momentum > 0.0:
            over_h = max(over_h, (float(np.max(np.abs(s.h[:, j]))) - w.max_momentum)
                         / w.max_momentum)
        if w.max_speed > 0.0:
            over_w = max(over_w, (float(np.max(np.abs(s.wheel_speed[:, j]))) - w.max_speed)
                         / w.max_speed)
    # reaching the momentum limit "exactly" leaves the rounding of h + (room / dt) dt; the
    # speed limit neglects the body's reaction on Omega (torques.limit_wheel_speed): 1e-3
    out.append(holds('no limit exceeded (largest u - max_torque, h / max_momentum - 1, '
                     'Omega / max_speed - 1)', 'SPEC 1', '<= 0, <= 1e-12, <= 1e-3',
                     f'{over_u:.3g}, {over_h:.3g}, {over_w:.3g}',
                     over_u <= 0.0 and over_h <= 1e-12 and over_w <= 1e-3, 'law'))
    return out


def _near_limit(ctx, inputs, z):
    """
    Tell per (period, wheel) whether a limit may act on the command +- z sigma in the period.

    Conservative: the torque limit at ``|u| + z sigma``; the momentum (speed) limit within
    ``(|u| + z sigma) P`` (over ``Js``) of the larger of the period's end values.
    """
    s, c = ctx.s, ctx.config
    u = np.max(np.abs(inputs.u_cmd_steps), axis=1) + z * inputs.sigma
    P = inputs.dt[:, None]
    h = np.maximum(np.abs(s.h[1:]), np.abs(s.h[:-1]))
    om = np.maximum(np.abs(s.wheel_speed[1:]), np.abs(s.wheel_speed[:-1]))
    near = np.zeros(u.shape, bool)
    for j, w in enumerate(c.wheels):
        if w.max_torque > 0.0:
            near[:, j] |= u[:, j] >= w.max_torque
        if w.max_momentum > 0.0:
            near[:, j] |= h[:, j] + u[:, j] * P[:, 0] >= w.max_momentum
        if w.max_speed > 0.0:
            near[:, j] |= om[:, j] + 2.0 * u[:, j] * P[:, 0] / w.spin_inertia >= w.max_speed
    return near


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
                return contract.stamp_s(*stamp)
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
