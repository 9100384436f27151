# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
``attitude_sim_check PATH``: hold a recording to the closed forms of Wie Chapter 6.

Universal checks (every recording): unit quaternions with w >= 0, monotonic stamps equal to the
log times, ``attitude`` consistent with ``attitude_inertial`` and the orbit, the active model's
invariant. Book checks: selected by the recorded ``scenario`` (:data:`SCENARIOS`). Every expected
value is computed here from the recorded parameters and the book's closed forms; every
measured value from the recorded messages. A check whose precondition the session does not
meet (too short for its statistics, wheels driven where it needs them idle) is reported as not
judged, with the reason. Exit 0 only if no judged check fails.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable, Sequence
from dataclasses import asdict
import json
import math
import os
import sys
from typing import Any

from attitude_sim import analysis
from attitude_sim import config as cfg
from attitude_sim.check import laws, reader, sensor_checks
from attitude_sim.check.verdict import at_most, Check, close, holds, not_judged, verdict
from attitude_sim.dynamics import closed_forms as cf
from attitude_sim.dynamics import equations
from attitude_sim.dynamics import inertia as inertia_mod
from attitude_sim.dynamics import invariants
from attitude_sim.engine import plant_of, Simulator
from attitude_sim.kinematics import euler
from attitude_sim.kinematics import quaternion as quat
import numpy as np
from numpy.typing import NDArray

QUATERNIONS = 'docs/conventions.md#quaternions'
STAMPS = 'docs/conventions.md#time-and-stamps'
"""The contract pages the universal checks cite in the equation column."""


class Context:
    """A recording with its configuration, plant (model, layout, wheels) and arrays."""

    notes: list[str]
    """Lines printed before the table (set by :func:`run_checks`)."""
    invariant_tol: float
    """The scenario's tolerance of the invariant's drift (set by :func:`run_checks`)."""

    def __init__(self, rec: reader.Recording) -> None:
        self.rec = rec
        self.params: dict[str, Any] = rec.parameters
        self.config = cfg.build_config({k: v for k, v in self.params.items()
                                        if k in cfg.SPECS})
        self.plant = plant_of(self.config)
        self.model = self.plant.model
        self.orbit = self.config.orbit
        self.s = reader.series(rec)
        self.J: NDArray[np.float64] = np.array(self.config.inertia).reshape(3, 3)

    def state(self, i: int) -> list[float]:
        """Model state at sample i (whole: q, w, h, wheel angles; else q, w only)."""
        s = self.s
        y = list(s.q_NB[i]) + list(s.omega[i])
        if self.plant.state_recorded:
            y += list(s.h[i]) + list(s.wheel_angle[i])
        return y

    def principal(self) -> NDArray[np.float64]:
        """Principal moments of the recorded inertia in the body axes (must be diagonal)."""
        return np.diag(self.J)

    @property
    def externally_driven(self) -> bool | int | np.bool_:
        """Tell whether a body torque (parameter or command) or a wheel torque ever acted."""
        return (any(self.config.body_torque) or bool(self.rec.topic('body_torque_cmd'))
                or (self.s.effort.size and np.any(self.s.effort != 0.0)))


# --- universal checks ------------------------------------------------------------------------

