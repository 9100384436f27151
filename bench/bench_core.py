# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""Core benchmark: microseconds per RK4 step (median of repeats, min-max shown)."""

import statistics
import time

from attitude_sim import config
from attitude_sim.dynamics import integrators, models
from attitude_sim.orbit.circular import CircularOrbit
import numpy as np

J_LEO = [[120.0, 2.0, -1.5], [2.0, 100.0, 0.8], [-1.5, 0.8, 80.0]]


def params_file(path):
    """Return a ROS params file's parameters flattened to dotted names."""
    return config.read_params_file(path)


def cases():
    """Return (name, rhs, y0, args, model) of the benchmarked models."""
    orbit = CircularOrbit.from_altitude(500e3)
    wheels = [models.Wheel(a, 0.05) for a in ((1.0, 0, 0), (0, 1.0, 0), (0, 0, 1.0))]
    rigid = models.Gyrostat(J_LEO)
    gyro = models.Gyrostat(J_LEO, wheels, orbit=orbit, gravity_gradient=True)
    gyro_p = models.Gyrostat(np.diag([100.0, 120.0, 80.0]), wheels, orbit=orbit,
                             gravity_gradient=True)
    slug = models.FuelSlug(np.diag([2000.0, 1500.0, 1000.0]), 18.0, 30.0)
    q0 = orbit.q_NA(0.0)
    u = ((0.001, 0.0, -0.001), (0.0, 0.0, 0.0))
    return [
        ('rigid body (full J)', rigid.rhs, rigid.initial_state(q0, (0.01, -0.02, 0.03)),
         ((), (0.0, 0.0, 0.0)), rigid),
        ('gyrostat, 3 wheels, gravity gradient, full J', gyro.rhs,
         gyro.initial_state(q0, (0.001, -orbit.rate, 0.0), h=(0.1, -0.2, 0.05)), u, gyro),
        ('gyrostat, 3 wheels, gravity gradient, principal J (leo_gyrostat)', gyro_p.rhs,
         gyro_p.initial_state(q0, (0.001, -orbit.rate, 0.0), h=(0.1, -0.2, 0.05)), u, gyro_p),
        ('fuel slug (Problem 6.8)', slug.rhs, slug.initial_state(q0, (0.1224, 0.0, 2.99)), (),
         slug),
    ]


def time_steps(rhs, y0, args, steps=20000, dt=0.1, repeats=7):
    """Return per-step microseconds of each repeat."""
    out = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        integrators.rk4(rhs, 0.0, y0, dt, steps, args=args)
        out.append((time.perf_counter() - t0) / steps * 1e6)
    return out


def main():
    """Print a Markdown table of microseconds per RK4 step."""
    rows = ['| model | us per RK4 step, median (min-max) |', '| --- | --- |']
    for name, rhs, y0, args, _ in cases():
        us = time_steps(rhs, y0, args)
        rows.append(f'| {name} | {statistics.median(us):.2f} ({min(us):.2f}-{max(us):.2f}) |')
    print('\n'.join(rows))
    return rows


if __name__ == '__main__':
    main()
