# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The checker's law checks evaluate the one definition of the laws, sample by sample.

:class:`attitude_sim.check.laws.RowLaws` calls :mod:`attitude_sim.dynamics.equations` (and the
quaternion, torque and friction functions it calls) on numpy columns, one entry per recorded
sample. Elementwise numpy arithmetic is the same IEEE operations in the same order as the float
path of ``Gyrostat``; here they are compared entry by entry. ROS-free: no recording needed.
"""

import math

from attitude_sim.check import laws
from attitude_sim.dynamics import batch, dispatch, equations, integrators, invariants, models
from attitude_sim.dynamics import torques
from attitude_sim.kinematics import quaternion as quat
from attitude_sim.orbit.circular import CircularOrbit
import numpy as np
import pytest

S = math.sqrt(2.0 / 3.0)
C = math.sqrt(1.0 / 3.0)
N = 300
EPS = np.finfo(float).eps


def _model():
    """Full inertia, a 4-wheel pyramid with smoothed and sharp Coulomb and viscous friction."""
    wheels = [models.Wheel((S, 0.0, C), 0.05, name='w1', coulomb_friction=5e-4,
                           viscous_friction=2e-6, coulomb_speed=0.5),
              models.Wheel((0.0, S, C), 0.05, name='w2', viscous_friction=3e-6),
              models.Wheel((-S, 0.0, C), 0.04, name='w3', coulomb_friction=1e-3,
                           coulomb_speed=0.0),   # sign(Omega), not tanh
              models.Wheel((0.0, -S, C), 0.06, name='w4', coulomb_friction=2e-4,
                           viscous_friction=1e-6, coulomb_speed=2.0)]
    orbit = CircularOrbit.from_altitude(5e5, inclination=0.9, raan=0.4, arg_latitude=0.3)
    return models.Gyrostat([[100.0, 2.0, -1.0], [2.0, 120.0, 1.5], [-1.0, 1.5, 80.0]], wheels,
                           orbit=orbit, gravity_gradient=True)


def _samples(model, seed=3):
    """N random samples: times, states (rows), wheel and body torques; one wheel at rest."""
    rng = np.random.default_rng(seed)
    nw = model.n_wheels
    t = rng.uniform(0.0, 6000.0, N)
    q = rng.normal(size=(N, 4))
    q /= np.linalg.norm(q, axis=1)[:, None]
    w = rng.normal(scale=0.05, size=(N, 3))
    h = rng.normal(scale=0.5, size=(N, nw))
    phi = rng.uniform(-10.0, 10.0, (N, nw))
    Y = np.hstack([q, w, h, phi])
    # wheel 3 (axis (-S, 0, C)) exactly at rest relative to the body in the first samples:
    # w = (0, w2, 0) and h_3 = 0 give Omega_3 = 0 exactly, where sign(0) = 0
    Y[:5, 4] = Y[:5, 6] = Y[:5, 7 + 2] = 0.0
    U = rng.normal(scale=0.05, size=(N, nw))
    TAU = rng.normal(scale=1e-3, size=(N, 3))
    return t, Y, U, TAU


def _float_rows(fun, *arrays):
    """Apply a float function to each sample (Python floats), stacked as rows."""
    out = [fun(*[a[i].tolist() if np.ndim(a) > 1 else float(a[i]) for a in arrays])
           for i in range(len(arrays[0]))]
    return np.array(out, dtype=float).reshape(len(out), -1)


def _compare(m, t, Y, U, TAU, tol_rhs=0.0, tol_friction=0.0):
    """Assert RowLaws = the float model per sample; tolerances in units of eps x col. scale."""
    b = laws.RowLaws(m.parameters)
    assert b.gg and b.has_friction and b.nw == 4

    def close(got, expected, tol):
        assert got.shape == expected.shape
        if tol == 0.0:
            np.testing.assert_array_equal(got, expected)
        else:
            scale = np.max(np.abs(expected), axis=0)
            assert np.all(np.abs(got - expected) <= tol * EPS * scale), \
                np.max(np.abs(got - expected) / (EPS * scale))
    rhs = b.rhs(t, Y, U, TAU)
    expected = _float_rows(lambda ti, y, u, tau: m.rhs(ti, y, u, tau), t, Y, U, TAU)
    close(rhs, expected, tol_rhs)
    # q and the wheel angles' rates involve no friction: bit for bit in every case
    lay = m.layout
    np.testing.assert_array_equal(rhs[:, lay.q_NB], expected[:, lay.q_NB])
    np.testing.assert_array_equal(rhs[:, lay.wheel_angle], expected[:, lay.wheel_angle])
    fr = b.friction(Y)
    close(fr, _float_rows(m.friction_torques, Y), tol_friction)
    assert np.all(fr[:5, 2] == 0.0) and np.all(fr[5:, 2] != 0.0)   # sign(0) path taken
    np.testing.assert_array_equal(
        b.momentum_N(Y), _float_rows(lambda y: invariants.angular_momentum_N(m, y), Y))
    np.testing.assert_array_equal(b.kinetic_energy(Y), _float_rows(m.kinetic_energy, Y)[:, 0])
    np.testing.assert_array_equal(b.speeds(Y), _float_rows(m.wheel_speeds, Y))
    np.testing.assert_array_equal(
        b.gravity_gradient(t, Y[:, :4]),
        _float_rows(lambda ti, q: m.gravity_gradient_torque_B(ti, q), t, Y[:, :4]))
    np.testing.assert_array_equal(
        laws.qdot(Y[:, :4], Y[:, 4:7]), _float_rows(quat.derivative, Y[:, :4], Y[:, 4:7]))


def test_rows_equal_the_float_gyrostat_bit_for_bit_with_one_tanh(monkeypatch):
    """
    rhs, friction, H_N, T, wheel speeds, M_gg of RowLaws = the float model's, per sample.

    Tolerance 0 (bit for bit) when both paths take the same tanh (numpy's, for floats too):
    the same functions, the same IEEE operations in the same order. np.cos / np.sin give
    libm's results here (checked by the M_gg row, no tolerance).
    """
    monkeypatch.setattr(dispatch, 'tanh', np.tanh)
    m = _model()
    _compare(m, *_samples(m))


@pytest.mark.parametrize('seed', [3, 4])
def test_rows_equal_the_float_gyrostat_to_a_few_ulps(seed):
    """
    The same with libm's tanh on the float path: a few ulps where the friction's tanh enters.

    numpy's float64 tanh (SIMD, SVML on AVX-512) differs from libm's by up to 2 ulps (of
    |tanh| <= 1; measured here on 1e5 arguments: one in five differs, never more than 2 ulps).
    Tolerance 4 eps x each column's largest magnitude (the friction c tanh is below it): the
    2 ulps plus a rounding flip in the sums after it (measured: <= 0.2 eps x scale). Without
    friction every entry is exact (next test).
    """
    m = _model()
    _compare(m, *_samples(m, seed), tol_rhs=4.0, tol_friction=4.0)


def test_rows_without_gravity_gradient_friction_or_wheels():
    """The same equality for a rigid body (no wheels) and a frictionless gyrostat (exact)."""
    rigid = models.Gyrostat([[100.0, 2.0, -1.0], [2.0, 120.0, 1.5], [-1.0, 1.5, 80.0]])
    plain = models.Gyrostat(rigid.J_B, [models.Wheel((0.0, 0.6, 0.8), 0.05)])
    for m in (rigid, plain):
        t, Y, U, TAU = _samples(_model())
        Y = np.hstack([Y[:, :7], Y[:, 7:7 + m.n_wheels], Y[:, 11:11 + m.n_wheels]])
        U = U[:, :m.n_wheels]
        b = laws.RowLaws(m.parameters)
        assert not b.gg and not b.has_friction
        np.testing.assert_array_equal(
            b.rhs(t, Y, U, TAU),
            _float_rows(lambda ti, y, u, tau: m.rhs(ti, y, u, tau), t, Y, U, TAU))
        np.testing.assert_array_equal(b.kinetic_energy(Y), _float_rows(m.kinetic_energy, Y)[:, 0])
        assert not np.any(b.gravity_gradient(t, Y[:, :4]))
        assert b.friction(Y).shape == (N, m.n_wheels) and not np.any(b.friction(Y))


def test_rk4_of_the_integrator_defect_equals_the_float_rk4():
    """
    The Richardson estimate's RK4 (batch.rk4_step on the rows' columns) = rk4_step(model.rhs).

    Bit for bit over 20 steps: batch.rk4_step is the arithmetic of integrators.rk4_step and
    both evaluate equations.gyrostat (renormalising by 1 / |q| alike).
    """
    m = _model()
    t, Y, U, TAU = _samples(m)
    b = laws.RowLaws(m.parameters)
    rows = slice(0, 40)
    held = b.held(U[rows], TAU[rows])
    y = Y[rows].T.copy()
    dt = 0.1
    for k in range(20):
        y = batch.rk4_step(held, t[rows] + k * dt, y, dt)
    for i in range(40):
        yi = Y[i].tolist()
        for k in range(20):
            yi = integrators.rk4_step(m.rhs, float(t[i]) + k * dt, yi, dt,
                                      (U[i].tolist(), TAU[i].tolist()))
        assert y[:, i].tolist() == yi


def test_kinetic_energy_law_is_the_models():
    """equations.gyrostat_kinetic_energy is Gyrostat.kinetic_energy (floats, bit for bit)."""
    m = _model()
    y = m.initial_state(quat.normalize((0.1, 0.2, 0.3, 0.9)), (0.01, -0.02, 0.03),
                        [1.0, -0.3, 0.01, 0.2])
    w, h = y[4:7], y[7:11]
    jr, inv_js = m.J_rate, m.parameters.inv_js
    # written out here in the model's former operation order, the closed form of the docstring
    t = 0.5 * sum(w[i] * jr[i][k] * w[k] for i in range(3) for k in range(3))
    for i in range(4):
        t += 0.5 * h[i] ** 2 * inv_js[i]
    assert m.kinetic_energy(y) == t == equations.gyrostat_kinetic_energy(m.parameters, w, h)
    # and against numpy's quadratic form of the same law (rounding only: 1e-15 relative)
    ref = 0.5 * np.array(w) @ np.array(jr) @ np.array(w) + 0.5 * np.sum(
        np.array(h) ** 2 * np.array(inv_js))
    assert m.kinetic_energy(y) == pytest.approx(ref, rel=1e-15, abs=0.0)


@pytest.mark.parametrize('module,name', [
    (quat, 'derivative'), (quat, 'rotate'), (quat, 'rotate_inverse'),
    (torques, 'gravity_gradient'), (torques, 'friction_torque'),
    (equations, 'gyrostat'), (equations, 'gyrostat_momentum_B'),
    (equations, 'gyrostat_kinetic_energy'), (equations, 'wheel_speed'),
])
def test_the_checker_has_no_law_of_its_own(monkeypatch, module, name):
    """
    Perturb one law where it is defined: the checker's rows change with it.

    A copy of the law inside check/laws.py (quaternion kinematics, rotation, gravity gradient,
    friction, momentum, energy, wheel speed, the gyrostat's rhs) would not see the change.
    """
    m = _model()
    t, Y, U, TAU = _samples(m)
    b = laws.RowLaws(m.parameters)

    def everything():
        return [b.rhs(t, Y, U, TAU), b.momentum_N(Y), b.kinetic_energy(Y), b.speeds(Y),
                b.friction(Y), b.gravity_gradient(t, Y[:, :4]), laws.qdot(Y[:, :4], Y[:, 4:7]),
                laws.rotate(Y[:, :4], Y[:, 4:7])]
    before = everything()
    orig = getattr(module, name)

    def perturbed(*args):
        out = orig(*args)
        if isinstance(out, (tuple, list)) and len(out) == 4 and name == 'gyrostat':
            return (tuple(2.0 * x for x in out[0]),) + tuple(out[1:])
        if isinstance(out, (tuple, list)):
            return type(out)(2.0 * x for x in out)
        return 2.0 * out
    monkeypatch.setattr(module, name, perturbed)
    after = everything()
    changed = [not np.array_equal(a, c) for a, c in zip(before, after)]
    assert any(changed), f'{module.__name__}.{name} is not what the checker evaluates'
    # the row functions that must go through it
    uses = {'derivative': [0, 6], 'rotate': [1, 7], 'rotate_inverse': [5],
            'gravity_gradient': [0, 5], 'friction_torque': [0, 4], 'gyrostat': [0],
            'gyrostat_momentum_B': [0, 1], 'gyrostat_kinetic_energy': [2],
            'wheel_speed': [0, 3, 4]}[name]
    assert all(changed[i] for i in uses), (name, changed)
