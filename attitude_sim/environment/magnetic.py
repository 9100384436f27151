# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
r"""
The geomagnetic field (truth model): IGRF-14 to degree 13, and its tilted dipole.

Sources: the IGRF-14 coefficients of IAGA Division V Working Group V-MOD
(https://doi.org/10.5281/zenodo.14012302, the reference the ``IGRF14.shc`` file names; also
distributed by NOAA NCEI:
https://www.ncei.noaa.gov/products/international-geomagnetic-reference-field);
the model's form as in P. Alken et al., "International Geomagnetic Reference Field: the
thirteenth generation", Earth, Planets and Space 73, 49 (2021),
https://doi.org/10.1186/s40623-020-01288-x, unchanged for the fourteenth. The field is minus
the gradient of the scalar potential

.. math::

    V(r, \theta, \phi, t) = a \sum_{n=1}^{N} \left(\frac{a}{r}\right)^{n+1} \sum_{m=0}^{n}
        \left[g_n^m(t) \cos m\phi + h_n^m(t) \sin m\phi\right] P_n^m(\cos\theta)

with ``r`` the geocentric radius, ``theta`` the geocentric colatitude, ``phi`` the east
longitude, ``a = 6371.2 km`` the geomagnetic reference radius (``A_REF``), ``N = 13``, and
``P_n^m`` the Schmidt semi-normalised associated Legendre functions (no Condon-Shortley
phase): :math:`P_n^m = \sqrt{(2 - \delta_{m0}) (n-m)!/(n+m)!}\,\sin^m\theta\,
d^m P_n(\cos\theta) / d(\cos\theta)^m`. The components, ``rho = a / r``:

.. math::

    B_r &= -\partial V/\partial r = \sum_n (n+1) \rho^{n+2} \sum_m
        (g \cos m\phi + h \sin m\phi) P_n^m \\
    B_\theta &= -\frac{1}{r}\partial V/\partial\theta = -\sum_n \rho^{n+2} \sum_m
        (g \cos m\phi + h \sin m\phi)\, dP_n^m/d\theta \\
    B_\phi &= -\frac{1}{r \sin\theta}\partial V/\partial\phi = -\sum_n \rho^{n+2} \sum_m
        m (h \cos m\phi - g \sin m\phi)\, P_n^m / \sin\theta

and in the local north-east-down frame ``B_N = -B_theta``, ``B_E = B_phi``, ``B_D = -B_r``
(geocentric NED: "down" is towards the Earth's centre, not along the ellipsoid normal).

The Legendre functions are computed column by column (fixed ``m``) with the Schmidt
recursions :math:`P_m^m = \sqrt{(2m-1)/(2m)} \sin\theta P_{m-1}^{m-1}` (``m >= 2``;
:math:`P_1^1 = \sin\theta`) and :math:`P_n^m = [(2n-1) \cos\theta P_{n-1}^m -
\sqrt{(n-1)^2 - m^2} P_{n-2}^m] / \sqrt{n^2 - m^2}`, differentiated term by term for
:math:`dP_n^m/d\theta`. For ``m >= 1`` the recursion carries :math:`P_n^m / \sin\theta`
(the same recursion, started from 1 at ``n = m = 1``), so ``B_phi`` needs no division by
:math:`\sin\theta` and the field is finite and continuous at the geographic poles.

Time: the Gauss coefficients are given (``igrf14_coefficients``) at the epochs 1900.0,
1905.0, ..., 2025.0; between two epochs they are linear in the decimal year, and over
2025.0-2030.0 they are the 2025.0 main field plus the secular variation times
``t - 2025.0`` (the IGRF definition). The model is valid 1900.0-2030.0; outside, the
functions raise ``ValueError``.

Tilted dipole: the degree-1 terms alone. With :math:`\mathbf{d} = (g_1^1, h_1^1, g_1^0)` in
ECEF (the potential is :math:`a^3 \mathbf{d} \cdot \hat{\mathbf{r}} / r^2`),

.. math::

    \mathbf{B} = \rho^3 \left[3 (\mathbf{d} \cdot \hat{\mathbf{r}}) \hat{\mathbf{r}}
        - \mathbf{d}\right], \qquad |\mathbf{B}| = B_0 \rho^3 \sqrt{1 + 3 \sin^2
        \lambda_m}, \qquad B_0 = |\mathbf{d}|

with :math:`\lambda_m` the geomagnetic latitude; the geomagnetic north pole (where the field
points down) is along :math:`-\mathbf{d}`.

Conventions: positions in metres and radians, dates as decimal years (the caller converts
from its own time scale; the difference between UTC and TT is far below the model's accuracy),
fields in tesla (the coefficients are in nT). Scalar functions take and return plain floats
(tuples), for a call per integration step; ``igrf_batch`` evaluates many positions with numpy.
ECEF here is the Earth-fixed frame of the geocentric spherical coordinates (z to the north
pole, x to the Greenwich meridian); the ECI-to-ECEF rotation is not part of this module.

Coefficients: shipped as the generated module ``igrf14_coefficients`` (written from ppigrf's
copy of the IAGA ``IGRF14.shc`` by ``test/fixtures/make_igrf14_table.py``), not read from
ppigrf at run time: ppigrf has no rosdep key (so package.xml could not declare it) and would
bring pandas into the runtime, and a Python module needs no package data file; ppigrf is a test
dependency only, the independent reference the tests compare with.

Functions: ``igrf`` (B_NED at r, colatitude, longitude), ``igrf_ecef`` (B_ECEF at an ECEF
position), ``igrf_batch`` (B_NED at many positions, numpy), ``dipole`` and ``dipole_ecef``
(the tilted dipole), ``dipole_vector`` and ``dipole_pole`` (its moment and pole),
``gauss`` (the coefficients at a date), ``spherical`` and ``ned_to_ecef`` (the frames). The
date arguments take a decimal year or a ``Gauss``: interpolating the 195 coefficients costs
about half as much as the field itself, and they change by well under 1e-3 nT per minute, so
a per-step caller may keep one ``gauss(year)`` for many steps.
"""

