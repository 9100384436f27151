# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""Inertia, orbit, torques, models, integrators and invariants against closed forms."""

import math
from types import SimpleNamespace

from attitude_sim.dynamics import codegen, inertia, integrators, invariants, models, torques
from attitude_sim.dynamics.state import StateLayout
from attitude_sim.kinematics import quaternion as quat
from attitude_sim.orbit.circular import CircularOrbit, MU_EARTH, R_EARTH
import numpy as np
import pytest

J_BOOK_6_3 = [[1500.0, 0.0, -1000.0], [0.0, 2700.0, 0.0], [-1000.0, 0.0, 3000.0]]
J_LEO = [[120.0, 2.0, -1.5], [2.0, 100.0, 0.8], [-1.5, 0.8, 80.0]]
J_STABLE = [[100.0, 1.0, -0.5], [1.0, 120.0, 0.3], [-0.5, 0.3, 80.0]]
LEO = CircularOrbit.from_altitude(500e3, inclination=0.9, raan=0.4, arg_latitude=0.3)


W = StateLayout().omega_BN_B


def generated_rk4(model, y0, dt, steps, u=None, tau=(0.0, 0.0, 0.0), t0=0.0):
    """Run the engine's hot path, the step generated for ``model``, from t0; return (t, y)."""
    step = codegen.make_rk4_step(model)
    u = (0.0,) * model.n_wheels if u is None else u
    y = list(y0)
    for k in range(steps):
        y = step(t0 + k * dt, y, dt, u, tau)
    return t0 + steps * dt, y


def three_wheels(js=0.05):
    """Three orthogonal wheels with a skewed fourth-free layout (tests arbitrary axes)."""
    return [models.Wheel((1.0, 0.0, 0.0), js, name='x'),
            models.Wheel((0.0, 1.0, 0.0), js, name='y'),
            models.Wheel((0.0, 0.6, 0.8), js, name='skew')]


# --- inertia ---

def test_principal_axes_example_6_3():
    """Section 6.3 example: moments 1000, 2700, 3500 and the book's C of (6.35)."""
    moments, c = inertia.principal_axes(J_BOOK_6_3)
    np.testing.assert_allclose(moments, [1000.0, 2700.0, 3500.0], rtol=1e-13)
    r5 = math.sqrt(5.0)
    book_c = [[2 / r5, 0, 1 / r5], [0, 1, 0], [-1 / r5, 0, 2 / r5]]
    np.testing.assert_allclose(c, book_c, atol=1e-14)
    # (6.36): C J C^T = diag(J1, J2, J3), to rounding of 3000-sized numbers
    np.testing.assert_allclose(c @ np.array(J_BOOK_6_3) @ c.T,
                               np.diag([1000.0, 2700.0, 3500.0]), atol=1e-10)


@pytest.mark.parametrize('bad,rule', [
    ([[1.0, 0, 0], [0, 1.0, 0], [0, 0, 3.0]], 'triangle inequality'),  # 1 + 1 < 3
    ([[10.0, 0, 0], [0, 2.0, 0], [0, 0, 3.0]], 'triangle inequality'),  # 2 + 3 < 10
    ([[1.0, 0.5, 0], [0, 1.0, 0], [0, 0, 1.0]], 'symmetric'),
    ([[1.0, 2.0, 0], [2.0, 1.0, 0], [0, 0, 1.0]], 'positive definite'),  # eigenvalue -1
    ([[-1.0, 0, 0], [0, -1.0, 0], [0, 0, -1.0]], 'positive definite'),
    ([[float('nan'), 0, 0], [0, 1.0, 0], [0, 0, 1.0]], 'finite'),
    ([1.0, 2.0, 3.0], '9 elements'),
])
def test_inertia_validation_names_the_rule(bad, rule):
    """Problem 6.2: each impossible inertia is rejected with the violated rule named."""
    with pytest.raises(inertia.InertiaError, match=rule):
        inertia.validate(bad)


