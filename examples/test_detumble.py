# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Example FSW test: B-dot detumbling with three magnetorquer rods only.

``cubesat_detumble.yaml``: a wheel-less 6U CubeSat tumbling at 3 deg/s in a 500 km
sun-synchronous orbit, IGRF-14 field, residual dipole, drag and SRP. The flight software is the
reference ADCS (``attitude_sim_adcs``, in process), which without wheels stays in its B-dot
mode: m = -(k / |B|^2) dB/dt on the magnetometer, 0.2 A m^2 per rod. The test: the body rate
falls below 0.5 deg/s within two orbits and stays there, and the recording passes the checker
(the balance laws with the rods' torque recomputed from the recorded field and dipoles).
"""

import math

from attitude_sim.node.adcs_node import AdcsNode, overrides_for
import numpy as np

SCENARIO = 'cubesat_detumble'
DETUMBLED_DEG_S = 0.5
ORBIT = 5677.0   # s: the period at 500 km
HOLD = 1500.0    # s the rate must stay below the bound (a quarter orbit: the field turns)


def test_bdot_detumbles_within_two_orbits(attitude_sim):
    """|omega| from 3 deg/s to below 0.5 deg/s within 2 orbits, kept; the checker passes."""
    sim = attitude_sim(SCENARIO, overrides={'stop_after': 0.0})
    sim.add_node(lambda context: AdcsNode(context=context,
                                          parameter_overrides=overrides_for(sim.config)))
    rate0 = math.degrees(np.linalg.norm(sim.latest('body_rate')['omega']))
    assert abs(rate0 - 3.0) < 0.05
    below_since = [None]

    def detumbled_and_held(s):
        # stop once the rate has stayed below the bound for HOLD s (or at two orbits)
        r = math.degrees(np.linalg.norm(s.latest('body_rate')['omega']))
        if r >= DETUMBLED_DEG_S:
            below_since[0] = None
        elif below_since[0] is None:
            below_since[0] = s.t
        return (below_since[0] is not None and s.t - below_since[0] >= HOLD) or \
            s.t >= 2.0 * ORBIT
    sim.run_until(detumbled_and_held, timeout=600.0)
    h = sim.history('body_rate')
    rate = np.degrees(np.linalg.norm(h['omega'], axis=1))
    below = np.nonzero(rate > DETUMBLED_DEG_S)[0]
    t_detumbled = float(h['t'][below[-1] + 1])
    print(f'detumbled (|omega| < {DETUMBLED_DEG_S} deg/s for good) at t = {t_detumbled:.0f} s '
          f'= {t_detumbled / ORBIT:.2f} orbits; final {rate[-1]:.3f} deg/s')
    assert t_detumbled < 2.0 * ORBIT
    # the rods were used within their limits, every command applied
    m = sim.history('magnetorquer_state')['m_applied']
    assert np.max(np.abs(m)) <= 0.2 + 1e-12 and np.max(np.abs(m)) > 0.1
    result = sim.check()
    assert result.passed, str(result)
    assert result.row('angular momentum balance').passed
