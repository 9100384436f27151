# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Example flight-software test: copy this file and put your own node in ``fsw()``.

The FSW here is the example controller (``attitude_sim.node.example_controller``), a quaternion
PD law on a 4-wheel pyramid. ``leo_slew.yaml`` starts the spacecraft 30 deg from LVLH (about
(1, 1, 1)/sqrt(3), at rest in LVLH) in a 500 km orbit with gravity gradient on; the FSW must
slew it to LVLH and hold. The simulator runs in lockstep: it advances one publish period
(0.1 s) per ``wheel_torque_cmd``, so the test is as fast as the FSW answers (a few seconds of
wall time for minutes of simulated time) and exactly reproducible.
"""

import hashlib
import math

from attitude_sim.kinematics import quaternion as quat
from attitude_sim.node.example_controller import ExampleController, parameters_for

SCENARIO = 'leo_slew'
SLEW_DEG = 30.0
CONVERGED_DEG = 0.1
# closed loop wn = 0.05 rad/s, zeta = 0.9: the error decays as exp(-zeta wn t), 30 deg -> 0.1 deg
# in ln(300) / 0.045 = 127 s; the wheels' torque limit is not reached on this slew
CONVERGE_WITHIN = 150.0
HOLD = 30.0


def fsw(sim):
    """Return the factory of the FSW node under test (receives the simulation's context)."""
    return lambda context: ExampleController(context=context,
                                             parameter_overrides=parameters_for(sim.config))


def error_deg(sim):
    """Attitude error from LVLH (the FSW's target), deg, at the latest sample."""
    q_AB = tuple(sim.latest('attitude')['q'])
    return math.degrees(quat.angle_between(q_AB, quat.IDENTITY))


def test_slew_converges_without_saturation_and_passes_the_checker(attitude_sim):
    """30 deg slew: converged within 150 s simulated, held 30 s, no wheel limit, laws hold."""
    sim = attitude_sim(SCENARIO, overrides={'stop_after': 0.0})
    sim.add_node(fsw(sim))
    assert abs(error_deg(sim) - SLEW_DEG) < 1e-9

    def converged(s):
        return error_deg(s) < CONVERGED_DEG or s.t >= CONVERGE_WITHIN
    sim.run_until(converged, timeout=120.0)
    assert error_deg(sim) < CONVERGED_DEG, f'{error_deg(sim):.3f} deg at t = {sim.t:.1f} s'
    t_converged = sim.t
    sim.run_until(t_converged + HOLD, timeout=60.0)
    errors = [math.degrees(quat.angle_between(tuple(q), quat.IDENTITY))
              for t, q in sim.history('attitude')[['t', 'q']] if t >= t_converged]
    assert max(errors) < CONVERGED_DEG
    assert sim.saturation_events() == []
    # one command per sample (lockstep), every one applied
    assert len(sim.history('wheel_torque_cmd')) == len(sim.history('attitude')) - 1
    result = sim.check()
    assert result.passed, str(result)
    assert result.row('angular momentum balance').passed


def _run_and_hash(attitude_sim, seconds):
    sim = attitude_sim(SCENARIO, overrides={'stop_after': 0.0})
    sim.add_node(fsw(sim))
    sim.run_until(seconds, timeout=120.0)
    # the whole trajectory (every field of every sample), bit for bit
    return hashlib.sha256(sim.history('state').tobytes()).hexdigest()


def test_three_runs_are_bit_identical(attitude_sim):
    """The same FSW on the same scenario gives the same trajectory, bit for bit, three times."""
    hashes = [_run_and_hash(attitude_sim, 60.0) for _ in range(3)]
    assert len(set(hashes)) == 1, hashes