def universal(ctx: Context, invariant_tol: float) -> list[Check]:
    """Run the checks that hold for every recording."""
    s, out = ctx.s, []
    worst_norm, min_w = 0.0, 1.0
    for name in ('attitude', 'attitude_inertial', 'imu'):
        msgs = ctx.rec.topic(name)
        qs = np.array([[m.quaternion.x, m.quaternion.y, m.quaternion.z, m.quaternion.w]
                       if name != 'imu' else
                       [m.orientation.x, m.orientation.y, m.orientation.z, m.orientation.w]
                       for _, m in msgs])
        if len(qs):
            worst_norm = max(worst_norm, float(np.max(np.abs(np.linalg.norm(qs, axis=1) - 1))))
            min_w = min(min_w, float(np.min(qs[:, 3])))
    out.append(at_most('unit quaternions', QUATERNIONS, worst_norm, 1e-12, 'universal'))
    out.append(holds('w >= 0', QUATERNIONS, '>= 0', f'{min_w:.3g}', min_w >= 0.0, 'universal'))
    bad_order, bad_stamp = 0, 0.0
    for topic, msgs in ctx.rec.messages.items():
        times = [t for t, _ in msgs]
        bad_order += sum(1 for a, b in zip(times, times[1:]) if b < a)
        if '_cmd' in topic.rsplit('/', 2)[-1] or topic.endswith('_cmd/rejected'):
            continue  # commands are recorded as received: their stamps are the sender's
        for t, m in msgs:
            if hasattr(m, 'header'):
                bad_stamp = max(bad_stamp, abs(t * 1e-9 - reader.stamp_s(m.header)))
    out.append(holds('monotonic log times', STAMPS, 0, bad_order, bad_order == 0, 'universal'))
    out.append(at_most('header stamp = log time (s)', STAMPS, bad_stamp, 1e-9, 'universal'))
    worst = 0.0
    for t, qa, qi in zip(s.t, s.q_AB, s.q_NB):
        worst = max(worst, quat.angle_between(quat.multiply(ctx.orbit.q_NA(t), tuple(qa)),
                                              tuple(qi)))
    out.append(at_most('attitude = q_NA^-1 attitude_inertial (rad)', f'(6.138), {QUATERNIONS}',
                       worst, 1e-9, 'universal'))
    out.extend(invariant_checks(ctx, invariant_tol))
    return out


def invariant_checks(ctx: Context, tol: float) -> list[Check]:
    """Check the conserved quantity of the active model, if one holds in the run."""
    s = ctx.s
    if ctx.externally_driven or sensor_checks.friction_breaks_invariant(ctx):
        why = ('torques acted (a body torque or the wheels)' if ctx.externally_driven else
               'wheel friction dissipates energy under gravity gradient')
        return [not_judged(holds('invariant', 'H_N (6.7) or Jacobi', 'none (torques acted): see '
                                 'the law checks', 'n/a', True, 'universal'),
                           f'{why}: no quantity is conserved; the law checks judge the session')]
    if ctx.plant.gravity_gradient:
        e = np.array([invariants.jacobi_energy(ctx.model, ctx.orbit, t, ctx.state(i))
                      for i, t in enumerate(s.t)])
        scale = invariants.jacobi_energy_scale(ctx.model, ctx.orbit, s.t[0], ctx.state(0))
        drift = float(np.max(np.abs(e - e[0])) / scale)
        return [at_most('Jacobi energy E = T + V + n a2.H drift', '(6.138), (6.146)',
                        drift, tol, 'universal')]
    h = s.H_N
    drift = float(np.max(np.linalg.norm(h - h[0], axis=1)) / np.linalg.norm(h[0]))
    return [at_most('angular momentum H_N drift', '(6.7), (6.74)', drift, tol, 'universal')]


# --- book checks -----------------------------------------------------------------------------

def _rates(ctx: Context) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    return ctx.s.t, ctx.s.omega


def check_principal_axes(ctx: Context) -> list[Check]:
    """6.3 example: principal moments and C of (6.35) from the recorded inertia; H, T."""
    moments, c = inertia_mod.principal_axes(ctx.J)
    out = [close(f'principal moment J{i + 1}', '(6.31)-(6.33)', e, m, 1e-12)
           for i, (e, m) in enumerate(zip((1000.0, 2700.0, 3500.0), moments))]
    r5 = math.sqrt(5.0)
    book_c = np.array([[2 / r5, 0, 1 / r5], [0, 1, 0], [-1 / r5, 0, 2 / r5]])
    out.append(at_most('C of (6.35) vs the book', '(6.35)', float(np.max(np.abs(c - book_c))),
                       1e-12))
    out.append(at_most('C J C^T diagonal (off-diagonal / J)', '(6.36)',
                       float(np.max(np.abs(c @ ctx.J @ c.T - np.diag(moments))) / 3500.0),
                       1e-12))
    t_kin = equations.rotational_energy(ctx.J, tuple(np.asarray(ctx.s.omega, dtype=float).T))
    out.append(at_most('kinetic energy T drift', '(6.25)', analysis.relative_drift(t_kin),
                       1e-10))
    return out


