# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""Wie Chapter 6 book cases: the nonlinear simulation against each closed form."""

from attitude_sim import analysis
from attitude_sim.dynamics import closed_forms as cf
from attitude_sim.dynamics import integrators, invariants, models
from attitude_sim.dynamics.state import FUEL_SLUG, StateLayout
from attitude_sim.kinematics import euler
from attitude_sim.kinematics import quaternion as quat
from attitude_sim.orbit.circular import CircularOrbit
import numpy as np
import pytest

J_6_3 = (3500.0, 2700.0, 1000.0)  # principal moments of the 6.3 example, J1 > J2 > J3
ORBIT = CircularOrbit.from_altitude(500e3)
Q, W = StateLayout().q_NB, StateLayout().omega_BN_B
SIGMA = StateLayout(FUEL_SLUG).sigma_B


def assert_same_roots(a, b, atol):
    """Each root of a has a distinct partner in b within atol (order-free comparison)."""
    a, b = list(np.asarray(a, dtype=complex)), list(np.asarray(b, dtype=complex))
    assert len(a) == len(b)
    for r in a:
        d = [abs(r - s) for s in b]
        k = int(np.argmin(d))
        assert d[k] <= atol, f'root {r} has no partner in {b} within {atol}'
        b.pop(k)


def rigid(J_diag, **kw):
    """Rigid body (no wheels) with a diagonal inertia."""
    return models.Gyrostat(np.diag(J_diag), **kw)


# --- 6.5 axisymmetric torque-free ---

@pytest.mark.parametrize('J3', [150.0, 50.0], ids=['oblate', 'prolate'])
def test_6_5_axisymmetric_transverse_rate_rotates_at_lambda(J3):
    """(6.58): w1, w2 rotate at lambda = (J - J3) n / J; RK4 dt 0.01 s error < 1e-10 rad/s."""
    J, n = 100.0, 1.0
    m = rigid((J, J, J3))
    t, Y = integrators.rk4_trajectory(m.rhs, 0.0, m.initial_state(quat.IDENTITY, (0.1, 0.0, n)),
                                      0.01, 10000, every=100)
    lam = cf.relative_spin_rate(J, J3, n)
    w1, w2 = cf.axisymmetric_transverse_rates(t, 0.1, 0.0, lam)
    np.testing.assert_allclose(Y[:, W][:, 0], w1, atol=1e-10)
    np.testing.assert_allclose(Y[:, W][:, 1], w2, atol=1e-10)
    np.testing.assert_allclose(Y[:, W][:, 2], n, atol=1e-12)  # (6.52) w3 = const