def test_flat_plate_is_allowed():
    """J3 = J1 + J2 (a thin plate) is the triangle inequality's equality: accepted."""
    inertia.validate([[1.0, 0, 0], [0, 2.0, 0], [0, 0, 3.0]])


def test_parallel_axis_theorem_6_26():
    """(6.26) against summing point masses directly (exact up to rounding)."""
    rng = np.random.default_rng(7)
    pts = rng.normal(size=(20, 3))
    mass = rng.uniform(0.5, 2.0, size=20)
    pts -= (mass[:, None] * pts).sum(0) / mass.sum()  # centre of mass at origin

    def about(o):
        r = pts - o
        return sum(m * (np.dot(p, p) * np.eye(3) - np.outer(p, p)) for m, p in zip(mass, r))

    o = np.array([0.3, -1.0, 2.0])
    np.testing.assert_allclose(inertia.parallel_axis(about(np.zeros(3)), mass.sum(), -o),
                               about(o), rtol=1e-12)


# --- orbit ---

def test_orbit_rate_and_geometry():
    """Rate n = sqrt(mu/r^3); |r| = r; v = n r along a1; LVLH right-handed with a3 = -r/|r|."""
    r = R_EARTH + 500e3
    assert LEO.rate == pytest.approx(math.sqrt(MU_EARTH / r ** 3), rel=1e-15)
    for t in (0.0, 1234.5, 5000.0):
        pos, vel = np.array(LEO.position(t)), np.array(LEO.velocity(t))
        a1, a2, a3 = (np.array(a) for a in LEO.lvlh_axes(t))
        assert np.linalg.norm(pos) == pytest.approx(r, rel=1e-14)
        np.testing.assert_allclose(a3, -pos / r, atol=1e-15)
        np.testing.assert_allclose(a1, vel / np.linalg.norm(vel), atol=1e-15)
        np.testing.assert_allclose(np.cross(a1, a2), a3, atol=1e-15)
        # a2 = -orbit normal = -(r x v)/|r x v|
        h = np.cross(pos, vel)
        np.testing.assert_allclose(a2, -h / np.linalg.norm(h), atol=1e-15)


def test_orbit_position_formula_R3_R1():
    """r_N = R3(-raan) R1(-i) [r cos u, r sin u, 0] written out with explicit matrices."""
    i, om, t = LEO.inclination, LEO.raan, 777.0
    u = LEO.arg_latitude + LEO.rate * t
    r3 = np.array([[math.cos(om), -math.sin(om), 0], [math.sin(om), math.cos(om), 0], [0, 0, 1]])
    r1 = np.array([[1, 0, 0], [0, math.cos(i), -math.sin(i)], [0, math.sin(i), math.cos(i)]])
    expected = r3 @ r1 @ np.array([LEO.radius * math.cos(u), LEO.radius * math.sin(u), 0.0])
    np.testing.assert_allclose(LEO.position(t), expected, rtol=1e-14)


def test_lvlh_rotates_at_minus_n_a2():
    """(6.138): dq_NA/dt = 1/2 q_NA (omega_AN_A, 0) with omega_AN_A = (0, -n, 0)."""
    t, dt = 300.0, 1e-2
    q0, q1 = LEO.q_NA(t - dt), LEO.q_NA(t + dt)
    rate = [(b - a) / (2 * dt) for a, b in zip(q0, q1)]
    np.testing.assert_allclose(rate, quat.derivative(LEO.q_NA(t), LEO.omega_AN_A()), atol=1e-10)


def test_orbit_rate_override():
    """orbit.rate > 0 overrides the altitude-derived rate."""
    assert CircularOrbit.from_altitude(500e3, rate=0.002).rate == 0.002


# --- torques ---

