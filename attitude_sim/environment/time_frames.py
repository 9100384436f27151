# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Time and Earth rotation: the epoch, sidereal time, ECI -> ECEF, geodetic coordinates (WGS-84).

The epoch (``orbit.epoch``) is an ISO 8601 UTC string; time is carried as days since J2000.0
(JD 2451545.0), which keeps 0.2 us of resolution where a Julian date as one float keeps 40 us.

ECI here is the frame of the Sun model (:mod:`attitude_sim.environment.sun`): the mean equator
and mean equinox of date. It is rotated to ECEF (Earth-fixed, Greenwich meridian) by the
Greenwich mean sidereal time (GMST, IAU 1982, Aoki et al. 1982): the angle of Greenwich from
the mean equinox. GMST and not the IERS 2003 Earth rotation angle (ERA): the ERA is measured
from the celestial intermediate origin, not from the equinox, and would need the equation of
the origins (the accumulated precession in right ascension, about 0.33 deg in 2026) to agree
with a Sun given in equinox coordinates.

Neglected, with their size:

- UT1 - UTC (|UT1 - UTC| < 0.9 s by the definition of UTC): UT1 is taken as UTC, an error of up
  to 0.9 s * 7.292e-5 rad/s = 6.6e-5 rad (13.5 arcsec, 420 m on the equator) in the rotation.
- Nutation: the true equator and equinox differ from the mean ones by up to about 17 arcsec in
  longitude (1.1 s of sidereal time, the equation of the equinoxes) and 9 arcsec in obliquity.
