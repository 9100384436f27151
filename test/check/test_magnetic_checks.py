# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The checker on sessions with magnetorquers and a magnetometer, and its negative cases.

Sessions are recorded in-process: the node gets its commands through its subscription
callbacks (the path a received message takes), in lockstep. One session without wheels (the
magnetorquer command drives each period; command latency and timeout inside periods,
commands beyond max_dipole, rejected commands), one with wheels and rods (the rods' command
of a period taken before its wheel command). Then copies with one thing changed, each failing
the row that reads it.
"""

import math

from attitude_sim.check import checker
from attitude_sim.node.sim_node import AttitudeSimNode
from magnetic_params import cubesat, WHEELS
import numpy as np
import pytest
import rclpy
from rclpy.parameter import Parameter
from std_msgs.msg import Float64MultiArray
import tamper

pytestmark = pytest.mark.ros

COUPLING = [2e-6, -1e-6, 5e-7, 0.0, 3e-6, -2e-6, 1e-6, 0.0, 4e-6]
METER = {
    'sensors.seed': 11, 'sensors.magnetometer.rate': 1.0, 'sensors.magnetometer.noise': 5e-8,
    'sensors.magnetometer.bias': [2e-7, -1e-7, 3e-7],
    'sensors.magnetometer.scale_factor': [1e-3, -2e-3, 5e-4],
    'sensors.magnetometer.misalignment': [1e-3, -2e-3, 3e-3],
    'sensors.magnetometer.quantization': 1e-8,
    'sensors.magnetometer.torquer_coupling': COUPLING,
}
SLOW = {'initial.body_rate': [0.002, -0.003, 0.004]}
"""rad/s: a slow tumble, so that the balances' quadrature bounds at the 1 s period are tight."""
PERIODS = 240
COMMANDED = 200
"""The rods are commanded for the first COMMANDED periods, the rest advance by ~/step (their
last command times out inside a period)."""


def _m(t):
    """Rod commands: smooth, rod x driven beyond its 0.2 A m^2 half the time."""
    return [0.3 * math.sin(0.05 * t), 0.15 * math.cos(0.07 * t), -0.1 + 0.05 * math.sin(0.1 * t)]


def record(path, params, wheels=False):
    """Record a lockstep session; with ``wheels`` each period is driven by a wheel command."""
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    try:
        params = dict(params, **{'record.path': str(path), 'lockstep': True})
        node = AttitudeSimNode(context=ctx, parameter_overrides=[
            Parameter(k, value=v) for k, v in params.items()])
        for i in range(PERIODS):
            t = node.sim.t
            if i < COMMANDED:
                if i in (40, 41):   # rejected: wrong length, then NaN (recorded, counted)
                    node._on_mtq_cmd(Float64MultiArray(data=[0.1, 0.1] if i == 40
                                                       else [0.1, math.nan, 0.0]))
                node._on_mtq_cmd(Float64MultiArray(data=_m(t)))
            if wheels:
                node._on_wheel_cmd(Float64MultiArray(data=[1e-6 * math.sin(0.02 * t), -5e-7,
                                                           2e-7]))
            elif i >= COMMANDED:
                node.pending_steps += 1
            node.update()
        assert node.rejected_commands == 2 and abs(node.sim.t - PERIODS) < 1e-9
        assert node.finish() is None
        node.destroy_node()
    finally:
        rclpy.shutdown(context=ctx)
    return path


@pytest.fixture(scope='module')
def rods_bag(tmp_path_factory):
    """No wheels: the rods drive each period; latency 0.2 s, timeout 3.05 s (inside periods)."""
    out = tmp_path_factory.mktemp('rods') / 'bag'
    return record(out, cubesat(**METER, **SLOW, command_latency=0.2, command_timeout=3.05))


@pytest.fixture(scope='module')
def both_bag(tmp_path_factory):
    """Wheels and rods: the rods' command of a period, then the wheel command driving it."""
    out = tmp_path_factory.mktemp('both') / 'bag'
    return record(out, cubesat(**METER, **SLOW, **WHEELS), wheels=True)


def _checks(path):
    ctx, checks = checker.check_recording(str(path))
    return ctx, checks


def _failed(path):
    return {c.name for c in _checks(path)[1] if c.failed}


APPLIED = 'applied dipole = last valid magnetorquer_cmd through max_dipole (A m^2)'
MOMENTUM = 'angular momentum balance: H_N(t) - H_N(0) - int M_N dt (N m s)'
ENERGY = 'work-energy: T(t) - T(0) - int (w.M + sum (u - f) Omega) dt (J)'