def test_gravity_gradient_against_independent_formula():
    """(6.146) 3n^2 a3 x J a3 equals 3 mu / r^3 rhat x (J rhat) computed independently in ECI."""
    q_NB = quat.normalize((0.2, -0.4, 0.1, 0.8))
    model = models.Gyrostat(J_LEO, orbit=LEO, gravity_gradient=True)
    t = 1000.0
    r_N = np.array(LEO.position(t))
    rhat_B = np.array(quat.rotate_inverse(q_NB, tuple(r_N / np.linalg.norm(r_N))))
    r = np.linalg.norm(r_N)
    truth = 3.0 * MU_EARTH / r ** 3 * np.cross(rhat_B, np.array(J_LEO) @ rhat_B)
    ours = torques.gravity_gradient(LEO.rate, model.a3_B(t, q_NB), model.J_B)
    np.testing.assert_allclose(ours, truth, rtol=1e-12, atol=1e-18)
    # and the model's rhs applies it: with w = 0 and no wheels dw/dt = J^-1 M
    y = model.initial_state(q_NB, (0.0, 0.0, 0.0))
    np.testing.assert_allclose(model.rhs(t, y)[W], np.linalg.solve(J_LEO, truth), rtol=1e-12)
    # and so does the generated step: one tiny step from rest, w(dt) = J^-1 M dt + O(dt^2)
    dt = 1e-3
    _, y1 = generated_rk4(model, y, dt, 1, t0=t - 0.5 * dt)
    # centred on t: (w(t + dt/2) - 0) / dt = dw/dt(t) + O(dt^2); the torque's time and
    # attitude scales are the orbit (1/n ~ 900 s), so the relative error is ~(n dt)^2 ~ 1e-12
    np.testing.assert_allclose(np.array(y1[W]) / dt, np.linalg.solve(J_LEO, truth), rtol=1e-9)


def test_gravity_gradient_zero_at_principal_lvlh():
    """Principal axes aligned with LVLH: no gravity-gradient torque (equilibrium of 6.10)."""
    assert torques.gravity_gradient(0.001, (0.0, 0.0, 1.0), np.diag([3.0, 2.0, 1.0])) == \
        (0.0, 0.0, 0.0)


@pytest.mark.parametrize('u_cmd,h,expected,sat', [
    (0.5, 0.0, 0.2, False),        # torque limit 0.2
    (-0.5, 0.0, -0.2, False),
    (0.1, 10.0, 0.0, True),        # at +max momentum: no increase
    (-0.1, 10.0, -0.1, False),     # decreasing |h| allowed
    (-0.1, -10.0, 0.0, True),
    (0.2, 9.99, 0.1, True),        # would cross the limit within dt = 0.1: reach it exactly
])
def test_wheel_limits(u_cmd, h, expected, sat):
    """docs/conventions.md#limits: |u| <= max_torque; no increase of |h| past max_momentum."""
    u, s = torques.limit_wheel_torque(u_cmd, h, 0.2, 10.0, 0.1)
    assert u == pytest.approx(expected, abs=1e-12) and s == sat


# --- integrator order and conservation ---

def _gyrostat_case():
    model = models.Gyrostat(J_LEO, three_wheels(), orbit=LEO, gravity_gradient=False)
    y0 = model.initial_state(quat.normalize((0.1, 0.2, -0.3, 0.9)), (0.05, -0.03, 0.08),
                             h=(0.5, -0.2, 0.3))
    return model, y0


def test_rk4_observed_order_is_four():
    """Generated step's errors against DOP853 (rtol 1e-13) at dt, dt/2, dt/4: order 4 +- 0.25."""
    model, y0 = _gyrostat_case()
    t_end = 200.0
    ref = np.array(integrators.dop853(model.rhs, 0.0, y0, t_end, rtol=1e-13, atol=1e-14).y[:, -1])
    errs = []
    for dt in (4.0, 2.0, 1.0):
        _, y = generated_rk4(model, y0, dt, int(round(t_end / dt)))
        errs.append(np.max(np.abs(np.array(y[W]) - ref[W])))
    orders = [math.log2(errs[i] / errs[i + 1]) for i in range(2)]
    for p in orders:
        assert abs(p - 4.0) <= 0.25, orders