- Polar motion: below 0.5 arcsec (15 m at the surface).
- Precession during a run: the mean equinox of date moves by 50.3 arcsec per year (1.4e-4 deg
  per day) against the stars; the frame is taken as inertial over a run (the ECI of the
  simulator's topics). Against the GCRS (J2000) it differs by the precession since 2000,
  about 0.36 deg in longitude in 2026.
- Leap seconds within a run: the simulated time is added to the epoch as uniform seconds.
"""

from datetime import datetime, timedelta, timezone
import math
import re

J2000_JD = 2451545.0
"""Julian date of J2000.0 (2000-01-01T12:00:00)."""
SECONDS_PER_DAY = 86400.0

WGS84_A = 6378137.0
"""WGS-84 semi-major axis, m."""
WGS84_F = 1.0 / 298.257223563
"""WGS-84 flattening."""
WGS84_E2 = WGS84_F * (2.0 - WGS84_F)
"""WGS-84 first eccentricity squared."""

_EPOCH = re.compile(r'(\d{4})-(\d{2})-(\d{2})T(\d{2}):(\d{2}):(\d{2})(\.\d{1,9})?(Z|\+00:00)')
_J2000 = datetime(2000, 1, 1, 12, 0, 0, tzinfo=timezone.utc)
EPOCH_RULE = ('an ISO 8601 UTC time YYYY-MM-DDTHH:MM:SS[.fff]Z (or +00:00 for Z), '
              'e.g. 2026-03-20T12:00:00Z')


def epoch_days(epoch: str) -> float:
    """
    Return the days since J2000.0 (UTC) of an ISO 8601 UTC epoch string.

    The rule: ``YYYY-MM-DDTHH:MM:SS[.fraction]Z`` (``+00:00`` in place of ``Z``), seconds 0..59
    (a leap second 60 is refused), a real calendar date. Anything else is a ValueError naming
    the rule. Days count 86400 s each (UTC as a uniform scale, leap seconds neglected).
    """
    m = _EPOCH.fullmatch(epoch) if isinstance(epoch, str) else None
    if m is None:
        raise ValueError(f'epoch {epoch!r} must be {EPOCH_RULE}')
    year, month, day, hour, minute, second = (int(g) for g in m.groups()[:6])
    try:
        whole = datetime(year, month, day, hour, minute, second, tzinfo=timezone.utc)
    except ValueError as e:
        raise ValueError(f'epoch {epoch!r} must be {EPOCH_RULE}: {e}') from None
    delta = whole - _J2000  # exact integers: days and seconds
    fraction = float(m.group(7)) if m.group(7) else 0.0
    return delta.days + (delta.seconds + fraction) / SECONDS_PER_DAY


def decimal_year(days: float) -> float:
    """
    Return the decimal year of an instant given in days since J2000.0 (UTC).

    The calendar year plus the fraction of that year elapsed (365 or 366 days), as IGRF's
    dates are counted: 2026.0 is 2026-01-01T00:00:00Z.
    """
    when = _J2000 + timedelta(days=days)
    start = datetime(when.year, 1, 1, tzinfo=timezone.utc)
    end = datetime(when.year + 1, 1, 1, tzinfo=timezone.utc)
    return when.year + (when - start).total_seconds() / (end - start).total_seconds()


def julian_date(epoch: str) -> float:
    """Return the Julian date (UTC) of an ISO 8601 UTC epoch string (:func:`epoch_days`)."""
    return J2000_JD + epoch_days(epoch)


def gmst(days: float) -> float:
    """
    Return the Greenwich mean sidereal time (rad, in [0, 2 pi)), IAU 1982.

    ``days``: days since J2000.0 of UT1 (here UTC, UT1 - UTC neglected). Aoki et al. (1982),
    as Vallado, *Fundamentals of Astrodynamics and Applications*, eq. (3-47):
    ``GMST = 67310.54841 s + (876600 h + 8640184.812866 s) T + 0.093104 s T^2 - 6.2e-6 s T^3``
    with T = days / 36525 (Julian centuries of UT1); 1 s of sidereal time is 2 pi / 86400 rad.
    """
    t = days / 36525.0
    # 876600 h T = 86400 s * days: a whole turn per day, so only the day's fraction is kept
    seconds = (67310.54841 + (8640184.812866 + (0.093104 - 6.2e-6 * t) * t) * t
               + (days % 1.0) * SECONDS_PER_DAY)
    theta = (seconds % SECONDS_PER_DAY) * (2.0 * math.pi / SECONDS_PER_DAY)
    return theta % (2.0 * math.pi)


def C_EN(theta: float) -> tuple[tuple[float, ...], ...]:
    """
    Return the rotation from ECI (N) to ECEF (E), ``v_E = C_EN v_N``: R3(theta), theta = GMST.

    A 3x3 tuple of rows.
    """
    c, s = math.cos(theta), math.sin(theta)
    return ((c, s, 0.0), (-s, c, 0.0), (0.0, 0.0, 1.0))


def eci_to_ecef(v_N: tuple[float, ...], theta: float) -> tuple[float, ...]:
    """Rotate a vector from ECI to ECEF, ``v_E = R3(theta) v_N`` (theta = GMST, rad)."""
    c, s = math.cos(theta), math.sin(theta)
    x, y, z = v_N
    return (c * x + s * y, -s * x + c * y, z)


def ecef_to_eci(v_E: tuple[float, ...], theta: float) -> tuple[float, ...]:
    """Rotate a vector from ECEF to ECI, ``v_N = R3(-theta) v_E`` (theta = GMST, rad)."""
    return eci_to_ecef(v_E, -theta)


def ecef_from_geodetic(lat: float, lon: float, alt: float) -> tuple[float, ...]:
    """ECEF position (m) of a geodetic latitude, longitude (rad) and altitude (m), WGS-84."""
    sl, cl = math.sin(lat), math.cos(lat)
    n = WGS84_A / math.sqrt(1.0 - WGS84_E2 * sl * sl)
    return ((n + alt) * cl * math.cos(lon), (n + alt) * cl * math.sin(lon),
            (n * (1.0 - WGS84_E2) + alt) * sl)


def geodetic(r_E: tuple[float, ...]) -> tuple[float, ...]:
    """
    Return geodetic latitude, longitude (rad) and altitude (m) of an ECEF position, WGS-84.

    Fixed-point iteration of ``lat = atan2(z + e^2 N(lat) sin(lat), p)``, p = sqrt(x^2 + y^2),
    from the surface solution ``atan2(z, (1 - e^2) p)``; each step shrinks the error by about
    e^2 (0.0067), and the loop stops when a step changes lat by < 1e-14 rad (at most 10 steps).
    The altitude ``h = p cos(lat) + z sin(lat) - a sqrt(1 - e^2 sin^2(lat))`` holds at the poles.
    Accuracy: the position rebuilt by :func:`ecef_from_geodetic` is within 1e-7 m, from the
    surface to beyond GEO (tested, and against ERFA's closed form ``gc2gd``, which is itself
    less accurate far from the surface: 0.7 mm at 28000 km). The Earth's centre is a
    ValueError.
    """
    x, y, z = r_E
    p = math.hypot(x, y)
    if p == 0.0 and z == 0.0:
        raise ValueError("geodetic coordinates of the Earth's centre are undefined")
    lat = math.atan2(z, (1.0 - WGS84_E2) * p)
    for _ in range(10):
        s = math.sin(lat)
        n = WGS84_A / math.sqrt(1.0 - WGS84_E2 * s * s)
        new = math.atan2(z + WGS84_E2 * n * s, p)
        done = abs(new - lat) < 1e-14
        lat = new
        if done:
            break
    s, c = math.sin(lat), math.cos(lat)
    alt = p * c + z * s - WGS84_A * math.sqrt(1.0 - WGS84_E2 * s * s)
    return lat, math.atan2(y, x), alt