@pytest.mark.parametrize('bag', ['rods_bag', 'both_bag'])
def test_every_check_passes_with_the_rods_driven(bag, request):
    """
    Balances with the rods' torque, applied dipoles, magnetometer statistics: all pass.

    The balance is not trivially met: the momentum the rods add, |sum R(q) tau P|, exceeds the
    momentum balance's tolerance 1e4 times with wheels (measured 7.6e4) and 30 times without
    (measured 40: there every period holds a latency switch, which the balance bounds to first
    order, P |g_b - g_a|), so leaving their torque out fails it.
    """
    ctx, checks = _checks(request.getfixturevalue(bag))
    failed = [c for c in checks if c.failed]
    assert not failed, checker.format_table(checks)
    names = {c.name: c for c in checks}
    assert names[APPLIED].passed and names[MOMENTUM].passed and names[ENERGY].passed
    for axis in 'xyz':
        assert names[f'magnetometer {axis} residual mean (T)'].passed
        assert names[f'magnetometer {axis} residual variance / (noise^2 + q^2/12)'].passed
    inputs = ctx.inputs
    tau = inputs.body_steps.mean(axis=1)
    q = np.asarray(ctx.s.q_NB)[:-1]
    from attitude_sim.check.laws import rotate
    dH = np.linalg.norm(np.sum(rotate(q, tau) * inputs.dt[:, None], axis=0))
    print(f'{bag}: rods momentum {dH:.3e} N m s, balance tolerance '
          f'{names[MOMENTUM].tolerance:.3e}, residual {names[MOMENTUM].error:.3e}')
    factor = 30.0 if bag == 'rods_bag' else 1e4
    assert dH > factor * names[MOMENTUM].tolerance, (dH, names[MOMENTUM].tolerance)
    # the session exercised the clamp, and (without wheels) the latency and the timeout
    assert np.any(np.abs(inputs.rod_dipoles[:, :, 0]) == 0.2)
    if bag == 'rods_bag':
        assert inputs.mixed_body.any() and not inputs.rod_dipoles[-1].any()


def test_rejected_commands_are_recorded_apart_and_change_nothing(rods_bag):
    """The two bad commands sit on magnetorquer_cmd/rejected; the valid ones drive the run."""
    from attitude_sim.check import reader
    rec = reader.read(str(rods_bag))
    assert len(rec.topic('magnetorquer_cmd/rejected')) == 2
    assert len(rec.topic('magnetorquer_cmd')) == COMMANDED


def _effort(index, delta):
    def transform(topic, i, t, m):
        if topic.endswith('/magnetorquer_state') and i == index:
            m.effort[1] += delta
        return t, m
    return transform


@pytest.mark.parametrize('bag', ['rods_bag', 'both_bag'])
def test_a_tampered_applied_dipole_fails_that_row_only(bag, request, tmp_path):
    """One published dipole off by 1e-9 A m^2 fails the applied-dipole row and nothing else."""
    bad = tamper.rewrite(request.getfixturevalue(bag), tmp_path / 'effort', _effort(120, 1e-9))
    assert _failed(bad) == {APPLIED}


def test_a_tampered_command_fails_the_replay_and_the_balances(rods_bag, tmp_path):
    """A recorded command other than the one that acted (+0.05 A m^2 from t = 100 s)."""
    def transform(topic, i, t, m):
        if topic.endswith('/magnetorquer_cmd') and t >= 100e9:
            m.data[1] += 0.05
        return t, m
    failed = _failed(tamper.rewrite(rods_bag, tmp_path / 'cmd', transform))
    assert {APPLIED, MOMENTUM, ENERGY} <= failed, failed


def test_rods_stated_weaker_than_they_were_fail(rods_bag, tmp_path):
    """
    max_dipole of rod x stated 0.19 (was 0.2): the clamp's replay fails, and the reference.

    The published dipoles exceed the stated limit; the DOP853 re-integration with the stated
    clamp drifts from the recorded rates. (The momentum it leaves out, 0.01 A m^2 x 30 uT on
    half the periods with alternating sign, stays inside this session's momentum tolerance.)
    """
    bad = tamper.rewrite(rods_bag, tmp_path / 'limit',
                         params={'magnetorquers.max_dipole': [0.19, 0.2, 0.15]})
    failed = _failed(bad)
    assert {APPLIED, 'no rod beyond max_dipole (largest |m| - max_dipole, A m^2)',
            'reference DOP853: rate deviation (rad/s)'} <= failed, failed


@pytest.mark.parametrize('param, value, failing', [
    ('sensors.magnetometer.torquer_coupling', [0.0] * 9, {'magnetometer y residual mean (T)',
                                                          'magnetometer z residual mean (T)'}),
    ('sensors.magnetometer.bias', [2e-7, -1e-7, 3.5e-7], {'magnetometer z residual mean (T)'}),
    ('sensors.magnetometer.noise', 1e-7, {
        f'magnetometer {a} residual variance / (noise^2 + q^2/12)' for a in 'xyz'}),
])
def test_a_magnetometer_stated_otherwise_fails(rods_bag, tmp_path, param, value, failing):
    """
    The coupling left out, one bias 50 nT off, or the noise doubled: those rows fail.

    Only magnetometer rows fail (the covariance row too when the noise is misstated). The
    coupling's mean over the run, C mean(m), is 0.19 and 0.29 uT on y and z (rod x's command
    averages out on x), against a bound of 14 nT; its fluctuation fails the variances too.
    """
    bad = tamper.rewrite(rods_bag, tmp_path / 'meter', params={param: value})
    failed = _failed(bad)
    assert failing <= failed and all(n.startswith(('magnetometer', 'sensors/magnetometer'))
                                     for n in failed), failed