@pytest.mark.slow
@pytest.mark.parametrize('n_wheels', [0, 3])
def test_torque_free_momentum_and_energy_5400s(n_wheels):
    """Torque-free rigid body and gyrostat, 5400 s, generated step dt 0.1 s: drift <= 1e-10."""
    wheels = three_wheels()[:n_wheels]
    model = models.Gyrostat(J_LEO, wheels)
    y0 = model.initial_state(quat.IDENTITY, (0.02, -0.01, 0.03), h=[0.3, -0.1, 0.2][:n_wheels])
    h0 = np.array(invariants.angular_momentum_N(model, y0))
    t0 = model.kinetic_energy(y0)
    _, y = generated_rk4(model, y0, 0.1, 54000)
    h1 = np.array(invariants.angular_momentum_N(model, y))
    assert abs(np.linalg.norm(h1) - np.linalg.norm(h0)) / np.linalg.norm(h0) <= 1e-10
    assert np.linalg.norm(h1 - h0) / np.linalg.norm(h0) <= 1e-10  # the vector, not only |H|
    assert abs(model.kinetic_energy(y) - t0) / t0 <= 1e-10


def test_wheel_spin_up_closed_form():
    """Constant motor torque u on a wheel of a body at rest: h = u t, body w = -u t/J' (axis)."""
    wheel = models.Wheel((0.0, 0.0, 1.0), 0.1)
    model = models.Gyrostat(np.diag([10.0, 10.0, 8.0]), [wheel])
    y0 = model.initial_state(quat.IDENTITY, (0.0, 0.0, 0.0), h=(0.0,))
    u, t_end = 0.01, 100.0
    lay = model.layout
    _, y = generated_rk4(model, y0, 0.1, 1000, u=(u,))
    assert y[lay.h(0)] == pytest.approx(u * t_end, rel=1e-12)
    # H_total = 0 = J' w3 + h ; J' = 8 - 0.1
    assert y[W][2] == pytest.approx(-u * t_end / 7.9, rel=1e-10)
    # wheel speed relative to the body: Omega = h/Js - w3; angle exact (RK4 on a quadratic)
    omega_rel = u * t_end / 0.1 + u * t_end / 7.9
    assert model.wheel_speeds(y)[0] == pytest.approx(omega_rel, rel=1e-10)
    assert y[lay.wheel_angle][0] == pytest.approx(0.5 * omega_rel * t_end, rel=1e-10)
    # the body's attitude about z: angle = -1/2 u t^2 / J'
    ang = 2.0 * math.atan2(y[2], y[3])
    wrapped = (ang + 0.5 * u * t_end ** 2 / 7.9 + math.pi) % (2.0 * math.pi) - math.pi
    assert abs(wrapped) < 1e-9


def test_jacobi_energy_constant_over_an_orbit():
    """Jacobi energy E = T + V + n a2.H, idle wheels, one orbit (generated step): <= 1e-9."""
    model = models.Gyrostat(J_LEO, three_wheels(), orbit=LEO, gravity_gradient=True)
    q_NB = quat.multiply(LEO.q_NA(0.0), quat.normalize((0.05, -0.1, 0.02, 1.0)))
    y0 = model.initial_state(q_NB, (0.001, -LEO.rate + 0.0005, -0.0007), h=(0.2, -0.5, 0.1))
    e0 = invariants.jacobi_energy(model, LEO, 0.0, y0)
    steps = int(LEO.period / 0.5)
    t, y = generated_rk4(model, y0, 0.5, steps)
    e1 = invariants.jacobi_energy(model, LEO, t, y)
    scale = model.kinetic_energy(y0)
    assert abs(e1 - e0) / scale <= 1e-9
    # and it is not trivially constant: H_N itself changes under the gravity gradient
    h0 = np.array(invariants.angular_momentum_N(model, y0))
    h1 = np.array(invariants.angular_momentum_N(model, y))
    assert np.linalg.norm(h1 - h0) / np.linalg.norm(h0) > 1e-6