def check_axisymmetric(ctx: Context) -> list[Check]:
    """6.5: w1, w2 rotate at lambda (6.58); nutation (6.61) constant; precession (6.69)."""
    t, w = _rates(ctx)
    Jt, J3 = ctx.J[0, 0], ctx.J[2, 2]
    n = w[0, 2]
    lam = cf.relative_spin_rate(Jt, J3, n)
    w1, w2 = cf.axisymmetric_transverse_rates(t - t[0], w[0, 0], w[0, 1], lam)
    out = [close('|lambda| from w1(t)', '(6.58)', abs(lam),
                 analysis.dominant_frequency(t, w[:, 0]), 1e-6),
           at_most('w1, w2 vs (6.58) (rad/s)', '(6.58)',
                   float(max(np.max(np.abs(w[:, 0] - w1)), np.max(np.abs(w[:, 1] - w2)))), 1e-9)]
    w12 = math.hypot(w[0, 0], w[0, 1])
    theta_expected = cf.nutation_angle(Jt, J3, w12, n)
    hhat = ctx.s.H_N[0] / np.linalg.norm(ctx.s.H_N[0])
    b3 = np.array([quat.rotate(tuple(q), (0.0, 0.0, 1.0)) for q in ctx.s.q_NB])
    theta = np.arccos(np.clip(b3 @ hhat, -1.0, 1.0))
    out.append(at_most('nutation angle - (6.61) (rad)', '(6.61)',
                       float(np.max(np.abs(theta - theta_expected))), 1e-9))
    e1 = np.cross(hhat, [1.0, 0.0, 0.0])
    e1 /= np.linalg.norm(e1)
    phi = np.unwrap(np.arctan2(b3 @ np.cross(hhat, e1), b3 @ e1))
    out.append(close('precession rate', '(6.69)', cf.precession_rate(Jt, J3, n, theta_expected),
                     float(np.polyfit(t, phi, 1)[0]), 1e-7))
    return out


def check_asymmetric(ctx: Context) -> list[Check]:
    """6.6: H (6.75), T (6.76) constant; polhode (6.80)-(6.83); Jacobi elliptic w(t)."""
    t, w = _rates(ctx)
    J = tuple(ctx.principal())
    h2, t2 = zip(*(cf.momentum_energy(J, wi) for wi in w))
    out = [at_most('H^2 drift', '(6.75)', analysis.relative_drift(h2), 1e-10),
           at_most('2T drift', '(6.76)', analysis.relative_drift(t2), 1e-10)]
    for eq, r in zip(('(6.80)', '(6.81)', '(6.82)', '(6.83)'), cf.polhode_residuals(J, w)):
        out.append(at_most(f'polhode residual {eq}', eq, float(np.max(np.abs(r))), 1e-10))
    closed = cf.torque_free_asymmetric(J, w[0], t - t[0])
    out.append(at_most('w(t) - Jacobi elliptic form (rad/s)', '6.6 (Leimanis/Hughes)',
                       float(np.max(np.abs(w - closed))), 1e-8))
    return out


def check_spin(ctx: Context) -> list[Check]:
    """6.7: (6.89) frequency about the major/minor axis, growth rate about the intermediate."""
    t, w = _rates(ctx)
    J = ctx.principal()
    axis = int(np.argmax(np.abs(w[0])))
    n = w[0, axis]
    o = [i for i in range(3) if i != axis]
    kind, value = cf.spin_stability_root(J[axis], J[o[0]], J[o[1]], n)
    if kind == 'oscillation':
        measured = analysis.dominant_frequency(t, w[:, o[0]])
        small = float(np.max(np.abs(w[:, o])) / abs(n))
        return [close('oscillation frequency', '(6.89)', value, measured, 1e-5),
                holds('stays near the spin (max |w_perp| / n)', '6.7 text', '< 1e-3',
                      f'{small:.2e}', small < 1e-3)]
    amp = np.abs(w[:, o[0]])
    large = amp > 1e-4 * abs(n)
    t_end = t[np.argmax(large)] if np.any(large) else t[-1]
    window = (t > t[0] + 5.0 / value) & (t < t_end)
    measured = analysis.growth_rate(t[window], amp[window]) if window.sum() > 10 else 0.0
    tumble = float(np.max(amp) / abs(n))
    growth = close('exponential growth rate', '(6.89)', value, measured, 5e-3)
    if window.sum() <= 10 and not np.any(large):
        # the session ended before the linear growth (after 5 time constants) was sampled;
        # a perturbation that left the linear regime before then is a failure
        growth = not_judged(growth, f'session too short: the growth is fitted from t = '
                            f'{t[0] + 5.0 / value:.4g} s (5 / rate) on, over more than 10 '
                            f'samples; {int(window.sum())} there')
    return [growth,
            holds('unstable: tumbles (max |w_perp| / n)', '6.7 text', '> 0.1',
                  f'{tumble:.3g}', tumble > 0.1)]


