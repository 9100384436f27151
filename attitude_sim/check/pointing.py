# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Pointing budgets: the error indices of ECSS-E-ST-60-10C (Control performance, 15 Nov 2008).

The standard defines the errors of a pointing (Section 3.2 and Annex A) as functions of time
over an observation period, and an index as the value an error does not exceed with a stated
probability (the confidence level P_C, "temporal" interpretation: the fraction of the time).
Here, from sampled attitudes (uniform sampling: time means are sample means):

- the error e(t): the rotation vector (rad) of ``q_ref(t)^-1 q(t)``, components in the
  reference frame's axes (the small-angle error about each axis; its norm the total angle);
- **APE**, absolute performance error: e(t), actual against target (``q = truth``,
  ``q_ref = target``);
- **MPE**, mean performance error: the mean of the APE over each window of length Δt
  (consecutive windows from the first sample);
- **RPE**, relative performance error: the APE minus the mean of the window it falls in;
- **AKE**, absolute knowledge error: e(t) of the estimate against the truth (``q = estimate``,
  ``q_ref = truth``).

:func:`statistics` gives, for each index, per axis (of |e_i|) and for the total angle |e|: the
mean, the maximum and the value not exceeded a fraction P_C of the time (the P_C quantile,
``numpy.quantile`` with linear interpolation). MPE is judged over its window means, one value a
window. Not computed: the drift and reproducibility errors (PDE, PRE), which need several
observation periods, and the knowledge indices other than AKE.
"""

from __future__ import annotations

import math
from typing import Any, Mapping, Optional

from attitude_sim.kinematics import quaternion as quat
import numpy as np

INDICES = ('APE', 'MPE', 'RPE', 'AKE')
"""The indices computed, in the report's order."""
AXES = ('x', 'y', 'z', 'total')


def error_vectors(q_ref: np.ndarray, q: np.ndarray) -> np.ndarray:
    """
    Return rows (N, 3) of the rotation vector of ``q_ref^-1 q`` (rad) for rows (N, 4).

    :func:`quaternion.multiply` on numpy columns (its arithmetic is elementwise), then the
    logarithm map of :func:`quaternion.to_rotation_vector` (sign w >= 0, angle 2 atan2(|v|, w)).
    """
    a = np.asarray(q_ref, dtype=float).T
    b = np.asarray(q, dtype=float).T
    x, y, z, w = (np.asarray(c) for c in quat.multiply(quat.conjugate(tuple(a)), tuple(b)))
    sign = np.where(w < 0.0, -1.0, 1.0)
    x, y, z, w = x * sign, y * sign, z * sign, w * sign
    s = np.sqrt(x * x + y * y + z * z)
    small = s < 1e-12
    k = np.where(small, 2.0, 2.0 * np.arctan2(s, w) / np.where(small, 1.0, s))
    return np.column_stack((x * k, y * k, z * k))


def windows(t: np.ndarray, window: float) -> np.ndarray:
    """Return each sample's window index: floor((t - t0) / window) (consecutive windows)."""
    t = np.asarray(t, dtype=float)
    if not window > 0.0:
        raise ValueError(f'window {window!r} s: must be > 0')
    # a sample on a boundary (up to rounding of t) opens the next window
    return np.floor((t - t[0]) / window + 1e-9).astype(np.int64)


def window_means(t: np.ndarray, e: np.ndarray, window: float) -> tuple[np.ndarray, np.ndarray]:
    """Return (the mean of each window, each sample's window mean): rows (K, 3) and (N, 3)."""
    idx = windows(t, window)
    e = np.asarray(e, dtype=float)
    k = int(idx[-1]) + 1
    sums = np.zeros((k, e.shape[1]))
    np.add.at(sums, idx, e)
    counts = np.bincount(idx, minlength=k).astype(float)
    means = sums[counts > 0] / counts[counts > 0][:, None]
    per_sample = (sums / np.maximum(counts, 1.0)[:, None])[idx]
    return means, per_sample


def statistics(e: np.ndarray, confidence: float) -> dict[str, dict[str, float]]:
    """Return {axis: {'mean', 'max', 'quantile'}} of |e_i| per axis and of the total |e| (rad)."""
    if not 0.0 < confidence < 1.0:
        raise ValueError(f'confidence {confidence!r}: must be in (0, 1)')
    e = np.asarray(e, dtype=float)
    cols = [np.abs(e[:, i]) for i in range(3)] + [np.linalg.norm(e, axis=1)]
    return {axis: {'mean': float(np.mean(c)), 'max': float(np.max(c)),
                   'quantile': float(np.quantile(c, confidence))}
            for axis, c in zip(AXES, cols)}


def budget(t: np.ndarray, q_true: np.ndarray, q_target: np.ndarray,
           q_estimate: Optional[np.ndarray] = None, window: float = 10.0,
           confidence: float = 0.95) -> dict[str, Any]:
    """
    Return the pointing budget: each index's statistics (rad), the window and confidence.

    ``t`` (s), rows of ``q_true`` (q_NB), ``q_target`` (the target q_NB at each sample) and
    optionally ``q_estimate`` (the FSW's q_NB); ``window`` Δt (s) of MPE and RPE;
    ``confidence`` P_C. Without an estimate there is no AKE.
    """
    ape = error_vectors(q_target, q_true)
    means, per_sample = window_means(t, ape, window)
    out: dict[str, Any] = {'window': float(window), 'confidence': float(confidence),
                           'samples': int(len(t)), 'duration': float(t[-1] - t[0]),
                           'APE': statistics(ape, confidence),
                           'MPE': statistics(means, confidence),
                           'RPE': statistics(ape - per_sample, confidence)}
    if q_estimate is not None:
        out['AKE'] = statistics(error_vectors(q_true, q_estimate), confidence)
    return out


def table(b: Mapping[str, Any], unit: str = 'deg') -> list[str]:
    """Return Markdown lines of a budget: one row per index and axis (quantile, mean, max)."""
    k = math.degrees(1.0) if unit == 'deg' else math.degrees(1.0) * 3600.0
    lines = [f'Pointing budget (ECSS-E-ST-60-10C): window {b["window"]:g} s, confidence '
             f'{100 * b["confidence"]:g} %, {b["samples"]} samples over {b["duration"]:g} s; '
             f'{unit}.', '',
             f'| index | axis | {100 * b["confidence"]:g} % | mean | max |',
             '| --- | --- | --- | --- | --- |']
    for name in INDICES:
        if name not in b:
            continue
        for axis in AXES:
            s = b[name][axis]
            lines.append(f'| {name} | {axis} | {s["quantile"] * k:.4g} | {s["mean"] * k:.4g} | '
                         f'{s["max"] * k:.4g} |')
    return lines
