# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The magnetorquers and the magnetometer as the engine sees them (docs/sensors.md).

:class:`Rods`: the rods of a configuration. A ``magnetorquer_cmd`` (one dipole per rod, A m^2)
is valid when it has one finite value per rod (:meth:`Rods.command`); it is held like the body
torque command (:class:`attitude_sim.engine.commands.Schedule`: latency, zero-order hold,
timeout), and what acts at an integrator step is the held command through each rod's
``max_dipole`` (:func:`clamp`, the one definition the checker replays). The rods' dipole
``m_B = sum m_i a_i`` (body axes) in the geomagnetic field gives the torque ``m_B x B_B``
(:func:`attitude_sim.environment.disturbances.magnetic_dipole_torque`, the law of the residual
dipole), with ``B_B`` the field at the start of the publish period, held over it as the
disturbance torques are (docs/environment.md#how-often).

:class:`MagnetometerSensor`: when the magnetometer is due (t = 0, T, 2T, ...; at most once an
instant) and its error model (:class:`attitude_sim.dynamics.magnetometer.Magnetometer`), fed
with the field the environment gives at that instant and the dipoles the rods hold then.
"""

from __future__ import annotations

from typing import Any, Optional, Sequence

from attitude_sim.dynamics import sensors
from attitude_sim.dynamics.magnetometer import Magnetometer
from attitude_sim.engine.commands import finite, MTQ, WHEEL
from attitude_sim.environment.disturbances import magnetic_dipole_torque

Vector3 = tuple[float, float, float]
_ZERO3: Vector3 = (0.0, 0.0, 0.0)
STREAM = 'sensors.magnetometer'
"""The name of the magnetometer's random stream of ``sensors.seed``."""


def driving_command(config: Any) -> str:
    """
    Return the command whose answer advances a lockstep period (docs/lockstep.md).

    ``magnetorquer_cmd`` for a spacecraft with magnetorquers and no wheels; otherwise
    ``wheel_torque_cmd`` (the other commands of a period are held, taken before it).
    """
    return MTQ if config.magnetorquers and not config.wheels else WHEEL


def clamp(m: Sequence[float], max_dipole: Sequence[float]) -> tuple[float, ...]:
    """Return each dipole ``m_i`` (A m^2) clamped to ``[-max_dipole_i, max_dipole_i]``."""
    return tuple(-lim if x < -lim else lim if x > lim else float(x)
                 for x, lim in zip(m, max_dipole))


class Rods:
    """
    The magnetorquer rods of a configuration: ``names``, unit ``axes`` (body), ``max_dipole``.

    ``zero``: no dipole on any rod.
    """

    def __init__(self, rods: Sequence[Any]) -> None:
        self.names = tuple(r.name for r in rods)
        self.n = len(self.names)
        self.axes = tuple(tuple(r.axis) for r in rods)
        self.max_dipole = tuple(float(r.max_dipole) for r in rods)
        self.zero = (0.0,) * self.n

    def command(self, values: Sequence[float]) -> tuple[float, ...]:
        """Return a valid ``magnetorquer_cmd`` (A m^2 per rod), or raise CommandRejected."""
        return finite(values, self.n, MTQ)

    def applied(self, m_cmd: Sequence[float]) -> tuple[float, ...]:
        """Return the dipoles that act for a held command: clamped to ``max_dipole``."""
        return clamp(m_cmd, self.max_dipole)

    def dipole_B(self, m: Sequence[float]) -> Vector3:
        """Return the rods' dipole ``sum m_i a_i`` (A m^2, body axes)."""
        x = y = z = 0.0
        for mi, a in zip(m, self.axes):
            x, y, z = x + mi * a[0], y + mi * a[1], z + mi * a[2]
        return (x, y, z)

    def torque_B(self, m: Sequence[float], B_B: Sequence[float]) -> Vector3:
        """Return the rods' torque ``(sum m_i a_i) x B_B`` (N m, body axes); B_B in tesla."""
        return magnetic_dipole_torque(self.dipole_B(m), B_B)


class MagnetometerSensor:
    """The magnetometer of a configuration: its schedule and its model (:meth:`read`)."""

    def __init__(self, config: Any, seed: int, n_rods: int) -> None:
        c = config.magnetometer
        self.model = Magnetometer(c.noise, c.bias, c.scale_factor, c.misalignment,
                                  c.quantization, c.coupling or (0.0,) * (3 * n_rods),
                                  sensors.stream(seed, STREAM))
        self.every = config.steps_per_publish * int(round(c.period * config.publish_rate))
        self._last: Optional[int] = None

    @property
    def variance(self) -> float:
        """Per-axis variance of one reading's error (T^2): ``noise^2 + q^2 / 12``."""
        return self.model.variance

    def read(self, step: int, B_B: Sequence[float],
             m_applied: Sequence[float]) -> Optional[Vector3]:
        """Return the reading due at integrator step ``step`` (T, body axes), once; else None."""
        if step % self.every or self._last == step:
            return None
        self._last = step
        return self.model.measure(B_B, m_applied)
