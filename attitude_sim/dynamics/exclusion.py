# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Star tracker exclusion angles: the Sun and the Earth's limb too close to the boresight.

ROS-free. With ``b`` the boresight, ``s`` the unit vector to the Sun and ``d`` the unit vector
to the Earth's centre (nadir), all in body axes, and ``rho = asin(R_earth / |r|)`` the Earth's
angular radius seen from the orbit radius ``|r|``::

    angle to the Sun  = angle(b, s)
    angle to the limb = angle(b, d) - rho

A sample is dropped (no measurement published) when the Sun exclusion is set (> 0), the Sun
is not in umbra (shadow < 1) and the angle to the Sun is below it, or when the Earth exclusion
is set and the angle to the limb is below it (a boresight inside the Earth's disc has a
negative angle to the limb, so it is dropped for any Earth exclusion). Angles by
atan2(|a x b|, a . b), exact to rounding near 0 and pi.
"""

from __future__ import annotations

import math
from typing import NamedTuple, Sequence

from attitude_sim.dynamics.sun_sensor import angle


class Geometry(NamedTuple):
    """
    What the exclusions compare: angles from the boresight (rad) and the Sun's light.

    ``sun``: the angle to the Sun; ``limb``: the angle to the Earth's limb (negative inside
    the Earth's disc); ``lit``: the Sun not in umbra (shadow fraction < 1).
    """

    sun: float
    limb: float
    lit: bool


def geometry(boresight_B: Sequence[float], sun_B: Sequence[float], nadir_B: Sequence[float],
             radius: float, earth_radius: float, shadow: float) -> Geometry:
    """
    Return the boresight's geometry of one sample (module docstring).

    ``boresight_B``, ``sun_B``, ``nadir_B``: unit vectors, body axes; ``radius``: the orbit
    radius |r| (m); ``earth_radius``: the Earth's (m); ``shadow``: 0 lit .. 1 umbra.
    """
    rho = math.asin(min(1.0, earth_radius / radius))
    return Geometry(angle(boresight_B, sun_B), angle(boresight_B, nadir_B) - rho, shadow < 1.0)


def excluded(g: Geometry, sun_exclusion: float, earth_exclusion: float) -> bool:
    """Tell whether a sample is dropped; the exclusions in rad, 0 = none (module docstring)."""
    return ((sun_exclusion > 0.0 and g.lit and g.sun < sun_exclusion)
            or (earth_exclusion > 0.0 and g.limb < earth_exclusion))
