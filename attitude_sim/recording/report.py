# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""``attitude_sim_check --report DIR``: Markdown with PNG plots (matplotlib, Agg)."""

import math
import os

from attitude_sim.dynamics import closed_forms as cf
from attitude_sim.kinematics import euler
import numpy as np


def _plt():
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    return plt


def _save(fig, out_dir, name):
    path = os.path.join(out_dir, name)
    fig.savefig(path, dpi=90, bbox_inches='tight')
    _plt().close(fig)
    return name


def plot_states(ctx, out_dir):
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
            axes[2].plot(s.t, s.h[:, k], label=ctx.sim.wheel_names[k])
            axes[3].plot(s.t, s.effort[:, k], label=ctx.sim.wheel_names[k])
        axes[2].set_ylabel('h (N m s)')
        axes[3].set_ylabel('applied u (N m)')
        axes[2].legend(loc='upper right')
    axes[-1].set_xlabel('simulated time (s)')
    return _save(fig, out_dir, 'states.png')


def plot_polhode(ctx, out_dir):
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


def plot_nutation(ctx, out_dir):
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


def plot_epicycloid(ctx, out_dir):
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


def plot_phase_plane(ctx, out_dir, axis):
    """Fig. 6.6: the (theta, x) phase plane with the separatrices through theta*."""
    plt = _plt()
    J = tuple(np.diag(ctx.J))
    _, scale, _ = cf.nondimensional_scale(J, ctx.config.body_torque[axis - 1], axis)
    x = ctx.s.omega / np.array(scale)
    fig, ax = plt.subplots(figsize=(7, 5))
    if axis == 1:
        theta = 2.0 * np.unwrap(np.arctan2(x[:, 2], x[:, 1]))
        ax.plot(theta, 2.0 * x[:, 0], 'k', label='recorded')
        a2 = x[0, 1] ** 2 + x[0, 2] ** 2
        if a2 > 2.0:
            grid = np.linspace(theta.min() - 2, theta.max() + 2, 800)
            for k in range(-2, 4):
                ts = math.asin(-2.0 / a2) + 2 * math.pi * k
                e_star = a2 * math.cos(ts) - 2 * ts
                xx2 = 2.0 * (e_star - a2 * np.cos(grid) + 2 * grid)
                ok = xx2 >= 0
                ax.plot(grid[ok], np.sqrt(xx2[ok]), 'r', linewidth=0.6)
                ax.plot(grid[ok], -np.sqrt(xx2[ok]), 'r', linewidth=0.6)
        ax.set_xlabel('theta = 2 (theta1 + phi)')
        ax.set_ylabel('x = 2 x1')
        ax.set_title('Fig. 6.6 phase plane (red: separatrices (6.125))')
    else:
        ax.plot(x[:, 0], x[:, 2], 'k')
        ax.set_xlabel('x1')
        ax.set_ylabel('x3')
        ax.set_title('(6.131) hyperbola in the (x1, x3) plane')
    ax.set_ylim(max(ax.get_ylim()[0], -12), min(ax.get_ylim()[1], 12))
    return _save(fig, out_dir, 'phase_plane.png')


def plot_stability(ctx, out_dir):
    """Fig. 6.9: the (k1, k3) plane, analytic regions, and the scenario's point."""
    plt = _plt()
    k1s, k3s = np.meshgrid(np.linspace(-1, 1, 301), np.linspace(-1, 1, 301))
    region = np.vectorize(lambda a, b: {'lagrange': 2, 'debra_delp': 1}.get(cf.gg_region(a, b), 0))
    fig, ax = plt.subplots(figsize=(6, 6))
    ax.contourf(k1s, k3s, region(k1s, k3s), levels=[-0.5, 0.5, 1.5, 2.5],
                colors=['white', 'tab:green', 'tab:blue'], alpha=0.5)
    k1, k3 = cf.gg_k(tuple(np.diag(ctx.J)))
    ax.plot([k1], [k3], 'r*', markersize=15, label=f'scenario ({k1:.3f}, {k3:.3f})')
    ax.set_xlabel('k1 = (J2 - J3)/J1')
    ax.set_ylabel('k3 = (J2 - J1)/J3')
    ax.set_title('Fig. 6.9: Lagrange (blue), DeBra-Delp (green)')
    ax.legend()
    return _save(fig, out_dir, 'stability.png')


def plot_fuel_slug(ctx, out_dir):
    """Problem 6.8: the body-rate components going to a major-axis spin."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(9, 4))
    for k in range(3):
        ax.plot(ctx.s.t, ctx.s.omega[:, k], label=f'w{k + 1}')
    ax.set_xlabel('t (s)')
    ax.set_ylabel('rad/s')
    ax.legend()
    return _save(fig, out_dir, 'fuel_slug.png')


def write(out_dir, ctx, checks):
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
    passed = all(c.passed for c in checks)
    lines = [f'# attitude_sim check: {scen}', '',
             f'Recording: `{ctx.rec.path}` ({ctx.rec.count()} messages, '
             f'{"complete" if ctx.rec.complete else "unfinished"}).', '',
             f'Result: **{"PASS" if passed else "FAIL"}**', '',
             '| check | equation | expected | measured | error | tolerance | result |',
             '| --- | --- | --- | --- | --- | --- | --- |']
    for c in checks:
        lines.append(f'| {c.name} | {c.equation} | {c.expected} | {c.measured} | '
                     f'{c.error:.2e} | {c.tolerance:.1e} | {"PASS" if c.passed else "FAIL"} |')
    lines.append('')
    for p in plots:
        lines += [f'![{p}]({p})', '']
    path = os.path.join(out_dir, 'report.md')
    with open(path, 'w') as f:
        f.write('\n'.join(lines))
    return path
