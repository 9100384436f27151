# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""The vectorised batch integrator against the scalar models, and the sweeps."""

from attitude_sim import sweep
from attitude_sim.dynamics import batch, codegen, integrators, models
from attitude_sim.dynamics import closed_forms as cf
from attitude_sim.dynamics.state import StateLayout
from attitude_sim.kinematics import quaternion as quat
from attitude_sim.orbit.circular import CircularOrbit
import numpy as np
import pytest

ORBIT = CircularOrbit.from_altitude(500e3, inclination=0.5, raan=0.2)
LAYOUT = StateLayout()


@pytest.mark.slow
def test_batch_rigid_gravity_gradient_equals_the_engines_step_bit_for_bit():
    """
    Each column of the batch is the engine's generated RK4 step of the same spacecraft, exactly.

    Both are generated from ``equations.gyrostat`` with the same RK4 arithmetic: any
    difference (not a tolerance) means one of them no longer runs the one law.
    """
    J = np.array([[100.0, 120.0, 80.0], [300.0, 200.0, 150.0], [50.0, 60.0, 70.0]])
    rng = np.random.default_rng(1)
    y = np.zeros((LAYOUT.size, 3))
    for i in range(3):
        y[LAYOUT.q_NB, i] = quat.normalize(tuple(rng.normal(size=4)))
        y[LAYOUT.omega_BN_B, i] = rng.normal(scale=0.01, size=3)
    b = batch.BatchRigid(J, ORBIT, gravity_gradient=True)
    _, yb = batch.rk4(b, 0.0, y, 1.0, 500)
    for i in range(3):
        m = models.Gyrostat(np.diag(J[i]), orbit=ORBIT, gravity_gradient=True)
        step = codegen.make_rk4_step(m)
        ys = list(y[:, i])
        for k in range(500):
            ys = step(k * 1.0, ys, 1.0, (), (0.0, 0.0, 0.0))
        np.testing.assert_array_equal(yb[:, i], ys)
        # and the generic RK4 of Gyrostat.rhs (floats, zero terms not dropped): rounding
        _, yg = integrators.rk4(m.rhs, 0.0, list(y[:, i]), 1.0, 500)
        np.testing.assert_allclose(yb[:, i], yg, rtol=0, atol=1e-15)


@pytest.mark.slow
def test_batch_axisymmetric_rates_rotate_at_lambda():
    """(6.58): w1, w2 of each batch column at t = 100 s are rotated by lambda t, to 1e-10 rad/s."""
    J3 = np.array([150.0, 50.0, 120.0])
    J, n, w12 = 100.0, 1.0, 0.1
    b = batch.BatchRigid(np.column_stack([np.full(3, J), np.full(3, J), J3]))
    y = np.zeros((LAYOUT.size, 3))
    y[LAYOUT.q_NB.stop - 1] = 1.0
    y[LAYOUT.omega_BN_B] = np.array([[w12], [0.0], [n]])
    t, yb = batch.rk4(b, 0.0, y, 0.01, 10000)
    lam = cf.relative_spin_rate(J, J3, n)
    w1, w2 = cf.axisymmetric_transverse_rates(t, w12, 0.0, lam)
    # RK4 at dt 0.01 s, |lambda| dt <= 0.005: global error ~1e-12 rad/s over 100 s
    np.testing.assert_allclose(yb[LAYOUT.omega_BN_B][0], w1, rtol=0, atol=1e-10)
    np.testing.assert_allclose(yb[LAYOUT.omega_BN_B][1], w2, rtol=0, atol=1e-10)


@pytest.mark.slow
def test_batch_fuel_slug_equals_scalar_model_bit_for_bit():
    """The batch fuel slug is FuelSlug's RK4 (Problem 6.8) exactly: one law, same arithmetic."""
    w1 = np.array([0.1224, 0.125, 0.2])
    b = batch.BatchFuelSlug((2000.0, 1500.0, 1000.0), 18.0, 30.0)
    lay = b.layout
    y = np.zeros((lay.size, 3))
    y[lay.q_NB.stop - 1] = 1.0
    y[lay.omega_BN_B] = np.array([w1, np.zeros(3), np.full(3, 2.99)])
    _, yb = batch.rk4(b, 0.0, y, 0.02, 1000)
    m = models.FuelSlug(np.diag([2000.0, 1500.0, 1000.0]), 18.0, 30.0)
    for i in range(3):
        _, ys = integrators.rk4(m.rhs, 0.0, list(y[:, i]), 0.02, 1000)
        np.testing.assert_array_equal(yb[:, i], ys)


@pytest.mark.slow
def test_gg_sweep_agrees_with_fig_6_9_on_sampled_points():
    """Simulated divergence matches (6.163)/(6.168) at points away from the boundaries."""
    k1 = np.array([0.5, 0.3, 0.5, -0.05, -0.5, 0.6, 0.2])
    k3 = np.array([0.3, 0.5, -0.3, -0.9, 0.5, -0.6, 0.1])
    growth = sweep.gg_stability_map(k1, k3, orbits=8.0, dt=10.0)
    for a, b, g in zip(k1, k3, growth):
        unstable = cf.gg_region(a, b) == 'unstable'
        # offset 1e-6 rad: bounded motions stay within ~10x, divergences exceed 100x
        assert (g > 100.0) == unstable, (a, b, g)
