# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The book checks: the closed forms of Wie Chapter 6, selected by the recorded ``scenario``.

:data:`SCENARIOS` maps a scenario to its checks and its tolerance of the invariant's drift.
Every expected value is computed from the recorded parameters and the book's closed forms;
every measured value from the recorded messages.
"""

from __future__ import annotations

from collections.abc import Callable
import math

from attitude_sim import analysis
from attitude_sim.check import environment_checks, sensor_checks
from attitude_sim.check.context import Context
from attitude_sim.check.verdict import at_most, Check, close, holds, not_judged
from attitude_sim.dynamics import closed_forms as cf
from attitude_sim.dynamics import equations
from attitude_sim.dynamics import inertia as inertia_mod
from attitude_sim.engine import Simulator
from attitude_sim.kinematics import euler
from attitude_sim.kinematics import quaternion as quat
import numpy as np
from numpy.typing import NDArray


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
    'leo_environment': (environment_checks.scenario_checks, 1e-9),
}
