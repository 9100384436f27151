# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Environmental disturbance laws: residual magnetic dipole, atmospheric density and drag, SRP.

Pure functions of plain floats (SI units; body axes B unless a name says otherwise), each law
written once; they are not yet wired into the node or the engine (docs/environment.md).

Residual dipole: ``tau_B = m_B x B_B`` (m in A m^2, B in tesla; Wertz (ed.), *Spacecraft
Attitude Determination and Control*, 1978, Section 17.2, environmental torques).

Density: the exponential atmosphere of Vallado, *Fundamentals of Astrodynamics and
Applications*, 4th ed., Table 8-4 (CIRA-72 based): in the band of base altitude ``h0``,
``rho = rho0 exp(-(h - h0) / H)`` for ``h0 <= h < `` the next base; the last band, 1000 km,
continues upward. Each band is continuous; the table's scale heights join the bands to its
four-digit rounding: a band's end differs from the next base's density by at most 1e-4
relative, except 1.4e-3 at 25 km (``band_jumps``), where the density steps up by 0.14 %.

Facet drag, as Basilisk's ``facetDragDynamicEffector`` (``plateDrag``): for plate i of area
A_i, outward unit normal n_i, centre of pressure r_i (from the centre of mass) and drag
coefficient Cd_i, with ``v`` the velocity of the spacecraft relative to the air (body axes)::

    F_i = -1/2 rho |v|^2 Cd_i A_i max(0, n_i . v_hat) v_hat,   tau = sum r_i x F_i

Facet SRP, as Basilisk's ``facetSRPDynamicEffector`` (the flat-plate model with absorbed,
specular and Lambertian-diffuse fractions, Wertz Section 17.2): with ``s_hat`` the unit vector
from the spacecraft to the Sun, ``cos theta = n . s_hat`` and ``P = P_1AU (1 AU / d)^2``::

    F = -P nu A cos(theta) [(1 - rho_s) s_hat + 2 (rho_s cos(theta) + rho_d / 3) n]
        for cos(theta) > 0, else 0;   tau = sum r x F

