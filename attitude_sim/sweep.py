# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
``attitude_sim_sweep``: Monte Carlo / grid sweeps with the vectorised batch integrator.

- ``fuel-slug``: the Problem 6.8 polarity map: final sign of w1 over a grid of initial w1
  (w(0) = (w1, 0, 2.99) rad/s), the book's two cases included.
- ``gg-stability``: Fig. 6.9 by simulation: every (k1, k3) of a grid simulated from a small
  attitude offset for some orbits; divergence compared with the analytic regions (6.163),
  (6.168).

Both take ``--dask``: the vectorised batch is cut into chunks of ``--chunk`` spacecraft, one
Dask task each, on a LocalCluster (``--workers N``) or an existing cluster
(``--scheduler ADDRESS``), for M >= 1e6 spacecraft. Each spacecraft's integration is
independent of the others (element-wise numpy arithmetic), so the chunked result equals the
one-process result exactly, bit for bit (tested).
"""

import argparse
import math
import os
import sys
import time

from attitude_sim.dynamics import batch
from attitude_sim.dynamics import closed_forms as cf
from attitude_sim.orbit.circular import CircularOrbit
import numpy as np


def _identity(m, n_state):
    y = np.zeros((n_state, m))
    y[3] = 1.0
    return y


def fuel_slug_map(w1_values, t_end=4000.0, dt=0.02):
    """Return the final (w1, w2, w3) for each initial w1 of Problem 6.8's spacecraft."""
    w1 = np.asarray(w1_values, dtype=float)
    model = batch.BatchFuelSlug((2000.0, 1500.0, 1000.0), 18.0, 30.0)
    y = _identity(len(w1), 10)
    rate = model.layout.omega_BN_B
    y[rate.start] = w1
    y[rate.start + 2] = 2.99
    _, y = batch.rk4(model, 0.0, y, dt, int(round(t_end / dt)))
    return y[rate].T


def gg_stability_map(k1, k3, orbits=10.0, dt=10.0, offset=1e-6, orbit=None):
    """
    Growth of the attitude deviation from LVLH for each (k1, k3) point over ``orbits``.

    Returns the largest deviation divided by the initial one (``offset`` rad about each axis):
    of order 1 (up to ~10 where nearly degenerate modes amplify transiently) for a bounded,
    linearly stable motion; ``exp(sigma T)`` for a divergence at rate sigma over the time T,
    until it saturates near pi (so a small offset leaves room).
    """
    from attitude_sim.kinematics import quaternion as quat
    orbit = orbit or CircularOrbit.from_altitude(500e3)
    k1 = np.asarray(k1, dtype=float)
    k3 = np.asarray(k3, dtype=float)
    J = np.array([cf.inertia_from_gg_k(a, b, 100.0) for a, b in zip(k1, k3)])
    model = batch.BatchRigid(J, orbit, gravity_gradient=True)
    m = len(k1)
    q_AB = quat.from_rotation_vector((offset, offset, offset))
    q_NB = quat.multiply(orbit.q_NA(0.0), q_AB)
    w = quat.rotate_inverse(q_AB, orbit.omega_AN_A())
    y = np.zeros((model.layout.size, m))
    y[model.layout.q_NB] = np.array(q_NB)[:, None]
    y[model.layout.omega_BN_B] = np.array(w)[:, None]
    start = 2.0 * math.asin(min(1.0, math.sqrt(3.0) * math.sin(0.5 * offset)))
    worst = np.zeros(m)
    steps = int(round(orbits * orbit.period / dt))

    def track(t, yy):
        # q_AB = q_NA^* q_NB, the quaternion module's product on numpy rows
        q_NB = tuple(yy[model.layout.q_NB])
        dx, dy, dz, dw = quat.multiply(quat.conjugate(orbit.q_NA(t)), q_NB)
        ang = 2.0 * np.arctan2(np.sqrt(dx * dx + dy * dy + dz * dz), np.abs(dw))
        np.maximum(worst, ang, out=worst)

    batch.rk4(model, 0.0, y, dt, steps, callback=track, every=10)
    return worst / start


