# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Coarse sun sensor: a set of cosine heads and the Sun vector solved from their readings.

ROS-free; the Sun's direction and the lit fraction come from the caller (the engine's
environment: :class:`attitude_sim.engine.surroundings.EnvironmentState`). Head i has a unit
normal ``n_i`` (body axes) and a half-angle field of view ``f_i`` (rad, at most pi/2). With
``s`` the unit vector from the spacecraft to the Sun (body axes) and ``nu = 1 - shadow`` the
lit fraction of the Sun's disc, it reads (normalised: 1 = the full Sun on its normal)::

    I_i = nu max(0, n_i . s)   when angle(n_i, s) <= f_i (the head sees the Sun), else 0
    reading_i = max(0, quantize(I_i + sigma N_i, q))

with ``N_i`` independent standard normal draws (one per head and sample, drawn also when the
head is dark), ``quantize`` the rounding to multiples of ``q`` and the clamp because a
photocell's current is never negative. The measured Sun vector is the least-squares solution
over the heads that see the Sun, normalised::

    s_meas = x / |x|,   x = (N^T N)^-1 N^T I      (N: the normals of those heads, as rows)

For the usual six heads along +-x, +-y, +-z with a field of view of pi/2 the heads that see
the Sun are one of each opposite pair (and the heads at exactly 90 deg, which read 0), N^T N
is the identity on the axes they span, and ``x`` is the difference of opposite heads' readings.
It is the zero vector when

- ``nu < NU_MIN`` (umbra, and the deep penumbra: less than 1 % of the Sun's disc), or
- fewer than ``MIN_HEADS`` (3) heads see the Sun, or their normals do not span the body axes
  (the smallest eigenvalue of ``N^T N`` below ``MIN_EIGENVALUE``), or ``x = 0``.

The error of ``s_meas``: with ``e_i`` the reading errors (variance ``sigma^2 + q^2/12``, clear
of the clamp), ``x = nu s + (N^T N)^-1 N^T e``, so to first order in ``sigma / nu`` the
direction error is ``P (N^T N)^-1 N^T e / nu`` with ``P = I - s s^T``: covariance
``(sigma^2 + q^2/12) / nu^2 P (N^T N)^-1 P`` (:func:`direction_covariance`). The heads'
selection uses the true direction (the heads' geometry, as a sensor's processing that knows
which heads face the Sun); the Earth's albedo is not modelled.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple, Optional, Sequence

from attitude_sim.dynamics.sensors import quantize
import numpy as np

NU_MIN = 0.01
"""Lit fraction below which no Sun vector is solved (the zero vector is published)."""
MIN_HEADS = 3
"""Heads that must see the Sun to solve for its direction."""
MIN_EIGENVALUE = 1e-6
"""Smallest eigenvalue of N^T N (unit normals) of the seeing heads below which no vector."""

Vector3 = tuple[float, float, float]


class SunReading(NamedTuple):
    """One sample: each head's normalised reading, the measured unit Sun vector (body axes)."""

    readings: tuple[float, ...]
    s_B: Vector3


def angle(a: Sequence[float], b: Sequence[float]) -> float:
    """Return the angle between two vectors, rad in [0, pi]: atan2(|a x b|, a . b)."""
    cx = a[1] * b[2] - a[2] * b[1]
    cy = a[2] * b[0] - a[0] * b[2]
    cz = a[0] * b[1] - a[1] * b[0]
    return math.atan2(math.sqrt(cx * cx + cy * cy + cz * cz),
                      a[0] * b[0] + a[1] * b[1] + a[2] * b[2])


def smallest_eigenvalue(normals: Sequence[Sequence[float]]) -> float:
    """Return the smallest eigenvalue of N^T N for the rows ``normals`` (0 for none)."""
    if not len(normals):
        return 0.0
    n = np.array(normals, dtype=float).reshape(-1, 3)
    return float(np.linalg.eigvalsh(n.T @ n)[0])


def sees(normals: Sequence[Vector3], field_of_view: Sequence[float],
         s_B: Sequence[float]) -> tuple[bool, ...]:
    """Tell, per head, whether the Sun is within its field of view: angle(n_i, s) <= f_i."""
    return tuple(angle(n, s_B) <= f for n, f in zip(normals, field_of_view))


def ideal_readings(normals: Sequence[Vector3], seen: Sequence[bool], s_B: Sequence[float],
                   nu: float) -> tuple[float, ...]:
    """Return the noise-free readings ``nu max(0, n_i . s)``, 0 where a head is not ``seen``."""
    out = []
    for n, seen in zip(normals, seen):
        c = n[0] * s_B[0] + n[1] * s_B[1] + n[2] * s_B[2]
        out.append(nu * max(0.0, c) if seen else 0.0)
    return tuple(out)


Inverse = tuple[tuple[float, float, float], tuple[float, float, float],
                tuple[float, float, float]]


def normal_inverse(normals: Sequence[Vector3], seen: Sequence[bool]) -> Optional[Inverse]:
    """
    Return ``(N^T N)^-1`` of the heads that see the Sun (rows), or None if none can be solved.

    None: fewer than ``MIN_HEADS`` heads, or the smallest eigenvalue of ``N^T N`` below
    ``MIN_EIGENVALUE`` (their normals do not span the body axes).
    """
    rows = [n for n, s in zip(normals, seen) if s]
    if len(rows) < MIN_HEADS or smallest_eigenvalue(rows) < MIN_EIGENVALUE:
        return None
    n = np.array(rows, dtype=float)
    inv = np.linalg.inv(n.T @ n)
    return tuple(tuple(float(x) for x in row) for row in inv)  # type: ignore[return-value]


def solve(normals: Sequence[Vector3], seen: Sequence[bool], readings: Sequence[float],
          nu: float, inverse: Optional[Inverse] = None) -> Vector3:
    """
    Return the unit Sun vector from the readings of the heads that see the Sun, or zeros.

    The normalised least-squares solution (module docstring); the zero vector when
    ``nu < NU_MIN``, fewer than ``MIN_HEADS`` heads see the Sun, their normals do not span the
    body axes, or the solution is zero. ``inverse``: :func:`normal_inverse` of ``seen``, if
    known.
    """
    if nu < NU_MIN:
        return (0.0, 0.0, 0.0)
    m = inverse if inverse is not None else normal_inverse(normals, seen)
    if m is None:
        return (0.0, 0.0, 0.0)
    bx = by = bz = 0.0   # N^T I over the seeing heads
    for n, s, i in zip(normals, seen, readings):
        if s:
            bx += n[0] * i
            by += n[1] * i
            bz += n[2] * i
    x = (m[0][0] * bx + m[0][1] * by + m[0][2] * bz, m[1][0] * bx + m[1][1] * by + m[1][2] * bz,
         m[2][0] * bx + m[2][1] * by + m[2][2] * bz)
    size = math.sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2])
    if not size > 0.0:
        return (0.0, 0.0, 0.0)
    return (x[0] / size, x[1] / size, x[2] / size)