def check_fuel_slug(ctx: Context) -> list[Check]:
    """Problem 6.8: final w = (+-H/J1, 0, 0) with the book's polarity; H constant."""
    w = ctx.s.omega
    J1 = ctx.J[0, 0]
    H = float(np.linalg.norm(ctx.s.H_N[0]))
    sign = -1.0 if abs(w[0, 0] - 0.1224) < 1e-9 else 1.0  # (e) ends negative, (f) positive
    out = [close('final w1 = +-H/J1', 'Problem 6.8(e)/(f)', sign * H / J1, w[-1, 0], 1e-4),
           close('final |w1| (book: 1.5)', 'Problem 6.8', 1.5, abs(w[-1, 0]), 2e-3),
           at_most('final |w2|, |w3| (rad/s)', 'Problem 6.8', float(np.max(np.abs(w[-1, 1:]))),
                   1e-5)]
    return out


def check_rocket(ctx: Context) -> list[Check]:
    """6.8 / Problem 6.9: Ap, An, wp, wn of (6.104) from the nonlinear run."""
    t = ctx.s.t
    ang = np.array([euler.euler_from_quaternion((3, 2, 1), tuple(q)) for q in ctx.s.q_NB])
    z = ang[:, 2] + 1j * ang[:, 1]
    J, J3 = ctx.J[0, 0], ctx.J[2, 2]
    n = ctx.s.omega[0, 2]
    mu = ctx.config.body_torque[0] / J
    ap, an, wp, wn = cf.rocket_linear_solution(J, J3, n, mu, ctx.s.omega[0, 1])
    (wp_m, ap_m), (wn_m, an_m) = analysis.fit_two_tone(t - t[0], z, [wp, wn])
    return [close('Ap precessional amplitude', '(6.104)', ap, ap_m, 1e-2),
            close('An nutational amplitude', '(6.104)', an, an_m, 1e-2),
            close('wp precessional frequency', '(6.104)', wp, wp_m, 1e-2),
            close('wn nutational frequency', '(6.104)', wn, wn_m, 1e-2)]


def _nondim(ctx: Context, axis: int) -> NDArray[np.float64]:
    J = tuple(ctx.principal())
    M = ctx.config.body_torque[axis - 1]
    _, scale, _ = cf.nondimensional_scale(J, M, axis)
    return ctx.s.omega / np.array(scale)


def check_constant_torque_major(ctx: Context) -> list[Check]:
    """6.9.2: (6.115) and (6.123) constant; bounded/unbounded as (6.117)-(6.125) predict."""
    x = _nondim(ctx, 1)
    e = cf.integral_6_123(x)
    bounded = cf.major_axis_torque_bounded(tuple(x[0]))
    observed = float(np.max(np.abs(x[:, 0])))
    return [at_most('x2^2 + x3^2 drift', '(6.115)', analysis.relative_drift(cf.integral_6_115(x)),
                    1e-9),
            at_most('trajectory integral drift', '(6.123)', float(np.max(np.abs(e - e[0]))),
                    1e-8),
            holds('bounded as (6.124)-(6.125) predict (max |x1|)', '(6.117)-(6.125)',
                  'bounded' if bounded else 'unbounded', f'{observed:.3g}',
                  (observed < 5.0) == bounded)]


def check_constant_torque_intermediate(ctx: Context) -> list[Check]:
    """6.9.3: (6.131) and (6.137) constant; bounded unless |x1(0)| = |x3(0)|."""
    x = _nondim(ctx, 2)
    e = cf.integral_6_137(x)
    bounded = abs(abs(x[0, 0]) - abs(x[0, 2])) > 1e-9
    observed = float(np.max(np.abs(x)))
    return [at_most('x1^2 - x3^2 drift', '(6.131)', analysis.relative_drift(cf.integral_6_131(x)),
                    1e-9),
            at_most('trajectory integral drift', '(6.137)', float(np.max(np.abs(e - e[0]))),
                    1e-8),
            holds('bounded for |x1(0)| != |x3(0)| (max |x|)', '6.9.3 text',
                  'bounded' if bounded else 'unbounded', f'{observed:.3g}',
                  (observed < 5.0) == bounded)]


