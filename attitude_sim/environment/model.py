# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The spacecraft's surroundings at a simulated time: position, Earth rotation, field, Sun, air.

:class:`EnvironmentConfig` is what the ``orbit.epoch``, ``environment.*``, ``disturbances.*``
and ``facets.*`` parameters describe; :class:`Environment` evaluates, for the circular orbit of
the configuration, everything in ECI that depends on the time only (:class:`Surroundings`):

- exact at every call: the position ``r_N`` and velocity ``v_N`` (the orbit's closed form), the
  Greenwich mean sidereal time ``theta`` (IAU 1982, :func:`time_frames.gmst`) and so the ECEF
  position, and the shadow fraction (conical Earth shadow) from ``r_N`` and the Sun's position;
- on nodes every ``interpolation_step`` seconds (t = 0, h, 2h, ...) and linear in t between two
  nodes: the geomagnetic field ``B_N`` (IGRF-14 or its tilted dipole at the node's ECEF position
  and date, rotated into ECI), the Sun's position ``sun_N`` (the Almanac's formula) and the air
  density ``rho`` (Vallado's exponential table at the node's WGS-84 altitude). These vary on
  the orbit's time scale (the dipole's direction turns at about twice the orbital rate, the
  higher degrees faster): the interpolation error is ``h^2/8 max|f''|``; measured over a
  500 km sun-synchronous orbit at h = 10 s (``test/environment/test_model.py``): 4.0 nT for
  IGRF (1e-4 of the field), 2.2 nT for the dipole, 1e-5 relative in density, 0.1 m in the
  Sun's position; the error grows as h^2. ``interpolation_step`` 0 evaluates them at every
  call.

Everything is a pure function of t: the engine and the checker evaluate the same numbers.
Dates: t = 0 is the epoch (UTC), simulated seconds are added as uniform seconds; IGRF's date
is the decimal year of the node's instant.
"""

from __future__ import annotations

from dataclasses import dataclass, field
import math
from typing import NamedTuple, Optional, Sequence

from attitude_sim.environment import disturbances, magnetic, sun, time_frames
from attitude_sim.environment.disturbances import Plate

Vector3 = tuple[float, float, float]

FIELD_MODELS = ('none', 'dipole', 'igrf')
"""The values of ``environment.magnetic_field``."""


@dataclass(frozen=True)
class EnvironmentConfig:
    """
    The environment's configuration (all off by default: no epoch, no field, no disturbance).

    ``epoch``: ISO 8601 UTC of t = 0 ('' = none); ``magnetic_field``: one of
    :data:`FIELD_MODELS`; ``interpolation_step``: s between the nodes of the field, Sun and
    density (0 = exact at every call); ``residual_dipole``: A m^2, body axes; ``drag``,
    ``srp``: whether the facet drag and solar radiation pressure torques act; ``plates``: the
    surface (:class:`~attitude_sim.environment.disturbances.Plate`), named by ``plate_names``;
    ``corotating``: the atmosphere turns with the Earth.
    """

    epoch: str = ''
    magnetic_field: str = 'none'
    interpolation_step: float = 10.0
    residual_dipole: Vector3 = (0.0, 0.0, 0.0)
    drag: bool = False
    srp: bool = False
    plates: tuple[Plate, ...] = ()
    plate_names: tuple[str, ...] = ()
    corotating: bool = True
    days0: float = field(default=0.0, compare=False)
    """Days since J2000.0 of the epoch (computed from ``epoch``)."""

    def __post_init__(self) -> None:
        """Compute the epoch's day number (a ValueError names the rule)."""
        if self.epoch:
            object.__setattr__(self, 'days0', time_frames.epoch_days(self.epoch))

    @property
    def enabled(self) -> bool:
        """Tell whether an epoch is set: the environment's truth is then published."""
        return bool(self.epoch)

    @property
    def has_torques(self) -> bool:
        """Tell whether any disturbance torque acts."""
        return any(self.residual_dipole) or self.drag or self.srp


class Surroundings(NamedTuple):
    """
    The surroundings at time t, ECI unless named otherwise (SI units).

    ``r_N``, ``v_N``: position and velocity (m, m/s); ``theta``: GMST (rad; ECEF = R3(theta)
    ECI); ``B_N``: geomagnetic field (T; zeros without a field model); ``sun_N``: the Sun's
    position from the Earth's centre (m); ``shadow``: the fraction of the Sun's disc the
    Earth hides (0 lit .. 1 umbra); ``rho``: air density (kg/m^3).
    """

    t: float
    r_N: Vector3
    v_N: Vector3
    theta: float
    B_N: Vector3
    sun_N: Vector3
    shadow: float
    rho: float

    @property
    def r_E(self) -> Vector3:
        """Return the ECEF position (m)."""
        return time_frames.eci_to_ecef(self.r_N, self.theta)  # type: ignore[return-value]

    @property
    def sun_from_spacecraft_N(self) -> Vector3:
        """Return the vector from the spacecraft to the Sun, ECI (m)."""
        s, r = self.sun_N, self.r_N
        return (s[0] - r[0], s[1] - r[1], s[2] - r[2])


class _Node(NamedTuple):
    B_N: Vector3
    sun_N: Vector3
    rho: float