def gg_chunk(k1, k3, orbits, dt):
    """
    One chunk of the gg-stability sweep: (growth, sigma / n, analytically unstable).

    ``sigma`` is the largest analytic growth rate of (6.163)/(6.168) (roll/yaw roots, pitch
    divergence), divided by the orbit rate n.
    """
    growth = gg_stability_map(k1, k3, orbits, dt)
    n = CircularOrbit.from_altitude(500e3).rate
    sigma = np.array([max(float(np.max(cf.roll_yaw_roots(a, b, n).real)),
                          math.sqrt(max(0.0, 3.0 * n * n * (cf.inertia_from_gg_k(a, b)[2]
                                                            - cf.inertia_from_gg_k(a, b)[0])
                                        / cf.inertia_from_gg_k(a, b)[1])))
                      for a, b in zip(k1, k3)]) / n
    analytic_unstable = np.array([cf.gg_region(a, b) == 'unstable' for a, b in zip(k1, k3)],
                                 dtype=bool)
    return growth, sigma, analytic_unstable


def chunked(fn, arrays, chunk, *args, scheduler=None, workers=None):
    """
    Apply ``fn(*slices, *args)`` to consecutive chunks of ``arrays`` as Dask tasks.

    ``fn`` returns an array or a tuple of arrays (one value per spacecraft); the chunks' results
    are concatenated in order. Runs on a LocalCluster of ``workers`` processes (1 thread each)
    unless ``scheduler`` names an existing one.
    """
    import logging

    from distributed import Client, LocalCluster
    m = len(arrays[0])
    bounds = [(a, min(m, a + chunk)) for a in range(0, m, chunk)]
    cluster = None
    if scheduler:
        client = Client(scheduler, timeout='30s')
    else:
        cluster = LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1,
                               processes=True, dashboard_address=None,
                               silence_logs=logging.ERROR)
        client = Client(cluster)
    try:
        futures = [client.submit(fn, *[x[a:b] for x in arrays], *args, pure=False)
                   for a, b in bounds]
        parts = client.gather(futures)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    if isinstance(parts[0], tuple):
        return tuple(np.concatenate([p[k] for p in parts]) for k in range(len(parts[0])))
    return np.concatenate(parts)


def _grid(n):
    v = np.linspace(-0.95, 0.95, n)
    k1, k3 = np.meshgrid(v, v)
    return k1.ravel(), k3.ravel()


def run_gg(args):
    """Fig. 6.9 by simulation against the analytic regions."""
    k1, k3 = _grid(args.grid)
    t0 = time.perf_counter()
    if args.dask:
        growth, sigma, analytic_unstable = chunked(
            gg_chunk, (k1, k3), args.chunk, args.orbits, args.dt, scheduler=args.scheduler,
            workers=args.workers)
    else:
        growth, sigma, analytic_unstable = gg_chunk(k1, k3, args.orbits, args.dt)
    wall = time.perf_counter() - t0
    simulated_unstable = growth > args.threshold
    # near a boundary the growth over a few orbits is too slow to show: 0 < sigma/n < margin
    margin = (1.2 * math.log(args.threshold) / (2.0 * math.pi * args.orbits)
              if args.margin is None else args.margin)
    decided = ~(analytic_unstable & (sigma < margin))
    agree = (analytic_unstable == simulated_unstable) & decided
    steps = int(round(args.orbits * CircularOrbit.from_altitude(500e3).period / args.dt))
    print(f'{len(k1)} spacecraft x {steps} RK4 steps in {wall:.1f} s (analysis included): '
          f'{len(k1) * steps / wall:,.0f} spacecraft-steps/s')
    print(f'agreement with (6.163)/(6.168) where decidable: {agree.sum()} / {decided.sum()} '
          f'({100.0 * agree.sum() / decided.sum():.1f} %); '
          f'{(~decided).sum()} points within the slow-growth margin left out')
    if args.out:
        _plot_gg(args.out, k1, k3, simulated_unstable, decided)
    return 0 if agree.sum() == decided.sum() else 1


def _plot_gg(out, k1, k3, unstable, decided):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    os.makedirs(out, exist_ok=True)
    fig, ax = plt.subplots(figsize=(6, 6))
    g = np.linspace(-1, 1, 301)
    K1, K3 = np.meshgrid(g, g)
    reg = np.vectorize(lambda a, b: {'lagrange': 2, 'debra_delp': 1}.get(cf.gg_region(a, b), 0))
    ax.contourf(K1, K3, reg(K1, K3), levels=[-0.5, 0.5, 1.5, 2.5],
                colors=['white', 'tab:green', 'tab:blue'], alpha=0.4)
    ax.plot(k1[~unstable & decided], k3[~unstable & decided], 'k.', markersize=3,
            label='simulated: bounded')
    ax.plot(k1[unstable & decided], k3[unstable & decided], 'rx', markersize=3,
            label='simulated: diverged')
    ax.set_xlabel('k1')
    ax.set_ylabel('k3')
    ax.set_title('Fig. 6.9 by simulation (shading: analytic regions)')
    ax.legend(loc='lower right')
    fig.savefig(os.path.join(out, 'gg_stability.png'), dpi=90, bbox_inches='tight')
    plt.close(fig)


