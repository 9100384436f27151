# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The flight software's own topics in a recording: its target, its estimate, its mode.

Conventional names an FSW may publish (and ``record.topics`` records beside the simulator's;
docs/checker.md#the-flight-softwares-topics), relative to the namespace:

- ``fsw/attitude_target`` (geometry_msgs/QuaternionStamped): the attitude the FSW commands;
  ``header.frame_id`` ``lvlh`` for q_AB (the body in LVLH), ``eci`` (or empty) for q_NB;
- ``fsw/attitude_estimate`` (geometry_msgs/QuaternionStamped): the FSW's estimate, the same
  convention;
- ``fsw/rate_estimate`` (geometry_msgs/Vector3Stamped): its estimate of omega_BN_B, rad/s;
- ``fsw/mode`` (std_msgs/String): its mode, at each change or each tick (log time).

Each stamped message is matched to the truth sample of the same stamp and held (zero-order)
until the next one: the target and the estimate at every sample from the first message on.
"""

from __future__ import annotations

from typing import Any, Optional

from attitude_sim import contract
from attitude_sim.check import pointing
from attitude_sim.kinematics import quaternion as quat
import numpy as np

TARGET = 'fsw/attitude_target'
ESTIMATE = 'fsw/attitude_estimate'
RATE = 'fsw/rate_estimate'
MODE = 'fsw/mode'


def held_q_NB(ctx: Any, topic: str) -> Optional[tuple[np.ndarray, np.ndarray]]:
    """
    Return (rows of the sample indices covered, rows q_NB) of a quaternion topic, held.

    None without any message. A message stamped between two samples acts from the next one.
    """
    msgs = ctx.rec.topic(topic)
    if not msgs:
        return None
    t = np.asarray(ctx.s.t, dtype=float)
    stamps, values = [], []
    for _, m in msgs:
        ts = contract.stamp_s(m.header.stamp.sec, m.header.stamp.nanosec)
        q = (m.quaternion.x, m.quaternion.y, m.quaternion.z, m.quaternion.w)
        if m.header.frame_id == 'lvlh':
            q = quat.multiply(ctx.orbit.q_NA(ts), q)
        stamps.append(ts)
        values.append(quat.normalize(q))
    order = np.argsort(stamps, kind='stable')
    stamps_arr = np.asarray(stamps)[order]
    vals = np.asarray(values)[order]
    # the last message stamped at or before each sample (1e-9 s: stamps are integer ns)
    k = np.searchsorted(stamps_arr, t + 1e-9, side='right') - 1
    covered = np.nonzero(k >= 0)[0]
    return covered, vals[k[covered]]


def mode_timeline(ctx: Any) -> list[tuple[float, str]]:
    """Return the (log time s, mode) of each change of ``fsw/mode``."""
    out: list[tuple[float, str]] = []
    for ns, m in ctx.rec.topic(MODE):
        if not out or out[-1][1] != m.data:
            out.append((ns * 1e-9, str(m.data)))
    return out


def budget(ctx: Any, window: float = 10.0, confidence: float = 0.95,
           settle: float = 0.0) -> Optional[dict[str, Any]]:
    """
    Return the pointing budget of the FSW's target (and estimate), or None without a target.

    Over the samples from ``settle`` s after the first target message on (a transient before
    the FSW points is not a pointing budget): APE, MPE, RPE against ``fsw/attitude_target``,
    AKE of ``fsw/attitude_estimate`` (where it covers those samples).
    """
    tgt = held_q_NB(ctx, TARGET)
    if tgt is None:
        return None
    rows, q_target = tgt
    t = np.asarray(ctx.s.t, dtype=float)
    keep = t[rows] >= t[rows[0]] + settle
    rows, q_target = rows[keep], q_target[keep]
    if len(rows) < 2:
        return None
    q_true = np.asarray(ctx.s.q_NB, dtype=float)[rows]
    est = held_q_NB(ctx, ESTIMATE)
    q_est = None
    if est is not None:
        lookup = dict(zip(est[0].tolist(), est[1]))
        if all(r in lookup for r in rows.tolist()):
            q_est = np.array([lookup[r] for r in rows.tolist()])
    out = pointing.budget(t[rows], q_true, q_target, q_est, window, confidence)
    out['from'] = float(t[rows[0]])
    return out
