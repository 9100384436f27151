# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""The vectorised batch integrator against the scalar models, and the sweeps."""

from attitude_sim import sweep
from attitude_sim.dynamics import batch, integrators, models
from attitude_sim.dynamics import closed_forms as cf
from attitude_sim.kinematics import quaternion as quat
from attitude_sim.orbit.circular import CircularOrbit
import numpy as np

ORBIT = CircularOrbit.from_altitude(500e3, inclination=0.5, raan=0.2)


def test_batch_rigid_gravity_gradient_equals_scalar_model():
    """The batch rigid body with gravity gradient equals Gyrostat (no wheels) to 1e-13."""
    J = np.array([[100.0, 120.0, 80.0], [300.0, 200.0, 150.0], [50.0, 60.0, 70.0]])
    rng = np.random.default_rng(1)
    y = np.zeros((7, 3))
    for i in range(3):
        y[0:4, i] = quat.normalize(tuple(rng.normal(size=4)))
        y[4:7, i] = rng.normal(scale=0.01, size=3)
    b = batch.BatchRigid(J, ORBIT, gravity_gradient=True)
    _, yb = batch.rk4(b, 0.0, y, 1.0, 500)
    for i in range(3):
        m = models.Gyrostat(np.diag(J[i]), orbit=ORBIT, gravity_gradient=True)
        _, ys = integrators.rk4(m.rhs, 0.0, list(y[:, i]), 1.0, 500)
        np.testing.assert_allclose(yb[:, i], ys, rtol=0, atol=1e-13)


def test_batch_fuel_slug_equals_scalar_model():
    """The batch fuel slug reproduces FuelSlug (Problem 6.8) to 1e-12 per state over 20 s."""
    w1 = np.array([0.1224, 0.125, 0.2])
    b = batch.BatchFuelSlug((2000.0, 1500.0, 1000.0), 18.0, 30.0)
    y = np.zeros((10, 3))
    y[3] = 1.0
    y[4] = w1
    y[6] = 2.99
    _, yb = batch.rk4(b, 0.0, y, 0.02, 1000)
    m = models.FuelSlug(np.diag([2000.0, 1500.0, 1000.0]), 18.0, 30.0)
    for i in range(3):
        _, ys = integrators.rk4(m.rhs, 0.0, list(y[:, i]), 0.02, 1000)
        np.testing.assert_allclose(yb[:, i], ys, rtol=0, atol=1e-12)


def test_gg_sweep_agrees_with_fig_6_9_on_sampled_points():
    """Simulated divergence matches (6.163)/(6.168) at points away from the boundaries."""
    k1 = np.array([0.5, 0.3, 0.5, -0.05, -0.5, 0.6, 0.2])
    k3 = np.array([0.3, 0.5, -0.3, -0.9, 0.5, -0.6, 0.1])
    growth = sweep.gg_stability_map(k1, k3, orbits=8.0, dt=10.0)
    for a, b, g in zip(k1, k3, growth):
        unstable = cf.gg_region(a, b) == 'unstable'
        # offset 1e-6 rad: bounded motions stay within ~10x, divergences exceed 100x
        assert (g > 100.0) == unstable, (a, b, g)