@pytest.mark.slow
def test_rk4_and_dop853_agree_gyrostat_with_gravity_gradient():
    """
    The generated step against scipy's DOP853 over one orbit: rates agree to 1e-9 rad/s.

    A Lagrange-stable inertia (k1 = 0.4, k3 = 0.25), so errors are not amplified exponentially.
    """
    model = models.Gyrostat(J_STABLE, three_wheels(), orbit=LEO, gravity_gradient=True)
    y0 = model.initial_state(LEO.q_NA(0.0), (0.002, -LEO.rate, 0.001), h=(0.1, 0.0, -0.1))
    steps = int(LEO.period / 0.1)
    t_end = steps * 0.1
    ref = integrators.dop853(model.rhs, 0.0, y0, t_end, rtol=1e-12, atol=1e-13).y[:, -1]
    _, y = generated_rk4(model, y0, 0.1, steps)
    lay = model.layout
    assert np.max(np.abs(np.array(y[W]) - ref[W])) < 1e-9
    assert quat.angle_between(y[lay.q_NB], ref[lay.q_NB]) < 1e-7
    # wheel momenta are constant with idle wheels; the wheel angles integrate Omega
    np.testing.assert_array_equal(y[lay.h_W], y0[lay.h_W])
    assert np.max(np.abs(np.array(y[lay.wheel_angle]) - ref[lay.wheel_angle])) < 1e-6


def test_dop853_step_renormalises():
    """dop853_step returns a unit quaternion and the same state as one long dop853 call."""
    model, y0 = _gyrostat_case()
    y = integrators.dop853_step(model.rhs, 0.0, y0, 5.0)
    assert abs(quat.norm(y[model.layout.q_NB]) - 1.0) < 1e-15
    ref = integrators.dop853(model.rhs, 0.0, y0, 5.0).y[:, -1]
    rest = slice(W.start, model.layout.size)
    np.testing.assert_allclose(y[rest], ref[rest], atol=1e-12)


def test_integration_error_on_nan():
    """A non-finite state raises instead of returning garbage."""
    model, y0 = _gyrostat_case()
    y0[W.start] = float('nan')
    with pytest.raises(integrators.IntegrationError):
        integrators.rk4_step(model.rhs, 0.0, y0, 0.1)
    with pytest.raises(integrators.IntegrationError):
        generated_rk4(model, y0, 0.1, 1)


def test_wheel_inertia_must_leave_body_positive_definite():
    """J - sum Js g g^T must stay positive definite: a clear error otherwise."""
    with pytest.raises(inertia.InertiaError, match='wheel spin'):
        models.Gyrostat(np.diag([1.0, 1.0, 1.0]), [models.Wheel((1.0, 0, 0), 1.5)])


# --- fuel slug and dual spinner models ---

def test_fuel_slug_matches_book_component_equations():
    """Our vector form equals the six scalar equations of Problem 6.8 (principal axes)."""
    J1, J2, J3, J, mu = 2000.0, 1500.0, 1000.0, 18.0, 30.0
    m = models.FuelSlug(np.diag([J1, J2, J3]), J, mu)
    w1, w2, w3, s1, s2, s3 = 0.3, -0.2, 2.0, 0.05, 0.1, -0.07
    d = m.rhs(0.0, m.initial_state(quat.IDENTITY, (w1, w2, w3), (s1, s2, s3)))
    dw1 = ((J2 - J3) * w2 * w3 + mu * s1) / (J1 - J)
    dw2 = ((J3 - J1) * w3 * w1 + mu * s2) / (J2 - J)
    dw3 = ((J1 - J2) * w1 * w2 + mu * s3) / (J3 - J)
    book = [dw1, dw2, dw3,
            -dw1 - mu / J * s1 - w2 * s3 + w3 * s2,
            -dw2 - mu / J * s2 - w3 * s1 + w1 * s3,
            -dw3 - mu / J * s3 - w1 * s2 + w2 * s1]
    lay = m.layout
    np.testing.assert_allclose(list(d[lay.omega_BN_B]) + list(d[lay.sigma_B]), book, rtol=1e-13)


