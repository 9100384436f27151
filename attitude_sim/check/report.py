# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""``attitude_sim_check --report DIR``: Markdown with PNG plots (matplotlib, Agg)."""

from __future__ import annotations

from collections.abc import Sequence
import math
import os
from types import ModuleType
from typing import TYPE_CHECKING

from attitude_sim.dynamics import closed_forms as cf
from attitude_sim.kinematics import euler
import numpy as np
from numpy.typing import NDArray

if TYPE_CHECKING:
    from attitude_sim.check.sensor_checks import SessionContext
    from attitude_sim.check.verdict import Check
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure


def _plt() -> ModuleType:
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    return plt


def _save(fig: Figure, out_dir: str, name: str) -> str:
    path = os.path.join(out_dir, name)
    fig.savefig(path, dpi=90, bbox_inches='tight')
    _plt().close(fig)
    return name


def plot_states(ctx: SessionContext, out_dir: str) -> str:
    """Body rates, roll/pitch/yaw, wheel momenta and applied torques against time."""
    plt = _plt()
    s = ctx.s
    rows = 4 if s.h.size else 2
    fig, axes = plt.subplots(rows, 1, figsize=(9, 2.3 * rows), sharex=True)
    for k, lab in enumerate(('w1', 'w2', 'w3')):
        axes[0].plot(s.t, s.omega[:, k], label=lab)
    axes[0].set_ylabel('omega^{B/N} (rad/s)')
    axes[0].legend(loc='upper right')
    for k, lab in enumerate(('roll', 'pitch', 'yaw')):
        axes[1].plot(s.t, np.degrees(s.rpy[:, k]), label=lab)
    axes[1].set_ylabel('LVLH 1-2-3 (deg)')
    axes[1].legend(loc='upper right')
    if s.h.size:
        for k in range(s.h.shape[1]):
            axes[2].plot(s.t, s.h[:, k], label=ctx.plant.wheel_names[k])
            axes[3].plot(s.t, s.effort[:, k], label=ctx.plant.wheel_names[k])
        axes[2].set_ylabel('h (N m s)')
        axes[3].set_ylabel('applied u (N m)')
        axes[2].legend(loc='upper right')
    axes[-1].set_xlabel('simulated time (s)')
    return _save(fig, out_dir, 'states.png')


def plot_polhode(ctx: SessionContext, out_dir: str) -> str:
    """Return the polhode on the momentum and energy ellipsoids (6.77), (6.78)."""
    plt = _plt()
    J = np.diag(ctx.J)
    w = ctx.s.omega
    h2, t2 = cf.momentum_energy(J, w[0])
    fig = plt.figure(figsize=(6, 6))
    ax = fig.add_subplot(projection='3d')
    u, v = np.mgrid[0:2 * np.pi:40j, 0:np.pi:20j]
    for radii, color in ((np.sqrt(h2) / J, 'tab:blue'), (np.sqrt(t2 / J), 'tab:orange')):
        ax.plot_wireframe(radii[0] * np.cos(u) * np.sin(v), radii[1] * np.sin(u) * np.sin(v),
                          radii[2] * np.cos(v), color=color, alpha=0.15, linewidth=0.5)
    ax.plot(w[:, 0], w[:, 1], w[:, 2], 'k', linewidth=2)
    ax.set_xlabel('w1')
    ax.set_ylabel('w2')
    ax.set_zlabel('w3')
    ax.set_title('polhode on the momentum (blue) and energy (orange) ellipsoids')
    return _save(fig, out_dir, 'polhode.png')