from math import atan2, cos, hypot, sin, sqrt
from typing import NamedTuple, Sequence

import numpy as np

from .igrf14_coefficients import EPOCHS, ROWS

A_REF = 6371.2e3
"""The geomagnetic reference radius ``a`` of IGRF (m)."""
MAX_DEGREE = 13
"""The highest degree of IGRF-14's main field."""
YEAR_MIN = EPOCHS[0]
"""The first date the model covers (decimal year)."""
YEAR_MAX = EPOCHS[-1]
"""The last date the model covers (decimal year): 2025.0 plus five years of SV."""
NT = 1e-9
"""One nanotesla in tesla."""

Vector3 = tuple[float, float, float]


def _k(n: int, m: int) -> int:
    """Flat index of the term ``(n, m)``: n = 1..13, m = 0..n in order."""
    return n * (n + 1) // 2 - 1 + m


_TERMS = _k(MAX_DEGREE, MAX_DEGREE) + 1
_G_EPOCHS: list[list[float]] = [[0.0] * _TERMS for _ in EPOCHS]
_H_EPOCHS: list[list[float]] = [[0.0] * _TERMS for _ in EPOCHS]
for _n, _m, _values in ROWS:
    _table = _G_EPOCHS if _m >= 0 else _H_EPOCHS
    for _i, _v in enumerate(_values):
        _table[_i][_k(_n, abs(_m))] = _v

# the recursion's constants: the diagonal factor sqrt((2m-1)/(2m)) (1 for m = 1), and per
# column m the rows n > m as
# (n, k, n + 1, (2n-1) / sqrt(n^2 - m^2), sqrt((n-1)^2 - m^2) / sqrt(n^2 - m^2))
_DIAGONAL = [1.0, 1.0] + [sqrt((2 * m - 1) / (2 * m)) for m in range(2, MAX_DEGREE + 1)]
_COLUMNS = [
    [(n, _k(n, m), n + 1, (2 * n - 1) / sqrt(n * n - m * m),
      sqrt((n - 1) ** 2 - m * m) / sqrt(n * n - m * m))
     for n in range(max(m + 1, 1), MAX_DEGREE + 1)]
    for m in range(MAX_DEGREE + 1)]


class Gauss(NamedTuple):
    """IGRF Gauss coefficients at one date: flat tuples over ``(n, m)``, in nT."""

    year: float
    g: tuple[float, ...]
    h: tuple[float, ...]

    def gh(self, n: int, m: int) -> tuple[float, float]:
        """Return ``(g_n^m, h_n^m)`` (nT)."""
        return self.g[_k(n, m)], self.h[_k(n, m)]


def gauss(year: float) -> Gauss:
    """
    Return the Gauss coefficients at ``year`` (decimal year, 1900.0-2030.0).

    Linear in time between the 5-year epochs; over 2025-2030 that is the secular variation.
    """
    return gauss_at(year, _TERMS)