def run_slug(args):
    """Problem 6.8 polarity map."""
    w1 = np.unique(np.concatenate([np.linspace(args.w1_min, args.w1_max, args.points),
                                   [0.1224, 0.125]]))
    t0 = time.perf_counter()
    if args.dask:
        final = chunked(fuel_slug_map, (w1,), args.chunk, args.t_end, args.dt,
                        scheduler=args.scheduler, workers=args.workers)
    else:
        final = fuel_slug_map(w1, args.t_end, args.dt)
    wall = time.perf_counter() - t0
    for a, f in zip(w1, final):
        if a in (0.1224, 0.125) or args.verbose:
            print(f'w1(0) = {a:.5f} -> w = ({f[0]:+.4f}, {f[1]:+.1e}, {f[2]:+.1e})')
    pos = final[:, 0] > 0
    print(f'{len(w1)} spacecraft in {wall:.1f} s; {pos.sum()} end at +1.5, '
          f'{(~pos).sum()} at -1.5; polarity changes {int(np.sum(pos[1:] != pos[:-1]))} times')
    if args.out:
        import matplotlib
        matplotlib.use('Agg')
        import matplotlib.pyplot as plt
        os.makedirs(args.out, exist_ok=True)
        fig, ax = plt.subplots(figsize=(8, 3))
        ax.plot(w1, final[:, 0], 'k.')
        ax.set_xlabel('initial w1 (rad/s), w(0) = (w1, 0, 2.99)')
        ax.set_ylabel('final w1 (rad/s)')
        ax.set_title('Problem 6.8: final spin polarity')
        fig.savefig(os.path.join(args.out, 'fuel_slug_polarity.png'), dpi=90,
                    bbox_inches='tight')
        plt.close(fig)
    book = {round(a, 4): f[0] for a, f in zip(w1, final)}
    return 0 if book[0.1224] < 0 < book[0.125] else 1


def main(argv=None):
    """Console script ``attitude_sim_sweep``."""
    ap = argparse.ArgumentParser(prog='attitude_sim_sweep', description=__doc__.split('\n')[1])
    sub = ap.add_subparsers(dest='cmd', required=True)
    s = sub.add_parser('fuel-slug', help='Problem 6.8 polarity map')
    s.add_argument('--w1-min', type=float, default=0.10)
    s.add_argument('--w1-max', type=float, default=0.15)
    s.add_argument('--points', type=int, default=51)
    s.add_argument('--t-end', type=float, default=4000.0)
    s.add_argument('--dt', type=float, default=0.02)
    s.add_argument('--out')
    s.add_argument('--verbose', action='store_true')
    g = sub.add_parser('gg-stability', help='Fig. 6.9 by simulation')
    g.add_argument('--grid', type=int, default=41, help='points per axis in [-0.95, 0.95]')
    g.add_argument('--orbits', type=float, default=10.0)
    g.add_argument('--dt', type=float, default=10.0)
    g.add_argument('--threshold', type=float, default=100.0,
                   help='diverged if the largest deviation exceeds this times the offset')
    g.add_argument('--margin', type=float, default=None,
                   help='leave out unstable points whose growth rate / n is below this '
                        '(default: 1.2 ln(threshold) / (2 pi orbits), too slow to show)')
    g.add_argument('--out')
    for p in (s, g):
        p.add_argument('--dask', action='store_true',
                       help='chunk the batch over Dask tasks (LocalCluster unless --scheduler)')
        p.add_argument('--chunk', type=int, default=100000, help='spacecraft per Dask task')
        p.add_argument('--workers', type=int, help='LocalCluster workers (default: CPUs)')
        p.add_argument('--scheduler', metavar='ADDRESS', help='an existing Dask scheduler')
    args = ap.parse_args(argv)
    if args.chunk < 1:
        ap.error('--chunk must be >= 1')
    return run_slug(args) if args.cmd == 'fuel-slug' else run_gg(args)


if __name__ == '__main__':
    sys.exit(main())
