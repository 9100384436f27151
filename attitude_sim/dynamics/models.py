# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Right-hand sides of the attitude models of Wie Chapter 6.

Each model has ``rhs(t, y, *inputs) -> list`` on a flat state of Python floats, usable by the
fixed-step RK4 of :mod:`attitude_sim.dynamics.integrators` and (through ``y.tolist()``) by
``scipy.integrate.solve_ivp``. Every state starts with the attitude ``q_NB`` (x, y, z, w) of
the body in ECI and ``omega_BN_B`` (rad/s). Inertia kg m^2, torque N m, momentum N m s.

- :class:`Gyrostat`: rigid body with full inertia (6.42) plus N wheels of arbitrary axes in a
  circular orbit with gravity gradient (6.146), (6.169)-(6.170); no wheels = rigid body.
- :class:`FuelSlug`: Problem 6.8 spherical dissipative fuel slug.
- :class:`DualSpinner`: Section 6.12 dual-spinner with a platform mass-spring-damper.
"""

from dataclasses import dataclass
import math

from attitude_sim.dynamics import inertia as inertia_mod
from attitude_sim.dynamics.sensors import friction_torque
from attitude_sim.kinematics import quaternion as quat
import numpy as np


def _rows(m):
    return tuple(tuple(float(x) for x in row) for row in np.asarray(m, dtype=float))


@dataclass(frozen=True)
class Wheel:
    """A reaction/momentum wheel: unit spin axis (body), spin inertia (kg m^2), limits."""

    axis: tuple
    spin_inertia: float
    max_torque: float = 0.0
    max_momentum: float = 0.0
    name: str = ''
    coulomb_friction: float = 0.0
    viscous_friction: float = 0.0
    coulomb_speed: float = 0.0

    def __post_init__(self):
        n = math.sqrt(sum(a * a for a in self.axis))
        if not n > 0.0:
            raise ValueError(f'wheel {self.name!r} axis {self.axis} has zero length')
        object.__setattr__(self, 'axis', tuple(float(a) / n for a in self.axis))
        if not self.spin_inertia > 0.0:
            raise ValueError(f'wheel {self.name!r} spin_inertia must be > 0')


class Gyrostat:
    """
    Gyrostat in a circular orbit: rigid body (6.42) + N wheels (6.169)-(6.170).

    State ``y = [qx, qy, qz, qw, wx, wy, wz, h_1..h_N, phi_1..phi_N]``: ``q_NB``,
    ``omega_BN_B``, wheel absolute spin momenta ``h_i = Js_i (Omega_i + g_i . omega)`` and wheel
    angles ``phi_i`` relative to the body (rad). Inputs: applied motor torques ``u`` (N m, one per
    wheel: ``dh_i/dt = u_i``, reaction ``-u_i g_i`` on the body) and an external body torque
    ``tau_B`` (N m). With ``J`` the whole-spacecraft inertia and ``J' = J - sum Js g g^T``:

        J' dw/dt = tau_B + M_gg - w x (J' w + sum h_i g_i) - sum u_i g_i

    and ``M_gg = 3 n^2 a3 x J a3`` (6.146) with the whole J, when ``gravity_gradient``.

    Wheel friction (:func:`attitude_sim.dynamics.sensors.friction_torque` of the relative speed
    ``Omega_i = h_i / Js_i - g_i . w``), when a wheel has any, replaces ``u_i`` by the net
    ``u_i - f_i`` in both places: it acts on the wheel and, reversed, on the body, so the total
    angular momentum is unchanged by it.
    """

    def __init__(self, J_B, wheels=(), orbit=None, gravity_gradient=False):
        j = inertia_mod.validate(J_B)
        self.J_B = _rows(j)
        self.wheels = tuple(wheels)
        self.n_wheels = len(self.wheels)
        jr = j.copy()
        for w in self.wheels:
            g = np.array(w.axis)
            jr -= w.spin_inertia * np.outer(g, g)
        if np.linalg.eigvalsh(jr)[0] <= 0.0:
            raise inertia_mod.InertiaError(
                'inertia minus the wheel spin inertias (J - sum Js g g^T) must be positive '
                'definite')
        self.J_rate = _rows(jr)
        self.J_rate_inv = _rows(np.linalg.inv(jr))
        self.orbit = orbit
        self.gravity_gradient = bool(gravity_gradient) and orbit is not None
        self.size = 7 + 2 * self.n_wheels
        if orbit is not None:
            p, q, _ = orbit.plane_axes()
            self._pq = p + q
            self._n = orbit.rate
            self._u0 = orbit.arg_latitude
        else:
            self._pq = (1.0, 0.0, 0.0, 0.0, 1.0, 0.0)
            self._n = 0.0
            self._u0 = 0.0
        self._axes = tuple(w.axis for w in self.wheels)
        self._inv_js = tuple(1.0 / w.spin_inertia for w in self.wheels)
        self.friction = tuple((w.coulomb_friction, w.viscous_friction, w.coulomb_speed)
                              for w in self.wheels)
        self.has_friction = any(c > 0.0 or b > 0.0 for c, b, _ in self.friction)

    def friction_torques(self, y):
        """Friction torque f_i of each wheel (N m; ``dh_i/dt = u_i - f_i``) at state y."""
        return [friction_torque(om, c, b, s)
                for om, (c, b, s) in zip(self.wheel_speeds(y), self.friction)]

    def initial_state(self, q_NB, omega_BN_B, h=None, phi=None):
        """Flat state from attitude, rate and wheel momenta (default zero) and angles."""
        n = self.n_wheels
        h = [0.0] * n if h is None else [float(x) for x in h]
        phi = [0.0] * n if phi is None else [float(x) for x in phi]
        if len(h) != n or len(phi) != n:
            raise ValueError(f'expected {n} wheel momenta and angles')
        return list(quat.normalize(q_NB)) + [float(x) for x in omega_BN_B] + h + phi

    def a3_B(self, t, q):
        """Nadir unit vector (LVLH a3) in body components at time t for ``q = q_NB``."""
        u = self._u0 + self._n * t
        c = math.cos(u)
        s = math.sin(u)
        px, py, pz, qx, qy, qz = self._pq
        return quat.rotate_inverse(q, (-(c * px + s * qx), -(c * py + s * qy),
                                       -(c * pz + s * qz)))

    def rhs(self, t, y, u=(), tau_B=(0.0, 0.0, 0.0)):
        """Time derivative of the state (see class doc)."""
        qx, qy, qz, qw, wx, wy, wz = y[0], y[1], y[2], y[3], y[4], y[5], y[6]
        jr = self.J_rate
        hx = jr[0][0] * wx + jr[0][1] * wy + jr[0][2] * wz
        hy = jr[1][0] * wx + jr[1][1] * wy + jr[1][2] * wz
        hz = jr[2][0] * wx + jr[2][1] * wy + jr[2][2] * wz
        mx, my, mz = tau_B
        nw = self.n_wheels
        if self.has_friction:
            u = self._net_torques(y, u)
        dphi = []
        for i in range(nw):
            gx, gy, gz = self._axes[i]
            hi = y[7 + i]
            hx += hi * gx
            hy += hi * gy
            hz += hi * gz
            if u:
                ui = u[i]
                mx -= ui * gx
                my -= ui * gy
                mz -= ui * gz
            dphi.append(hi * self._inv_js[i] - (gx * wx + gy * wy + gz * wz))
        if self.gravity_gradient:
            ang = self._u0 + self._n * t
            c = math.cos(ang)
            s = math.sin(ang)
            px, py, pz, q2x, q2y, q2z = self._pq
            nx, ny, nz = -(c * px + s * q2x), -(c * py + s * q2y), -(c * pz + s * q2z)
            # a3_B = R(q)^T a3_N
            tx = 2.0 * (-qy * nz + qz * ny)
            ty = 2.0 * (-qz * nx + qx * nz)
            tz = 2.0 * (-qx * ny + qy * nx)
            ax = nx + qw * tx - qy * tz + qz * ty
            ay = ny + qw * ty - qz * tx + qx * tz
            az = nz + qw * tz - qx * ty + qy * tx
            jb = self.J_B
            jx = jb[0][0] * ax + jb[0][1] * ay + jb[0][2] * az
            jy = jb[1][0] * ax + jb[1][1] * ay + jb[1][2] * az
            jz = jb[2][0] * ax + jb[2][1] * ay + jb[2][2] * az
            k = 3.0 * self._n * self._n
            mx += k * (ay * jz - az * jy)
            my += k * (az * jx - ax * jz)
            mz += k * (ax * jy - ay * jx)
        # - w x H
        rx = mx - (wy * hz - wz * hy)
        ry = my - (wz * hx - wx * hz)
        rz = mz - (wx * hy - wy * hx)
        ji = self.J_rate_inv
        out = [0.5 * (qw * wx + qy * wz - qz * wy),
               0.5 * (qw * wy + qz * wx - qx * wz),
               0.5 * (qw * wz + qx * wy - qy * wx),
               -0.5 * (qx * wx + qy * wy + qz * wz),
               ji[0][0] * rx + ji[0][1] * ry + ji[0][2] * rz,
               ji[1][0] * rx + ji[1][1] * ry + ji[1][2] * rz,
               ji[2][0] * rx + ji[2][1] * ry + ji[2][2] * rz]
        if nw:
            out.extend(u if u else [0.0] * nw)
            out.extend(dphi)
        return out

    def _net_torques(self, y, u):
        wx, wy, wz = y[4], y[5], y[6]
        out = []
        for i in range(self.n_wheels):
            gx, gy, gz = self._axes[i]
            om = y[7 + i] * self._inv_js[i] - (gx * wx + gy * wy + gz * wz)
            c, b, s = self.friction[i]
            out.append((u[i] if u else 0.0) - friction_torque(om, c, b, s))
        return out

    def angular_momentum_B(self, y):
        """Total angular momentum ``H = J' w + sum h_i g_i`` (6.169) in body axes, N m s."""
        w = y[4:7]
        h = [sum(self.J_rate[i][k] * w[k] for k in range(3)) for i in range(3)]
        for i, g in enumerate(self._axes):
            for k in range(3):
                h[k] += y[7 + i] * g[k]
        return tuple(h)

    def kinetic_energy(self, y):
        """``T = 1/2 w.J'w + sum h_i^2 / (2 Js_i)``, J."""
        w = y[4:7]
        t = 0.5 * sum(w[i] * self.J_rate[i][k] * w[k] for i in range(3) for k in range(3))
        for i in range(self.n_wheels):
            t += 0.5 * y[7 + i] ** 2 * self._inv_js[i]
        return t

    def wheel_speeds(self, y):
        """Wheel speeds relative to the body ``Omega_i = h_i / Js_i - g_i . w``, rad/s."""
        w = y[4:7]
        return [y[7 + i] * self._inv_js[i] - sum(g[k] * w[k] for k in range(3))
                for i, g in enumerate(self._axes)]

    def potential_energy(self, t, y):
        """Gravity-gradient potential ``V = 3/2 n^2 a3.J a3`` (J); 0 without gravity gradient."""
        if not self.gravity_gradient:
            return 0.0
        a = self.a3_B(t, y[0:4])
        jb = self.J_B
        return 1.5 * self._n ** 2 * sum(a[i] * jb[i][k] * a[k] for i in range(3) for k in range(3))


