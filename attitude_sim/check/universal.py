# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The universal checks, which every recording is held to (family ``universal``).

Unit quaternions with w >= 0, monotonic log times, header stamps equal to them (but the
commands'), ``attitude`` consistent with ``attitude_inertial`` and the orbit, the active model's
invariant, and the message counts of a finished bag's ``metadata.yaml``.
"""

from __future__ import annotations

import os

from attitude_sim.check import reader, sensor_checks
from attitude_sim.check.context import Context
from attitude_sim.check.verdict import at_most, Check, holds, not_judged
from attitude_sim.dynamics import invariants
from attitude_sim.kinematics import quaternion as quat
import numpy as np

QUATERNIONS = 'docs/conventions.md#quaternions'
STAMPS = 'docs/conventions.md#time-and-stamps'
"""The contract pages the universal checks cite in the equation column."""


def universal(ctx: Context, invariant_tol: float) -> list[Check]:
    """Run the checks that hold for every recording."""
    s, out = ctx.s, []
    worst_norm, min_w = 0.0, 1.0
    for name in ('attitude', 'attitude_inertial', 'imu'):
        msgs = ctx.rec.topic(name)
        qs = np.array([[m.quaternion.x, m.quaternion.y, m.quaternion.z, m.quaternion.w]
                       if name != 'imu' else
                       [m.orientation.x, m.orientation.y, m.orientation.z, m.orientation.w]
                       for _, m in msgs])
        if len(qs):
            worst_norm = max(worst_norm, float(np.max(np.abs(np.linalg.norm(qs, axis=1) - 1))))
            min_w = min(min_w, float(np.min(qs[:, 3])))
    out.append(at_most('unit quaternions', QUATERNIONS, worst_norm, 1e-12, 'universal'))
    out.append(holds('w >= 0', QUATERNIONS, '>= 0', f'{min_w:.3g}', min_w >= 0.0, 'universal'))
    bad_order, bad_stamp = 0, 0.0
    for topic, msgs in ctx.rec.messages.items():
        times = [t for t, _ in msgs]
        bad_order += sum(1 for a, b in zip(times, times[1:]) if b < a)
        if '_cmd' in topic.rsplit('/', 2)[-1] or topic.endswith('_cmd/rejected'):
            continue  # commands are recorded as received: their stamps are the sender's
        for t, m in msgs:
            if hasattr(m, 'header'):
                bad_stamp = max(bad_stamp, abs(t * 1e-9 - reader.stamp_s(m.header)))
    out.append(holds('monotonic log times', STAMPS, 0, bad_order, bad_order == 0, 'universal'))
    out.append(at_most('header stamp = log time (s)', STAMPS, bad_stamp, 1e-9, 'universal'))
    worst = 0.0
    for t, qa, qi in zip(s.t, s.q_AB, s.q_NB):
        worst = max(worst, quat.angle_between(quat.multiply(ctx.orbit.q_NA(t), tuple(qa)),
                                              tuple(qi)))
    out.append(at_most('attitude = q_NA^-1 attitude_inertial (rad)', f'(6.138), {QUATERNIONS}',
                       worst, 1e-9, 'universal'))
    out.extend(invariant_checks(ctx, invariant_tol))
    return out


def invariant_checks(ctx: Context, tol: float) -> list[Check]:
    """Check the conserved quantity of the active model, if one holds in the run."""
    s = ctx.s
    if ctx.externally_driven or sensor_checks.friction_breaks_invariant(ctx):
        why = ('torques acted (a body torque, a disturbance or the wheels)'
               if ctx.externally_driven else
               'wheel friction dissipates energy under gravity gradient')
        return [not_judged(holds('invariant', 'H_N (6.7) or Jacobi', 'none (torques acted): see '
                                 'the law checks', 'n/a', True, 'universal'),
                           f'{why}: no quantity is conserved; the law checks judge the session')]
    if ctx.plant.gravity_gradient:
        e = np.array([invariants.jacobi_energy(ctx.model, ctx.orbit, t, ctx.state(i))
                      for i, t in enumerate(s.t)])
        scale = invariants.jacobi_energy_scale(ctx.model, ctx.orbit, s.t[0], ctx.state(0))
        drift = float(np.max(np.abs(e - e[0])) / scale)
        return [at_most('Jacobi energy E = T + V + n a2.H drift', '(6.138), (6.146)',
                        drift, tol, 'universal')]
    h = s.H_N
    drift = float(np.max(np.linalg.norm(h - h[0], axis=1)) / np.linalg.norm(h[0]))
    return [at_most('angular momentum H_N drift', '(6.7), (6.74)', drift, tol, 'universal')]


def count_checks(path: str, rec: reader.Recording) -> list[Check]:
    """Check a finished bag: counts in metadata.yaml equal the messages in the MCAP."""
    meta = os.path.join(path, 'metadata.yaml') if os.path.isdir(path) else None
    if not meta or not os.path.exists(meta):
        return []
    import yaml
    with open(meta) as f:
        info = yaml.safe_load(f)['rosbag2_bagfile_information']
    counts = {x['topic_metadata']['name']: x['message_count']
              for x in info['topics_with_message_count']}
    actual = {k: len(v) for k, v in rec.messages.items()}
    ok = counts == actual and info['message_count'] == rec.count()
    return [holds('metadata.yaml counts = MCAP messages', 'rosbag2 metadata', sum(counts.values()),
                  rec.count(), ok, 'universal')]