def _rpy(ctx: Context) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    return ctx.s.t, ctx.s.rpy


def check_gg_pitch(ctx: Context) -> list[Check]:
    """6.10: pitch libration frequency of (6.162)."""
    t, rpy = _rpy(ctx)
    expected = cf.pitch_libration_frequency(tuple(ctx.principal()), ctx.orbit.rate)
    return [close('pitch libration frequency', '(6.162)', expected,
                  analysis.dominant_frequency(t, rpy[:, 1]), 1e-4)]


def check_gg_roll_yaw(ctx: Context) -> list[Check]:
    """6.10: the two roll/yaw frequencies of (6.167), measured on the roll angle."""
    t, rpy = _rpy(ctx)
    k1, k3 = cf.gg_k(tuple(ctx.principal()))
    expected = cf.roll_yaw_frequencies(k1, k3, ctx.orbit.rate)
    measured = analysis.dominant_frequencies(t, rpy[:, 0], 2)
    return [close(f'roll/yaw frequency {i + 1}', '(6.167)', e, m, 1e-3)
            for i, (e, m) in enumerate(zip(expected, measured))] + [
        holds('(k1, k3) in a stable region of Fig. 6.9', '(6.163), (6.168)', 'stable',
              cf.gg_region(k1, k3), cf.gg_region(k1, k3) != 'unstable')]


def check_gg_unstable(ctx: Context) -> list[Check]:
    """6.10: divergence where (6.163)/(6.168) fail, at the rate of the (6.167) roots."""
    t, rpy = _rpy(ctx)
    J = tuple(ctx.principal())
    k1, k3 = cf.gg_k(J)
    roots = cf.roll_yaw_roots(k1, k3, ctx.orbit.rate)
    top = roots[int(np.argmax(roots.real))]
    sigma = float(top.real)
    dev = np.hypot(rpy[:, 0], rpy[:, 2])
    # linear regime: after 5/sigma (the neutral modes are then < 1/150 of the growing one) and
    # before the deviation reaches 300 times its start (0.03 rad for the 1e-4 rad offset)
    large = dev > 300.0 * dev[0]
    t_end = t[np.argmax(large)] if np.any(large) else t[-1]
    window = (t > t[0] + 5.0 / sigma) & (t < t_end)
    idx = np.nonzero(window)[0]
    if abs(top.imag) > 1e-3 * sigma:
        # a growing oscillation: fit the envelope through its local maxima
        idx = [i for i in idx[1:-1] if dev[i] >= dev[i - 1] and dev[i] >= dev[i + 1]]
    measured = analysis.growth_rate(t[idx], dev[idx]) if len(idx) >= 3 else 0.0
    rate = close('divergence rate (largest Re root)', '(6.167)', sigma, measured, 2e-2)
    if len(idx) < 3 and not np.any(large):
        # the session ended before the linear divergence was sampled (see check_spin)
        rate = not_judged(rate, f'session too short: the divergence is fitted from t = '
                          f'{t[0] + 5.0 / sigma:.4g} s (5 / rate) on, over 3 or more samples '
                          f'(local maxima if it oscillates); {len(idx)} there')
    return [holds('(k1, k3) outside the stable regions of Fig. 6.9', '(6.163), (6.168)',
                  'unstable', cf.gg_region(k1, k3), cf.gg_region(k1, k3) == 'unstable'),
            rate,
            holds('diverges (max roll/yaw / initial)', '6.10.2 text', '> 100',
                  f'{float(np.max(dev) / dev[0]):.3g}', float(np.max(dev) / dev[0]) > 100.0)]


def check_gyrostat(ctx: Context) -> list[Check]:
    """6.11: roll/yaw modes of (6.174), (6.176) and the pitch mode of (6.175)."""
    t, rpy = _rpy(ctx)
    J = tuple(ctx.principal())
    wheels = ctx.config.wheels
    pitch = [w for w in wheels if abs(w.axis[1]) > 0.999]
    H0 = -pitch[0].initial_momentum
    js = np.zeros(3)
    for w in wheels:
        js += w.spin_inertia * np.array(w.axis) ** 2
    j_rate = tuple(np.array(J) - js)
    roots = cf.gyrostat_roll_yaw_roots(J, ctx.orbit.rate, H0, J_rate=j_rate)
    expected = sorted({round(abs(r.imag), 15) for r in roots})
    measured = analysis.dominant_frequencies(t, rpy[:, 0], 2)
    out = [close(f'roll/yaw mode {i + 1}', '(6.174), (6.176)', e, m, 1e-3)
           for i, (e, m) in enumerate(zip(expected, measured))]
    out.append(close('pitch mode', '(6.175)',
                     cf.gyrostat_pitch_frequency(J, ctx.orbit.rate, j_rate[1]),
                     analysis.dominant_frequency(t, rpy[:, 1]), 1e-3))
    return out