Where these differ from Basilisk (src/simulation/dynamics/facetDragEffector and
facetSRPDynamicEffector, AVSLab/basilisk at babdff7, bsk 2.12.1): the laws are the same term
for term (test/environment/test_disturbances.py runs both on one case each: 1e-15 relative);
Basilisk gives torques about its body point B and places the plates from B, here from the
centre of mass; Basilisk's SRP pressure is 1368 W/m^2 / c = 4.563e-6 N/m^2, the default here
4.56e-6 (``pressure_1au``); Basilisk takes the wind from a message, here
:func:`air_relative_velocity_N` gives the co-rotating atmosphere; Basilisk's articulated
facets have no counterpart (a caller passes the plates' current normals).

Neglected: self-shadowing between plates, lift and the angle-dependence of Cd, thermal
re-emission, Earth albedo and infrared, the winds and the variations of the atmosphere with
solar and geomagnetic activity, time of day and latitude.
"""

from dataclasses import dataclass
import functools
import math
from typing import Sequence

from attitude_sim.environment.sun import AU

SOLAR_PRESSURE_1AU = 4.56e-6
"""Solar radiation pressure at 1 AU on an absorbing surface, N/m^2 (1367 W/m^2 over c)."""
OMEGA_EARTH = 7.292115e-5
"""The Earth's rotation rate, rad/s (WGS-84): the co-rotating atmosphere's."""

Vector3 = tuple[float, float, float]

# Vallado, Fundamentals of Astrodynamics and Applications, 4th ed., Table 8-4: base altitude
# h0 (km), nominal density rho0 (kg/m^3), scale height H (km)
VALLADO_TABLE_8_4: tuple[tuple[float, float, float], ...] = (
    (0.0, 1.225, 7.249),
    (25.0, 3.899e-2, 6.349),
    (30.0, 1.774e-2, 6.682),
    (40.0, 3.972e-3, 7.554),
    (50.0, 1.057e-3, 8.382),
    (60.0, 3.206e-4, 7.714),
    (70.0, 8.770e-5, 6.549),
    (80.0, 1.905e-5, 5.799),
    (90.0, 3.396e-6, 5.382),
    (100.0, 5.297e-7, 5.877),
    (110.0, 9.661e-8, 7.263),
    (120.0, 2.438e-8, 9.473),
    (130.0, 8.484e-9, 12.636),
    (140.0, 3.845e-9, 16.149),
    (150.0, 2.070e-9, 22.523),
    (180.0, 5.464e-10, 29.740),
    (200.0, 2.789e-10, 37.105),
    (250.0, 7.248e-11, 45.546),
    (300.0, 2.418e-11, 53.628),
    (350.0, 9.518e-12, 53.298),
    (400.0, 3.725e-12, 58.515),
    (450.0, 1.585e-12, 60.828),
    (500.0, 6.967e-13, 63.822),
    (600.0, 1.454e-13, 71.835),
    (700.0, 3.614e-14, 88.667),
    (800.0, 1.170e-14, 124.64),
    (900.0, 5.245e-15, 181.05),
    (1000.0, 3.019e-15, 268.00),
)


def _cross(a: Sequence[float], b: Sequence[float]) -> Vector3:
    """Return ``a x b`` of two 3-vectors."""
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _dot(a: Sequence[float], b: Sequence[float]) -> float:
    """Return ``a . b`` of two 3-vectors."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def magnetic_dipole_torque(m_B: Sequence[float], B_B: Sequence[float]) -> Vector3:
    """
    Return the torque of a residual magnetic dipole, ``tau_B = m_B x B_B`` (N m).

    ``m_B``: the spacecraft's dipole moment (A m^2), ``B_B``: the field (tesla), both in body
    axes (the field of :mod:`attitude_sim.environment.magnetic` rotated into B).
    """
    return _cross(m_B, B_B)


def density(alt_m: float) -> float:
    """
    Return the mass density of the air (kg/m^3) at a geometric altitude (m), Vallado Table 8-4.

    ``rho0 exp(-(h - h0) / H)`` in the band whose base h0 is the highest at or below h; above
    1000 km the last band continues. A negative or non-finite altitude is a ``ValueError``.
    """
    if not math.isfinite(alt_m) or alt_m < 0.0:
        raise ValueError(f'altitude {alt_m!r} m: the table starts at 0 m')
    h = alt_m / 1000.0
    h0, rho0, scale = VALLADO_TABLE_8_4[0]
    for row in VALLADO_TABLE_8_4:
        if row[0] > h:
            break
        h0, rho0, scale = row
    return rho0 * math.exp(-(h - h0) / scale)


def band_jumps() -> tuple[float, ...]:
    """Return each band's end value over the next base's, minus 1: how the table fails to join."""
    out = []
    for (h0, rho0, scale), nxt in zip(VALLADO_TABLE_8_4, VALLADO_TABLE_8_4[1:]):
        out.append(rho0 * math.exp(-(nxt[0] - h0) / scale) / nxt[1] - 1.0)
    return tuple(out)


@dataclass(frozen=True)
class Plate:
    """
    A flat plate of the spacecraft's surface, for drag and solar radiation pressure.

    ``area`` (m^2); ``normal_B`` the outward unit normal, body axes (held to unit norm within
    1e-9); ``r_B`` the centre of pressure from the centre of mass (m, body axes);
    ``drag_coefficient`` Cd; ``specular`` rho_s and ``diffuse`` rho_d, the fractions of the
    incident light reflected specularly and diffusely (each in [0, 1], their sum <= 1; the
    rest is absorbed).
    """

    area: float
    normal_B: Vector3
    r_B: Vector3 = (0.0, 0.0, 0.0)
    drag_coefficient: float = 2.2
    specular: float = 0.0
    diffuse: float = 0.0

    @functools.cached_property
    def row(self) -> tuple[float, ...]:
        """Return ``(nx, ny, nz, rx, ry, rz, Cd, A, rho_s, rho_d)``: the loops' flat form."""
        n, r = self.normal_B, self.r_B
        return (n[0], n[1], n[2], r[0], r[1], r[2], self.drag_coefficient, self.area,
                self.specular, self.diffuse)

    def __post_init__(self) -> None:
        """Refuse a negative area, a normal that is not a unit vector, impossible optics."""
        if not (self.area >= 0.0 and math.isfinite(self.area)):
            raise ValueError(f'plate area {self.area!r}: not a finite value >= 0')
        if abs(math.sqrt(_dot(self.normal_B, self.normal_B)) - 1.0) > 1e-9:
            raise ValueError(f'plate normal {self.normal_B!r}: not a unit vector')
        if not (0.0 <= self.specular <= 1.0 and 0.0 <= self.diffuse <= 1.0
                and self.specular + self.diffuse <= 1.0):
            raise ValueError(f'plate reflectivities {self.specular!r}, {self.diffuse!r}: each '
                             'in [0, 1] and their sum <= 1')
        if not self.drag_coefficient >= 0.0:
            raise ValueError(f'plate drag coefficient {self.drag_coefficient!r}: not >= 0')


def air_relative_velocity_N(r_N: Sequence[float], v_N: Sequence[float],
                            corotating: bool = True) -> Vector3:
    """
    Return the spacecraft's velocity relative to the air, ECI (m/s): ``v - omega_E x r``.

    ``r_N``, ``v_N``: position and velocity in ECI (m, m/s). With ``corotating`` the atmosphere
    turns with the Earth (``omega_E = OMEGA_EARTH`` about the ECI z axis, the mean pole: the
    tilt of the true pole is below 1e-4 rad); without, it is at rest in ECI. Rotate the result
    into body axes (``quaternion.rotate_inverse(q_NB, v)``) for :func:`facet_drag`.
    """
    if not corotating:
        return (float(v_N[0]), float(v_N[1]), float(v_N[2]))
    return (v_N[0] + OMEGA_EARTH * r_N[1], v_N[1] - OMEGA_EARTH * r_N[0], float(v_N[2]))


def facet_drag(plates: Sequence[Plate], rho: float,
               v_rel_B: Sequence[float]) -> tuple[Vector3, Vector3]:
    """
    Return the drag force and torque about the centre of mass, ``(F_B, tau_B)`` (N, N m).

    ``rho``: density (kg/m^3); ``v_rel_B``: the spacecraft's velocity relative to the air,
    body axes (m/s; :func:`air_relative_velocity_N` rotated into B). A plate whose normal
    faces the flow (``n . v_hat > 0``) feels ``F = -1/2 rho |v|^2 Cd A (n . v_hat) v_hat``
    (Basilisk's facetDragDynamicEffector); ``tau = sum r x F``. Below 1e-12 m/s: no force.
    """
    vx, vy, vz = v_rel_B
    speed = math.sqrt(vx * vx + vy * vy + vz * vz)
    fx = fy = fz = tx = ty = tz = 0.0
    if speed <= 1e-12:
        return (fx, fy, fz), (tx, ty, tz)
    ux, uy, uz = vx / speed, vy / speed, vz / speed
    q = 0.5 * rho * speed * speed
    for p in plates:
        n0, n1, n2, r0, r1, r2, cd, area, _, _ = p.row
        cos_a = n0 * ux + n1 * uy + n2 * uz
        if cos_a <= 0.0:
            continue
        k = -q * cd * area * cos_a
        f0, f1, f2 = k * ux, k * uy, k * uz
        fx, fy, fz = fx + f0, fy + f1, fz + f2
        # r x F, written out (the hot loop)
        tx, ty, tz = tx + (r1 * f2 - r2 * f1), ty + (r2 * f0 - r0 * f2), tz + (r0 * f1 - r1 * f0)
    return (fx, fy, fz), (tx, ty, tz)


def facet_srp(plates: Sequence[Plate], s_B: Sequence[float], nu: float = 1.0,
              pressure_1au: float = SOLAR_PRESSURE_1AU) -> tuple[Vector3, Vector3]:
    """
    Return the solar radiation force and torque about the centre of mass, ``(F_B, tau_B)``.

    ``s_B``: the vector from the spacecraft to the Sun, body axes (m; its length d gives the
    pressure ``pressure_1au (AU / d)^2``); ``nu``: the lit fraction of the Sun's disc, 0..1
    (``1 - shadow_fraction``). A plate facing the Sun (``cos theta = n . s_hat > 0``) feels
    ``F = -P nu A cos(theta) [(1 - rho_s) s_hat + 2 (rho_s cos(theta) + rho_d / 3) n]``
    (Basilisk's facetSRPDynamicEffector); ``tau = sum r x F``.
    """
    if not 0.0 <= nu <= 1.0:
        raise ValueError(f'lit fraction nu {nu!r}: not in [0, 1]')
    sx, sy, sz = s_B
    d = math.sqrt(sx * sx + sy * sy + sz * sz)
    if not d > 0.0:
        raise ValueError('the spacecraft-to-Sun vector is zero')
    ux, uy, uz = sx / d, sy / d, sz / d
    ratio = AU / d
    pressure = pressure_1au * ratio * ratio * nu
    fx = fy = fz = tx = ty = tz = 0.0
    for p in plates:
        n0, n1, n2, r0, r1, r2, _, area, spec, diff = p.row
        cos_t = n0 * ux + n1 * uy + n2 * uz
        if cos_t <= 0.0:
            continue
        k = -pressure * area * cos_t
        a = k * (1.0 - spec)
        b = k * 2.0 * (spec * cos_t + diff / 3.0)
        f0, f1, f2 = a * ux + b * n0, a * uy + b * n1, a * uz + b * n2
        fx, fy, fz = fx + f0, fy + f1, fz + f2
        tx, ty, tz = tx + (r1 * f2 - r2 * f1), ty + (r2 * f0 - r0 * f2), tz + (r0 * f1 - r1 * f0)
    return (fx, fy, fz), (tx, ty, tz)
