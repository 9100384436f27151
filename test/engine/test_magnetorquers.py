# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The magnetorquers and the magnetometer in the engine, against closed forms and numpy.

The torque (sum m_i a_i) x B_B in the field of each period's start, the clamp to max_dipole,
the command schedule (latency, timeout), rejected commands, an implausible period undone, the
parameter rules, and the magnetometer's statistics with the rods' coupling.
"""

import math

from attitude_sim import config as cfg
from attitude_sim.engine import CommandRejected, Simulator
from attitude_sim.environment.model import Environment, EnvironmentConfig
from magnetic_params import cubesat, EPOCH, MAX_DIPOLE, ROD_AXES
import numpy as np
import pytest
from scipy import stats
from scipy.spatial.transform import Rotation

STIFF = 1e9
"""kg m^2: a body so stiff that the rods' torque (1e-5 N m) turns it by < 1e-14 rad a period."""
Q0 = [0.1, -0.2, 0.3, 0.9]


def stiff(**over):
    """Return a stiff, non-rotating spacecraft in ECI (the rods' torque barely moves it)."""
    return cubesat(**{'inertia': [STIFF, 0.0, 0.0, 0.0, STIFF, 0.0, 0.0, 0.0, STIFF],
                      'gravity_gradient': False, 'initial.frame': 'eci',
                      'initial.rate_frame': 'eci', 'initial.quaternion': list(Q0),
                      'initial.body_rate': [0.0, 0.0, 0.0],
                      'environment.interpolation_step': 0.0, **over})


def field_B(config, t):
    """Return B_B (T) at t for the initial attitude, independently: scipy's rotation."""
    env = Environment(EnvironmentConfig(epoch=EPOCH, magnetic_field='igrf',
                                        interpolation_step=0.0), config.orbit)
    q = np.array(Q0) / np.linalg.norm(Q0)
    return Rotation.from_quat(q).inv().apply(np.array(env.at(t).B_N))   # scipy: x, y, z, w


def torque_B(m_cmd, B_B):
    """Return (sum clip(m_i) a_i) x B_B with numpy: the closed form."""
    m = np.clip(np.array(m_cmd, dtype=float), -np.array(MAX_DIPOLE), np.array(MAX_DIPOLE))
    return np.cross(np.array(ROD_AXES).reshape(3, 3).T @ m, B_B)


def momentum_N(sim):
    return np.array(sim.sample().H_N)


def test_torque_is_the_rods_dipole_cross_the_field_of_each_period_start():
    """
    H_N gains R(q0) (sum m_i a_i) x B_B(t_i) P per period, B_B at the period's start.

    Over 20 periods of 1 s with one command (clamped on rod x). Tolerance 1e-12 of |dH|: the
    stiff body turns by < tau P^2 / 2J = 5e-15 rad per period (R(q) is q0's to that), RK4 is
    exact for a constant torque on w, and the sums round at 1e-16 (measured: 2.5e-13). Holding
    the field of the period's middle instead differs by 2e-3 of |dH| (the field turns in body
    axes as the orbit goes on): the test tells the two apart by 1e9.
    """
    config = cfg.build_config(stiff())
    sim = Simulator(config)
    m_cmd = (0.3, -0.1, 0.05)        # rod x beyond its 0.2 A m^2
    sim.set_magnetorquer_command(m_cmd)
    H0 = momentum_N(sim)
    R0 = Rotation.from_quat(np.array(Q0) / np.linalg.norm(Q0)).as_matrix()
    want = np.zeros(3)
    mid = np.zeros(3)
    for i in range(20):
        want += R0 @ torque_B(m_cmd, field_B(config, float(i))) * 1.0
        mid += R0 @ torque_B(m_cmd, field_B(config, i + 0.5)) * 1.0
        sim.advance_period()
    dH = momentum_N(sim) - H0
    err = float(np.linalg.norm(dH - want))
    assert np.linalg.norm(want) > 1e-5   # 7e-5 N m s over 20 s (3.5e-6 N m)
    print(f'|dH| {np.linalg.norm(want):.4e} N m s, error {err:.2e}, mid-period field '
          f'{np.linalg.norm(mid - want):.2e}')
    assert err <= 1e-12 * np.linalg.norm(want), err
    assert np.linalg.norm(mid - want) > 1e8 * 1e-12 * np.linalg.norm(want)


def test_the_command_is_clamped_to_max_dipole_where_it_acts():
    """m_applied = clip(command, +-max_dipole) exactly; the recorded command stays as sent."""
    sim = Simulator(cfg.build_config(stiff()))
    sim.set_magnetorquer_command([-0.7, 0.19999, 1e9])
    assert sim.m_cmd == (-0.7, 0.19999, 1e9)
    sim.advance_period()
    assert sim.m_applied == (-0.2, 0.19999, 0.15)
    assert sim.sample().m_applied == (-0.2, 0.19999, 0.15)


