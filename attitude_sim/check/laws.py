# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The balance laws that hold for every session, commanded or not (checker family ``law``).

From the recorded samples, the recorded commands and the recorded parameters only:

- angular momentum balance ``H_N(t) - H_N(0) = int R(q_NB) (M_gg + M_body) dt`` (Wie (6.7); the
  wheel torques are internal, (6.169)-(6.170)), with ``H_N = R(q_NB) (J' w + sum h_i g_i)``
  recomputed from the recorded state;
- work-energy ``T(t) - T(0) = int (w . (M_gg + M_body) + sum (u_i - f_i) Omega_i) dt`` with
  ``T = 1/2 w.J'w + sum h_i^2 / (2 Js_i)`` (body and wheels), ``u_i Omega_i`` the motor power
  and ``f_i Omega_i`` the wheel friction's dissipation (friction is internal: the momentum
  balance has no term for it);
- applied torque = the last valid command received (acting from receipt + command_latency),
  through the limits of docs/conventions.md#limits and ``wheels.max_speed``; with torque noise a
  statistical check (:func:`applied_torque`); ``dh_i/dt = u_i - f_i``; no limit exceeded.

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

The laws themselves (H, T, the wheel speeds and friction, M_gg, the quaternion kinematics and
the gyrostat's right-hand side for the derivatives and the re-integration) are not written here:
:class:`RowLaws` calls their one definition, :mod:`attitude_sim.dynamics.equations`, on the
recorded samples, and the re-integration is :func:`attitude_sim.dynamics.batch.rk4_step`.
"""

import collections
import dataclasses
import math

from attitude_sim import contract
from attitude_sim.check import environment_checks, magnetic_checks, sensor_checks
from attitude_sim.check.verdict import at_most, Check, holds, not_judged
from attitude_sim.dynamics import batch, equations, torques
from attitude_sim.dynamics.state import OMEGA_BN_B as W, Q_NB as Q, StateLayout
from attitude_sim.engine import commands
from attitude_sim.kinematics import quaternion as quat
import numpy as np

EPS = np.finfo(float).eps
ROUNDOFF_ULPS = 100.0
"""Round-off floor: ulps of the momentum / energy scale per integrator step (random walk)."""
QUADRATURE_SAFETY = 2.0
"""Tolerance / stated quadrature error (second differences estimate f'' to a factor 2)."""
LIMITS = 'docs/conventions.md#limits'
"""The wheel limits' contract, cited in the equation column of the applied-torque rows."""


class Inputs:
    """
    The inputs held over each publish interval ``[t_i, t_i+1]`` (arrays of length n - 1).

    ``tau_B``: mean external torque over the interval's integrator steps (parameter + held
    ``body_torque_cmd``, the magnetorquers' torque), N m; ``body_steps``: the commanded part at
    each step (held ``body_torque_cmd`` plus the rods' torque, (n - 1, k, 3)); ``rod_dipoles``:
    the rods' dipoles at each step (:func:`.magnetic_checks.rod_steps`); ``u_held``: the wheel
    command held at the interval's last step,
    N m; ``u_cmd_steps``: the command held at each step (n - 1, k, wheels); ``u_steps``: that
    command through the limits, replayed step by step (``wheels.max_torque``,
    ``wheels.max_momentum``, ``wheels.max_speed``; noise-free); ``u_expected``: what
    ``wheel_state.effort`` at ``t_i+1`` is from the replay (the mean over the steps where the
    engine publishes it, the last step otherwise); ``u_acting``: the best estimate of each
    step's applied torque (``u_steps`` shifted by the recorded effort minus ``u_expected``: exact
    without torque noise); ``uniform``: the wheel inputs are the same at every step of the
    interval (no command timeout, no latency switch and no limit acting inside it).

    ``command_latency`` L: a command received at t (its log time) acts from the first
    integrator step at ``t + L`` and its timeout counts from then; with DOP853 it is taken at
    the first period start at or after ``t + L``: the engine's
    :class:`attitude_sim.engine.commands.Schedule`, asked here with the recorded times.
    """

    def __init__(self, ctx):
        s, c = ctx.s, ctx.config
        n = len(s.t)
        self.n = n
        ni = max(n - 1, 0)
        self.k = 1 if c.method == 'dop853' else c.steps_per_publish
        self.step_dt = c.dt * c.steps_per_publish / self.k
        self.dt = np.diff(s.t)
        self.schedule = commands.Schedule.of(c)
        self.latency_steps = self.schedule.latency_steps
        self._receipt, self._due = [], []     # integrator steps of every valid command
        body = self._steps_schedule(ctx.rec.topic('body_torque_cmd'), s.t, 3,
                                    lambda m: (m.vector.x, m.vector.y, m.vector.z), c)
        # the magnetorquers' torque, step by step in the field of each period's start: an
        # external torque held in body axes like the body command, so it joins body_steps
        self.rod_dipoles, rod_torque = magnetic_checks.rod_steps(ctx, self)
        body = body + rod_torque
        self.body_steps = body
        self.cmd_body, self.frac_body, self.mixed_body = self._prefix_form(body)
        # the disturbance torques, recomputed at each period's start and held over it
        self.tau_env = environment_checks.disturbance_rows(ctx)[:-1]
        self.tau_B = np.mean(body, axis=1) + np.array(c.body_torque) + self.tau_env
        nw = ctx.plant.n_wheels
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
        # a torque that changes inside a period (any wheel's, or the body's: the wheels
        # couple through w) puts a kink into every wheel's speed there
        inside = (self.frac_body > 0.0) & (self.frac_body < 1.0)
        self.kinked = ~self.uniform | self.mixed_body | inside
        if nw and ni and self.kinked.any():
            _, self.friction_bound = sensor_checks.friction_integral(
                ctx, np.repeat(self.kinked[:, None], nw, axis=1))

    def _steps_schedule(self, msgs, t, width, get, c):
        """
        Return the command held at each integrator step of each interval, (n - 1, k, width).

        The engine's rules (:attr:`schedule`): a command received at step r (its log time) is
        due at ``schedule.due(r)`` and taken up at the first step at or after it (DOP853: the
        first period start), the last one due winning; it is held while
        ``schedule.in_force`` at the step's time ``t_i + m dt``, counted from
        ``schedule.since``.
        """
        n = len(t)
        k = self.k
        out = np.zeros((max(n - 1, 0), k, width))
        sched = self.schedule
        cmds = []
        for ns, m in msgs:
            v = np.array(get(m), dtype=float)
            if v.shape == (width,):
                cmds.append((sched.step_of(ns * 1e-9), v))
        self._receipt += [r for r, _ in cmds]
        self._due += [sched.due(r) for r, _ in cmds]
        if not cmds:
            return out
        pending = collections.deque((sched.due(r), r, v) for r, v in cmds)
        steps_per_period = c.steps_per_publish
        step = c.dt * steps_per_period / k
        cur, t_act = None, None
        for i in range(n - 1):
            n0 = sched.step_of(t[i])
            for m in range(k):
                now = n0 + m * (steps_per_period // k)
                for _, r, v in commands.take_due(pending, now):
                    cur, t_act = v, sched.since(r, now)
                if cur is None:
                    continue
                if sched.in_force(t[i] + m * step, t_act):
                    out[i, m] = cur
        return out

    def _prefix_form(self, steps):
        """
        Return (held command, fraction of the steps, mixed) per interval.

        The command is held over a prefix of the interval's steps (a timeout inside it), or
        the interval is ``mixed``: it changes between values inside it (a command_latency not
        a multiple of the publish period), integrated step by step from ``body_steps``.
        """
        ni, k = steps.shape[:2]
        cmd = np.zeros((ni, steps.shape[2]))
        frac = np.zeros(ni)
        mixed = np.zeros(ni, bool)
        for i in np.nonzero(np.any(steps != 0.0, axis=(1, 2)))[0]:
            on = np.any(steps[i] != 0.0, axis=1)
            cnt = int(np.sum(on))
            if np.all(on[:cnt]) and np.all(steps[i, :cnt] == steps[i, 0]):
                frac[i] = cnt / k
                cmd[i] = steps[i, 0]
            else:
                mixed[i] = True
        return cmd, frac, mixed


def _columns(rows):
    """Return the columns of rows (N, k): k 1-D arrays (views), one entry per sample."""
    return tuple(np.asarray(rows, dtype=float).T)


def _stack(columns, n):
    """Rows (n, k) from k columns (1-D arrays of n entries, or scalars broadcast to n)."""
    out = np.empty((n, len(columns)))
    for j, c in enumerate(columns):
        out[:, j] = c
    return out


def qdot(q, w):
    """Rows of ``dq_NB/dt`` (N, 4) from rows of q_NB (N, 4) and omega_BN_B (N, 3), 1/s."""
    return _stack(quat.derivative(_columns(q), _columns(w)), len(q))


def rotate(q, v):
    """Rows of ``R(q_XY) v_Y`` (N, 3) from rows of q (N, 4) and v (N, 3)."""
    return _stack(quat.rotate(_columns(q), _columns(v)), len(q))


class RowLaws:
    """
    The laws of :mod:`attitude_sim.dynamics.equations`, called on the recorded samples.

    Not a copy: every method calls the one definition (:func:`equations.gyrostat`,
    :func:`equations.gyrostat_momentum_B`, :func:`equations.gyrostat_kinetic_energy`,
    :func:`equations.wheel_speed`, :func:`equations.nadir_B`,
    :func:`equations.friction_torques`, :func:`attitude_sim.dynamics.torques.gravity_gradient`)
    with numpy columns, one 1-D array per state component and one entry per sample; that
    arithmetic is elementwise, so each row is what the float path (``Gyrostat.rhs``) gives for
    that sample (numpy's tanh, in the friction, may differ from libm's by a few ulps). States
    and results are rows ``(N, n_state)`` in the order of :class:`StateLayout`.
    ``parameters``: the model's :class:`equations.GyrostatParameters`, or None for a model
    whose internal state is not recorded (fuel slug, dual spinner: the kinematics only, no
    gravity gradient).
    """

    def __init__(self, parameters=None):
        p = self.p = parameters
        self.nw = p.n_wheels if p is not None else 0
        self.gg = p is not None and p.gravity_gradient
        self.has_friction = p is not None and p.has_friction
        self.layout = StateLayout(n_wheels=self.nw)
        self.H_W = self.layout.h_W
        if p is not None:
            # parameters as arrays, for the tolerances' scales and bounds (not the laws)
            self.Jr = np.array(p.J_rate)
            self.Jr_inv = np.array(p.J_rate_inv)
            self.G = np.array(p.axes, dtype=float).reshape(self.nw, 3)
            self.inv_js = np.array(p.inv_js, dtype=float)

    def gravity_gradient(self, t, q):
        """Rows of M_gg (6.146), body axes, N m, at times t (N,) and rows q (zeros when off)."""
        if not self.gg:
            return np.zeros((len(q), 3))
        p = self.p
        a3_B = equations.nadir_B(p.orbit, t, _columns(q))
        return _stack(torques.gravity_gradient(p.orbit.rate, a3_B, p.J_B), len(q))

    def wheel_speeds(self, h, w):
        """Rows of the wheel speeds relative to the body (N, nw), rad/s, from rows h and w."""
        wc, hc = _columns(w), _columns(h)
        return _stack([equations.wheel_speed(self.p, i, hc[i], wc) for i in range(self.nw)],
                      len(w))

    def speeds(self, y):
        """Rows of the wheel speeds Omega = h / Js - g.w of states y, rad/s."""
        return self.wheel_speeds(y[:, self.H_W], y[:, W])

    def friction(self, y):
        """Rows of the wheel friction torques f (N m; dh/dt = u - f), zeros without friction."""
        if not self.has_friction:
            return np.zeros((len(y), self.nw))
        return _stack(equations.friction_torques(self.p, _columns(self.speeds(y))), len(y))

    def kinetic_energy(self, y):
        """T = 1/2 w.J'w + sum h^2 / 2Js of states y (N,), J."""
        c = _columns(y)
        return equations.gyrostat_kinetic_energy(self.p, c[W], c[self.H_W])

    def momentum_N(self, y):
        """Rows of H_N = R(q_NB) (J'w + sum h g) of states y, N m s."""
        c = _columns(y)
        H_B = equations.gyrostat_momentum_B(self.p, c[W], c[self.H_W])
        return _stack(quat.rotate(c[Q], H_B), len(y))

    def derivative_columns(self, t, c, u, tau):
        """Columns of the state derivative (:func:`equations.gyrostat`) of state columns c."""
        dq, dw, dh, dphi = equations.gyrostat(self.p, t, c[Q], c[W], list(c[self.H_W]),
                                              list(u), tuple(tau))
        return [*dq, *dw, *dh, *dphi]

    def rhs(self, t, y, u, tau):
        """Rows of the state derivative with wheel torques u (N, nw), body torques tau (N, 3)."""
        cols = self.derivative_columns(t, _columns(y), _columns(u), _columns(tau))
        return _stack(cols, len(y))

    def held(self, u, tau):
        """Return the model with inputs u, tau (rows) held, on component-major states."""
        return _Held(self, _columns(u), _columns(tau))


class _Held:
    """``rhs(t, Y)`` on component-major states ``(n_state, N)``, for :func:`batch.rk4_step`."""

    def __init__(self, laws, u, tau):
        self.laws, self.u, self.tau = laws, u, tau
        self.layout = laws.layout

    def rhs(self, t, y):
        """Return the derivative of the states y, component-major (n_state, N)."""
        cols = self.laws.derivative_columns(t, tuple(y), self.u, self.tau)
        out = np.empty_like(y)
        for j, c in enumerate(cols):
            out[j] = c
        return out


def _states(ctx):
    """Rows of the recorded model state (whole: q, w, h, wheel angles; else q, w only)."""
    s = ctx.s
    parts = [s.q_NB, s.omega]
    if ctx.plant.state_recorded:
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
    mixed = inputs.mixed_body
    if partial is not None and np.any(mixed):
        # the command changes between two values inside the interval (command_latency not a
        # multiple of the period): step by step, the integrand linear in t over the interval,
        # int = dt (g_a(c0 - c1) + g_b(c1)) with c0 = mean tau_m, c1 = mean tau_m (m + 1/2) / k
        # (g is linear in the command); first-order bound dt mean |g_b(tau_m) - g_a(tau_m)|
        r = np.nonzero(mixed)[0]
        k = inputs.k
        steps = inputs.body_steps[r]
        mid = (np.arange(k) + 0.5) / k
        c0 = np.mean(steps, axis=1)
        c1 = np.mean(steps * mid[None, :, None], axis=1)

        def pv(tt, yy, cmd):
            return np.asarray(partial(tt, yy, r, cmd), dtype=float).reshape(len(r), -1)
        inc[r] += dt[r, None] * (pv(ta[r], ya[r], c0 - c1) + pv(tb[r], yb[r], c1))
        for m in range(k):
            d = pv(tb[r], yb[r], steps[:, m]) - pv(ta[r], ya[r], steps[:, m])
            err[r] += dt[r] * np.linalg.norm(d, axis=1) / k
        mag += float(np.sum(dt[r] * np.linalg.norm(pv(ta[r], ya[r], c0), axis=1)))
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
    tau0 = np.array(ctx.config.body_torque, dtype=float) + inputs.tau_env
    if m is None:
        tau = tau0 + np.mean(inputs.body_steps, axis=1)
        u = np.mean(inputs.u_acting, axis=1) if inputs.nw else np.zeros((inputs.n - 1, 0))
    else:
        tau = tau0 + inputs.body_steps[:, m]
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
    if not ctx.plant.state_recorded:
        return None
    if c.method == 'dop853':
        return 'dop853'
    b = ctx.laws
    k, dt = inputs.k, inputs.step_dt
    # component-major (n_state, N): batch.rk4_step, the RK4 of integrators.rk4_step on columns
    ya = ctx.states[:-1].T.copy()
    yb = ya.copy()
    t0 = ctx.s.t[:-1]
    for m in range(k):
        held = b.held(*_interval_inputs(ctx, inputs, m))
        tm = t0 + m * dt
        ya = batch.rk4_step(held, tm, ya, dt)
        yb = batch.rk4_step(held, tm, yb, 0.5 * dt)
        yb = batch.rk4_step(held, tm + 0.5 * dt, yb, 0.5 * dt)
    ya, yb = ya.T, yb.T
    d_h = 16.0 / 15.0 * (b.momentum_N(ya) - b.momentum_N(yb))
    d_t = 16.0 / 15.0 * (b.kinetic_energy(ya) - b.kinetic_energy(yb))
    rel = float(np.max(np.linalg.norm(ctx.s.omega, axis=1))) * dt
    worst_h = float(np.max(np.linalg.norm(np.cumsum(d_h, axis=0), axis=1)))
    worst_t = float(np.max(np.abs(np.cumsum(d_t))))
    return (worst_h + rel * float(np.sum(np.linalg.norm(d_h, axis=1))),
            worst_t + rel * float(np.sum(np.abs(d_t))))


def momentum_state_N(ctx):
    """H_N (N m s) at each sample: from the recorded state where whole, else as published."""
    if not ctx.plant.state_recorded:
        return np.array(ctx.s.H_N), False
    return ctx.laws.momentum_N(ctx.states), True


def momentum_balance(ctx, inputs):
    """Angular momentum balance and (gyrostat) published H_N = H from the recorded state."""
    s = ctx.s
    b = ctx.laws
    H, from_state = momentum_state_N(ctx)
    tau0 = np.array(ctx.config.body_torque, dtype=float)

    def value(t, y, rows):
        return rotate(y[:, Q], b.gravity_gradient(t, y[:, Q]) + tau0 + inputs.tau_env[rows])

    def partial(t, y, rows, cmd=None):
        return rotate(y[:, Q], inputs.cmd_body[rows] if cmd is None else cmd)

    def ydot(t, y, rows):
        d = np.zeros_like(y)
        d[:, Q] = qdot(y[:, Q], y[:, W])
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
    env = ' + M_env' if ctx.config.environment.has_torques else ''
    what = f'int R(q)(M_gg + M_body{env}) dt' if mag > 0.0 else '0 (only internal torques)'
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
    s = ctx.s
    if not ctx.plant.state_recorded:
        return [not_judged(holds('work-energy', 'T = int P dt', 'gyrostat only',
                                 f'not checked ({ctx.plant.kind}: its internal state is not '
                                 'recorded)', True, 'law'),
                           f'the internal state of the {ctx.plant.kind} model (slug, or rotor '
                           'and damper) is not recorded: its energy cannot be computed')]
    b = ctx.laws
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
        p = np.sum(y[:, W] * (b.gravity_gradient(t, y[:, Q]) + tau0 + inputs.tau_env[rows]),
                   axis=1)
        if nw:
            # motor power u Omega less the friction's dissipation f Omega (net torque u - f)
            p = p + np.sum((u[rows] - b.friction(y)) * b.speeds(y), axis=1)
        return p

    def partial(t, y, rows, cmd=None):
        return np.sum(y[:, W] * (inputs.cmd_body[rows] if cmd is None else cmd), axis=1)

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
            inc += float(np.dot(um, b.wheel_speeds(h_mid[None], w_mid[None])[0])) * sdt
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
    b = ctx.laws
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
        out.append(Check('applied u = last valid command through the limits (N m)', LIMITS, '0',
                         f'{worst:.3e}', worst, tol_u, ok, 'law'))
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
                         'noise)', f'{LIMITS}, z ~ N(0, 1)',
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
                             'chi2(N), wheels.torque_noise',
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
                     'Omega / max_speed - 1)', LIMITS, '<= 0, <= 1e-12, <= 1e-3',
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
    """Tell whether the session received any valid wheel, body torque or magnetorquer command."""
    return bool(rec.topic('wheel_torque_cmd') or rec.topic('body_torque_cmd')
                or rec.topic(magnetic_checks.ROD_CMD))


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
        ctx.laws = RowLaws(ctx.model.parameters if ctx.plant.state_recorded else None)
        out = momentum_balance(ctx, inputs) + work_energy(ctx, inputs) + applied_torque(
            ctx, inputs) + magnetic_checks.applied_dipole_checks(ctx, inputs)
    finally:
        ctx.law_series = ctx.s
        ctx.s = full
    # the environment's truth holds at every sample, resets included
    return out + environment_checks.environment_checks(ctx)