class FuelSlug:
    """
    Problem 6.8: rigid body with a spherical dissipative fuel slug.

    State ``[q_NB (4), omega (3), sigma (3)]``, sigma the slug rate relative to the body. ``J_B``
    the whole inertia (slug included), ``J`` the slug's inertia, ``mu`` its viscous damping
    (N m s). Re-derived from ``H = J_B w + J sigma`` and the slug's ``J (dw + dsigma) +
    J w x sigma = -mu sigma``:

        (J_B - J I) dw = -w x J_B w + mu sigma + tau_B
        dsigma = -dw - (mu/J) sigma - w x sigma

    which for principal axes are the book's six equations of Problem 6.8.
    """

    def __init__(self, J_B, slug_inertia, damping):
        j = inertia_mod.validate(J_B)
        if not slug_inertia > 0.0 or not damping >= 0.0:
            raise ValueError('fuel slug inertia must be > 0 and damping >= 0')
        self.J_B = _rows(j)
        self.J = float(slug_inertia)
        self.mu = float(damping)
        jr = j - self.J * np.eye(3)
        if np.linalg.eigvalsh(jr)[0] <= 0.0:
            raise inertia_mod.InertiaError('inertia minus the slug inertia must be positive '
                                           'definite')
        self._jr_inv = _rows(np.linalg.inv(jr))
        self.size = 10

    def initial_state(self, q_NB, omega_BN_B, sigma=(0.0, 0.0, 0.0)):
        """Flat state."""
        return list(quat.normalize(q_NB)) + [float(x) for x in omega_BN_B] + \
            [float(x) for x in sigma]

    def rhs(self, t, y, tau_B=(0.0, 0.0, 0.0)):
        """Time derivative of the state (class doc)."""
        qx, qy, qz, qw, wx, wy, wz, sx, sy, sz = y[:10]
        jb = self.J_B
        hx = jb[0][0] * wx + jb[0][1] * wy + jb[0][2] * wz
        hy = jb[1][0] * wx + jb[1][1] * wy + jb[1][2] * wz
        hz = jb[2][0] * wx + jb[2][1] * wy + jb[2][2] * wz
        mu = self.mu
        rx = tau_B[0] - (wy * hz - wz * hy) + mu * sx
        ry = tau_B[1] - (wz * hx - wx * hz) + mu * sy
        rz = tau_B[2] - (wx * hy - wy * hx) + mu * sz
        ji = self._jr_inv
        dwx = ji[0][0] * rx + ji[0][1] * ry + ji[0][2] * rz
        dwy = ji[1][0] * rx + ji[1][1] * ry + ji[1][2] * rz
        dwz = ji[2][0] * rx + ji[2][1] * ry + ji[2][2] * rz
        c = mu / self.J
        return [0.5 * (qw * wx + qy * wz - qz * wy),
                0.5 * (qw * wy + qz * wx - qx * wz),
                0.5 * (qw * wz + qx * wy - qy * wx),
                -0.5 * (qx * wx + qy * wy + qz * wz),
                dwx, dwy, dwz,
                -dwx - c * sx - (wy * sz - wz * sy),
                -dwy - c * sy - (wz * sx - wx * sz),
                -dwz - c * sz - (wx * sy - wy * sx)]

    def angular_momentum_B(self, y):
        """``H = J_B w + J sigma`` (Problem 6.8 note), N m s."""
        w = y[4:7]
        return tuple(sum(self.J_B[i][k] * w[k] for k in range(3)) + self.J * y[7 + i]
                     for i in range(3))

    def kinetic_energy(self, y):
        """``2T = w.(J_B - J)w + J |w + sigma|^2`` (Problem 6.8 note), J."""
        w = y[4:7]
        s = y[7:10]
        t = sum(w[i] * self.J_B[i][k] * w[k] for i in range(3) for k in range(3))
        t -= self.J * sum(x * x for x in w)
        t += self.J * sum((w[i] + s[i]) ** 2 for i in range(3))
        return 0.5 * t