@pytest.mark.parametrize('bad', [[0.1, 0.1], [0.1, 0.1, 0.1, 0.1], [0.1, math.nan, 0.0],
                                 [math.inf, 0.0, 0.0]])
def test_a_bad_command_is_rejected_and_the_held_one_stays(bad):
    """Wrong length, NaN, Inf: CommandRejected naming the topic; the held command acts on."""
    sim = Simulator(cfg.build_config(stiff()))
    sim.set_magnetorquer_command([0.1, 0.0, -0.1])
    with pytest.raises(CommandRejected, match='magnetorquer_cmd'):
        sim.set_magnetorquer_command(bad)
    sim.advance_period()
    assert sim.m_applied == (0.1, 0.0, -0.1)


def test_a_spacecraft_without_rods_rejects_a_magnetorquer_command():
    """No magnetorquers.names: every magnetorquer_cmd is rejected, one line saying why."""
    p = stiff()
    for k in ('magnetorquers.names', 'magnetorquers.axes', 'magnetorquers.max_dipole'):
        del p[k]
    sim = Simulator(cfg.build_config(p))
    with pytest.raises(CommandRejected, match='no magnetorquers'):
        sim.set_magnetorquer_command([])
    assert sim.sample().m_applied == ()


def test_latency_and_timeout_act_step_by_step_like_the_body_torque_command():
    """
    command_latency 0.3 s: 7 of the 10 steps; command_timeout 0.45 s: the steps at 0 .. 0.4 s.

    dH over the first period is that fraction of R(q0) tau P (the Schedule's rules, in
    integrator steps of 0.1 s); tolerance as in the torque test (1e-12 relative).
    """
    R0 = Rotation.from_quat(np.array(Q0) / np.linalg.norm(Q0)).as_matrix()
    m_cmd = (0.1, 0.2, -0.1)
    for over, fraction, last in (({'command_latency': 0.3}, 0.7, (0.1, 0.2, -0.1)),
                                 ({'command_timeout': 0.45}, 0.5, (0.0, 0.0, 0.0))):
        config = cfg.build_config(stiff(**over))
        sim = Simulator(config)
        H0 = momentum_N(sim)
        sim.set_magnetorquer_command(m_cmd)
        sim.advance_period()
        want = fraction * (R0 @ torque_B(m_cmd, field_B(config, 0.0)))
        err = float(np.linalg.norm(momentum_N(sim) - H0 - want))
        assert err <= 1e-12 * np.linalg.norm(want), (over, err)
        assert sim.m_applied == last, over


def test_an_implausible_rod_torque_is_undone_and_the_command_dropped():
    """A dipole that would spin a tiny body past 0.5 rad per step: the period is run again."""
    p = cubesat(**{'inertia': [1e-9, 0.0, 0.0, 0.0, 1e-9, 0.0, 0.0, 0.0, 1e-9],
                   'magnetorquers.max_dipole': [1e6, 1e6, 1e6],
                   'initial.body_rate': [0.0, 0.0, 0.0], 'gravity_gradient': False})
    sim = Simulator(cfg.build_config(p))
    sim.set_magnetorquer_command([1e6, 1e6, 1e6])
    assert sim.advance_period() == ('magnetorquer_cmd',)
    assert sim.rejected_periods == 1 and sim.m_cmd_time is None
    assert sim.m_applied == (0.0, 0.0, 0.0)


@pytest.mark.parametrize('over, name', [
    ({'environment.magnetic_field': 'none'}, 'magnetorquers.names'),
    ({'magnetorquers.max_dipole': [0.2, 0.0, 0.1]}, 'magnetorquers.max_dipole'),
    ({'magnetorquers.max_dipole': [0.2, 0.2]}, 'magnetorquers.max_dipole'),
    ({'magnetorquers.axes': [1.0, 0.0, 0.0]}, 'magnetorquers.axes'),
    ({'magnetorquers.axes': [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]},
     'magnetorquers.axes'),
    ({'magnetorquers.names': ['a', 'a', 'b']}, 'magnetorquers.names'),
    ({'sensors.magnetometer.rate': 3.0}, 'sensors.magnetometer.rate'),
    ({'sensors.magnetometer.rate': 1.0, 'environment.magnetic_field': 'none',
      'magnetorquers.names': [], 'magnetorquers.axes': [], 'magnetorquers.max_dipole': []},
     'sensors.magnetometer.rate'),
    ({'sensors.magnetometer.rate': 1.0, 'sensors.magnetometer.torquer_coupling': [1e-6] * 6},
     'sensors.magnetometer.torquer_coupling'),
    ({'sensors.magnetometer.rate': 1.0, 'sensors.magnetometer.misalignment': [0.2, 0.0, 0.0]},
     'sensors.magnetometer.misalignment'),
    ({'sensors.magnetometer.rate': 1.0, 'sensors.magnetometer.bias': [0.0, 0.0]},
     'sensors.magnetometer.bias'),
    ({'sensors.magnetometer.noise': 0.5}, 'sensors.magnetometer.noise'),
])
def test_invalid_parameters_give_one_line_naming_the_parameter(over, name):
    """Each rule broken raises ConfigError for its parameter, in one line."""
    with pytest.raises(cfg.ConfigError) as e:
        cfg.build_config(cubesat(**over))
    assert e.value.name == name and '\n' not in str(e.value), str(e.value)


