# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Circular orbit and the LVLH frame A of Wie Section 6.10.1.

LVLH (frame A): a1 along the orbital velocity, a2 = -orbit normal, a3 toward the Earth (nadir);
A rotates relative to the inertial frame N at ``omega_AN = -n a2`` (6.138).
Position at argument of latitude u: ``r_N = R3(-raan) R1(-i) [r cos u, r sin u, 0]``,
``u = u0 + n t``. SI units: m, s, rad.
"""

from dataclasses import dataclass
import functools
import math

from attitude_sim.kinematics import quaternion as quat, scalar

R_EARTH = 6378137.0
"""Equatorial radius of the Earth, m (docs/conventions.md#orbit)."""
MU_EARTH = 3.986004418e14
"""Gravitational parameter of the Earth, m^3/s^2 (docs/conventions.md#orbit)."""


@dataclass(frozen=True)
class CircularOrbit:
    """A circular orbit: radius ``radius`` (m), rate ``rate`` (rad/s), angles in rad."""

    radius: float
    rate: float
    inclination: float = 0.0
    raan: float = 0.0
    arg_latitude: float = 0.0

    @classmethod
    def from_altitude(cls, altitude, rate=0.0, inclination=0.0, raan=0.0, arg_latitude=0.0):
        """Make an orbit of altitude (m) above R_EARTH; ``rate > 0`` overrides sqrt(mu/r^3)."""
        r = R_EARTH + altitude
        if not r > 0.0:
            raise ValueError(f'orbit radius {r} m must be positive')
        n = rate if rate > 0.0 else math.sqrt(MU_EARTH / r ** 3)
        return cls(r, n, inclination, raan, arg_latitude)

    @property
    def period(self):
        """Orbital period 2 pi / n, s."""
        return 2.0 * math.pi / self.rate

    def plane_axes(self):
        """Return unit vectors P (u = 0), Q (u = 90 deg) and the orbit normal W, in ECI."""
        ci, si = math.cos(self.inclination), math.sin(self.inclination)
        co, so = math.cos(self.raan), math.sin(self.raan)
        # R3(-raan) R1(-i) applied to x, y, z
        p = (co, so, 0.0)
        q = (-so * ci, co * ci, si)
        w = (so * si, -co * si, ci)
        return p, q, w

    def argument_of_latitude(self, t):
        """u(t) = u0 + n t, rad."""
        return self.arg_latitude + self.rate * t

    def position(self, t):
        """ECI position r_N (m) at time t (s)."""
        p, q, _ = self.plane_axes()
        u = self.argument_of_latitude(t)
        c, s = math.cos(u) * self.radius, math.sin(u) * self.radius
        return tuple(c * pi + s * qi for pi, qi in zip(p, q))

    def velocity(self, t):
        """ECI velocity v_N (m/s) at time t (s)."""
        p, q, _ = self.plane_axes()
        u = self.argument_of_latitude(t)
        v = self.rate * self.radius
        c, s = math.cos(u) * v, math.sin(u) * v
        return tuple(-s * pi + c * qi for pi, qi in zip(p, q))

    def lvlh_axes(self, t):
        """Return unit vectors (a1, a2, a3) of LVLH in ECI at time t."""
        p, q, w = self.plane_axes()
        u = self.argument_of_latitude(t)
        c, s = math.cos(u), math.sin(u)
        a3 = tuple(-(c * pi + s * qi) for pi, qi in zip(p, q))
        a1 = tuple(-s * pi + c * qi for pi, qi in zip(p, q))
        a2 = tuple(-wi for wi in w)
        return a1, a2, a3

    def q_NA_from_axes(self, t):
        """Orientation of LVLH in ECI from the triad (columns of R are a1, a2, a3 in N)."""
        a1, a2, a3 = self.lvlh_axes(t)
        m = tuple((a1[i], a2[i], a3[i]) for i in range(3))
        return quat.from_rotation_matrix(m)

    @functools.cached_property
    def q_NA0(self):
        """``q_NA`` at t = 0, from the LVLH triad (:meth:`q_NA_from_axes`); computed once."""
        return self.q_NA_from_axes(0.0)

    def q_NA(self, t):
        """
        Orientation of LVLH in ECI, ``q_NA`` (v_N = R(q_NA) v_A); unit, sign continuous in t.

        A rotates at the constant ``omega_AN_A = (0, -n, 0)`` (6.138), so
        ``q_NA(t) = q_NA(0) * (0, sin(-n t / 2), 0, cos(-n t / 2))``: two trigonometric
        calls instead of building the triad (tested against :meth:`q_NA_from_axes`). Written
        with :mod:`attitude_sim.kinematics.scalar`, so that t may also be a symbol of the code
        generator (the node's state packer is generated from this method).
        """
        h = -0.5 * self.rate * t
        s, c = scalar.sin(h), scalar.cos(h)
        x, y, z, w = self.q_NA0
        # q0 * (0, s, 0, c)
        return (x * c - z * s, w * s + y * c, z * c + x * s, w * c - y * s)

    def omega_AN_A(self):
        """Angular velocity of LVLH relative to ECI, in LVLH: (0, -n, 0) rad/s (6.138)."""
        return (0.0, -self.rate, 0.0)