def check_dual_spinner(ctx: Context) -> list[Check]:
    """6.12: H constant (universal), energy decreasing, nutation damped (prolate, despun)."""
    # the recording has no rotor/damper state: re-integrate the recorded run (same model and
    # inputs, deterministic) to get it, and check that it reproduces the recorded rates
    sim = Simulator(ctx.config)
    energies, nutation = [], []
    hhat = ctx.s.H_N[0] / np.linalg.norm(ctx.s.H_N[0])
    for i, t in enumerate(ctx.s.t):
        while sim.t < t - 1e-9:
            sim.advance_period()
        energies.append(sim.model.kinetic_energy(sim.y))
        b3 = quat.rotate(tuple(ctx.s.q_NB[i]), (0.0, 0.0, 1.0))
        nutation.append(math.acos(max(-1.0, min(1.0, float(np.dot(b3, hhat))))))
    energies = np.array(energies)
    replay = float(np.max(np.abs(np.array(sim.y[sim.layout.omega_BN_B]) - ctx.s.omega[-1])))
    increases = float(np.max(np.diff(energies))) if len(energies) > 1 else 0.0
    return [at_most('re-integration matches the recorded rates (rad/s)', 'determinism', replay,
                    1e-12),
            holds('energy never increases (max step, J)', '6.12: dE/dt = -c zdot^2',
                  '<= 1e-9', f'{increases:.3e}', increases <= 1e-9),
            holds('energy decreased', '6.12', '< E(0)', f'{energies[-1]:.9g}',
                  energies[-1] < energies[0]),
            holds('nutation damped (final / initial)', '6.12 text (platform damper)', '< 0.5',
                  f'{nutation[-1] / nutation[0]:.3g}', nutation[-1] < 0.5 * nutation[0])]


def check_leo_gyrostat(ctx: Context) -> list[Check]:
    """6.10-6.11 demo: wheels idle, so the universal Jacobi check is the book check here."""
    idle = bool(ctx.s.effort.size == 0 or np.all(ctx.s.effort == 0.0))
    row = holds('wheels idle (Jacobi energy applies)', '(6.138), (6.146)', 'idle',
                'idle' if idle else 'driven', idle)
    if not idle:
        row = not_judged(row, 'the wheels were driven: the Jacobi energy is not conserved; the '
                              'law checks judge the session')
    return [row]


SCENARIOS: dict[str, tuple[Callable[[Context], list[Check]], float]] = {
    'principal_axes': (check_principal_axes, 1e-10),
    'axisymmetric_torque_free': (check_axisymmetric, 1e-10),
    'asymmetric_torque_free': (check_asymmetric, 1e-10),
    'spin_major_axis': (check_spin, 1e-10),
    'spin_minor_axis': (check_spin, 1e-10),
    'spin_intermediate_axis': (check_spin, 1e-10),
    # RK4 at dt 0.01 s over 4000 s: the H vector drifts 3.5e-9 (5.6e-8 at dt 0.02 s), measured
    'fuel_slug_6_8e': (check_fuel_slug, 1e-8),
    'fuel_slug_6_8f': (check_fuel_slug, 1e-8),
    'spinning_rocket_6_9a': (check_rocket, 1e-10),
    'spinning_rocket_6_9b': (check_rocket, 1e-10),
    'constant_torque_major_axis': (check_constant_torque_major, 1e-10),
    'constant_torque_intermediate_axis': (check_constant_torque_intermediate, 1e-10),
    'gravity_gradient_pitch': (check_gg_pitch, 1e-9),
    'gravity_gradient_roll_yaw': (check_gg_roll_yaw, 1e-9),
    'gravity_gradient_unstable': (check_gg_unstable, 1e-9),
    'gyrostat_bias_momentum': (check_gyrostat, 1e-9),
    'dual_spinner_damper': (check_dual_spinner, 1e-10),
    'leo_gyrostat': (check_leo_gyrostat, 1e-9),
    'leo_sensors': (sensor_checks.scenario_checks, 1e-9),
}


