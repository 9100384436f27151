# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Example FSW test: fine pointing for five orbits, the wheels' momentum dumped by the rods.

``cubesat_adcs.yaml`` started at rest in LVLH (``initial.*`` overridden), so the reference
ADCS (``attitude_sim_adcs``, in process) goes straight through its mode logic to fine pointing:
its wheels hold LVLH against gravity gradient, the residual dipole, drag and solar pressure,
and its rods unload the momentum those torques pile into the wheels (m = k (h x B)/|B|^2).
The test: over 5 orbits the largest wheel momentum stays below BOUND_H (a tenth of the
wheels' 50 mN m s: without dumping the secular torques would keep adding to it), the LVLH
error after the first orbit stays below BOUND_DEG, and the checker passes.
"""

import math

from attitude_sim.kinematics import quaternion as quat
from attitude_sim.node.adcs_node import AdcsNode, overrides_for
import numpy as np

SCENARIO = 'cubesat_adcs'
ORBIT = 5677.0
ORBITS = 5
BOUND_H = 0.005     # N m s: a tenth of the wheels' capacity
# deg: the ADCS propagates the star tracker's attitude with the gyro through the tracker's Sun
# exclusions (45 deg: about a fifth of each orbit near orbit noon, ~20 min), and does not
# estimate the gyro's bias (1 deg/h at the start, walking at 1e-7 rad/s^1.5: ~3 deg/h after 8
# h): b T ~ 0.3-1 deg at each return of the tracker, plus the step the controller then takes
# back; measured 2.45 deg at most (1.36 deg at the end). A bias-estimating filter (a
# multiplicative Kalman filter) would bring it to the tracker's 6 arcsec: that is the FSW's.
BOUND_DEG = 3.0


def test_momentum_stays_bounded_while_pointing(attitude_sim):
    """Five orbits of fine pointing: |h| < 5 mN m s, LVLH error < 3 deg, the checker passes."""
    sim = attitude_sim(SCENARIO, overrides={
        'stop_after': 0.0, 'initial.quaternion': [0.0, 0.0, 0.0, 1.0],
        'initial.rate_frame': 'lvlh', 'initial.body_rate': [0.0, 0.0, 0.0]})
    adcs = sim.add_node(lambda context: AdcsNode(
        context=context, parameter_overrides=overrides_for(sim.config)))
    sim.run_until(ORBITS * ORBIT, timeout=1200.0)
    modes = [m for _, m in adcs.adcs.transitions]
    assert modes[-1] == 'fine_pointing', adcs.adcs.transitions
    h = sim.history('wheel_momentum')['h']
    peak = float(np.max(np.abs(h)))
    att = sim.history('attitude')
    late = att['t'] >= ORBIT
    err = [math.degrees(quat.angle_between(tuple(q), quat.IDENTITY)) for q in att['q'][late]]
    print(f'modes {adcs.adcs.transitions}; peak |h| {peak * 1e3:.2f} mN m s; LVLH error after '
          f'one orbit: max {max(err):.3f} deg, final {err[-1]:.3f} deg')
    assert peak < BOUND_H
    assert max(err) < BOUND_DEG
    result = sim.check()
    assert result.passed, str(result)