def test_fuel_slug_energy_decreases_momentum_constant():
    """Slug: dT/dt = -mu |sigma|^2 <= 0 (checked numerically) and H_N constant to 1e-10."""
    m = models.FuelSlug(np.diag([2000.0, 1500.0, 1000.0]), 18.0, 30.0)
    y = m.initial_state(quat.IDENTITY, (0.1224, 0.0, 2.99))
    h0 = np.array(invariants.angular_momentum_N(m, y))
    energies = [m.kinetic_energy(y)]
    for _ in range(50):
        _, y = integrators.rk4(m.rhs, 0.0, y, 0.01, 100)
        energies.append(m.kinetic_energy(y))
    assert all(b <= a + 1e-9 for a, b in zip(energies, energies[1:]))
    assert energies[-1] < energies[0]
    h1 = np.array(invariants.angular_momentum_N(m, y))
    assert np.linalg.norm(h1 - h0) / np.linalg.norm(h0) < 1e-10


def _dual():
    return models.DualSpinner(J1=300.0, J2=320.0, J3=200.0, rotor_inertia=150.0, mass=2.0,
                              total_mass=600.0, arm=1.0, stiffness=50.0, damping=5.0)


def test_dual_spinner_damper_equation_6_192():
    """The damper row of our mass-matrix solve satisfies (6.192) as printed."""
    d = _dual()
    y = d.initial_state(quat.IDENTITY, (0.05, -0.03, 0.01), rotor_rate=6.0, z=0.02, zdot=-0.01)
    f = d.rhs(0.0, y)
    m, mp, ell, c, k = d.m, d.mp, d.arm, d.c, d.k
    lay = d.layout
    w1, w2, w3 = y[lay.omega_BN_B]
    z, zd = y[lay.damper_z], y[lay.damper_zdot]
    residual = (mp * f[lay.damper_zdot] + c * zd + k * z - mp * (w1 ** 2 + w2 ** 2) * z
                + m * ell * w1 * w3 - m * ell * f[lay.omega_BN_B][1])
    assert abs(residual) < 1e-12


@pytest.mark.slow
def test_dual_spinner_power_balance_and_momentum():
    """
    E(t) - E(0) = -integral c zdot^2 dt (energy consistent with the rhs); H_N constant.

    The dissipation integral is accumulated with the trapezoid rule at the RK4 step 1 ms, whose
    error (dt^2/12 of the second derivative of the power, ~1e-7 relative here) sets the 1e-5.
    """
    d = _dual()
    y = d.initial_state(quat.IDENTITY, (0.05, -0.03, 0.01), rotor_rate=6.0, z=0.02)
    h0 = np.array(invariants.angular_momentum_N(d, y))
    e0 = d.kinetic_energy(y)
    dt, dissipated = 1e-3, 0.0
    for k in range(5000):
        y1 = integrators.rk4_step(d.rhs, k * dt, y, dt)
        zd = d.layout.damper_zdot
        dissipated += 0.5 * dt * d.c * (y[zd] ** 2 + y1[zd] ** 2)
        y = y1
    assert dissipated > 0.0
    assert d.kinetic_energy(y) - e0 == pytest.approx(-dissipated, rel=1e-5)
    _, y = integrators.rk4(d.rhs, 0.0, y, 0.01, 2000)
    h1 = np.array(invariants.angular_momentum_N(d, y))
    assert np.linalg.norm(h1 - h0) / np.linalg.norm(h0) < 1e-10


def friction_wheels(dt=0.1):
    """three_wheels with Coulomb and viscous friction (tanh sign, as the engine sets it)."""
    from attitude_sim.dynamics.torques import coulomb_speed
    return [models.Wheel(w.axis, w.spin_inertia, name=w.name, coulomb_friction=c,
                         viscous_friction=b, coulomb_speed=coulomb_speed(c, w.spin_inertia, dt))
            for w, c, b in zip(three_wheels(), (5e-4, 0.0, 2e-4), (2e-6, 1e-5, 0.0))]


