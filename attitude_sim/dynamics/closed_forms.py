# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Closed-form results of Wie Chapter 6 used by the tests and the checker.

Every function cites the book equation it implements; where the OCR of the chapter is garbled,
the docstring says what was re-derived. SI units: kg m^2, rad/s, N m, s.
"""

import math

import numpy as np
from scipy import special


# --- 6.5 axisymmetric torque-free body ---

def relative_spin_rate(J, J3, n):
    """``lambda = (J - J3) n / J`` (6.53 definition), rad/s; J transverse, J3 axial, n = w3."""
    return (J - J3) * n / J


def axisymmetric_transverse_rates(t, w1_0, w2_0, lam):
    """``w1(t), w2(t)`` of (6.58): rotation of the transverse rate at ``lambda``."""
    c, s = np.cos(lam * t), np.sin(lam * t)
    return w1_0 * c + w2_0 * s, w2_0 * c - w1_0 * s


def nutation_angle(J, J3, w12, n):
    """
    Nutation angle between H and b3 (6.61), rad.

    ``cos(theta) = J3 n / sqrt((J w12)^2 + (J3 n)^2)``.
    """
    return math.atan2(J * w12, J3 * n)


def precession_rate(J, J3, n, theta):
    """Precession (coning) rate ``phi_dot = J3 n / (J cos(theta))`` (6.69), rad/s."""
    return J3 * n / (J * math.cos(theta))


# --- 6.6 asymmetric torque-free body ---

def momentum_energy(J_principal, omega):
    """``(H^2, 2T)`` of (6.75), (6.76) for principal moments and body rates."""
    J = np.asarray(J_principal, dtype=float)
    w = np.asarray(omega, dtype=float)
    return float(np.sum((J * w) ** 2)), float(np.sum(J * w * w))


def polhode_j_star(J_principal, omega):
    """``J* = H^2 / 2T`` (6.79), kg m^2."""
    h2, t2 = momentum_energy(J_principal, omega)
    return h2 / t2


def polhode_residuals(J_principal, omega):
    """
    Residuals of the polhode (6.80) and its projections (6.81)-(6.83), divided by 2T J1.

    ``omega`` may be an (N, 3) array; the constants use the first row. Zero on a true polhode.
    """
    J1, J2, J3 = J_principal
    w = np.atleast_2d(np.asarray(omega, dtype=float))
    h2, t2 = momentum_energy(J_principal, w[0])
    js = h2 / t2
    w1, w2, w3 = w[:, 0], w[:, 1], w[:, 2]
    scale = t2 * J1
    r80 = J1 * (J1 - js) * w1 ** 2 + J2 * (J2 - js) * w2 ** 2 + J3 * (J3 - js) * w3 ** 2
    r81 = J1 * (J1 - J3) * w1 ** 2 + J2 * (J2 - J3) * w2 ** 2 - t2 * (js - J3)
    r82 = J2 * (J1 - J2) * w2 ** 2 + J3 * (J1 - J3) * w3 ** 2 - t2 * (J1 - js)
    r83 = J1 * (J1 - J2) * w1 ** 2 - J3 * (J2 - J3) * w3 ** 2 - t2 * (js - J2)
    return r80 / scale, r81 / scale, r82 / scale, r83 / scale


_FLIP = np.array([[0.0, 0.0, 1.0], [0.0, -1.0, 0.0], [1.0, 0.0, 0.0]])


def torque_free_asymmetric(J_principal, omega0, t):
    """
    Body rates w(t) of a torque-free asymmetric body, Jacobi elliptic closed form (6.6).

    ``J_principal = (J1, J2, J3)`` with ``J1 > J2 > J3``; ``omega0`` the rates at t = 0; ``t`` an
    array of times (s). For a polhode about the major axis (``H^2 > 2T J2``):
    ``w1 = s a1 dn(u), w2 = a2 sn(u), w3 = -s a3 cn(u)``, ``u = wp t + u0``, with
    ``a1^2 = (H^2 - 2T J3) / (J1 (J1 - J3))``, ``a2^2 = (2T J1 - H^2) / (J2 (J1 - J2))``,
    ``a3^2 = (2T J1 - H^2) / (J3 (J1 - J3))``,
    ``k^2 = (J2 - J3)(2T J1 - H^2) / ((J1 - J2)(H^2 - 2T J3))``, ``wp = (J1 - J3) a1 a3 / (J2 a2)``
    (derived here from (6.72), (6.75), (6.76); the book refers to Leimanis and Hughes).
    About the minor axis the same form holds in axes (3, -2, 1). Returns an (N, 3) array.
    """
    J1, J2, J3 = (float(x) for x in J_principal)
    if not J1 > J2 > J3:
        raise ValueError('torque_free_asymmetric needs J1 > J2 > J3')
    w0 = np.asarray(omega0, dtype=float)
    t = np.atleast_1d(np.asarray(t, dtype=float))
    h2, t2 = momentum_energy((J1, J2, J3), w0)
    flip = h2 < t2 * J2
    if flip:
        w0 = _FLIP @ w0
        J1, J3 = J3, J1
    a1 = math.sqrt(max(0.0, (h2 - t2 * J3) / (J1 * (J1 - J3))))
    a2sq = (t2 * J1 - h2) / (J2 * (J1 - J2))
    a3 = math.sqrt(max(0.0, (t2 * J1 - h2) / (J3 * (J1 - J3))))
    if a2sq <= 1e-300 or a3 == 0.0:
        out = np.tile(w0, (t.size, 1))
    else:
        a2 = math.sqrt(a2sq)
        m = (J2 - J3) * (t2 * J1 - h2) / ((J1 - J2) * (h2 - t2 * J3))
        if not 0.0 <= m < 1.0:
            raise ValueError(f'on or too near the separatrix (k^2 = {m})')
        s = 1.0 if w0[0] >= 0.0 else -1.0
        wp = (J1 - J3) * a1 * a3 / (J2 * a2)
        sn0 = max(-1.0, min(1.0, w0[1] / a2))
        cn0 = w0[2] / (-s * a3)
        phi0 = math.atan2(sn0, cn0)
        u0 = float(special.ellipkinc(phi0, m))
        sn, cn, dn, _ = special.ellipj(wp * t + u0, m)
        out = np.column_stack((s * a1 * dn, a2 * sn, -s * a3 * cn))
    if flip:
        out = out @ _FLIP.T
    return out


# --- 6.7 stability of spin about a principal axis ---

def spin_stability_root(J_spin, J_a, J_b, n):
    """
    Root of (6.88)-(6.89) for a spin ``n`` about the axis of moment ``J_spin``.

    ``s^2 = -n^2 (J_a - J_spin)(J_b - J_spin) / (J_a J_b)``. Returns ``('oscillation', w)`` with
    w the frequency (rad/s) for a major or minor axis, ``('growth', sigma)`` with the
    exponential rate (1/s) for the intermediate axis.
    """
    s2 = -n * n * (J_a - J_spin) * (J_b - J_spin) / (J_a * J_b)
    if s2 < 0.0:
        return 'oscillation', math.sqrt(-s2)
    return 'growth', math.sqrt(s2)


# --- 6.8 spinning axisymmetric body with constant transverse torque ---

def rocket_linear_solution(J, J3, n, mu, w2_0=0.0):
    """
    ``(Ap, An, wp, wn)`` of (6.104) for ``w1(0) = 0``, spin n, ``mu = M1 / J``.

    With ``w2(0) = 0``: ``Ap = mu J / (lambda n J3)``, ``An = mu / (lambda n)``,
    ``wp = J3 n / J``, ``wn = n``, ``lambda = (J - J3) n / J``. For ``w2(0) != 0`` (Problem 6.9b)
    the same integration of (6.98)-(6.101) gives ``Ap = (w2(0) + mu/lambda) / wp``.
    """
    lam = relative_spin_rate(J, J3, n)
    wp = J3 * n / J
    return (w2_0 + mu / lam) / wp, mu / (lam * n), wp, n


def rocket_linear_angles(t, J, J3, n, mu, w2_0=0.0):
    """theta1(t), theta2(t) of (6.104) (generalised to w2(0) as in rocket_linear_solution)."""
    ap, an, wp, wn = rocket_linear_solution(J, J3, n, mu, w2_0)
    th1 = -ap * (1.0 - np.cos(wp * t)) + an * (1.0 - np.cos(wn * t))
    th2 = ap * np.sin(wp * t) - an * np.sin(wn * t)
    return th1, th2


# --- 6.9 asymmetric body with constant body-fixed torques ---

def k_coefficients(J_principal):
    """``k1 = (J2 - J3)/J1, k2 = (J1 - J3)/J2, k3 = (J1 - J2)/J3`` (6.107), J1 > J2 > J3."""
    J1, J2, J3 = J_principal
    return (J2 - J3) / J1, (J1 - J3) / J2, (J1 - J2) / J3


def constant_torque_equilibria(J_principal, M):
    """
    Equilibrium rates of Euler's equations with constant torque M, M1 M2 M3 > 0 (6.105).

    ``Omega1^2 = M2 M3 (J2 - J3) / (M1 (J1 - J2)(J1 - J3))`` and the other two from the steady
    state equations; the signs of Omega2, Omega3 follow from that of Omega1, so two points.
    """
    J1, J2, J3 = J_principal
    M1, M2, M3 = M
    if not M1 * M2 * M3 > 0.0:
        return []
    o1 = math.sqrt(M2 * M3 * (J2 - J3) / (M1 * (J1 - J2) * (J1 - J3)))
    out = []
    for s in (1.0, -1.0):
        w1 = s * o1
        out.append((w1, -M3 / ((J1 - J2) * w1), M2 / ((J1 - J3) * w1)))
    return out


def constant_torque_jacobian(J_principal, Omega):
    """Linearised matrix of (6.106) about the rates Omega: d(dw)/dt = A dw."""
    k1, k2, k3 = k_coefficients(J_principal)
    o1, o2, o3 = Omega
    return np.array([[0.0, k1 * o3, k1 * o2], [-k2 * o3, 0.0, -k2 * o1],
                     [k3 * o2, k3 * o1, 0.0]])


def characteristic_6_108(J_principal, Omega):
    """
    Coefficients ``[1, 0, a1, a0]`` of the characteristic equation (6.108).

    ``s^3 + (k2 k3 O1^2 - k1 k3 O2^2 + k1 k2 O3^2) s + 2 k1 k2 k3 O1 O2 O3 = 0``.
    """
    k1, k2, k3 = k_coefficients(J_principal)
    o1, o2, o3 = Omega
    return [1.0, 0.0, k2 * k3 * o1 ** 2 - k1 * k3 * o2 ** 2 + k1 * k2 * o3 ** 2,
            2.0 * k1 * k2 * k3 * o1 * o2 * o3]


def linear_stable(J_principal, Omega, tol=1e-9):
    """
    Table 6.1: linear (Lyapunov) stability from the roots of (6.108).

    Unstable if a root has a positive real part or a root on the imaginary axis is repeated
    (so ``s^3 = 0`` at the origin is unstable, as the table says).
    """
    roots = np.roots(characteristic_6_108(J_principal, Omega))
    scale = max(1.0, float(np.max(np.abs(roots))))
    if np.any(roots.real > tol * scale):
        return False
    for i in range(len(roots)):
        for j in range(i + 1, len(roots)):
            if abs(roots[i] - roots[j]) <= tol * scale:
                return False
    return True


def nondimensional_scale(J_principal, M, axis):
    """
    ``(mu, x_scale, tau_rate)`` of (6.110)/(6.127): ``w_i = x_i sqrt(mu k_i)``, ``tau = t rate``.

    For a torque M on ``axis`` (1 or 2): ``mu = M / (J_axis k_axis sqrt(k_j k_k))`` (re-derived:
    the OCR is garbled), ``x_scale_i = sqrt(mu k_i)``, ``rate = sqrt(mu k1 k2 k3)``.
    """
    k = k_coefficients(J_principal)
    i = axis - 1
    others = [k[j] for j in range(3) if j != i]
    mu = M / (J_principal[i] * k[i] * math.sqrt(others[0] * others[1]))
    return mu, tuple(math.sqrt(mu * kk) for kk in k), math.sqrt(mu * k[0] * k[1] * k[2])


def integral_6_115(x):
    """``x2^2 + x3^2`` (6.115), constant under a torque about the major axis; x an (N, 3) array."""
    x = np.atleast_2d(x)
    return x[:, 1] ** 2 + x[:, 2] ** 2


def integral_6_123(x):
    """``2 x1^2 + x2^2 - x3^2 - 4 atan(x3/x2)`` (6.123), the angle unwrapped along the path."""
    x = np.atleast_2d(x)
    ang = np.unwrap(np.arctan2(x[:, 2], x[:, 1]))
    return 2.0 * x[:, 0] ** 2 + x[:, 1] ** 2 - x[:, 2] ** 2 - 4.0 * ang


def integral_6_131(x):
    """``x1^2 - x3^2`` (6.131), constant under a torque about the intermediate axis."""
    x = np.atleast_2d(x)
    return x[:, 0] ** 2 - x[:, 2] ** 2


def integral_6_137(x):
    """
    ``x1^2 + 2 x2^2 + x3^2 - 2 ln|(x1 + x3)/(x1 - x3)|`` (6.137).

    Re-derived from (6.130)-(6.136) (the OCR is garbled): it equals the book's form with
    ``4 tanh^-1(x3/x1)`` when ``|x3| < |x1|``.
    """
    x = np.atleast_2d(x)
    return (x[:, 0] ** 2 + 2.0 * x[:, 1] ** 2 + x[:, 2] ** 2
            - 2.0 * np.log(np.abs((x[:, 0] + x[:, 2]) / (x[:, 0] - x[:, 2]))))


def major_axis_torque_bounded(x0):
    """
    Whether the motion under a torque about the major axis stays bounded (6.117)-(6.125).

    Phase plane ``1/2 x^2 + A^2 cos(theta) - 2 theta = E`` with ``x = 2 x1``,
    ``theta = 2 atan2(x3, x2)``: bounded iff ``A > sqrt(2)`` and E is below the next unstable
    equilibrium ``theta* = asin(-2/A^2) + 2 k pi`` to the right of theta(0), whose level is
    ``E* = A^2 cos(theta*) - 2 theta*`` (6.125).
    """
    x1, x2, x3 = x0
    a2 = x2 * x2 + x3 * x3
    if a2 <= 2.0:
        return False
    th0 = 2.0 * math.atan2(x3, x2)
    e = 0.5 * (2.0 * x1) ** 2 + a2 * math.cos(th0) - 2.0 * th0
    base = math.asin(-2.0 / a2)
    # first local maximum of A^2 cos(theta) - 2 theta to the right of theta(0); the one to the
    # left is 4 pi higher, so the right one decides
    th_star = base + 2.0 * math.pi * (math.floor((th0 - base) / (2.0 * math.pi)) + 1)
    e_star = a2 * math.cos(th_star) - 2.0 * th_star
    return e < e_star


# --- 6.10 rigid body in a circular orbit ---

def gg_k(J_principal):
    """``k1 = (J2 - J3)/J1``, ``k3 = (J2 - J1)/J3`` (6.165)."""
    J1, J2, J3 = J_principal
    return (J2 - J3) / J1, (J2 - J1) / J3


def inertia_from_gg_k(k1, k3, J2=1.0):
    """Principal moments (J1, J2, J3) with the given (k1, k3) of (6.165) and J2."""
    d = 1.0 - k1 * k3
    return J2 * (1.0 - k3) / d, J2, J2 * (1.0 - k1) / d


def pitch_libration_frequency(J_principal, n):
    """Pitch root of (6.162): ``w = n sqrt(3 (J1 - J3) / J2)`` (rad/s); NaN if J1 < J3."""
    J1, J2, J3 = J_principal
    s = 3.0 * (J1 - J3) / J2
    return n * math.sqrt(s) if s > 0.0 else float('nan')


def roll_yaw_roots(k1, k3, n):
    """Roots s of the roll/yaw characteristic equation (6.167)."""
    return np.roots([1.0, 0.0, (1.0 + 3.0 * k1 + k1 * k3) * n * n, 0.0,
                     4.0 * k1 * k3 * n ** 4])


def roll_yaw_frequencies(k1, k3, n):
    """Return the two roll/yaw frequencies (rad/s, ascending) of (6.167) if (6.168) holds."""
    b = (1.0 + 3.0 * k1 + k1 * k3)
    c = 4.0 * k1 * k3
    disc = b * b - 4.0 * c
    if not roll_yaw_stable(k1, k3):
        raise ValueError('roll/yaw is not stable for these (k1, k3): (6.168) fails')
    r = math.sqrt(disc)
    return tuple(sorted((n * math.sqrt(0.5 * (b - r)), n * math.sqrt(0.5 * (b + r)))))


def roll_yaw_stable(k1, k3):
    """Conditions (6.168a)-(6.168c) for roll/yaw stability."""
    b = 1.0 + 3.0 * k1 + k1 * k3
    return k1 * k3 > 0.0 and b > 0.0 and b * b - 16.0 * k1 * k3 > 0.0


def gg_region(k1, k3):
    """Fig. 6.9 region: 'lagrange', 'debra_delp', or 'unstable'."""
    if not (k1 > k3 and roll_yaw_stable(k1, k3)):
        return 'unstable'
    return 'lagrange' if k3 > 0.0 else 'debra_delp'


# --- 6.11 gyrostat in a circular orbit ---

def gyrostat_roll_yaw_roots(J_principal, n, H0, J_rate=None):
    """
    Roots of the roll/yaw equations (6.174), (6.176) with bias momentum H0 (N m s).

    ``J_rate`` are the moments of the rate dynamics (J - Js g g^T, docs/conventions.md#inertia)
    used in the inertial and gyroscopic terms; the gravity-gradient terms use the whole J. With
    ``J_rate = J`` this is the book's form: with ``a = 4n^2(J2-J3) + nH0``,
    ``c = n^2(J2-J1) + nH0``, ``b = -n(J1-J2+J3) + H0``:
    ``J1 J3 s^4 + (J1 c + J3 a + b^2) s^2 + a c = 0``.
    """
    J1, J2, J3 = J_principal
    R1, R2, R3 = J_principal if J_rate is None else J_rate
    a = n * n * (R2 - R3) + 3.0 * n * n * (J2 - J3) + n * H0
    c = n * n * (R2 - R1) + n * H0
    b = -n * (R1 - R2 + R3) + H0
    return np.roots([R1 * R3, 0.0, R1 * c + R3 * a + b * b, 0.0, a * c])


def gyrostat_pitch_frequency(J_principal, n, J2_rate=None):
    """Pitch root of (6.175) with idle wheels: ``w = n sqrt(3 (J1 - J3) / J2')``."""
    J1, J2, J3 = J_principal
    j2 = J2 if J2_rate is None else J2_rate
    return n * math.sqrt(3.0 * (J1 - J3) / j2)