def magnetometer_run(m_cmd, periods, **over):
    """Return (readings, expected without the rods' field, config) over ``periods`` samples."""
    config = cfg.build_config(stiff(**{
        'sensors.seed': 3, 'sensors.magnetometer.rate': 1.0,
        'sensors.magnetometer.noise': 5e-8, 'sensors.magnetometer.bias': [2e-7, -1e-7, 3e-7],
        'sensors.magnetometer.scale_factor': [1e-3, -2e-3, 5e-4],
        'sensors.magnetometer.misalignment': [1e-3, -2e-3, 3e-3], **over}))
    sim = Simulator(config)
    if m_cmd is not None:
        sim.set_magnetorquer_command(m_cmd)
        sim.advance_period()     # the rods hold m from here on
    c = config.magnetometer
    s = np.array(c.scale_factor)
    tx, ty, tz = c.misalignment
    skew = np.array([[0.0, -tz, ty], [tz, 0.0, -tx], [-ty, tx, 0.0]])
    M = (np.eye(3) + np.diag(s)) @ (np.eye(3) - skew)      # the closed form, numpy
    got, ideal = [], []
    for _ in range(periods):
        b = sim.read_sensors()['magnetometer']
        got.append(b)
        ideal.append(M @ np.array(sim.environment().B_B) + np.array(c.bias))
        sim.advance_period()
    return np.array(got), np.array(ideal), config


def test_magnetometer_statistics_and_the_rods_coupling():
    """
    Residual = C m with the rods on, 0 off: mean within z sigma/sqrt(N), variance chi2(N-1).

    N = 2000 readings at 1 Hz, sigma = 50 nT, C (3 x 3 rods) a few uT per A m^2; the rods hold
    m = (0.2, -0.1, 0.15) clamped from the command. Bounds two-sided at alpha = 1e-4 per axis
    and statistic (z = 3.89): the noise draws are independent standard normal, so a correct
    model fails a bound with probability 1e-4.
    """
    C = [2e-6, -1e-6, 5e-7, 0.0, 3e-6, -2e-6, 1e-6, 0.0, 4e-6]
    n = 2000
    alpha = 1e-4
    z = float(stats.norm.isf(alpha / 2.0))
    sigma = 5e-8
    lo, hi = stats.chi2.ppf(alpha / 2.0, n - 1), stats.chi2.ppf(1.0 - alpha / 2.0, n - 1)
    m = np.array([0.2, -0.1, 0.15])
    for m_cmd, want in (((0.3, -0.1, 0.15), np.array(C).reshape(3, 3) @ m),
                        (None, np.zeros(3))):
        got, ideal, config = magnetometer_run(
            m_cmd, n, **{'sensors.magnetometer.torquer_coupling': C})
        r = got - ideal
        mean = r.mean(axis=0)
        assert np.all(np.abs(mean - want) <= z * sigma / math.sqrt(n)), (mean, want)
        chi = ((r - mean) ** 2).sum(axis=0) / sigma ** 2
        assert np.all((lo <= chi) & (chi <= hi)), chi / (n - 1)
    # the coupling is far outside the bound: the test sees it (|C m| ~ 0.5 uT, bound 4 nT)
    assert np.min(np.abs(np.array(C).reshape(3, 3) @ m)) > 50 * z * sigma / math.sqrt(n)


def test_magnetometer_without_noise_is_its_expectation_rounded():
    """Noise 0, q = 1 nT: |reading - (M B + b)| <= q/2 (+ 1e-12 |B|: the field's rounding)."""
    q = 1e-9
    got, ideal, _ = magnetometer_run(None, 50, **{'sensors.magnetometer.noise': 0.0,
                                                  'sensors.magnetometer.quantization': q})
    err = np.abs(got - ideal)
    scale = float(np.max(np.linalg.norm(ideal, axis=1)))
    assert float(np.max(err)) <= q / 2.0 + 1e-12 * scale
    assert np.all(np.abs(got / q - np.round(got / q)) < 1e-6)   # multiples of q


def test_the_magnetometer_stream_leaves_the_gyro_noise_unchanged():
    """sensors.seed: enabling the magnetometer does not change the gyro's readings."""
    gyro = {'sensors.seed': 9, 'sensors.gyro.rate': 1.0, 'sensors.gyro.arw': 1e-4}
    readings = []
    for extra in ({}, {'sensors.magnetometer.rate': 1.0, 'sensors.magnetometer.noise': 1e-7}):
        sim = Simulator(cfg.build_config(stiff(**gyro, **extra)))
        out = []
        for _ in range(20):
            out.append(sim.read_sensors()['gyro'])
            sim.advance_period()
        readings.append(out)
    assert readings[0] == readings[1]
