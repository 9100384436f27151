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

from attitude_sim.dynamics import equations, torques
from attitude_sim.dynamics import inertia as inertia_mod
from attitude_sim.dynamics.state import DUAL_SPIN, FUEL_SLUG, OMEGA_BN_B, Q_NB, StateLayout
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

    Wheel friction (:func:`attitude_sim.dynamics.torques.friction_torque` of the relative speed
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
        self.layout = StateLayout(n_wheels=self.n_wheels)
        self.size = self.layout.size
        self.friction = tuple((w.coulomb_friction, w.viscous_friction, w.coulomb_speed)
                              for w in self.wheels)
        self.parameters = equations.GyrostatParameters(
            J_B=self.J_B, J_rate=self.J_rate, J_rate_inv=self.J_rate_inv,
            axes=tuple(w.axis for w in self.wheels),
            inv_js=tuple(1.0 / w.spin_inertia for w in self.wheels), friction=self.friction,
            orbit=equations.OrbitPlane.of(orbit), gravity_gradient=self.gravity_gradient)
        """The public description the laws and the code generator read."""

    @property
    def has_friction(self) -> bool:
        """Tell whether any wheel has Coulomb or viscous friction (``parameters``)."""
        return self.parameters.has_friction

    def friction_torques(self, y):
        """Friction torque f_i of each wheel (N m; ``dh_i/dt = u_i - f_i``) at state y."""
        return equations.friction_torques(self.parameters, self.wheel_speeds(y))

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
        return equations.nadir_B(self.parameters.orbit, t, q)

    def gravity_gradient_torque_B(self, t, q):
        """Gravity-gradient torque (6.146) at time t for ``q = q_NB``, body axes, N m."""
        return torques.gravity_gradient(self.parameters.orbit.rate, self.a3_B(t, q), self.J_B)

    def rhs(self, t, y, u=(), tau_B=(0.0, 0.0, 0.0)):
        """Time derivative of the state: :func:`attitude_sim.dynamics.equations.gyrostat`."""
        lay = self.layout
        dq, dw, dh, dphi = equations.gyrostat(self.parameters, t, y[Q_NB], y[OMEGA_BN_B],
                                              y[lay.h_W], u, tau_B)
        return [*dq, *dw, *dh, *dphi]

    def angular_momentum_B(self, y):
        """Total angular momentum ``H = J' w + sum h_i g_i`` (6.169) in body axes, N m s."""
        return equations.gyrostat_momentum_B(self.parameters, y[OMEGA_BN_B], y[self.layout.h_W])

    def kinetic_energy(self, y):
        """``T = 1/2 w.J'w + sum h_i^2 / (2 Js_i)``, J: the law of :mod:`equations`."""
        return equations.gyrostat_kinetic_energy(self.parameters, y[OMEGA_BN_B],
                                                 y[self.layout.h_W])

    def wheel_speeds(self, y):
        """Wheel speeds relative to the body ``Omega_i = h_i / Js_i - g_i . w``, rad/s."""
        w = y[OMEGA_BN_B]
        p = self.parameters
        return [equations.wheel_speed(p, i, h, w) for i, h in enumerate(y[self.layout.h_W])]

    def potential_energy(self, t, y):
        """Gravity-gradient potential ``V = 3/2 n^2 a3.J a3`` (J); 0 without gravity gradient."""
        if not self.gravity_gradient:
            return 0.0
        a = self.a3_B(t, y[Q_NB])
        jb = self.J_B
        n = self.parameters.orbit.rate
        return 1.5 * n ** 2 * sum(a[i] * jb[i][k] * a[k] for i in range(3) for k in range(3))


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
        self.J_rate_inv = _rows(np.linalg.inv(jr))
        """(J_B - J I)^-1, rows."""
        self.layout = StateLayout(FUEL_SLUG)
        self.size = self.layout.size

    def initial_state(self, q_NB, omega_BN_B, sigma=(0.0, 0.0, 0.0)):
        """Flat state."""
        return list(quat.normalize(q_NB)) + [float(x) for x in omega_BN_B] + \
            [float(x) for x in sigma]

    def rhs(self, t, y, tau_B=(0.0, 0.0, 0.0)):
        """Time derivative of the state: :func:`attitude_sim.dynamics.equations.fuel_slug`."""
        dq, dw, ds = equations.fuel_slug(self.J_B, self.J_rate_inv, self.J, self.mu, y[Q_NB],
                                         y[OMEGA_BN_B], y[self.layout.sigma_B], tau_B)
        return [*dq, *dw, *ds]

    def angular_momentum_B(self, y):
        """``H = J_B w + J sigma`` (Problem 6.8 note), N m s."""
        w = y[OMEGA_BN_B]
        sigma = y[self.layout.sigma_B]
        return tuple(sum(self.J_B[i][k] * w[k] for k in range(3)) + self.J * sigma[i]
                     for i in range(3))

    def kinetic_energy(self, y):
        """``2T = w.(J_B - J)w + J |w + sigma|^2`` (Problem 6.8 note), J."""
        w = y[OMEGA_BN_B]
        s = y[self.layout.sigma_B]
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
        self.layout = StateLayout(DUAL_SPIN)
        self.size = self.layout.size

    def initial_state(self, q_NB, omega_BN_B, rotor_rate, z=0.0, zdot=0.0):
        """Flat state."""
        return list(quat.normalize(q_NB)) + [float(x) for x in omega_BN_B] + \
            [float(rotor_rate), float(z), float(zdot)]

    def mass_matrix(self, y):
        """5x5 mass matrix on (w1, w2, w3, Omega, zdot)."""
        z = y[self.layout.damper_z]
        ml = self.m * self.arm
        mz2 = self.mp * z * z
        return np.array([[self.J1 + mz2, 0.0, -ml * z, 0.0, 0.0],
                         [0.0, self.J2 + mz2, 0.0, 0.0, -ml],
                         [-ml * z, 0.0, self.J3, self.Jr, 0.0],
                         [0.0, 0.0, self.Jr, self.Jr, 0.0],
                         [0.0, -ml, 0.0, 0.0, self.mp]])

    def _velocities(self, y):
        """(w1, w2, w3, Omega, zdot): the velocities the mass matrix acts on."""
        lay = self.layout
        return np.array(list(y[lay.omega_BN_B]) + [y[lay.rotor_rate], y[lay.damper_zdot]])

    def angular_momentum_B(self, y):
        """H about the composite centre of mass, body axes, N m s (class doc)."""
        v = self.mass_matrix(y)[:3] @ self._velocities(y)
        return tuple(float(x) for x in v)

    def kinetic_energy(self, y):
        """Kinetic energy about the composite centre of mass plus spring energy, J."""
        v = self._velocities(y)
        z = y[self.layout.damper_z]
        return float(0.5 * v @ self.mass_matrix(y) @ v + 0.5 * self.k * z ** 2)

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
        return [*quat.derivative((qx, qy, qz, qw), (w1, w2, w3)),
                float(acc[0]), float(acc[1]), float(acc[2]), float(acc[3]), zd, float(acc[4])]
