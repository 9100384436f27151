# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The sensor schedule: which sensors the configuration enables, and when each one is due.

A sensor of period T is due at the samples ``t = 0, T, 2T, ...`` (T a multiple of the publish
period, checked by the configuration) and measures at most once per instant (a republished
sample does not draw again). The error models are :mod:`attitude_sim.dynamics.sensors`, each
with its own random stream of ``sensors.seed``; the sun sensor and the star tracker's exclusions
read the environment (:mod:`.sun_sensing`).
"""

from __future__ import annotations

from typing import Any, Callable, cast, Optional, Sequence, TYPE_CHECKING

from attitude_sim.dynamics import sensors
from attitude_sim.dynamics.sun_sensor import SunSensor
from attitude_sim.engine import sun_sensing

if TYPE_CHECKING:
    from attitude_sim.engine.plant import Plant
    from attitude_sim.engine.surroundings import EnvironmentState

Sensor = sensors.Gyro | sensors.StarTracker | sensors.WheelSpeedSensor | SunSensor
"""An error model of :mod:`attitude_sim.dynamics.sensors`."""


def _rate(plant: Plant, y: list[float]) -> tuple[float, ...]:
    return tuple(y[plant.layout.omega_BN_B])


def _attitude(plant: Plant, y: list[float]) -> tuple[float, ...]:
    return tuple(y[plant.layout.q_NB])


def _wheel_speeds(plant: Plant, y: list[float]) -> list[float]:
    return plant.model.wheel_speeds(y)


_TRUTH: dict[str, Callable[[Plant, list[float]], Sequence[float]]] = {
    'gyro': _rate, 'star_tracker': _attitude, 'wheel_speed': _wheel_speeds}
"""What each sensor measures: the true value from the plant's state."""


class Sensors:
    """
    The enabled sensors of a configuration and their schedule (``names``, :meth:`read`).

    ``models``: ``{name: error model}`` in the order 'gyro', 'star_tracker', 'wheel_speed',
    'sun'.
    """

    def __init__(self, config: Any, n_wheels: int) -> None:
        self.models: dict[str, Sensor] = {}
        self._every: dict[str, int] = {}
        self._last: dict[str, int] = {}
        self._latest: dict[str, tuple[int, tuple[Any, ...]]] = {}
        self._exclusion: Optional[sun_sensing.StarExclusion] = None
        sc = config.sensors
        if sc is None:
            return
        seed = sc.seed
        k = config.steps_per_publish
        if sc.gyro is not None:
            g = sc.gyro
            self.models['gyro'] = sensors.Gyro(
                g.period, g.arw, g.rrw, g.bias, g.scale_factor, g.misalignment, g.quantization,
                sensors.stream(seed, 'sensors.gyro'))
            self._every['gyro'] = k * int(round(g.period * config.publish_rate))
        if sc.star_tracker is not None:
            st = sc.star_tracker
            self.models['star_tracker'] = sensors.StarTracker(
                st.boresight, st.noise_cross, st.noise_about,
                sensors.stream(seed, 'sensors.star_tracker'))
            self._every['star_tracker'] = k * int(round(st.period * config.publish_rate))
            if st.excludes:
                self._exclusion = sun_sensing.StarExclusion(st)
        if sc.wheel_speed is not None:
            ws = sc.wheel_speed
            self.models['wheel_speed'] = sensors.WheelSpeedSensor(
                n_wheels, ws.noise, ws.quantization, sensors.stream(seed, 'sensors.wheel_speed'))
            self._every['wheel_speed'] = k * int(round(ws.period * config.publish_rate))
        sun = sun_sensing.sun_sensor_of(sc)
        if sun is not None:
            self.models['sun'] = sun
            self._every['sun'] = k * int(round(sc.sun.period * config.publish_rate))

    @property
    def names(self) -> tuple[str, ...]:
        """Names of the enabled sensors ('gyro', 'star_tracker', 'wheel_speed', 'sun')."""
        return tuple(self.models)

    def read(self, step: int, plant: Plant, y: list[float],
             environment: Optional[Callable[[], Optional[EnvironmentState]]] = None
             ) -> dict[str, tuple[Any, ...]]:
        """
        Measurements due at integrator step ``step`` of the state y, once per step.

        ``{name: value}``: 'gyro': rad/s (gyro = body axes), 'star_tracker': q_NB (x, y, z, w),
        'wheel_speed': rad/s per wheel, 'sun': a
        :class:`~attitude_sim.dynamics.sun_sensor.SunReading`. ``environment()``: the
        environment of this time and state (for the sun sensor and the star tracker's
        exclusions; the configuration requires an epoch for them). A star tracker sample inside
        an exclusion is left out (its noise is drawn all the same).
        """
        out: dict[str, tuple[Any, ...]] = {}
        for name, model in self.models.items():
            if step % self._every[name] or self._last.get(name) == step:
                continue
            self._last[name] = step
            value: tuple[Any, ...]
            if isinstance(model, SunSensor):
                value = sun_sensing.read_sun(model, _environment(environment))
            else:
                value = model.measure(_TRUTH[name](plant, y))
                if (name == 'star_tracker' and self._exclusion is not None
                        and self._exclusion.excluded(_environment(environment))):
                    continue
            out[name] = value
            self._latest[name] = (step, value)
        return out

    def reading_at(self, name: str, step: int) -> Optional[tuple[Any, ...]]:
        """Return the value sensor ``name`` gave at integrator step ``step``, or None."""
        latest = self._latest.get(name)
        return latest[1] if latest is not None and latest[0] == step else None

    def reset(self) -> None:
        """Put the gyro's bias back to its initial value (the random streams go on)."""
        for sensor in self.models.values():
            if hasattr(sensor, 'reset'):
                sensor.reset()

    def gyro_variance(self) -> Optional[float]:
        """Per-axis variance of one gyro sample's white error (rad^2/s^2), or None."""
        # the entry 'gyro' is the Gyro (__init__)
        g = cast(Optional[sensors.Gyro], self.models.get('gyro'))
        return None if g is None else g.variance


def _environment(environment: Optional[Callable[[], Optional[EnvironmentState]]]
                 ) -> EnvironmentState:
    e = environment() if environment is not None else None
    if e is None:
        raise ValueError('the sun sensor and the star tracker exclusions need the environment '
                         '(orbit.epoch)')
    return e
