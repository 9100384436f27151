# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The sensors that read the environment: the coarse sun sensor and the star tracker's exclusions.

Both take the environment of the sample's time and state
(:meth:`attitude_sim.engine.Simulator.environment`, an
:class:`~attitude_sim.engine.surroundings.EnvironmentState`): the Sun's direction in body axes
and the shadow fraction for the sun sensor (:mod:`attitude_sim.dynamics.sun_sensor`), and
also the position for the exclusions (:mod:`attitude_sim.dynamics.exclusion`). The checker
recomputes the same geometry from the recorded attitude (:mod:`attitude_sim.check.sun_checks`).
"""

from __future__ import annotations

import math
from typing import Any, Optional

from attitude_sim.dynamics import exclusion, sensors
from attitude_sim.dynamics.sun_sensor import SunReading, SunSensor
from attitude_sim.engine.surroundings import EnvironmentState
from attitude_sim.environment.sun import R_EARTH
from attitude_sim.kinematics import quaternion as quat

STREAM = 'sensors.sun'
"""Name of the sun sensor's random stream of ``sensors.seed``."""


def sun_sensor_of(sensors_config: Any) -> Optional[SunSensor]:
    """Return the sun sensor of a :class:`attitude_sim.config.SensorsConfig`, or None."""
    sun = sensors_config.sun
    if sun is None:
        return None
    return SunSensor(sun.normals, sun.field_of_view, sun.noise, sun.quantization,
                     sensors.stream(sensors_config.seed, STREAM))


def read_sun(model: SunSensor, e: EnvironmentState) -> SunReading:
    """Return one sun sensor sample in the environment ``e`` (its Sun vector and light)."""
    return model.measure(e.sun_B, 1.0 - e.s.shadow)


class StarExclusion:
    """The exclusion angles of a star tracker (:class:`attitude_sim.config.StarTrackerConfig`)."""

    def __init__(self, star_tracker: Any) -> None:
        self.boresight = tuple(star_tracker.boresight)
        self.sun_exclusion = float(star_tracker.sun_exclusion)
        self.earth_exclusion = float(star_tracker.earth_exclusion)

    def geometry(self, e: EnvironmentState) -> exclusion.Geometry:
        """Return the boresight's angles (rad) in the environment ``e`` at its attitude."""
        r = e.s.r_N
        radius = math.sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2])
        nadir_B = quat.rotate_inverse(e.q_NB, (-r[0] / radius, -r[1] / radius, -r[2] / radius))
        return exclusion.geometry(self.boresight, e.sun_B, nadir_B, radius, R_EARTH, e.s.shadow)

    def excluded(self, e: EnvironmentState) -> bool:
        """Tell whether the sample in the environment ``e`` is dropped."""
        return exclusion.excluded(self.geometry(e), self.sun_exclusion, self.earth_exclusion)