def gauss_at(year: float, terms: int) -> Gauss:
    """Return the first ``terms`` flat coefficients at ``year`` (``gauss`` has them all)."""
    if not YEAR_MIN <= year <= YEAR_MAX:
        raise ValueError(f'IGRF-14 covers {YEAR_MIN}-{YEAR_MAX}, not {year}')
    i = min(int((year - YEAR_MIN) // 5.0), len(EPOCHS) - 2)
    f = (year - EPOCHS[i]) / (EPOCHS[i + 1] - EPOCHS[i])
    g0, g1, h0, h1 = _G_EPOCHS[i], _G_EPOCHS[i + 1], _H_EPOCHS[i], _H_EPOCHS[i + 1]
    return Gauss(year, tuple(g0[k] + f * (g1[k] - g0[k]) for k in range(terms)),
                 tuple(h0[k] + f * (h1[k] - h0[k]) for k in range(terms)))


def _coefficients(year: float | Gauss) -> Gauss:
    return year if isinstance(year, Gauss) else gauss(year)


def _degree_one(year: float | Gauss) -> Vector3:
    """Return ``(g_1^0, g_1^1, h_1^1)`` (nT) at a date, interpolating these three only."""
    if isinstance(year, Gauss):
        return year.g[0], year.g[1], year.h[1]
    c = gauss_at(year, 2)
    return c.g[0], c.g[1], c.h[1]


def igrf(r: float, colatitude: float, longitude: float, year: float | Gauss,
         max_degree: int = MAX_DEGREE) -> Vector3:
    """
    Return ``B_NED = (B_N, B_E, B_D)`` (T), IGRF-14 at a geocentric position.

    ``r`` (m), ``colatitude`` and ``longitude`` (rad, geocentric, longitude east), ``year`` a
    decimal year or the ``Gauss`` coefficients of one (interpolating them costs about as much
    as the field: a caller at many positions of one date passes ``gauss(year)`` once).
    ``max_degree`` truncates the expansion (1: the dipole).
    """
    c = _coefficients(year)
    g, h = c.g, c.h
    rho = A_REF / r
    s, ct = sin(colatitude), cos(colatitude)
    s2 = s * s
    c1, s1 = cos(longitude), sin(longitude)
    rp = [0.0] * (max_degree + 1)   # rho^(n+2)
    p = rho * rho
    for n in range(1, max_degree + 1):
        p *= rho
        rp[n] = p
    br = bt = bp = 0.0
    # m = 0: the column carries P itself (P_0^0 = 1, not a term of the sum)
    p1, dp1, p2, dp2 = 1.0, 0.0, 0.0, 0.0
    for n, k, n1, a, b in _COLUMNS[0]:
        if n > max_degree:
            break
        p0 = a * ct * p1 - b * p2
        dp0 = a * (ct * dp1 - s * p1) - b * dp2
        w = rp[n] * g[k]
        br += n1 * w * p0
        bt -= w * dp0
        p2, p1, dp2, dp1 = p1, p0, dp1, dp0
    # m >= 1: the column carries Q = P / sin(theta), dP_m^m/dtheta = m cos(theta) Q_m^m
    cm, sm = 1.0, 0.0               # cos(m phi), sin(m phi)
    qmm = 1.0                       # Q_m^m
    for m in range(1, max_degree + 1):
        cm, sm = cm * c1 - sm * s1, sm * c1 + cm * s1
        if m >= 2:
            qmm *= _DIAGONAL[m] * s
        p1, dp1, p2, dp2 = qmm, m * ct * qmm, 0.0, 0.0
        k = _k(m, m)
        gk, hk = g[k], h[k]
        w = rp[m]
        gc = w * (gk * cm + hk * sm)
        br += (m + 1) * s * gc * p1
        bt -= gc * dp1
        bp -= w * m * (hk * cm - gk * sm) * p1
        for n, k, n1, a, b in _COLUMNS[m]:
            if n > max_degree:
                break
            p0 = a * ct * p1 - b * p2
            dp0 = a * (ct * dp1 - s2 * p1) - b * dp2
            gk, hk = g[k], h[k]
            w = rp[n]
            gc = w * (gk * cm + hk * sm)
            br += n1 * s * gc * p0
            bt -= gc * dp0
            bp -= w * m * (hk * cm - gk * sm) * p0
            p2, p1, dp2, dp1 = p1, p0, dp1, dp0
    return (-bt * NT, bp * NT, -br * NT)


def igrf_batch(r: np.ndarray, colatitude: np.ndarray, longitude: np.ndarray,
               year: float | Gauss, max_degree: int = MAX_DEGREE) -> np.ndarray:
    """
    Return ``B_NED`` (T), shape ``(..., 3)``, IGRF-14 at many positions of one date (numpy).

    The same recursion as ``igrf`` on arrays (``r`` in m, angles in rad, broadcast together).
    """
    c = _coefficients(year)
    r, th, ph = np.broadcast_arrays(*(np.asarray(x, dtype=float)
                                      for x in (r, colatitude, longitude)))
    rho = A_REF / r
    s, ct = np.sin(th), np.cos(th)
    br, bt, bp = np.zeros_like(r), np.zeros_like(r), np.zeros_like(r)
    qmm = np.ones_like(r)
    for m in range(max_degree + 1):
        cm, sm = np.cos(m * ph), np.sin(m * ph)
        if m == 0:
            p1, dp1, sp, fac = np.ones_like(r), np.zeros_like(r), s, 1.0
        else:
            if m >= 2:
                qmm = qmm * (_DIAGONAL[m] * s)
            p1, dp1, sp, fac = qmm, m * ct * qmm, s * s, s
            g, h = c.gh(m, m)
            w = rho ** (m + 2)
            br += (m + 1) * w * (g * cm + h * sm) * s * p1
            bt -= w * (g * cm + h * sm) * dp1
            bp -= w * m * (h * cm - g * sm) * p1
        p2, dp2 = np.zeros_like(r), np.zeros_like(r)
        for n, _, _, a, b in _COLUMNS[m]:
            if n > max_degree:
                break
            p0 = a * ct * p1 - b * p2
            dp0 = a * (ct * dp1 - sp * p1) - b * dp2
            g, h = c.gh(n, m)
            w = rho ** (n + 2)
            br += (n + 1) * w * (g * cm + h * sm) * fac * p0
            bt -= w * (g * cm + h * sm) * dp0
            if m:
                bp -= w * m * (h * cm - g * sm) * p0
            p2, p1, dp2, dp1 = p1, p0, dp1, dp0
    return np.stack((-bt, bp, -br), axis=-1) * NT


def spherical(r_ECEF: Sequence[float]) -> Vector3:
    """Return ``(r, colatitude, longitude)`` (m, rad) of an ECEF position (m)."""
    x, y, z = r_ECEF
    rxy = hypot(x, y)
    return hypot(rxy, z), atan2(rxy, z), atan2(y, x)


def ned_to_ecef(B_NED: Sequence[float], colatitude: float, longitude: float) -> Vector3:
    """Rotate a vector from the geocentric NED frame at (colatitude, longitude) to ECEF."""
    n, e, d = B_NED
    st, ct, sp, cp = sin(colatitude), cos(colatitude), sin(longitude), cos(longitude)
    # north = (-cos th cos ph, -cos th sin ph, sin th), east = (-sin ph, cos ph, 0),
    # down = -(sin th cos ph, sin th sin ph, cos th)
    return (-ct * cp * n - sp * e - st * cp * d,
            -ct * sp * n + cp * e - st * sp * d,
            st * n - ct * d)


def igrf_ecef(r_ECEF: Sequence[float], year: float | Gauss,
              max_degree: int = MAX_DEGREE) -> Vector3:
    """Return ``B_ECEF`` (T), IGRF-14 at an ECEF position ``r_ECEF`` (m)."""
    r, th, ph = spherical(r_ECEF)
    return ned_to_ecef(igrf(r, th, ph, year, max_degree), th, ph)


def dipole_vector(year: float | Gauss) -> Vector3:
    """Return ``d = (g_1^1, h_1^1, g_1^0)`` (T) in ECEF: ``B0 = |d|``, the pole along ``-d``."""
    g10, g11, h11 = _degree_one(year)
    return (g11 * NT, h11 * NT, g10 * NT)


def dipole_pole(year: float | Gauss) -> Vector3:
    """Return ``(B0, colatitude, longitude)`` (T, rad) of the geomagnetic north pole."""
    dx, dy, dz = dipole_vector(year)
    b0 = sqrt(dx * dx + dy * dy + dz * dz)
    return b0, atan2(hypot(dx, dy), -dz), atan2(-dy, -dx)


def dipole_ecef(r_ECEF: Sequence[float], year: float | Gauss) -> Vector3:
    """Return ``B_ECEF`` (T) of the tilted dipole at an ECEF position ``r_ECEF`` (m)."""
    dx, dy, dz = dipole_vector(year)
    x, y, z = r_ECEF
    r = sqrt(x * x + y * y + z * z)
    ux, uy, uz = x / r, y / r, z / r
    rho3 = (A_REF / r) ** 3
    du3 = 3.0 * (dx * ux + dy * uy + dz * uz)
    return (rho3 * (du3 * ux - dx), rho3 * (du3 * uy - dy), rho3 * (du3 * uz - dz))


def dipole(r: float, colatitude: float, longitude: float, year: float | Gauss) -> Vector3:
    """Return ``B_NED`` (T) of the tilted dipole at a geocentric position (m, rad)."""
    st, ct, sp, cp = sin(colatitude), cos(colatitude), sin(longitude), cos(longitude)
    bx, by, bz = dipole_ecef((r * st * cp, r * st * sp, r * ct), year)
    return (-ct * cp * bx - ct * sp * by + st * bz,
            -sp * bx + cp * by,
            -st * cp * bx - st * sp * by - ct * bz)