class DualSpinner:
    """
    Section 6.12: dual-spinner (platform + axisymmetric rotor on b3) with a platform damper.

    Platform principal inertias ``J1, J2, J3`` about O (damper mass at z = 0 and the rotor
    included), rotor axial inertia ``Jr``, damper mass ``m`` at ``l b1 + z b3`` with spring ``k``
    and dashpot ``c``, total mass ``M``. State ``[q_NB (4), omega (3), Omega, z, zdot]``,
    Omega the rotor rate relative to the platform. Inputs: rotor torque T (6.188), body torque.

    Re-derived (the OCR of (6.185)-(6.187) is partly garbled) from the angular momentum about the
    composite centre of mass ``H = J_eff w + Jr Omega b3 - m l zdot b2`` with
    ``J_eff = [[J1 + m' z^2, 0, -m l z], [0, J2 + m' z^2, 0], [-m l z, 0, J3]]``,
    ``m' = m (1 - m/M)``: ``dH/dt + w x H = tau_B`` (6.177), the rotor ``Jr (dw3 + dOmega) = T``
    (6.188) and the damper (6.192), which is reproduced exactly. The three share the symmetric
    mass matrix of the kinetic energy
    ``T = 1/2 w.J_eff w + Jr Omega w3 + 1/2 Jr Omega^2 - m l w2 zdot + 1/2 m' zdot^2``.
    """

    def __init__(self, J1, J2, J3, rotor_inertia, mass, total_mass, arm, stiffness, damping):
        inertia_mod.validate(np.diag([J1, J2, J3]))
        if not (rotor_inertia > 0.0 and mass > 0.0 and total_mass > mass and stiffness >= 0.0
                and damping >= 0.0):
            raise ValueError('dual spinner needs rotor_inertia > 0, 0 < mass < total_mass, '
                             'stiffness >= 0, damping >= 0')
        self.J1, self.J2, self.J3 = float(J1), float(J2), float(J3)
        self.Jr = float(rotor_inertia)
        self.m = float(mass)
        self.M = float(total_mass)
        self.arm = float(arm)
        self.k = float(stiffness)
        self.c = float(damping)
        self.mp = self.m * (1.0 - self.m / self.M)
        self.size = 10

    def initial_state(self, q_NB, omega_BN_B, rotor_rate, z=0.0, zdot=0.0):
        """Flat state."""
        return list(quat.normalize(q_NB)) + [float(x) for x in omega_BN_B] + \
            [float(rotor_rate), float(z), float(zdot)]

    def mass_matrix(self, y):
        """5x5 mass matrix on (w1, w2, w3, Omega, zdot)."""
        z = y[8]
        ml = self.m * self.arm
        mz2 = self.mp * z * z
        return np.array([[self.J1 + mz2, 0.0, -ml * z, 0.0, 0.0],
                         [0.0, self.J2 + mz2, 0.0, 0.0, -ml],
                         [-ml * z, 0.0, self.J3, self.Jr, 0.0],
                         [0.0, 0.0, self.Jr, self.Jr, 0.0],
                         [0.0, -ml, 0.0, 0.0, self.mp]])

    def angular_momentum_B(self, y):
        """H about the composite centre of mass, body axes, N m s (class doc)."""
        v = self.mass_matrix(y)[:3] @ np.array(list(y[4:8]) + [y[9]])
        return tuple(float(x) for x in v)

    def kinetic_energy(self, y):
        """Kinetic energy about the composite centre of mass plus spring energy, J."""
        v = np.array(list(y[4:8]) + [y[9]])
        return float(0.5 * v @ self.mass_matrix(y) @ v + 0.5 * self.k * y[8] ** 2)

    def rhs(self, t, y, rotor_torque=0.0, tau_B=(0.0, 0.0, 0.0)):
        """Time derivative of the state (class doc)."""
        qx, qy, qz, qw, w1, w2, w3, om, z, zd = y[:10]
        ml, mp, jr = self.m * self.arm, self.mp, self.Jr
        mz2 = mp * z * z
        h1 = (self.J1 + mz2) * w1 - ml * z * w3
        h2 = (self.J2 + mz2) * w2 - ml * zd
        h3 = -ml * z * w1 + self.J3 * w3 + jr * om
        # dJ_eff/dt w: d(m' z^2) = 2 m' z zd ; d(-m l z) = -m l zd
        d1 = 2.0 * mp * z * zd * w1 - ml * zd * w3
        d2 = 2.0 * mp * z * zd * w2
        d3 = -ml * zd * w1
        b = np.array([
            tau_B[0] - d1 - (w2 * h3 - w3 * h2),
            tau_B[1] - d2 - (w3 * h1 - w1 * h3),
            tau_B[2] - d3 - (w1 * h2 - w2 * h1),
            rotor_torque,
            -self.c * zd - self.k * z + mp * (w1 * w1 + w2 * w2) * z - ml * w1 * w3,
        ])
        acc = np.linalg.solve(self.mass_matrix(y), b)
        return [0.5 * (qw * w1 + qy * w3 - qz * w2),
                0.5 * (qw * w2 + qz * w1 - qx * w3),
                0.5 * (qw * w3 + qx * w2 - qy * w1),
                -0.5 * (qx * w1 + qy * w2 + qz * w3),
                float(acc[0]), float(acc[1]), float(acc[2]), float(acc[3]), zd, float(acc[4])]