@pytest.mark.parametrize('J3', [150.0, 50.0], ids=['oblate', 'prolate'])
def test_6_5_nutation_angle_constant_and_precession_rate(J3):
    """Nutation (6.61) constant to 1e-10 rad; b3 precesses about H at (6.69) to 1e-8 relative."""
    J, n, w12 = 100.0, 1.0, 0.1
    m = rigid((J, J, J3))
    t, Y = integrators.rk4_trajectory(m.rhs, 0.0, m.initial_state(quat.IDENTITY, (w12, 0.0, n)),
                                      0.005, 20000, every=20)
    h_N = np.array(invariants.angular_momentum_N(m, Y[0]))
    hhat = h_N / np.linalg.norm(h_N)
    b3 = np.array([quat.rotate(q, (0.0, 0.0, 1.0)) for q in Y[:, Q]])
    theta = np.arccos(b3 @ hhat)
    expected = cf.nutation_angle(J, J3, w12, n)
    assert np.max(np.abs(theta - expected)) < 1e-10
    # precession: angle of b3 about H
    e1 = np.cross(hhat, [1.0, 0.0, 0.0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(hhat, e1)
    phi = np.unwrap(np.arctan2(b3 @ e2, b3 @ e1))
    rate = np.polyfit(t, phi, 1)[0]
    assert rate == pytest.approx(cf.precession_rate(J, J3, n, expected), rel=1e-8)


# --- 6.6 asymmetric torque-free ---

@pytest.mark.parametrize('w0', [(0.2, 0.05, 0.1), (0.02, 0.05, 0.4), (-0.1, 0.3, -0.05)],
                         ids=['major-axis polhode', 'minor-axis polhode', 'near separatrix'])
def test_6_6_jacobi_elliptic_closed_form(w0):
    """w(t) against the Jacobi-elliptic solution; H (6.75), T (6.76) and the polhode constant."""
    m = rigid(J_6_3)
    t, Y = integrators.rk4_trajectory(m.rhs, 0.0, m.initial_state(quat.IDENTITY, w0),
                                      0.02, 15000, every=50)
    w = Y[:, W]
    # RK4 dt 0.02 s on rates ~0.3 rad/s: global error ~1e-11; 1e-9 leaves room for phase error
    np.testing.assert_allclose(w, cf.torque_free_asymmetric(J_6_3, w0, t), atol=1e-9)
    h2, t2 = zip(*(cf.momentum_energy(J_6_3, wi) for wi in w))
    assert analysis.relative_drift(h2) < 1e-11
    assert analysis.relative_drift(t2) < 1e-11
    for r in cf.polhode_residuals(J_6_3, w):  # (6.80)-(6.83) hold along the path
        assert np.max(np.abs(r)) < 1e-11


def test_6_6_polhode_projection_shapes():
    """(6.81), (6.82) ellipses and (6.83) hyperbola: the coefficient signs the text states."""
    J1, J2, J3 = J_6_3
    js = cf.polhode_j_star(J_6_3, (0.2, 0.05, 0.1))
    assert J1 > js > J3
    assert J1 * (J1 - J3) > 0 and J2 * (J2 - J3) > 0          # (6.81) ellipse
    assert J2 * (J1 - J2) > 0 and J3 * (J1 - J3) > 0          # (6.82) ellipse
    assert J1 * (J1 - J2) > 0 and -J3 * (J2 - J3) < 0         # (6.83) hyperbola


# --- 6.7 stability of spin about principal axes ---

@pytest.mark.slow
@pytest.mark.parametrize('axis', [0, 2], ids=['major', 'minor'])
def test_6_7_stable_spin_oscillation_frequency(axis):
    """(6.89) frequency for a major/minor-axis spin, perturbation 1e-4 n: within 1e-5."""
    n = 0.5
    w0 = [1e-4 * n] * 3
    w0[axis] = n
    m = rigid(J_6_3)
    t, Y = integrators.rk4_trajectory(m.rhs, 0.0, m.initial_state(quat.IDENTITY, w0), 0.05,
                                      20000, every=4)
    others = [i for i in range(3) if i != axis]
    kind, freq = cf.spin_stability_root(J_6_3[axis], J_6_3[others[0]], J_6_3[others[1]], n)
    assert kind == 'oscillation'
    measured = analysis.dominant_frequency(t, Y[:, W][:, others[0]])
    # nonlinear correction is O((1e-4)^2); the fit over 60+ periods resolves 1e-7
    assert measured == pytest.approx(freq, rel=1e-5)
    assert np.max(np.abs(Y[:, W][:, others[0]])) < 1e-3 * n  # stays small: stable


def test_6_7_intermediate_axis_growth_rate():
    """(6.89) real root for the intermediate axis: measured growth within 0.5%."""
    n = 0.5
    m = rigid(J_6_3)
    y0 = m.initial_state(quat.IDENTITY, (1e-9, n, 1e-9))
    t, Y = integrators.rk4_trajectory(m.rhs, 0.0, y0, 0.05, 6000, every=2)
    kind, sigma = cf.spin_stability_root(J_6_3[1], J_6_3[0], J_6_3[2], n)
    assert kind == 'growth'
    amp = np.abs(Y[:, W][:, 0])
    first_large = t[np.argmax(amp > 1e-4 * n)]  # linear phase ends; it flips and returns later
    window = (t > 5.0 / sigma) & (t < first_large)
    assert window.sum() > 50
    # the decaying partner e^{-sigma t} is < 1e-2 of the growing mode after 5/sigma (2.5/sigma
    # each way), which bounds the fit's bias well below the 0.5%
    assert analysis.growth_rate(t[window], amp[window]) == pytest.approx(sigma, rel=5e-3)
    assert np.max(np.abs(Y[:, W][:, 0])) > 0.1 * n  # and it really tumbles


# --- Problem 6.8 fuel slug ---

@pytest.mark.slow
@pytest.mark.parametrize('w10,sign', [(0.1224, -1.0), (0.125, 1.0)], ids=['6.8e', '6.8f'])
def test_problem_6_8_fuel_slug_final_spin(w10, sign):
    """
    (e) (0.1224, 0, 2.99) ends at (-1.5, 0, 0); (f) (0.125, 0, 2.99) at (+1.5, 0, 0).

    Final w1 = +-H/J1 (all momentum on the major axis) to 1e-4; H constant to 1e-8 relative
    (RK4 at dt 0.02 s drifts 3e-9 over 4000 s; DOP853 at rtol 1e-11 agrees on the polarity).
    """
    m = models.FuelSlug(np.diag([2000.0, 1500.0, 1000.0]), 18.0, 30.0)
    y0 = m.initial_state(quat.IDENTITY, (w10, 0.0, 2.99))
    h0 = np.linalg.norm(invariants.angular_momentum_N(m, y0))
    assert h0 == pytest.approx(3000.0, rel=2e-4)  # the book's 3000 N m s
    _, y = integrators.rk4(m.rhs, 0.0, y0, 0.02, 200000)
    assert y[W][0] == pytest.approx(sign * h0 / 2000.0, rel=1e-4)
    assert sign * y[W][0] == pytest.approx(1.5, abs=2e-3)
    assert abs(y[W][1]) < 1e-6 and abs(y[W][2]) < 1e-6
    assert max(abs(s) for s in y[SIGMA]) < 1e-6
    h1 = np.linalg.norm(invariants.angular_momentum_N(m, y))
    assert abs(h1 - h0) / h0 < 1e-8


# --- 6.8 / Problem 6.9 spinning rocket ---

@pytest.mark.slow
@pytest.mark.parametrize('w20', [0.0, 0.025], ids=['6.9a', '6.9b'])
def test_problem_6_9_rocket_ap_an_wp_wn(w20):
    """Nonlinear run vs (6.104): Ap, An, wp, wn within 1% (the book: they 'agree very well')."""
    J, J3, n, mu = 100.0, 5.0, 15.0, 0.1875
    m = rigid((J, J, J3))
    t, Y = integrators.rk4_trajectory(m.rhs, 0.0, m.initial_state(quat.IDENTITY, (0.0, w20, n)),
                                      0.001, 40000, every=10, args=((), (mu * J, 0.0, 0.0)))
    ang = np.array([euler.euler_from_quaternion((3, 2, 1), q) for q in Y[:, Q]])
    z = ang[:, 2] + 1j * ang[:, 1]  # theta1 + i theta2
    ap, an, wp, wn = cf.rocket_linear_solution(J, J3, n, mu, w20)
    (wp_m, ap_m), (wn_m, an_m) = analysis.fit_two_tone(t, z, [wp, wn])
    for measured, expected in ((ap_m, ap), (an_m, an), (wp_m, wp), (wn_m, wn)):
        assert measured == pytest.approx(expected, rel=1e-2)


# --- 6.9 constant body-fixed torques ---

J_321 = (3.0, 2.0, 1.0)


def _nondim_run(axis, x0, tau_end, dtau=0.002):
    mu, scale, rate = cf.nondimensional_scale(J_321, 1.0, axis)
    torque = [0.0, 0.0, 0.0]
    torque[axis - 1] = 1.0
    m = rigid(J_321)
    w0 = [x * s for x, s in zip(x0, scale)]
    steps = int(tau_end / dtau)
    t, Y = integrators.rk4_trajectory(m.rhs, 0.0, m.initial_state(quat.IDENTITY, w0),
                                      dtau / rate, steps, every=10, args=((), tuple(torque)))
    return Y[:, W] / np.array(scale)


def test_6_9_nondimensional_equations_6_110():
    """The (6.110) scaling: dx1/dtau - x2 x3 = 1 etc. holds for the dimensional model."""
    mu, scale, rate = cf.nondimensional_scale(J_321, 1.0, 1)
    m = rigid(J_321)
    x = (0.3, -0.7, 1.1)
    d = m.rhs(0.0, m.initial_state(quat.IDENTITY, [a * s for a, s in zip(x, scale)]),
              (), (1.0, 0.0, 0.0))
    dx = [d[4 + i] / scale[i] / rate for i in range(3)]
    np.testing.assert_allclose(dx, [1.0 + x[1] * x[2], -x[2] * x[0], x[0] * x[1]], rtol=1e-12)


@pytest.mark.slow
def test_6_9_major_axis_torque_bounded_case_integrals():
    """x(0) = (0, 0, 3) of Fig. 6.6: bounded; (6.115) and (6.123) constant to 1e-9."""
    x0 = (0.0, 0.0, 3.0)
    assert cf.major_axis_torque_bounded(x0)
    x = _nondim_run(1, x0, 40.0)
    assert analysis.relative_drift(cf.integral_6_115(x)) < 1e-9
    e = cf.integral_6_123(x)
    assert np.max(np.abs(e - e[0])) < 1e-8 * abs(e[0])
    assert np.max(np.abs(x[:, 0])) < 5.0


@pytest.mark.slow
def test_6_9_major_axis_torque_unbounded_inside_circle():
    """
    A < sqrt(2) (inside the circle of Fig. 6.5): x1 grows without bound, (6.115) holds.

    x2, x3 turn at the rate x1 (up to 30): dtau 2e-4 keeps RK4's phase error per step ~1e-13.
    """
    x0 = (0.0, 0.5, 0.5)
    assert not cf.major_axis_torque_bounded(x0)
    x = _nondim_run(1, x0, 30.0, dtau=2e-4)
    assert x[-1, 0] > 20.0
    assert analysis.relative_drift(cf.integral_6_115(x)) < 1e-9


@pytest.mark.slow
def test_6_9_major_axis_outside_separatrix_unbounded():
    """A > sqrt(2) but E above the barrier E* of (6.125): unbounded."""
    x0 = (3.0, 0.0, 3.0)
    assert not cf.major_axis_torque_bounded(x0)
    assert _nondim_run(1, x0, 30.0)[-1, 0] > 20.0
    # and just below the barrier it stays bounded: x1 = 2.0 gives E = -7.3 < E* = -3.3
    assert cf.major_axis_torque_bounded((2.0, 0.0, 3.0))
    assert np.max(np.abs(_nondim_run(1, (2.0, 0.0, 3.0), 30.0)[:, 0])) < 5.0


def test_6_9_intermediate_axis_bounded_and_integrals():
    """Torque on the intermediate axis, |x1(0)| != |x3(0)|: bounded; (6.131), (6.137) constant."""
    x = _nondim_run(2, (0.5, 0.0, 0.2), 40.0)
    assert analysis.relative_drift(cf.integral_6_131(x)) < 1e-9
    e = cf.integral_6_137(x)
    assert np.max(np.abs(e - e[0])) < 1e-8
    assert np.max(np.abs(x)) < 5.0


def test_6_9_intermediate_axis_separatrix_unbounded():
    """
    x1(0) = -x3(0) with mu > 0: x approaches +infinity (the text after (6.136)).

    On the separatrix x3 = -x1, dx2/dtau = 1 + x1^2 >= 1, so x2(tau) >= tau: unbounded. It is a
    stable manifold of a saddle (deviations grow like exp(theta2), theta2 ~ tau^2/2), so the
    run stops at tau = 6 where rounding (1e-16 e^18 ~ 1e-8) is still negligible.
    """
    dtau = 0.002
    x = _nondim_run(2, (0.3, 0.0, -0.3), 6.0, dtau=dtau)
    tau = np.arange(len(x)) * 10 * dtau
    assert np.all(x[:, 1] >= tau - 1e-9)
    assert np.max(np.abs(cf.integral_6_131(x))) < 1e-9


@pytest.mark.parametrize('omega,stable', [
    ((0.0, 0.0, 0.0), False),
    ((1.0, 0.0, 0.0), True),
    ((0.0, 1.0, 0.0), False),
    ((0.0, 0.0, 1.0), True),
    ((0.0, 1.0, 0.2), False),   # k3 O2^2 > k2 O3^2
    ((0.0, 0.2, 1.0), True),    # k3 O2^2 < k2 O3^2
    ((0.5, 0.0, 1.0), True),
    ((1.0, 0.2, 0.0), True),    # Table 6.1 row 7, subscripts re-derived (see test body)
    ((0.2, 1.0, 0.0), False),
])
def test_table_6_1_linear_stability(omega, stable):
    """Table 6.1 via (6.108), checked also against eigenvalues of the (6.106) matrix."""
    J = J_6_3
    k1, k2, k3 = cf.k_coefficients(J)
    if omega[2] == 0.0 and omega[0] != 0.0 and omega[1] != 0.0:
        # row (O1, O2, 0): stable for k2 O2^2 > k1 O1^2 is the OCR; (6.108) gives
        # s^2 + k2 k3 O1^2 - k1 k3 O2^2, i.e. stable for k2 O1^2 > k1 O2^2
        assert stable == (k2 * omega[0] ** 2 > k1 * omega[1] ** 2)
    eig = np.linalg.eigvals(cf.constant_torque_jacobian(J, omega))
    assert_same_roots(np.roots(cf.characteristic_6_108(J, omega)), eig, atol=1e-12)
    assert cf.linear_stable(J, omega) == stable


def test_6_9_equilibria_with_all_three_torques():
    """(6.105): equilibria exist iff M1 M2 M3 > 0, satisfy the steady state, and are unstable."""
    J1, J2, J3 = J_6_3
    M = (2.0, 3.0, 1.5)
    eq = cf.constant_torque_equilibria(J_6_3, M)
    assert len(eq) == 2
    for o1, o2, o3 in eq:
        assert -(J2 - J3) * o2 * o3 == pytest.approx(M[0])
        assert (J1 - J3) * o3 * o1 == pytest.approx(M[1])
        assert -(J1 - J2) * o1 * o2 == pytest.approx(M[2])
        assert not cf.linear_stable(J_6_3, (o1, o2, o3))  # Table 6.1 last row
    assert cf.constant_torque_equilibria(J_6_3, (2.0, -3.0, 1.5)) == []


# --- 6.10 gravity gradient ---

def _lvlh_eigs(J_diag, wheels=(), extra=(), tau=None):
    m = models.Gyrostat(np.diag(J_diag), wheels, orbit=ORBIT, gravity_gradient=True)
    return analysis.lvlh_linearization(m, ORBIT, state_extra=extra, tau=tau)


@pytest.mark.slow
def test_6_10_pitch_libration_frequency_from_simulation():
    """Pitch libration of the nonlinear model vs (6.162), amplitude 0.01 rad: within 1e-4."""
    J = (100.0, 120.0, 80.0)
    m = models.Gyrostat(np.diag(J), orbit=ORBIT, gravity_gradient=True)
    q_AB = euler.quaternion_from_euler((1, 2, 3), (0.0, 0.01, 0.0))
    q_NB = quat.multiply(ORBIT.q_NA(0.0), q_AB)
    w = quat.rotate_inverse(q_AB, ORBIT.omega_AN_A())
    t, Y = integrators.rk4_trajectory(m.rhs, 0.0, m.initial_state(q_NB, w), 2.0,
                                      int(6 * ORBIT.period / 2.0), every=5)
    pitch = [euler.roll_pitch_yaw(quat.multiply(quat.conjugate(ORBIT.q_NA(ti)), q))[1]
             for ti, q in zip(t, Y[:, Q])]
    expected = cf.pitch_libration_frequency(J, ORBIT.rate)
    # amplitude 0.01 rad: the sin(2 theta) nonlinearity shifts the frequency by ~2.5e-5
    assert analysis.dominant_frequency(t, pitch) == pytest.approx(expected, rel=1e-4)


@pytest.mark.parametrize('k1,k3,region', [
    (0.5, 0.3, 'lagrange'),          # inside the Lagrange region
    (0.3, 0.5, 'unstable'),          # across k1 = k3: pitch unstable
    (0.5, 0.05, 'lagrange'),         # just above k3 = 0
    (0.5, -0.05, 'unstable'),        # just below: k1 k3 < 0
    (-0.05, -0.9, 'debra_delp'),     # DeBra-Delp region
    (-0.1, -0.9, 'unstable'),        # across (6.168c)
    (0.05, -0.9, 'unstable'),        # across k1 = 0
    (-0.4, -0.2, 'unstable'),        # k1 < k3: pitch unstable
])
def test_fig_6_9_regions_by_nonlinear_linearisation(k1, k3, region):
    """Fig. 6.9 by sampling: eigenvalues of the nonlinear model vs (6.162)/(6.167)/(6.168)."""
    assert cf.gg_region(k1, k3) == region
    J = cf.inertia_from_gg_k(k1, k3, J2=100.0)
    assert cf.gg_k(J) == pytest.approx((k1, k3), abs=1e-12)
    eig = _lvlh_eigs(J)
    n = ORBIT.rate
    expected = list(cf.roll_yaw_roots(k1, k3, n))
    s2 = -3.0 * n * n * (J[0] - J[2]) / J[1]
    expected += [np.sqrt(complex(s2)), -np.sqrt(complex(s2))]
    # finite differences (eps 1e-6) and RK4 over 1/20 orbit: eigenvalues to ~1e-9 n
    assert_same_roots(eig, expected, atol=1e-6 * n)
    measured_unstable = np.max(eig.real) > 1e-4 * n
    assert measured_unstable == (region == 'unstable')


def test_6_10_roll_yaw_frequencies_formula():
    """roll_yaw_frequencies are the imaginary parts of the (6.167) roots."""
    n = ORBIT.rate
    f = cf.roll_yaw_frequencies(0.5, 0.3, n)
    r = cf.roll_yaw_roots(0.5, 0.3, n)
    np.testing.assert_allclose(sorted(set(np.round(np.abs(r.imag), 15))), f, rtol=1e-12)


# --- 6.11 gyrostat ---

@pytest.mark.parametrize('H0', [0.0, 20.0, -20.0])
def test_6_11_gyrostat_bias_momentum_modes(H0):
    """(6.174)-(6.176) roots vs the nonlinear gyrostat with a pitch wheel at h = -H0."""
    J = (1200.0, 1000.0, 800.0)
    n = ORBIT.rate
    js = 0.5
    wheel = models.Wheel((0.0, 1.0, 0.0), js)
    # absolute momentum of the idle pitch wheel: h = -H0 (docs/conventions.md#wheels)
    # tau 30 s keeps the nutation mode (~H0 / sqrt(J1 J3) = 0.02 rad/s) below the log's alias
    eig = _lvlh_eigs(J, [wheel], extra=(-H0, 0.0), tau=30.0)
    j_rate = (J[0], J[1] - js, J[2])
    expected = list(cf.gyrostat_roll_yaw_roots(J, n, H0, J_rate=j_rate))
    w_pitch = cf.gyrostat_pitch_frequency(J, n, J2_rate=j_rate[1])
    expected += [1j * w_pitch, -1j * w_pitch]
    assert_same_roots(eig, expected, atol=1e-6 * n)
