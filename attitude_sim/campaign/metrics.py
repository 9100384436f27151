# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Per-case metrics of a closed-loop session, from its recorded samples, and their pass criteria.

ROS-free functions on numpy arrays (SI units, angles reported in degrees as GNC tables do):

- ``final_attitude_error`` (deg): angle of q_target^-1 q_AB at the last sample;
- ``max_attitude_error`` (deg): its largest value;
- ``settling_time`` (s): the first sample time after which every sample's error is <= the
  threshold (deg); 0 if none exceeds it, +inf if the last one does (never settled);
- ``final_rate_error`` (deg/s): |omega^{B/A}| at the last sample, omega^{B/A} = omega^{B/N} -
  R(q_AB)^T omega^{A/N}_A with omega^{A/N}_A = (0, -n, 0) (Wie 6.138);
- ``peak_wheel_momentum`` (N m s), ``peak_wheel_torque`` (N m): largest |h_i|, largest applied
  |u_i| over wheels and samples;
- ``saturation_time`` (s): sum of the publish intervals (t_{k-1}, t_k] in which some wheel was
  at a limit: applied |u_i| >= max_torque_i or |h_i(t_k)| >= max_momentum_i (relative margin
  1e-9; a limit of 0 means none). The torque recorded at t_k is the one applied over the
  interval ending at t_k.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
import math
from typing import TYPE_CHECKING

from attitude_sim.kinematics import quaternion as quat
import numpy as np
from numpy.typing import ArrayLike, NDArray

if TYPE_CHECKING:
    from attitude_sim.check.reader import Series

Column = NDArray[np.float64] | Sequence[float]
"""One value per sample."""
Rows = NDArray[np.float64] | Sequence[Sequence[float]]
"""One row (vector) per sample."""
Criteria = Mapping[str, Mapping[str, float]]
"""{metric: {'min' / 'max' / 'threshold': value}}, as in the campaign file."""

SATURATION_MARGIN = 1e-9
"""Relative margin of 'at the limit': the node clamps exactly to the limit, rounding aside."""


def attitude_error_deg(q_AB: Rows, target: Iterable[float]) -> NDArray[np.float64]:
    """Angle (deg) between each attitude (rows of x, y, z, w) and the target quaternion."""
    tgt = tuple(target)
    return np.array([math.degrees(quat.angle_between(tgt, tuple(q))) for q in q_AB])


def settling_time(t: Column, err: ArrayLike, threshold: float) -> float:
    """First sample time after which every error is <= threshold (0 if always, inf if never)."""
    above = np.nonzero(np.asarray(err) > threshold)[0]
    if above.size == 0:
        return float(t[0])
    k = int(above[-1])
    return float('inf') if k == len(t) - 1 else float(t[k + 1])


def rate_error(q_AB: Rows, omega_BN_B: Rows, n: float) -> NDArray[np.float64]:
    """omega^{B/A} in body axes (rad/s), rows per sample."""
    out = np.empty_like(np.asarray(omega_BN_B, dtype=float))
    for k, (q, w) in enumerate(zip(q_AB, omega_BN_B)):
        w_AN_B = quat.rotate_inverse(tuple(q), (0.0, -n, 0.0))
        out[k] = np.asarray(w) - np.asarray(w_AN_B)
    return out


def saturation_time(t: ArrayLike, h: ArrayLike, u: ArrayLike, max_torque: ArrayLike,
                    max_momentum: ArrayLike) -> float:
    """Return the simulated seconds with a wheel at its torque or momentum limit (module doc)."""
    t = np.asarray(t, dtype=float)
    h = np.abs(np.asarray(h, dtype=float))
    u = np.abs(np.asarray(u, dtype=float))
    if t.size < 2 or h.shape[1] == 0:
        return 0.0
    mt = np.asarray(max_torque, dtype=float)
    mm = np.asarray(max_momentum, dtype=float)
    sat = np.zeros(len(t), dtype=bool)
    sat |= np.any((mt > 0) & (u >= mt * (1.0 - SATURATION_MARGIN)), axis=1)
    sat |= np.any((mm > 0) & (h >= mm * (1.0 - SATURATION_MARGIN)), axis=1)
    return float(np.sum(np.diff(t)[sat[1:]]))


def compute(s: Series, orbit_rate: float, max_torque: Sequence[float],
            max_momentum: Sequence[float], target: Iterable[float],
            wanted: Criteria) -> dict[str, float]:
    """
    Return {metric: value} for the metrics named in ``wanted`` ({name: criteria}).

    ``s`` has arrays ``t``, ``q_AB``, ``omega``, ``h``, ``effort`` (a
    :class:`attitude_sim.check.reader.Series`).
    """
    err = attitude_error_deg(s.q_AB, target)
    out: dict[str, float] = {}
    for name, crit in wanted.items():
        if name == 'final_attitude_error':
            out[name] = float(err[-1])
        elif name == 'max_attitude_error':
            out[name] = float(np.max(err))
        elif name == 'settling_time':
            out[name] = settling_time(s.t, err, crit['threshold'])
        elif name == 'final_rate_error':
            w = rate_error(s.q_AB[-1:], s.omega[-1:], orbit_rate)[0]
            out[name] = float(math.degrees(np.linalg.norm(w)))
        elif name == 'peak_wheel_momentum':
            out[name] = float(np.max(np.abs(s.h))) if s.h.size else 0.0
        elif name == 'peak_wheel_torque':
            out[name] = float(np.max(np.abs(s.effort))) if s.effort.size else 0.0
        elif name == 'saturation_time':
            out[name] = saturation_time(s.t, s.h, s.effort, max_torque, max_momentum)
        elif name == 'detumble_time':
            rate = np.degrees(np.linalg.norm(np.asarray(s.omega, dtype=float), axis=1))
            out[name] = settling_time(s.t, rate, crit['threshold'])
        else:
            raise KeyError(name)
    return out


def judge(values: Mapping[str, float], wanted: Criteria) -> dict[str, bool]:
    """Return {metric: passed} for each criterion set (min <= value <= max; NaN fails)."""
    out: dict[str, bool] = {}
    for name, crit in wanted.items():
        v = values.get(name, float('nan'))
        ok = v == v  # NaN fails
        if 'max' in crit:
            ok = ok and v <= crit['max']
        if 'min' in crit:
            ok = ok and v >= crit['min']
        out[name] = bool(ok)
    return out
