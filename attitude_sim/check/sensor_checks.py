# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The checker's sensor and wheel-friction checks (called by :func:`checker.run_checks`).

From a recording with the models of :mod:`attitude_sim.dynamics.sensors` enabled:

- gyro: the Allan variance of (measured - ideal) at octaves of tau against the exact
  expectation of the discrete IEEE 952 model (``arw^2/tau + rrw^2 tau/3``, plus the
  quantization's ``q^2 T / (12 tau)``), inside chi-square bounds whose equivalent degrees of
  freedom come from the model's covariance of the cluster differences;
- star tracker: the residual rotation's components across and about the boresight have the
  configured sigma (chi-square, N degrees of freedom, mean known to be zero);
- wheel speed sensor: residual sigma against ``sqrt(noise^2 + q^2/12)``;
- wheel friction: ``dh_i/dt = u_i - f_i`` over every publish period from the recorded momenta,
  motor torques and speeds (trapezoid rule for the friction's integral, its error bound
  estimated from the second differences of f and the friction's relaxation rate).

Every bound is two-sided with false-alarm probability :data:`ALPHA` per check row.
"""

from __future__ import annotations

import math
from typing import Any, Protocol, TYPE_CHECKING

from attitude_sim import contract
from attitude_sim.check.verdict import Check, not_judged
from attitude_sim.dynamics import equations, sensors
from attitude_sim.kinematics import quaternion as quat
import numpy as np
from numpy.typing import ArrayLike, NDArray

if TYPE_CHECKING:
    from attitude_sim.check.reader import Messages, Recording, Series
    from attitude_sim.config import (GyroConfig, SimConfig, StarTrackerConfig,
                                     WheelSpeedConfig)
    from attitude_sim.engine import Plant

ALPHA = 1e-4
"""False-alarm probability of each statistical bound (per tau and axis, per axis)."""
MIN_SAMPLES = 20
"""Sensor samples a statistical check needs; a session too short for them is not judged."""

GYRO_TOPIC = 'sensors/imu'
STAR_TOPIC = 'sensors/star_tracker'
SPEED_TOPIC = 'sensors/wheel_speed'
SAMPLED = 't = 0, T, 2T, ... (T = 1 / rate)'
"""The sampling rule of every sensor, the equation column of its sample rows."""


class SessionContext(Protocol):
    """
    What the sensor checks and the report read of a session (a :class:`.context.Context`).

    The recording, its configuration, the plant and model built from it, the state arrays and
    the inertia matrix (kg m^2, body axes).
    """

    rec: Recording
    config: SimConfig
    plant: Plant
    model: Any
    s: Series
    J: NDArray[np.float64]


def _check(name: str, eq: str, expected: str, measured: str, error: float, tol: float,
           ok: bool | np.bool_) -> Check:
    return Check(name, eq, expected, measured, float(error), float(tol), bool(ok), 'sensors')


def expected_samples(ctx: SessionContext, period: float) -> int:
    """Return how many sensor outputs of ``period`` fall in the session (t = 0, T, 2T, ...)."""
    span = float(ctx.s.t[-1] - ctx.s.t[0]) if len(ctx.s.t) else 0.0
    return int(math.floor(span / period + 1e-9)) + 1


def _samples_row(ctx: SessionContext, row: Check, n: int, period: float) -> Check:
    """
    Return the samples row of a statistical check that has fewer than :data:`MIN_SAMPLES`.

    Not judged when the session is too short to hold them and none of its samples is missing;
    a FAIL (``row``) when samples that the session should hold are missing.
    """
    want = expected_samples(ctx, period)
    if want >= MIN_SAMPLES or n < want:
        return row
    span = float(ctx.s.t[-1] - ctx.s.t[0])
    return not_judged(row, f'session too short: {span:g} s holds {want} samples at '
                           f'{1.0 / period:g} Hz, the statistics need {MIN_SAMPLES} (a session '
                           f'of {(MIN_SAMPLES - 1) * period:g} s or more)')


def _chi2(df: float) -> tuple[float, float]:
    from scipy import stats
    return stats.chi2.ppf(ALPHA / 2, df) / df, stats.chi2.ppf(1 - ALPHA / 2, df) / df


def _stamp_ns(m: Any) -> int:
    return contract.stamp_ns(m.header.stamp.sec, m.header.stamp.nanosec)


def measured(rec: Recording, topic: str) -> Messages:
    """``[(stamp_ns, msg)]`` of a sensor topic, the first message of each stamp only."""
    out: Messages = []
    seen: set[int] = set()
    for _, m in rec.topic(topic):
        ns = _stamp_ns(m)
        if ns not in seen:
            seen.add(ns)
            out.append((ns, m))
    return out


def _truth_index(ctx: SessionContext) -> dict[int, int]:
    return {contract.time_ns(t): i for i, t in enumerate(ctx.s.t)}


def friction_breaks_invariant(ctx: SessionContext) -> bool:
    """Friction dissipates energy: with gravity gradient no invariant is left to check."""
    return ctx.plant.gravity_gradient and ctx.plant.has_friction


def friction_torques(ctx: SessionContext) -> NDArray[np.float64]:
    """
    Friction torque f_i (N m) of every wheel at every recorded sample, shape (samples, wheels).

    From the recorded relative speeds (``wheel_state`` velocity); ``dh_i/dt = u_i - f_i``, and
    the body receives ``+f_i g_i``, so f does no work on the total angular momentum but takes
    ``sum f_i Omega_i`` out of the kinetic energy (for the momentum and energy balances).
    """
    s = ctx.s
    f = np.zeros_like(s.wheel_speed)
    p = ctx.model.parameters
    for k in range(len(s.t)):
        f[k] = equations.friction_torques(p, s.wheel_speed[k])
    return f


def friction_integral(ctx: SessionContext, kinked: NDArray[np.bool_] | None = None
                      ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """
    Per publish period and wheel: the trapezoid integral of f (N m s) and its error bound.

    Returns ``(F, bound)``, shape (periods, wheels): ``F = P (f_k + f_{k+1}) / 2`` from the
    recorded speeds and ``bound = P x`` the estimate from second differences of f plus the
    friction's own relaxation rate (:func:`friction_checks`). Where f is not smooth at the samples'
    scale the second differences say nothing: a speed within ``3 Omega_s`` of zero or changing sign
    that moves by more than ``Omega_s`` in the period (the Coulomb tanh turns there, within a
    fraction of the period), or ``kinked`` (periods, wheels; a torque changes between the period's
    integrator steps: a limit reached, a command_latency switch). There the bound is the
    trapezoid's exact bound for a monotone integrand, ``P |f_{k+1} - f_k| / 2`` (f is monotone in
    Omega, and Omega is monotone over a period: ``Omega' ~ (u - f(Omega)) / Js'``, a scalar
    relaxation with u held, or driven through zero by |u| > c).
    """
    s = ctx.s
    f = friction_torques(ctx)
    dt = np.diff(s.t)
    nw = f.shape[1] if f.ndim == 2 else 0
    F = 0.5 * (f[1:] + f[:-1]) * dt[:, None]
    bound = np.zeros_like(F)
    j_inv = np.array(ctx.model.J_rate_inv)
    for i, w in enumerate(ctx.model.wheels[:nw]):
        g = np.array(w.axis)
        slope = w.viscous_friction + (w.coulomb_friction / w.coulomb_speed
                                      if w.coulomb_speed > 0.0 else 0.0)
        lam = slope * (1.0 / w.spin_inertia + float(g @ j_inv @ g))
        d2 = np.zeros_like(f[:, i])
        if len(d2) >= 3:
            d2[1:-1] = np.abs(f[2:, i] - 2.0 * f[1:-1, i] + f[:-2, i])
            d2[0], d2[-1] = d2[1], d2[-2]
        bound[:, i] = (2.0 * np.maximum(d2[1:], d2[:-1]) / 12.0
                       + lam * dt * np.abs(np.diff(f[:, i])) / 6.0) * dt
        om = s.wheel_speed[:, i]
        rough = np.zeros(len(dt), bool)
        if w.coulomb_friction > 0.0:
            # the period's speeds meet the turn (|Omega| < 3 Omega_s) and step over more than
            # Omega_s: the samples do not resolve it (a wheel at rest moves far less)
            near = (np.minimum(np.abs(om[1:]), np.abs(om[:-1])) < 3.0 * w.coulomb_speed) | (
                om[1:] * om[:-1] <= 0.0)
            rough |= near & (np.abs(np.diff(om)) > w.coulomb_speed)
        if kinked is not None:
            rough |= kinked[:, i]
        bound[:, i] = np.where(rough, np.maximum(bound[:, i],
                                                 0.5 * dt * np.abs(np.diff(f[:, i]))),
                               bound[:, i])
    return F, bound


def checks(ctx: SessionContext) -> list[Check]:
    """All sensor and friction checks that apply to the recording (empty if none)."""
    c = ctx.config
    out: list[Check] = []
    sc = c.sensors
    if sc is not None and sc.gyro is not None:
        out += gyro_checks(ctx, sc.gyro)
    if sc is not None and sc.star_tracker is not None:
        out += star_tracker_checks(ctx, sc.star_tracker)
    if sc is not None and sc.wheel_speed is not None:
        out += wheel_speed_checks(ctx, sc.wheel_speed)
    if ctx.plant.has_friction or any(w.torque_noise for w in c.wheels):
        out += friction_checks(ctx)
    return out


def gyro_errors(ctx: SessionContext, g: GyroConfig
                ) -> tuple[NDArray[np.float64], NDArray[np.float64], sensors.Gyro]:
    """Return (times s, errors (N, 3) rad/s): measured minus the ideal of the true rate."""
    msgs = measured(ctx.rec, GYRO_TOPIC)
    index = _truth_index(ctx)
    model = sensors.Gyro(g.period, g.arw, g.rrw, g.bias, g.scale_factor, g.misalignment,
                         g.quantization, None)
    t: list[float] = []
    e: list[tuple[float, float, float]] = []
    for ns, m in msgs:
        i = index.get(ns)
        if i is None:
            continue
        w = model.ideal(tuple(ctx.s.omega[i]))
        a = m.angular_velocity
        t.append(ns * 1e-9)
        e.append((a.x - w[0], a.y - w[1], a.z - w[2]))
    return np.array(t), np.array(e).reshape(-1, 3), model


def allan_table(e: NDArray[np.float64], g: GyroConfig
                ) -> list[tuple[float, list[float], float, float, float]]:
    """
    Per cluster size n: (tau, avar per axis, expected avar, low, high) at n = 1, 2, 4, ...

    Up to 10 clusters at the longest tau; ``low``/``high`` the chi-square bounds on avar.
    """
    rows: list[tuple[float, list[float], float, float, float]] = []
    n = 1
    q2 = g.quantization ** 2 / 12.0
    while len(e) // n >= 10:
        c0, c1 = sensors.allan_discrete(g.arw, g.rrw, g.period, n, q2)
        avar = []
        for axis in range(3):
            v, m = sensors.allan_variance(e[:, axis], n)
            avar.append(v)
        lo, hi = _chi2(sensors.allan_edf(c0, c1, m))
        rows.append((n * g.period, avar, c0 / 2.0, lo * c0 / 2.0, hi * c0 / 2.0))
        n *= 2
    return rows


def gyro_checks(ctx: SessionContext, g: GyroConfig) -> list[Check]:
    """Allan variance of the gyro error per axis; the published covariance."""
    t, e, model = gyro_errors(ctx, g)
    eq = 'IEEE 952 (ARW tau^-1/2, RRW tau^+1/2)'
    out = [_check('gyro samples on truth stamps', SAMPLED, f'>= 20 at {g.period:g} s',
                  str(len(t)), 0.0 if len(t) >= 20 else 1.0, 0.0, len(t) >= 20)]
    if len(t) < MIN_SAMPLES:
        return [_samples_row(ctx, out[0], len(t), g.period)]
    if g.arw == 0.0 and g.rrw == 0.0:
        worst = float(np.max(np.abs(e - np.array(g.bias))))
        tol = g.quantization / 2.0 + 1e-15
        out.append(_check('gyro error = bias (noise off)', eq, f'<= q/2 = {tol:.3g}',
                          f'{worst:.3e}', worst, tol, worst <= tol))
        return out
    if g.quantization > 0.5 * model.sigma_white:
        out.append(not_judged(
            _check('gyro quantization fine enough for the Allan check', eq,
                   f'q <= sigma/2 = {0.5 * model.sigma_white:.3g}', f'{g.quantization:.3g}',
                   1.0, 0.0, False),
            'the quantization is coarser than half the white noise per sample, so its error '
            'is not the q^2/12 white noise the model adds: the Allan deviation is not judged'))
        return out
    rows = allan_table(e, g)
    for axis, lab in enumerate('xyz'):
        worst, where, ok = 0.0, '', True
        for tau, avar, exp, lo, hi in rows:
            r = avar[axis] / exp
            inside = lo <= avar[axis] <= hi
            dist = abs(math.log(r))
            if not inside or dist > worst:
                worst, where = dist, f'{math.sqrt(r):.3f} x model at tau {tau:g} s'
            ok = ok and inside
        out.append(_check(f'gyro {lab} Allan deviation vs model ({len(rows)} tau)', eq,
                          f'inside chi2 {1 - ALPHA:.4f} bounds at every tau', where,
                          0.0 if ok else 1.0, 0.0, ok))
    cov = [m.angular_velocity_covariance for _, m in measured(ctx.rec, GYRO_TOPIC)[:1]]
    if cov:
        ok = abs(cov[0][0] - model.variance) <= 1e-12 * model.variance and cov[0][1] == 0.0
        out.append(_check('gyro angular_velocity_covariance', 'sigma_v^2/T + sigma_u^2 T/12 + '
                          'q^2/12', f'{model.variance:.6g}', f'{cov[0][0]:.6g}',
                          abs(cov[0][0] - model.variance), 1e-12 * model.variance, ok))
    return out


def _sigma_check(name: str, eq: str, residuals: ArrayLike, sigma: float,
                 extra_var: float = 0.0) -> Check:
    var_model = sigma * sigma + extra_var
    r = np.asarray(residuals, dtype=float)
    if var_model == 0.0:
        worst = float(np.max(np.abs(r))) if r.size else 0.0
        return _check(name, eq, '0 (noise off)', f'{worst:.3e}', worst, 1e-12, worst <= 1e-12)
    lo, hi = _chi2(r.size)
    ratio = float(np.mean(r * r)) / var_model
    ok = lo <= ratio <= hi
    return _check(name, eq, f'sigma {math.sqrt(var_model):.4g} (chi2 [{math.sqrt(lo):.3f}, '
                  f'{math.sqrt(hi):.3f}] x)', f'{math.sqrt(ratio) * math.sqrt(var_model):.4g}',
                  abs(math.sqrt(ratio) - 1.0), math.sqrt(hi) - 1.0, ok)


def star_tracker_checks(ctx: SessionContext, st: StarTrackerConfig) -> list[Check]:
    """Residual rotation components across (2) and about the boresight: sigma."""
    index = _truth_index(ctx)
    e1, e2, b = (np.array(a) for a in sensors.boresight_axes(st.boresight))
    res = []
    for ns, m in measured(ctx.rec, STAR_TOPIC):
        i = index.get(ns)
        if i is None:
            continue
        q = m.quaternion
        d = quat.to_rotation_vector(quat.multiply(quat.conjugate(tuple(ctx.s.q_NB[i])),
                                                  (q.x, q.y, q.z, q.w)))
        res.append(d)
    res = np.array(res).reshape(-1, 3)
    if len(res) < MIN_SAMPLES:
        row = _check('star tracker samples on truth stamps', SAMPLED, '>= 20', str(len(res)),
                     1.0, 0.0, False)
        if st.excludes:
            # the dropouts are judged against the geometry by the exclusion row (sun_checks)
            return [not_judged(row, f'{len(res)} samples published outside the exclusions, '
                                    f'the statistics need {MIN_SAMPLES}')]
        return [_samples_row(ctx, row, len(res), st.period)]
    eq = 'exp(dtheta/2) error, chi2 N dof'
    return [_sigma_check('star tracker residual across boresight (e1)', eq, res @ e1,
                         st.noise_cross),
            _sigma_check('star tracker residual across boresight (e2)', eq, res @ e2,
                         st.noise_cross),
            _sigma_check('star tracker residual about boresight', eq, res @ b, st.noise_about)]


def wheel_speed_checks(ctx: SessionContext, ws: WheelSpeedConfig) -> list[Check]:
    """Wheel speed residual (measured - wheel_state velocity): sigma with quantization."""
    index = _truth_index(ctx)
    res = []
    for ns, m in measured(ctx.rec, SPEED_TOPIC):
        i = index.get(ns)
        if i is not None:
            res.append(np.array(m.velocity) - ctx.s.wheel_speed[i])
    res = np.array(res)
    if len(res) < MIN_SAMPLES:
        return [_samples_row(ctx, _check('wheel speed samples on truth stamps', SAMPLED,
                                         '>= 20', str(len(res)), 1.0, 0.0, False),
                             len(res), ws.period)]
    q = ws.quantization
    if ws.noise == 0.0:
        worst = float(np.max(np.abs(res)))
        tol = q / 2.0 + 1e-9
        return [_check('wheel speed error (noise off)', 'quantization', f'<= q/2 = {tol:.3g}',
                       f'{worst:.3e}', worst, tol, worst <= tol)]
    if q > 2.0 * ws.noise:
        return [not_judged(
            _check('wheel speed quantization fine enough for the sigma check', 'Sheppard',
                   f'q <= 2 sigma = {2 * ws.noise:.3g}', f'{q:.3g}', 1.0, 0.0, False),
            'the quantization is coarser than twice the noise: the Sheppard correction does '
            'not hold, the residual sigma is not judged')]
    return [_sigma_check('wheel speed residual (all wheels)', 'noise^2 + q^2/12 (Sheppard)',
                         res.reshape(-1), ws.noise, q * q / 12.0)]


def friction_checks(ctx: SessionContext) -> list[Check]:
    """
    Per wheel: ``(h_{k+1} - h_k) / P = u_{k+1} - mean f`` over every publish period.

    ``u_{k+1}`` is the recorded (period-mean) motor torque, the mean of f over the period from
    the recorded speeds by the trapezoid rule. Tolerance per period: twice the rule's error
    estimate from second differences, 2 |f_{k+1} - 2 f_k + f_{k-1}| / 12, plus twice its error
    on a speed relaxing at the friction's own rate lambda = (df/dOmega) (1/Js + g.J'^-1 g)
    within the period (a noisy motor torque changes every step, so the samples cannot show
    that curvature), lambda P |f_{k+1} - f_k| / 6, plus rounding (64 ulp of |h| / P); where f
    is not smooth at the samples' scale, the monotone bound of :func:`friction_integral`.
    """
    s = ctx.s
    if len(s.t) < 3 or not s.h.size:
        return []
    inputs = getattr(ctx, 'inputs', None)
    kinked = None
    if inputs is not None and len(inputs.dt) == len(s.t) - 1:
        kinked = np.repeat(inputs.kinked[:, None], len(ctx.model.wheels), axis=1)
    F, bound = friction_integral(ctx, kinked)
    out = []
    dt = np.diff(s.t)
    for i, w in enumerate(ctx.model.wheels):
        dh = np.diff(s.h[:, i]) / dt
        # the period's mean motor torque: the laws' replay where it differs from the
        # published one (a limit reached inside a period whose last step's torque is published)
        u = (np.mean(inputs.u_acting[:, :, i], axis=1)
             if kinked is not None and inputs is not None else s.effort[1:, i])
        err = np.abs(dh - (u - F[:, i] / dt))
        tol = (bound[:, i] / dt
               + 64 * np.finfo(float).eps * (np.abs(s.h[1:, i]) + np.abs(s.h[:-1, i])) / dt)
        ratio = float(np.max(err / tol))
        out.append(_check(f'friction dh/dt = u - f, wheel {w.name}', 'f = b Omega + c tanh('
                          'Omega / Omega_s)', f'<= trapezoid bound ({len(err)} periods)',
                          f'{float(np.max(err)):.3e} N m', ratio, 1.0, ratio <= 1.0))
    return out


def scenario_checks(ctx: SessionContext) -> list[Check]:
    """``leo_sensors``: every enabled sensor published at its rate over the whole run."""
    sc = ctx.config.sensors
    out: list[Check] = []
    if sc is None:
        return out
    for topic, cfg_ in ((GYRO_TOPIC, sc.gyro), (STAR_TOPIC, sc.star_tracker),
                        (SPEED_TOPIC, sc.wheel_speed)):
        if cfg_ is None or (cfg_ is sc.star_tracker and sc.star_tracker.excludes):
            continue   # a star tracker with exclusions: counted by the exclusion row
        n = len(measured(ctx.rec, topic))
        want = expected_samples(ctx, cfg_.period)
        out.append(_check(f'{topic} messages at {1 / cfg_.period:g} Hz', SAMPLED, str(want),
                          str(n), abs(n - want), 0.0, n == want))
    return out
