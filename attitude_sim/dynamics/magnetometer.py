# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The three-axis magnetometer's error model (ROS-free; tesla, rad, A m^2).

Per sample, from the true field ``B_B`` (body axes) and the dipoles ``m`` the rods apply at
that instant::

    B_meas = quantize((I + diag(s)) (I - [theta x]) B_B + b + C m + sigma N, q)

with ``s`` the scale-factor errors, ``theta`` the small-angle rotation vector of the sensor
axes relative to the body (as the gyro's, :mod:`attitude_sim.dynamics.sensors`), ``b`` a
constant bias, ``C`` the rods' field at the sensor (3 x N, T per A m^2: a rod that is on
biases the reading by its own field; zero when it is off), ``N`` independent standard normal
draws per axis and sample (one stream, :func:`attitude_sim.dynamics.sensors.stream`) and ``q``
the output resolution (rounding to multiples of q, an error of variance q^2 / 12 when q is fine
against sigma).
"""

from __future__ import annotations

from typing import Any, Sequence

from attitude_sim.dynamics import sensors
from attitude_sim.dynamics.sensors import quantize

Vector3 = tuple[float, float, float]


class Magnetometer:
    """
    The magnetometer (module doc): ``measure(B_B, m)`` once per output sample.

    ``noise`` T (1 sigma per axis); ``bias`` (3, T); ``scale_factor`` (3, dimensionless);
    ``misalignment`` (3, rad, small angles); ``quantization`` T; ``coupling`` (3 N, T per
    A m^2, row-major: row i, column j is axis i's field per A m^2 of rod j); ``rng`` a numpy
    Generator (None: :meth:`ideal` and :meth:`expected` only).
    """

    def __init__(self, noise: float, bias: Sequence[float], scale_factor: Sequence[float],
                 misalignment: Sequence[float], quantization: float,
                 coupling: Sequence[float], rng: Any) -> None:
        self.noise = float(noise)
        self.bias = tuple(float(b) for b in bias)
        self.quantization = float(quantization)
        self.rng = rng
        self.matrix = sensors.error_matrix(scale_factor, misalignment)
        c = [float(x) for x in coupling]
        self.n_rods = len(c) // 3
        n = self.n_rods
        self.coupling = tuple(tuple(c[i * n: (i + 1) * n]) for i in range(3))
        self.coupled = any(c)
        self.variance = self.noise ** 2 + self.quantization ** 2 / 12.0
        """Per-axis variance of one sample's error about its expectation (T^2)."""

    def ideal(self, B_B: Sequence[float]) -> Vector3:
        """Return the scale factor and misalignment applied to the true field (T)."""
        m = self.matrix
        return (m[0][0] * B_B[0] + m[0][1] * B_B[1] + m[0][2] * B_B[2],
                m[1][0] * B_B[0] + m[1][1] * B_B[1] + m[1][2] * B_B[2],
                m[2][0] * B_B[0] + m[2][1] * B_B[1] + m[2][2] * B_B[2])

    def rods_field(self, m_applied: Sequence[float]) -> Vector3:
        """Return ``C m``: the rods' field at the sensor (T) for the applied dipoles (A m^2)."""
        if not self.coupled:
            return (0.0, 0.0, 0.0)
        c = self.coupling
        return (sum(a * x for a, x in zip(c[0], m_applied)),
                sum(a * x for a, x in zip(c[1], m_applied)),
                sum(a * x for a, x in zip(c[2], m_applied)))

    def expected(self, B_B: Sequence[float], m_applied: Sequence[float]) -> Vector3:
        """Return the noise-free, unrounded reading: ideal field + bias + rods' field (T)."""
        w = self.ideal(B_B)
        r = self.rods_field(m_applied)
        b = self.bias
        return (w[0] + b[0] + r[0], w[1] + b[1] + r[1], w[2] + b[2] + r[2])

    def measure(self, B_B: Sequence[float], m_applied: Sequence[float]) -> Vector3:
        """Return one reading (T, sensor = body axes) of the field B_B with the rods at m."""
        e = self.rng.standard_normal(3)
        x = self.expected(B_B, m_applied)
        q, sigma = self.quantization, self.noise
        return (quantize(x[0] + sigma * float(e[0]), q), quantize(x[1] + sigma * float(e[1]), q),
                quantize(x[2] + sigma * float(e[2]), q))