@pytest.mark.parametrize('J,gg,wheels', [
    (J_LEO, True, three_wheels()), (J_STABLE, True, three_wheels()),
    (np.diag([100.0, 120.0, 80.0]), True, three_wheels()[:1]), (J_LEO, False, []),
    (np.diag([3.0, 2.0, 1.0]), False, three_wheels()[:2]), (J_LEO, True, friction_wheels()),
    (J_LEO, False, [models.Wheel((0.0, 0.6, 0.8), 0.05, coulomb_friction=1e-3)]),
], ids=['leo', 'stable', 'diag-1wheel', 'rigid', 'diag-2wheels', 'friction', 'coulomb-sign'])
def test_generated_rk4_step_equals_generic_bit_for_bit(J, gg, wheels):
    """
    The generated step equals rk4_step(model.rhs) exactly: both evaluate equations.gyrostat.

    The generator's rewrites are exact in IEEE arithmetic except dropping products with a
    constant 0, which changes only the sign of a zero (equal under ==): no tolerance.
    """
    model = models.Gyrostat(J, wheels, orbit=LEO, gravity_gradient=gg)
    n = len(wheels)
    step = codegen.make_rk4_step(model)
    y0 = model.initial_state(quat.normalize((0.1, 0.2, -0.3, 0.9)), (0.05, -0.03, 0.08),
                             h=[0.5, -0.2, 0.3][:n])
    u, tau = tuple([0.01, -0.02, 0.005][:n]), (0.001, 0.0, -0.002)
    a, b = list(y0), list(y0)
    for k in range(500):
        a = step(k * 0.1, a, 0.1, u, tau)
        b = integrators.rk4_step(model.rhs, k * 0.1, b, 0.1, (u, tau))
    assert a == b


def test_codegen_reads_only_the_public_description():
    """make_rk4_step needs nothing but ``parameters`` and ``layout`` of the model."""
    model = models.Gyrostat(J_LEO, friction_wheels(), orbit=LEO, gravity_gradient=True)
    public = SimpleNamespace(parameters=model.parameters, layout=model.layout)
    y0 = model.initial_state(quat.normalize((0.1, 0.2, -0.3, 0.9)), (0.05, -0.03, 0.08),
                             h=(0.5, -0.2, 0.3))
    args = (0.0, y0, 0.1, (0.01, 0.0, -0.01), (0.0, 0.0, 0.0))
    assert codegen.make_rk4_step(public)(*args) == codegen.make_rk4_step(model)(*args)


def test_generated_friction_spins_a_wheel_down_as_the_closed_form():
    """
    Viscous friction alone on a free wheel: its relative speed decays as exp(-t/tau).

    Body and wheel share the momentum H = J' w + h (constant); with Omega = h/Js - w the
    relative speed obeys dOmega/dt = -b Omega (1/Js + 1/J') (a single axis), tau = 1/that.
    RK4 at dt = 0.01 tau: relative error ~ (dt/tau)^4/120 per step, 1e-9 after 1000 steps.
    """
    js, jb, b = 0.1, 8.0, 0.01
    wheel = models.Wheel((0.0, 0.0, 1.0), js, viscous_friction=b)
    model = models.Gyrostat(np.diag([10.0, 10.0, jb]), [wheel])
    jp = jb - js
    rate = b * (1.0 / js + 1.0 / jp)
    dt = 0.01 / rate
    omega0 = 100.0
    y0 = model.initial_state(quat.IDENTITY, (0.0, 0.0, 0.0), h=(js * omega0,))
    t, y = generated_rk4(model, y0, dt, 1000)
    assert model.wheel_speeds(y)[0] == pytest.approx(omega0 * math.exp(-rate * t), rel=1e-9)
    # the total angular momentum about b3 is unchanged by the internal friction
    assert model.angular_momentum_B(y)[2] == pytest.approx(js * omega0, rel=1e-12)


def test_q_NA_closed_form_equals_triad():
    """q_NA(t) = q_NA(0) (0, sin(-nt/2), 0, cos(-nt/2)) equals the LVLH triad's quaternion."""
    for t in np.linspace(0.0, 3.0 * LEO.period, 97):
        assert quat.angle_between(LEO.q_NA(t), LEO.q_NA_from_axes(t)) < 1e-14