class Environment:
    """The surroundings of a circular orbit at any simulated time (module docstring)."""

    def __init__(self, config: EnvironmentConfig, orbit: object) -> None:
        if not config.enabled:
            raise ValueError('the environment needs an epoch (orbit.epoch)')
        self.config = config
        self.orbit = orbit
        p, q, _ = orbit.plane_axes()  # type: ignore[attr-defined]
        self._p, self._q = tuple(p), tuple(q)
        self._radius = float(orbit.radius)  # type: ignore[attr-defined]
        self._rate = float(orbit.rate)  # type: ignore[attr-defined]
        self._u0 = float(orbit.arg_latitude)  # type: ignore[attr-defined]
        self.days0 = config.days0
        self.h = float(config.interpolation_step)
        self._field = config.magnetic_field
        self._need_rho = config.drag
        self._nodes: dict[int, _Node] = {}
        self._gauss: Optional[tuple[float, magnetic.Gauss]] = None

    # --- exact ----------------------------------------------------------------------------

    def position_velocity(self, t: float) -> tuple[Vector3, Vector3]:
        """Return ``(r_N, v_N)`` (m, m/s) at t: the orbit's closed form."""
        u = self._u0 + self._rate * t
        c, s = math.cos(u), math.sin(u)
        p, q, r = self._p, self._q, self._radius
        v = self._rate * r
        return ((r * (c * p[0] + s * q[0]), r * (c * p[1] + s * q[1]), r * (c * p[2] + s * q[2])),
                (v * (-s * p[0] + c * q[0]), v * (-s * p[1] + c * q[1]),
                 v * (-s * p[2] + c * q[2])))

    def days(self, t: float) -> float:
        """Return the days since J2000.0 (UTC) of simulated time t (s)."""
        return self.days0 + t / time_frames.SECONDS_PER_DAY

    def theta(self, t: float) -> float:
        """Return the GMST (rad) at simulated time t."""
        return time_frames.gmst(self.days(t))

    # --- on nodes -------------------------------------------------------------------------

    def field_N(self, t: float, r_N: Vector3) -> Vector3:
        """Return the field model's B (T) in ECI at t and position r_N, evaluated exactly."""
        if self._field == 'none':
            return (0.0, 0.0, 0.0)
        days = self.days(t)
        year = time_frames.decimal_year(days)
        theta = time_frames.gmst(days)
        r_E = time_frames.eci_to_ecef(r_N, theta)
        g = self._coefficients(year)
        if self._field == 'dipole':
            b_E = magnetic.dipole_ecef(r_E, g)
        else:
            b_E = magnetic.igrf_ecef(r_E, g)
        return time_frames.ecef_to_eci(b_E, theta)  # type: ignore[return-value]

    def _coefficients(self, year: float) -> magnetic.Gauss:
        # the coefficients at the node's own date (the secular variation applied exactly)
        cached = self._gauss
        if cached is None or cached[0] != year:
            cached = self._gauss = (year, magnetic.gauss(year))
        return cached[1]

    def density(self, t: float, r_N: Vector3) -> float:
        """Return the air's mass density, kg/m^3, at t and r_N: Vallado's table, WGS-84 height."""
        alt = time_frames.geodetic(time_frames.eci_to_ecef(r_N, self.theta(t)))[2]
        return disturbances.density(max(alt, 0.0))

    def _exact_node(self, t: float) -> _Node:
        r_N, _ = self.position_velocity(t)
        sun_N = sun.sun_position(self.days(t))
        rho = self.density(t, r_N) if self._need_rho else 0.0
        return _Node(self.field_N(t, r_N), tuple(sun_N), rho)  # type: ignore[arg-type]

    def _node(self, j: int) -> _Node:
        node = self._nodes.get(j)
        if node is None:
            if len(self._nodes) > 64:
                self._nodes.clear()
            node = self._nodes[j] = self._exact_node(j * self.h)
        return node

    def _interpolated(self, t: float) -> _Node:
        h = self.h
        if h <= 0.0:
            return self._exact_node(t)
        x = t / h
        j = math.floor(x)
        f = x - j
        a = self._node(j)
        if f == 0.0:
            return a
        b = self._node(j + 1)
        ab, bb, asn, bsn = a.B_N, b.B_N, a.sun_N, b.sun_N
        return _Node((ab[0] + f * (bb[0] - ab[0]), ab[1] + f * (bb[1] - ab[1]),
                      ab[2] + f * (bb[2] - ab[2])),
                     (asn[0] + f * (bsn[0] - asn[0]), asn[1] + f * (bsn[1] - asn[1]),
                      asn[2] + f * (bsn[2] - asn[2])),
                     a.rho + f * (b.rho - a.rho))

    # --- all ------------------------------------------------------------------------------

    def at(self, t: float) -> Surroundings:
        """Return the surroundings at simulated time t (s)."""
        r_N, v_N = self.position_velocity(t)
        node = self._interpolated(t)
        shadow = sun.shadow_fraction(r_N, node.sun_N)
        return Surroundings(t, r_N, v_N, self.theta(t), node.B_N, node.sun_N, shadow, node.rho)


def plates_of(names: Sequence[str], areas: Sequence[float], normals: Sequence[float],
              centers: Sequence[float], drag: Sequence[float], specular: Sequence[float],
              diffuse: Sequence[float]) -> tuple[Plate, ...]:
    """Return the plates of the flattened ``facets.*`` arrays (normals normalised)."""
    out = []
    for i in range(len(names)):
        n = normals[3 * i: 3 * i + 3]
        norm = math.sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2])
        out.append(Plate(float(areas[i]), (n[0] / norm, n[1] / norm, n[2] / norm),
                         tuple(float(c) for c in centers[3 * i: 3 * i + 3]),  # type: ignore
                         float(drag[i]), float(specular[i]), float(diffuse[i])))
    return tuple(out)
