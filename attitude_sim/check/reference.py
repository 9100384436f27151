# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""The reference re-integration: the session again with DOP853 (family ``reference``)."""

from __future__ import annotations

from attitude_sim.check import laws
from attitude_sim.check.context import Context
from attitude_sim.check.verdict import at_most, Check
from attitude_sim.kinematics import quaternion as quat
import numpy as np


def reference_checks(ctx: Context) -> list[Check]:
    """Re-integrate with DOP853 (rtol 1e-12) from the recorded initial state (--reference)."""
    from attitude_sim.dynamics import integrators
    s = getattr(ctx, 'law_series', ctx.s)   # up to a reset, as the laws
    full, ctx.s = ctx.s, s
    model = ctx.model
    y = ctx.state(0) if ctx.plant.state_recorded else list(ctx.plant.initial_state(s.t[0]))
    worst_att = worst_rate = worst_h = 0.0
    inputs = getattr(ctx, 'inputs', None) or laws.Inputs(ctx)
    tau0 = np.array(ctx.config.body_torque, dtype=float)
    for i in range(len(s.t) - 1):
        partial = 0.0 < inputs.frac_body[i] < 1.0 or inputs.mixed_body[i]
        if ctx.plant.state_recorded and (partial or not inputs.uniform[i]):
            # the inputs change between the interval's integrator steps (a limit reached, a
            # command timing out, a command_latency switch): integrate step by step with each
            # step's inputs (with torque noise: the replayed steps shifted to the recorded
            # period mean, laws.Inputs.u_acting)
            for m in range(inputs.k):
                tau = tuple(tau0 + inputs.body_steps[i, m] + inputs.tau_env[i])
                u = tuple(inputs.u_acting[i, m]) if inputs.nw else ()
                y = integrators.dop853_step(model.rhs, s.t[i] + m * inputs.step_dt, y,
                                            inputs.step_dt, (u, tau), rtol=1e-12, atol=1e-13)
        else:
            args = ctx.plant.arguments(tuple(s.effort[i + 1]), tuple(inputs.tau_B[i]))
            y = integrators.dop853_step(model.rhs, s.t[i], y, s.t[i + 1] - s.t[i], args,
                                        rtol=1e-12, atol=1e-13)
        lay = ctx.plant.layout
        worst_att = max(worst_att, quat.angle_between(tuple(y[lay.q_NB]), tuple(s.q_NB[i + 1])))
        worst_rate = max(worst_rate,
                         float(np.max(np.abs(np.array(y[lay.omega_BN_B]) - s.omega[i + 1]))))
        if ctx.plant.n_wheels:
            worst_h = max(worst_h, float(np.max(np.abs(np.array(y[lay.h_W]) - s.h[i + 1]))))
    ctx.s = full
    return [at_most('reference DOP853: attitude deviation (rad)', 'independent', worst_att, 1e-6,
                    'reference'),
            at_most('reference DOP853: rate deviation (rad/s)', 'independent', worst_rate, 1e-8,
                    'reference'),
            at_most('reference DOP853: wheel momentum deviation (N m s)', 'independent', worst_h,
                    1e-8, 'reference')]
