# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""The reference ADCS's modes: entry and exit conditions on synthetic measurements."""

import math

from attitude_sim.adcs.controller import (Adcs, AdcsConfig, DETUMBLE, FINE_POINTING,
                                          Measurements, PARAMETERS, SUN_ACQUISITION)
from attitude_sim.kinematics import quaternion as quat
import pytest

B = (2e-5, -1e-5, 3e-5)


def run(adcs, t0, t1, omega, q=True, dt=1.0):
    """Feed the ADCS one tick a second from t0 to t1; return the modes."""
    out = []
    t = t0
    while t <= t1:
        out.append(adcs.update(Measurements(t, omega, B, (1.0, 0.0, 0.0),
                                            (0.0, 0.0, 0.0, 1.0) if q else None,
                                            t if q else -math.inf, (0.0, 0.0, 0.0))).mode)
        t += dt
    return out


def test_the_modes_follow_their_conditions():
    """Detumble until |w| < 0.5 deg/s for 60 s, then Sun acquisition, then fine pointing."""
    a = Adcs(AdcsConfig.of({}))
    slow, fast = (0.001, 0.001, 0.001), (0.06, 0.0, 0.0)
    assert set(run(a, 0.0, 100.0, (0.02, 0.0, 0.0))) == {DETUMBLE}   # 1.1 deg/s: stays
    modes = run(a, 101.0, 300.0, (0.005, 0.0, 0.0))                   # 0.29 deg/s
    assert modes[59] == DETUMBLE and modes[60] == SUN_ACQUISITION     # after mode_hold
    modes = run(a, 301.0, 500.0, slow, q=False)                       # no star tracker
    assert set(modes) == {SUN_ACQUISITION}
    modes = run(a, 501.0, 700.0, slow)
    assert modes[59] == SUN_ACQUISITION and modes[60] == FINE_POINTING
    assert run(a, 701.0, 701.0, fast) == [DETUMBLE]                   # > 3 deg/s
    assert [m for _, m in a.transitions] == [DETUMBLE, SUN_ACQUISITION, FINE_POINTING,
                                             DETUMBLE]


def test_a_stale_star_tracker_leaves_fine_pointing():
    """In fine pointing, no star tracker for star_tracker_timeout: back to Sun acquisition."""
    a = Adcs(AdcsConfig.of({'mode_hold': 1.0}))
    run(a, 0.0, 10.0, (0.001, 0.0, 0.0))
    assert a.mode == FINE_POINTING
    t = 11.0
    while a.mode == FINE_POINTING:
        a.update(Measurements(t, (0.001, 0.0, 0.0), B, None, (0.0, 0.0, 0.0, 1.0), 10.0,
                              (0.0, 0.0, 0.0)))
        t += 1.0
    assert a.mode == SUN_ACQUISITION and t - 1.0 - 10.0 > 30.0


def test_without_wheels_it_stays_in_detumble():
    """A satellite without wheels keeps B-dot: no mode needs the wheels it has not."""
    a = Adcs(AdcsConfig.of({'wheel_axes': [], 'wheel_spin_inertia': []}))
    assert set(run(a, 0.0, 300.0, (0.001, 0.0, 0.0))) == {DETUMBLE}
    assert a.update(Measurements(301.0, (0.0, 0.0, 0.0), B)).wheel_torques == ()


@pytest.mark.parametrize('name, value', [('inertia', [1.0, 2.0]), ('rod_max_dipole', [0.2]),
                                         ('mode_hold', 0.0), ('rod_axes', [0.0, 0.0, 0.0]),
                                         ('nonsense', 1.0)])
def test_bad_parameters_name_themselves(name, value):
    """A bad parameter is one ValueError naming it."""
    with pytest.raises(ValueError, match=f"parameter '{name}'"):
        AdcsConfig.of({name: value})


def test_every_parameter_has_a_description():
    """The --help table: every parameter with a default and a description."""
    assert all(len(p) == 3 and p[2] for p in PARAMETERS)
    assert len({p[0] for p in PARAMETERS}) == len(PARAMETERS)


def test_the_estimate_is_the_star_tracker_propagated_by_the_gyro():
    """A constant rate about z, the tracker silent after t = 0: q(t) = q0 exp(w t) (1e-12)."""
    a = Adcs(AdcsConfig.of({}))
    q0 = (0.1, -0.2, 0.3, 0.9273618495495703)
    w = (0.0, 0.0, 0.01)
    for k in range(101):
        q = a.estimate(Measurements(float(k), w, None, None, q0, 0.0, None))
    want = quat.multiply(q0, quat.from_rotation_vector((0.0, 0.0, 1.0)))
    assert quat.angle_between(q, want) < 1e-12
    # a newer measurement replaces the estimate
    q1 = (0.0, 0.0, 0.0, 1.0)
    assert a.estimate(Measurements(101.0, w, None, None, q1, 101.0, None)) == q1