def run_checks(rec: reader.Recording) -> tuple[Context, list[Check]]:
    """
    All checks for a recording: universal, the laws (every session), the scenario's book checks.

    A scenario without book checks is not a failure: ``ctx.notes`` says so in one line.
    """
    ctx = Context(rec)
    ctx.notes = []
    scenario = rec.scenario
    fn, tol = SCENARIOS.get(scenario, (None, 1e-9))
    ctx.invariant_tol = tol
    out = universal(ctx, tol)
    out.extend(laws.law_checks(ctx))
    if fn is None:
        ctx.notes.append(f'scenario {scenario!r} has no book checks: universal and law checks '
                         'only')
    else:
        out.extend(fn(ctx))
    out.extend(sensor_checks.checks(ctx))
    return ctx, out


def check_recording(path: str | os.PathLike[str], reference: bool | None = None
                    ) -> tuple[Context, list[Check]]:
    """
    Read and check a recording; return ``(ctx, checks)`` (the table ``main`` prints).

    ``reference``: re-integrate with DOP853; None = for every commanded session (the default).
    """
    rec = reader.read(str(path))
    ctx, checks = run_checks(rec)
    checks = count_checks(str(path), rec) + checks
    if reference is None:
        reference = laws.commanded(rec)
    if reference:
        checks += reference_checks(ctx)
    return ctx, checks


def count_checks(path: str, rec: reader.Recording) -> list[Check]:
    """Check a finished bag: counts in metadata.yaml equal the messages in the MCAP."""
    meta = os.path.join(path, 'metadata.yaml') if os.path.isdir(path) else None
    if not meta or not os.path.exists(meta):
        return []
    import yaml
    with open(meta) as f:
        info = yaml.safe_load(f)['rosbag2_bagfile_information']
    counts = {x['topic_metadata']['name']: x['message_count']
              for x in info['topics_with_message_count']}
    actual = {k: len(v) for k, v in rec.messages.items()}
    ok = counts == actual and info['message_count'] == rec.count()
    return [holds('metadata.yaml counts = MCAP messages', 'rosbag2 metadata', sum(counts.values()),
                  rec.count(), ok, 'universal')]


def reference_checks(ctx: Context) -> list[Check]:
    """Re-integrate with DOP853 (rtol 1e-12) from the recorded initial state (--reference)."""
    from attitude_sim.dynamics import integrators
    s = getattr(ctx, 'law_series', ctx.s)   # up to a reset, as the laws
    full, ctx.s = ctx.s, s
    model = ctx.model
    y = ctx.state(0) if ctx.plant.state_recorded else list(ctx.plant.initial_state(s.t[0]))
    worst_att = worst_rate = worst_h = 0.0
    inputs = getattr(ctx, 'inputs', None) or laws.Inputs(ctx)
    tau0 = np.array(ctx.config.body_torque, dtype=float)
    for i in range(len(s.t) - 1):
        partial = 0.0 < inputs.frac_body[i] < 1.0 or inputs.mixed_body[i]
        if ctx.plant.state_recorded and (partial or not inputs.uniform[i]):
            # the inputs change between the interval's integrator steps (a limit reached, a
            # command timing out, a command_latency switch): integrate step by step with each
            # step's inputs (with torque noise: the replayed steps shifted to the recorded
            # period mean, laws.Inputs.u_acting)
            for m in range(inputs.k):
                tau = tuple(tau0 + inputs.body_steps[i, m])
                u = tuple(inputs.u_acting[i, m]) if inputs.nw else ()
                y = integrators.dop853_step(model.rhs, s.t[i] + m * inputs.step_dt, y,
                                            inputs.step_dt, (u, tau), rtol=1e-12, atol=1e-13)
        else:
            args = ctx.plant.arguments(tuple(s.effort[i + 1]), tuple(inputs.tau_B[i]))
            y = integrators.dop853_step(model.rhs, s.t[i], y, s.t[i + 1] - s.t[i], args,
                                        rtol=1e-12, atol=1e-13)
        lay = ctx.plant.layout
        worst_att = max(worst_att, quat.angle_between(tuple(y[lay.q_NB]), tuple(s.q_NB[i + 1])))
        worst_rate = max(worst_rate,
                         float(np.max(np.abs(np.array(y[lay.omega_BN_B]) - s.omega[i + 1]))))
        if ctx.plant.n_wheels:
            worst_h = max(worst_h, float(np.max(np.abs(np.array(y[lay.h_W]) - s.h[i + 1]))))
    ctx.s = full
    return [at_most('reference DOP853: attitude deviation (rad)', 'independent', worst_att, 1e-6,
                    'reference'),
            at_most('reference DOP853: rate deviation (rad/s)', 'independent', worst_rate, 1e-8,
                    'reference'),
            at_most('reference DOP853: wheel momentum deviation (N m s)', 'independent', worst_h,
                    1e-8, 'reference')]


