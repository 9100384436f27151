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
momentum / energy scale of the run.
"""

import math

from attitude_sim.dynamics import torques
from attitude_sim.dynamics.state import OMEGA_BN_B as W, Q_NB as Q
from attitude_sim.kinematics import quaternion as quat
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
        wheels = c.wheels if nw else ()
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


def _gg_B(ctx, t, q):
    """Gravity-gradient torque (6.146) at time t for q = q_NB, body axes, N m (0 if off)."""
    m = ctx.model
    if ctx.sim.kind == 'gyrostat' and m.gravity_gradient:
        return np.array(torques.gravity_gradient(ctx.orbit.rate, m.a3_B(t, tuple(q)), m.J_B))
    return np.zeros(3)


def _balance(ctx, inputs, value, ydot, partial=None, extra=None):
    """
    Cumulative trapezoid of an integrand along the recorded trajectory, with its stated error.

    ``value(t, y, i)``: the integrand at state ``y`` (numpy) with interval i's inputs held;
    ``ydot(t, y, i)``: the state's rate with those inputs, for the derivative ``f'`` that
    enters the trapezoid's error ``dt^2 / 12 (f'(t_i+1) - f'(t_i))`` (Euler-Maclaurin; central
    differences along the trajectory, step ``1e-3 dt``). ``partial(t, y, i)``: a part held only
    over the first ``frac`` of the interval (a command timing out inside a period), integrated
    with the integrand interpolated linearly, first-order bound ``frac dt |g_b - g_a|`` added.
    ``extra(i)``: a further (increment, error bound) for interval i.

    The sum is the corrected trapezoid ``dt/2 (f_a + f_b) + dt^2/12 (f'_a - f'_b)``
    (Euler-Maclaurin with one-sided derivatives, the inputs of each interval held); the stated
    quadrature error is the sum of the correction's magnitudes: the plain trapezoid's error,
    which bounds that of the corrected sum (higher order) while the samples resolve the motion.
    Returns (cumulative integral per sample, stated quadrature error, integral of |f|).
    """
    n = inputs.n
    ys = [np.array(ctx.state(j), dtype=float) for j in range(n)]
    t = ctx.s.t
    first = value(t[0], ys[0], 0) if n > 1 else np.zeros(())
    cum = np.zeros((n,) + np.shape(first))
    quad = mag = 0.0

    def deriv(fun, tj, yj, i, dt):
        e = 1e-3 * dt
        d = ydot(tj, yj, i)
        return (fun(tj + e, yj + e * d, i) - fun(tj - e, yj - e * d, i)) / (2.0 * e)
    for i in range(n - 1):
        dt = inputs.dt[i]
        fa, fb = value(t[i], ys[i], i), value(t[i + 1], ys[i + 1], i)
        corr = dt * dt / 12.0 * (deriv(value, t[i], ys[i], i, dt)
                                 - deriv(value, t[i + 1], ys[i + 1], i, dt))
        inc = 0.5 * dt * (fa + fb) + corr
        err = float(np.linalg.norm(corr))
        mag += 0.5 * dt * (float(np.linalg.norm(fa)) + float(np.linalg.norm(fb)))
        if partial is not None:
            a = inputs.frac_body[i]
            if a > 0.0:
                ga, gb = partial(t[i], ys[i], i), partial(t[i + 1], ys[i + 1], i)
                inc = inc + a * dt * (ga + 0.5 * a * (gb - ga))
                mag += a * dt * float(np.linalg.norm(ga))
                if a < 1.0:
                    err += a * dt * float(np.linalg.norm(gb - ga))
                else:
                    pc = dt * dt / 12.0 * (deriv(partial, t[i], ys[i], i, dt)
                                           - deriv(partial, t[i + 1], ys[i + 1], i, dt))
                    inc = inc + pc
                    err += float(np.linalg.norm(pc))
        if extra is not None:
            e_inc, e_err = extra(i)
            inc = inc + e_inc
            err += e_err
        cum[i + 1] = cum[i] + inc
        quad += err
    return cum, quad, mag


def _roundoff(scale, ctx, inputs):
    steps = max(1, (inputs.n - 1) * ctx.config.steps_per_publish)
    return ROUNDOFF_ULPS * EPS * math.sqrt(steps) * scale


def momentum_state_N(ctx):
    """H_N (N m s) at each sample: from the recorded state for a gyrostat, else as published."""
    s = ctx.s
    if ctx.sim.kind != 'gyrostat':
        return np.array(s.H_N), False
    out = np.array([quat.rotate(tuple(s.q_NB[i]), ctx.model.angular_momentum_B(ctx.state(i)))
                    for i in range(len(s.t))])
    return out, True


def _q_rate(t, y, i):
    d = np.zeros_like(y)
    d[Q] = quat.derivative(tuple(y[Q]), tuple(y[W]))
    return d


def momentum_balance(ctx, inputs):
    """Angular momentum balance and (gyrostat) published H_N = H from the recorded state."""
    from attitude_sim.recording.checker import at_most, Check
    s = ctx.s
    H, from_state = momentum_state_N(ctx)
    tau0 = np.array(ctx.config.body_torque, dtype=float)

    def value(t, y, i):
        return np.array(quat.rotate(tuple(y[Q]), tuple(_gg_B(ctx, t, y[Q]) + tau0)))

    def partial(t, y, i):
        return np.array(quat.rotate(tuple(y[Q]), tuple(inputs.cmd_body[i])))
    cum, quad, mag = _balance(ctx, inputs, value, _q_rate, partial)
    resid = H - H[0] - cum
    worst = float(np.max(np.linalg.norm(resid, axis=1)))
    stored = float(np.max(np.linalg.norm(np.einsum('ij,nj->ni', np.array(ctx.model.J_rate),
                                                   s.omega), axis=1)
                          + (np.sum(np.abs(s.h), axis=1) if s.h.size else 0.0))) \
        if from_state else float(np.max(np.linalg.norm(H, axis=1)))
    scale = stored + mag
    floor = _roundoff(scale, ctx, inputs)
    tol = QUADRATURE_SAFETY * quad + floor
    what = 'int R(q)(M_gg + M_body) dt' if mag > 0.0 else '0 (only internal torques)'
    out = [Check('angular momentum balance: H_N(t) - H_N(0) - int M_N dt (N m s)',
                 '(6.7), (6.169)-(6.170)', f'{what}; quadrature err {quad:.2e}',
                 f'{worst:.3e}', worst, tol, bool(worst <= tol), 'law')]
    ctx.law_figures['momentum'] = {'residual': worst, 'quadrature_error': quad,
                                   'tolerance': tol, 'scale': scale}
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
    model = ctx.model
    nw = inputs.nw
    T = np.array([model.kinetic_energy(ctx.state(i)) for i in range(len(s.t))])
    u = np.array(s.effort[1:]) if nw else np.zeros((len(s.t) - 1, 0))
    uneven = {int(i) for i in np.nonzero(~inputs.uniform)[0]}
    tau0 = np.array(ctx.config.body_torque, dtype=float)
    axes = np.array([w.axis for w in ctx.config.wheels]) if nw else np.zeros((0, 3))
    inv_js = np.array([1.0 / w.spin_inertia for w in ctx.config.wheels]) if nw else np.zeros(0)

    def speeds(y):
        return y[ctx.sim.layout.h_W] * inv_js - axes @ y[W]

    def value(t, y, i):
        p = float(np.dot(y[W], _gg_B(ctx, t, y[Q]) + tau0))
        if nw and i not in uneven:
            p += float(np.dot(u[i], speeds(y)))
        return np.array(p)

    def partial(t, y, i):
        return np.array(float(np.dot(y[W], inputs.cmd_body[i])))

    def ydot(t, y, i):
        tau = tau0 + inputs.frac_body[i] * inputs.cmd_body[i]
        ui = tuple(np.mean(inputs.u_steps[i], axis=0)) if nw else ()
        return np.array(model.rhs(t, y.tolist(), ui, tuple(tau)))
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
            inc += float(np.dot(um, (h + 0.5 * um * sdt) * inv_js - axes @ w_mid)) * sdt
            err += float(np.sum(np.abs(um) * np.abs(axes @ (w_b - w_a)))) * sdt
            h = h + um * sdt
        return np.array(inc), err
    cum, quad, mag = _balance(ctx, inputs, value, ydot, partial, extra)
    resid = T - T[0] - cum
    worst = float(np.max(np.abs(resid)))
    scale = float(np.max(T)) + mag
    tol = QUADRATURE_SAFETY * quad + _roundoff(scale, ctx, inputs)
    ctx.law_figures['energy'] = {'residual': worst, 'quadrature_error': quad, 'tolerance': tol,
                                 'scale': scale}
    return [Check('work-energy: T(t) - T(0) - int (w.M + sum u Omega) dt (J)', '(6.25), (6.169)',
                  f'int P dt; quadrature err {quad:.2e}', f'{worst:.3e}', worst, tol,
                  bool(worst <= tol), 'law')]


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


def law_checks(ctx):
    """All law checks of a recording (family ``law``)."""
    if len(ctx.s.t) < 2:
        return []
    inputs = Inputs(ctx)
    ctx.inputs = inputs
    ctx.law_figures = {}
    return momentum_balance(ctx, inputs) + work_energy(ctx, inputs) + applied_torque(ctx,
                                                                                     inputs)