def plot_nutation(ctx: SessionContext, out_dir: str) -> str:
    """Nutation angle and precession of b3 about H (6.61), (6.69)."""
    plt = _plt()
    from attitude_sim.kinematics import quaternion as quat
    s = ctx.s
    hhat = s.H_N[0] / np.linalg.norm(s.H_N[0])
    b3 = np.array([quat.rotate(tuple(q), (0.0, 0.0, 1.0)) for q in s.q_NB])
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    axes[0].plot(s.t, np.degrees(np.arccos(np.clip(b3 @ hhat, -1, 1))))
    axes[0].set_xlabel('t (s)')
    axes[0].set_ylabel('nutation angle (deg)')
    e1 = np.cross(hhat, [1.0, 0.0, 0.0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(hhat, e1)
    axes[1].plot(b3 @ e1, b3 @ e2)
    axes[1].set_aspect('equal')
    axes[1].set_title('tip of b3 seen along H (precession)')
    return _save(fig, out_dir, 'nutation.png')


def plot_epicycloid(ctx: SessionContext, out_dir: str) -> str:
    """Problem 6.9: path of the tip of the symmetry axis in the (theta1, theta2) plane."""
    plt = _plt()
    s = ctx.s
    ang = np.array([euler.euler_from_quaternion((3, 2, 1), tuple(q)) for q in s.q_NB])
    J, J3 = ctx.J[0, 0], ctx.J[2, 2]
    th1, th2 = cf.rocket_linear_angles(s.t - s.t[0], J, J3, s.omega[0, 2],
                                       ctx.config.body_torque[0] / J, s.omega[0, 1])
    fig, ax = plt.subplots(figsize=(6, 6))
    ax.plot(ang[:, 2], ang[:, 1], label='nonlinear (recorded)')
    ax.plot(th1, th2, '--', label='linear (6.104)')
    ax.set_xlabel('theta1 (rad)')
    ax.set_ylabel('theta2 (rad)')
    ax.set_aspect('equal')
    ax.legend()
    return _save(fig, out_dir, 'epicycloid.png')


def _phase_plane_theta(ctx: SessionContext, ax: Axes, x: NDArray[np.float64]) -> None:
    """Fig. 6.6 (Section 6.9.2): trajectories of (6.120), separatrices (6.125), the record."""
    theta = 2.0 * np.unwrap(np.arctan2(x[:, 2], x[:, 1]))
    xx = 2.0 * x[:, 0]
    a2 = x[0, 1] ** 2 + x[0, 2] ** 2  # A^2 of (6.118)
    lo, hi = min(-10.0, theta.min() - 1.0), max(20.0, theta.max() + 1.0)
    top = max(10.0, 1.2 * np.abs(xx).max())
    th, xg = np.meshgrid(np.linspace(lo, hi, 900), np.linspace(-top, top, 500))
    energy = 0.5 * xg ** 2 + a2 * np.cos(th) - 2.0 * th  # (6.120): constant on a trajectory
    ax.contour(th, xg, energy, levels=24, colors='0.75', linewidths=0.5,
               linestyles='solid')
    if a2 > 2.0:  # case 3 of Section 6.9.2: equilibria on the theta axis, (6.124)
        base = math.asin(-2.0 / a2)
        saddles = [base + 2.0 * math.pi * k for k in range(-3, 6)
                   if lo <= base + 2.0 * math.pi * k <= hi]
        centres = [math.pi - base + 2.0 * math.pi * k for k in range(-3, 6)
                   if lo <= math.pi - base + 2.0 * math.pi * k <= hi]
        levels = sorted({a2 * math.cos(t) - 2.0 * t for t in saddles})  # E* of (6.125)
        ax.contour(th, xg, energy, levels=levels, colors='r', linewidths=1.0,
                   linestyles='solid')
        ax.plot(saddles, [0.0] * len(saddles), 'rx', label='unstable equilibria theta*')
        ax.plot(centres, [0.0] * len(centres), 'o', color='tab:blue', markersize=4,
                label='stable equilibria')
    ax.plot(theta, xx, 'k', linewidth=1.5, label='recorded')
    ax.plot(theta[:1], xx[:1], 'ko', markersize=5)
    ax.set_xlim(lo, hi)
    ax.set_xlabel('theta = 2 (theta1 + phi)')
    ax.set_ylabel('x = 2 x1')
    ax.set_title(f'Fig. 6.6: (theta, x) plane, A^2 = {a2:.3g}; red: separatrices (6.125)')
    ax.legend(loc='lower right', fontsize=8)


def _phase_plane_hyperbola(ctx: SessionContext, ax: Axes, x: NDArray[np.float64]) -> None:
    """Section 6.9.3: (6.131) hyperbolas in the (x1, x3) plane; separatrices |x1| = |x3|."""
    top = 1.2 * max(np.abs(x[:, 0]).max(), np.abs(x[:, 2]).max(), 1.0)
    x1, x3 = np.meshgrid(np.linspace(-top, top, 500), np.linspace(-top, top, 500))
    ax.contour(x1, x3, x1 ** 2 - x3 ** 2, levels=16, colors='0.75', linewidths=0.5,
               linestyles='solid')
    ax.plot([-top, top], [-top, top], 'r', linewidth=1.0,
            label='separatrices x3 = +-x1 (Section 6.9.3)')
    ax.plot([-top, top], [top, -top], 'r', linewidth=1.0)
    ax.plot(x[:, 0], x[:, 2], 'k', linewidth=1.5, label='recorded')
    ax.plot(x[:1, 0], x[:1, 2], 'ko', markersize=5)
    ax.set_aspect('equal')
    ax.set_xlabel('x1')
    ax.set_ylabel('x3')
    ax.set_title('(6.131): x1^2 - x3^2 constant (grey: other values)')
    ax.legend(loc='lower right', fontsize=8)


def plot_phase_plane(ctx: SessionContext, out_dir: str, axis: int) -> str:
    """Fig. 6.6 for a torque on the major axis (1); the (6.131) hyperbolas for axis 2."""
    plt = _plt()
    J = tuple(np.diag(ctx.J))
    _, scale, _ = cf.nondimensional_scale(J, ctx.config.body_torque[axis - 1], axis)
    x = ctx.s.omega / np.array(scale)
    fig, ax = plt.subplots(figsize=(8, 5) if axis == 1 else (6, 6))
    if axis == 1:
        _phase_plane_theta(ctx, ax, x)
    else:
        _phase_plane_hyperbola(ctx, ax, x)
    return _save(fig, out_dir, 'phase_plane.png')


def plot_stability(ctx: SessionContext, out_dir: str) -> str:
    """Fig. 6.9: the (k1, k3) plane, the regions of (6.163)/(6.168), the scenario's point."""
    plt = _plt()
    k1s, k3s = np.meshgrid(np.linspace(-1, 1, 801), np.linspace(-1, 1, 801))
    b = 1.0 + 3.0 * k1s + k1s * k3s
    pitch = k1s > k3s                                                    # (6.163)
    roll_yaw = (k1s * k3s > 0.0) & (b > 0.0) & (b * b - 16.0 * k1s * k3s > 0.0)  # (6.168)
    region = np.where(pitch & roll_yaw, np.where(k3s > 0.0, 2, 1), 0)
    fig, ax = plt.subplots(figsize=(6, 6))
    ax.contourf(k1s, k3s, region, levels=[-0.5, 0.5, 1.5, 2.5],
                colors=['white', 'tab:green', 'tab:blue'], alpha=0.5)
    for f, style in ((k1s - k3s, '-'), (b * b - 16.0 * k1s * k3s, '--'), (b, ':')):
        ax.contour(k1s, k3s, f, levels=[0.0], colors='0.3', linewidths=0.8, linestyles=style)
    ax.axhline(0.0, color='0.3', linewidth=0.8)
    ax.axvline(0.0, color='0.3', linewidth=0.8)
    k1, k3 = cf.gg_k(tuple(np.diag(ctx.J)))
    ax.plot([k1], [k3], 'r*', markersize=15, label=f'scenario ({k1:.3f}, {k3:.3f}): '
            f'{cf.gg_region(k1, k3)}')
    ax.plot([], [], '-', color='0.3', label='k1 = k3 (6.163)')
    ax.plot([], [], '--', color='0.3', label='(1 + 3k1 + k1k3)^2 = 16 k1k3 (6.168)')
    ax.plot([], [], ':', color='0.3', label='1 + 3k1 + k1k3 = 0 (6.168)')
    ax.set_xlim(-1, 1)
    ax.set_ylim(-1, 1)
    ax.set_xlabel('k1 = (J2 - J3)/J1')
    ax.set_ylabel('k3 = (J2 - J1)/J3')
    ax.set_title('Fig. 6.9: Lagrange region (blue), DeBra-Delp region (green)')
    ax.legend(loc='lower right', fontsize=7)
    return _save(fig, out_dir, 'stability.png')


def plot_fuel_slug(ctx: SessionContext, out_dir: str) -> str:
    """Problem 6.8: the body-rate components going to a major-axis spin."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(9, 4))
    for k in range(3):
        ax.plot(ctx.s.t, ctx.s.omega[:, k], label=f'w{k + 1}')
    ax.set_xlabel('t (s)')
    ax.set_ylabel('rad/s')
    ax.legend()
    return _save(fig, out_dir, 'fuel_slug.png')


def plot_closed_loop(ctx: SessionContext, out_dir: str) -> str:
    """Commanded session: attitude error from LVLH, commanded vs applied torque, wheel momenta."""
    plt = _plt()
    from attitude_sim.kinematics import quaternion as quat
    from attitude_sim.check import laws
    s = getattr(ctx, 'law_series', ctx.s)   # the inputs cover the samples up to a reset
    inputs = getattr(ctx, 'inputs', None) or laws.Inputs(ctx)
    rows = 3 if s.h.size else 1
    fig, axes = plt.subplots(rows, 1, figsize=(9, 2.6 * rows), sharex=True, squeeze=False)
    axes = axes[:, 0]
    err = np.degrees([quat.angle_between(tuple(q), quat.IDENTITY) for q in s.q_AB])
    axes[0].semilogy(s.t, np.maximum(err, 1e-12))
    axes[0].set_ylabel('attitude error\nfrom LVLH (deg)')
    axes[0].grid(True, which='both', alpha=0.3)
    if s.h.size:
        names = ctx.plant.wheel_names
        for k in range(s.h.shape[1]):
            line, = axes[1].step(s.t[:-1], inputs.u_held[:, k], where='post', linestyle='--',
                                 linewidth=1.0, label=f'{names[k]} commanded')
            axes[1].step(s.t[:-1], s.effort[1:, k], where='post', color=line.get_color(),
                         linewidth=1.6, alpha=0.6, label=f'{names[k]} applied')
            axes[2].plot(s.t, s.h[:, k], color=line.get_color(), label=names[k])
        limits = sorted({w.max_momentum for w in ctx.config.wheels if w.max_momentum > 0.0})
        for lim in limits:
            for sign in (1.0, -1.0):
                axes[2].axhline(sign * lim, color='0.4', linestyle=':', linewidth=0.8)
        axes[1].set_ylabel('wheel torque (N m)')
        axes[1].legend(loc='upper right', fontsize=6, ncol=2)
        axes[2].set_ylabel('wheel momentum\nh (N m s)')
        axes[2].legend(loc='upper right', fontsize=7)
    axes[-1].set_xlabel('simulated time (s)')
    axes[0].set_title('closed loop: dashed = commanded (held), solid = applied; '
                      'dotted = momentum limits')
    return _save(fig, out_dir, 'closed_loop.png')


def plot_allan(ctx: SessionContext, out_dir: str) -> str | None:
    """Gyro Allan deviation of (measured - ideal) per axis, the IEEE 952 line and chi2 band."""
    from attitude_sim.dynamics import sensors
    from attitude_sim.check import sensor_checks
    sc = ctx.config.sensors
    g = sc.gyro if sc is not None else None
    if g is None:
        return None
    _, e, _ = sensor_checks.gyro_errors(ctx, g)
    rows = sensor_checks.allan_table(e, g)
    if not rows:
        return None
    plt = _plt()
    tau = np.array([r[0] for r in rows])
    fig, ax = plt.subplots(figsize=(7, 5))
    for k, lab in enumerate('xyz'):
        ax.loglog(tau, np.sqrt([r[1][k] for r in rows]), 'o-', ms=3, label=f'measured {lab}')
    fine = np.geomspace(tau[0], tau[-1], 100)
    model = np.sqrt(sensors.allan_variance_model(g.arw, g.rrw, fine)
                    + g.quantization ** 2 * g.period / (12.0 * fine))
    ax.loglog(fine, model, 'k-', lw=1.5,
              label=f'model: ARW {g.arw:.3g} rad/s^0.5, RRW {g.rrw:.3g} rad/s^1.5')
    ax.fill_between(tau, np.sqrt([r[3] for r in rows]), np.sqrt([r[4] for r in rows]),
                    color='0.8', label=f'chi2 {1 - sensor_checks.ALPHA:.4f} band')
    ax.set_xlabel('tau (s)')
    ax.set_ylabel('Allan deviation (rad/s)')
    ax.set_title('gyro: slope -1/2 (ARW), +1/2 (RRW); IEEE Std 952')
    ax.grid(True, which='both', alpha=0.3)
    ax.legend(fontsize=7)
    return _save(fig, out_dir, 'allan.png')


def write(out_dir: str, ctx: SessionContext, checks: Sequence[Check]) -> str:
    """Write ``report.md`` and its plots into out_dir; return the report's path."""
    os.makedirs(out_dir, exist_ok=True)
    scen = ctx.rec.scenario
    plots = [plot_states(ctx, out_dir)]
    if scen in ('asymmetric_torque_free', 'principal_axes') or scen.startswith('spin_'):
        if np.count_nonzero(ctx.J - np.diag(np.diag(ctx.J))) == 0:
            plots.append(plot_polhode(ctx, out_dir))
    if scen in ('axisymmetric_torque_free', 'dual_spinner_damper'):
        plots.append(plot_nutation(ctx, out_dir))
    if scen.startswith('spinning_rocket'):
        plots.append(plot_epicycloid(ctx, out_dir))
    if scen == 'constant_torque_major_axis':
        plots.append(plot_phase_plane(ctx, out_dir, 1))
    if scen == 'constant_torque_intermediate_axis':
        plots.append(plot_phase_plane(ctx, out_dir, 2))
    if scen.startswith('gravity_gradient') or scen in ('leo_gyrostat', 'gyrostat_bias_momentum'):
        plots.append(plot_stability(ctx, out_dir))
    if scen.startswith('fuel_slug'):
        plots.append(plot_fuel_slug(ctx, out_dir))
    from attitude_sim.check import laws
    if laws.commanded(ctx.rec):
        plots.append(plot_closed_loop(ctx, out_dir))
    sc = ctx.config.sensors
    if sc is not None and sc.gyro is not None and (sc.gyro.arw or sc.gyro.rrw):
        plots += [p for p in [plot_allan(ctx, out_dir)] if p]
    from attitude_sim.check.verdict import verdict
    passed = verdict(checks)
    lines = [f'# attitude_sim check: {scen}', '',
             f'Recording: `{ctx.rec.path}` ({ctx.rec.count()} messages, '
             f'{"complete" if ctx.rec.complete else "unfinished"}).', '',
             f'Result: **{"PASS" if passed else "FAIL"}**', '',
             *[f'{note}.' for note in getattr(ctx, 'notes', [])],
             *([''] if getattr(ctx, 'notes', []) else []),
             '| check | equation | expected | measured | error | tolerance | result |',
             '| --- | --- | --- | --- | --- | --- | --- |']
    for c in checks:
        err, tol = (f'{c.error:.2e}', f'{c.tolerance:.1e}') if c.judged else ('-', '-')
        lines.append(f'| {c.name} | {c.equation} | {c.expected} | {c.measured} | '
                     f'{err} | {tol} | {c.result} |')
    lines.append('')
    skipped = [c for c in checks if not c.judged]
    if skipped:
        lines += [f'- not judged: {c.name}: {c.reason}' for c in skipped] + ['']
    for p in plots:
        lines += [f'![{p}]({p})', '']
    path = os.path.join(out_dir, 'report.md')
    with open(path, 'w') as f:
        f.write('\n'.join(lines))
    return path