def direction_covariance(normals: Sequence[Vector3], seen: Sequence[bool], s_B: Sequence[float],
                         nu: float, variance: float) -> np.ndarray:
    """
    Return the first-order covariance (3x3) of the measured unit vector's error.

    ``variance / nu^2 P (N^T N)^-1 P``, ``P = I - s s^T`` (module docstring), ``variance`` the
    reading error's (``sigma^2 + q^2/12``); rank 2, across the Sun's direction.
    """
    n = np.array([a for a, s in zip(normals, seen) if s], dtype=float).reshape(-1, 3)
    s = np.asarray(s_B, dtype=float)
    p = np.eye(3) - np.outer(s, s)
    return variance / (nu * nu) * (p @ np.linalg.inv(n.T @ n) @ p)


class SunSensor:
    """
    The heads of a coarse sun sensor (module docstring): ``measure(s_B, nu)`` once per sample.

    ``normals``: unit normals (body axes), one per head; ``field_of_view``: half-angles (rad),
    one per head; ``noise``: 1-sigma of each normalised reading; ``quantization``: its
    resolution (0 = none); ``rng``: a numpy Generator.
    """

    def __init__(self, normals: Sequence[Vector3], field_of_view: Sequence[float],
                 noise: float, quantization: float, rng: Any) -> None:
        self.normals = tuple(tuple(float(x) for x in n) for n in normals)
        self.field_of_view = tuple(float(f) for f in field_of_view)
        self.noise = float(noise)
        self.quantization = float(quantization)
        self.variance = self.noise ** 2 + self.quantization ** 2 / 12.0
        self.rng = rng
        self._inverses: dict[tuple[bool, ...], Optional[Inverse]] = {}

    @property
    def heads(self) -> int:
        """Return the number of heads."""
        return len(self.normals)

    def measure(self, s_B: Sequence[float], nu: float) -> SunReading:
        """Return one sample for the true unit Sun vector ``s_B`` (body) and lit fraction."""
        e = self.rng.standard_normal(self.heads)
        seen = sees(self.normals, self.field_of_view, s_B)
        ideal = ideal_readings(self.normals, seen, s_B, nu)
        q, sigma = self.quantization, self.noise
        readings = tuple(max(0.0, quantize(i + sigma * float(x), q)) for i, x in zip(ideal, e))
        if seen not in self._inverses:   # one per set of seeing heads, computed once
            self._inverses[seen] = normal_inverse(self.normals, seen)
        m = self._inverses[seen]
        return SunReading(readings, solve(self.normals, seen, readings, nu, m) if m is not None
                          else (0.0, 0.0, 0.0))