def format_table(checks: Sequence[Check]) -> str:
    """Return the checker's table as text, then a line per row not judged with its reason."""
    head = ('check', 'equation', 'expected', 'measured', 'error', 'tolerance', 'result')
    rows = [head] + [(c.name, c.equation, c.expected, c.measured,
                      f'{c.error:.2e}' if c.judged else '-',
                      f'{c.tolerance:.1e}' if c.judged else '-', c.result) for c in checks]
    widths = [max(len(str(r[i])) for r in rows) for i in range(len(head))]
    lines = ['  '.join(str(v).ljust(w) for v, w in zip(r, widths)) for r in rows]
    lines.insert(1, '  '.join('-' * w for w in widths))
    lines += [f'not judged: {c.name}: {c.reason}' for c in checks if not c.judged]
    return '\n'.join(lines)


def summary(checks: Sequence[Check]) -> str:
    """Return the count line: passed, failed and (if any) not judged."""
    line = f'{sum(c.passed for c in checks)} passed, {sum(c.failed for c in checks)} failed'
    skipped = sum(not c.judged for c in checks)
    return line + (f', {skipped} not judged' if skipped else '')


def main(argv: Sequence[str] | None = None) -> int:
    """Console script ``attitude_sim_check``."""
    ap = argparse.ArgumentParser(prog='attitude_sim_check', description=__doc__.split('\n')[1])
    ap.add_argument('path', help='bag directory or .mcap file')
    ap.add_argument('--report', metavar='DIR', help='write a Markdown report with PNG plots')
    ap.add_argument('--json', metavar='FILE', help='write the results as JSON')
    ap.add_argument('--reference', action='store_true', default=None,
                    help='re-integrate independently (DOP853) and report the deviation '
                    '(default for commanded sessions)')
    ap.add_argument('--no-reference', dest='reference', action='store_false',
                    help='skip the DOP853 re-integration also for a commanded session')
    args = ap.parse_args(argv)
    try:
        rec = reader.read(args.path)
    except (OSError, FileNotFoundError) as e:
        print(f'attitude_sim_check: {e}', file=sys.stderr)
        return 2
    if not rec.messages or not rec.topic('attitude'):
        print(f'attitude_sim_check: {args.path}: no attitude_sim messages '
              f'({rec.error or "empty"})', file=sys.stderr)
        return 1
    try:
        ctx, checks = run_checks(rec)
    except cfg.ConfigError as e:
        print(f'attitude_sim_check: recorded parameters are invalid: {e}', file=sys.stderr)
        return 1
    checks = count_checks(args.path, rec) + checks
    reference = laws.commanded(rec) if args.reference is None else args.reference
    if reference:
        checks += reference_checks(ctx)
    state = 'complete' if rec.complete else f'unfinished ({rec.error or "no footer"})'
    print(f'{args.path}: scenario {rec.scenario!r}, {rec.count()} messages, '
          f'{ctx.s.t[-1] - ctx.s.t[0]:.1f} s simulated, file {state}')
    for note in ctx.notes:
        print(note)
    print(format_table(checks))
    passed = verdict(checks)
    print(summary(checks))
    if args.json:
        with open(args.json, 'w') as f:
            json.dump({'path': args.path, 'scenario': rec.scenario, 'complete': rec.complete,
                       'passed': passed, 'not_judged': sum(not c.judged for c in checks),
                       'checks': [dict(asdict(c), result=c.result) for c in checks]}, f,
                      indent=2)
    if args.report:
        from attitude_sim.check import report
        where = report.write(args.report, ctx, checks)
        print(f'report: {where}')
    return 0 if passed else 1


if __name__ == '__main__':
    sys.exit(main())
