# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The checker's law checks on commanded sessions, and their negative (tampered) cases.

Sessions are recorded in-process: the node gets its commands through its subscription
callbacks (the path a received message takes), one per lockstep period.
"""

import math
import subprocess
import sys

from attitude_sim.check import checker
from attitude_sim.node.sim_node import AttitudeSimNode
from geometry_msgs.msg import Vector3Stamped
import pytest
import rclpy
from rclpy.parameter import Parameter
from std_msgs.msg import Float64MultiArray
from std_srvs.srv import Trigger
import tamper

pytestmark = pytest.mark.ros

S = math.sqrt(2.0 / 3.0)
C = math.sqrt(1.0 / 3.0)
PYRAMID = {
    'inertia': [100.0, 2.0, -1.0, 2.0, 120.0, 1.5, -1.0, 1.5, 80.0],
    'wheels.names': ['w1', 'w2', 'w3', 'w4'],
    'wheels.axes': [S, 0.0, C, 0.0, S, C, -S, 0.0, C, 0.0, -S, C],
    'wheels.spin_inertia': [0.05, 0.05, 0.05, 0.05],
    'wheels.initial_momentum': [0.3, -0.2, 0.1, 0.0],
    'wheels.max_torque': [0.1, 0.1, 0.1, 0.1],
    # wheel 4 reaches its momentum limit within the run (0.1 N m for > 1 s)
    'wheels.max_momentum': [5.0, 5.0, 5.0, 0.1],
    'initial.body_rate': [0.01, -0.005, 0.008],
    'integrator.dt': 0.05,      # two RK4 steps per publish period: the k > 1 paths
    'publish_rate': 10.0,
    'rate_factor': 0.0,
    'lockstep': True,
}


def _u(t):
    """Wheel commands: smooth, one above the torque limit, wheel 4 driven into its limit."""
    return [0.05 * math.sin(0.3 * t), 0.15 * math.cos(0.2 * t), -0.03, 0.1]


def record(path, overrides, periods, body=None, reset_at=None):
    """Record a lockstep session driven through the node's command callbacks."""
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    try:
        params = dict(PYRAMID, **overrides)
        params['record.path'] = str(path)
        node = AttitudeSimNode(context=ctx, parameter_overrides=[
            Parameter(k, value=v) for k, v in params.items()])
        for _ in range(periods):
            t = node.sim.t
            if body is not None and body(t) is not None:
                m = Vector3Stamped()
                m.vector.x, m.vector.y, m.vector.z = body(t)
                node._on_body_cmd(m)
            node._on_wheel_cmd(Float64MultiArray(data=_u(t)))
            node.update()
            if reset_at is not None and abs(node.sim.t - reset_at) < 1e-9:
                node._on_reset(Trigger.Request(), Trigger.Response())
        assert node.finish() is None
        node.destroy_node()
    finally:
        rclpy.shutdown(context=ctx)
    return path


def _body(t):
    # a body torque command at t = 5 s, held until command_timeout expires (inside a period)
    return (0.002, -0.001, 0.0015) if abs(t - 5.0) < 1e-9 else None


@pytest.fixture(scope='module')
def gg_bag(tmp_path_factory):
    """Gravity gradient on, wheels commanded, a body torque command with a timeout."""
    out = tmp_path_factory.mktemp('laws') / 'gg'
    return record(out, {'gravity_gradient': True, 'command_timeout': 3.025}, 300, _body)


@pytest.fixture(scope='module')
def internal_bag(tmp_path_factory):
    """Gravity gradient off, only wheel torques (internal): H_N constant."""
    out = tmp_path_factory.mktemp('laws') / 'internal'
    return record(out, {'gravity_gradient': False}, 300)


def _checks(path):
    ctx, checks = checker.check_recording(path)
    return ctx, {_key(c.name): c for c in checks}


def _key(name):
    # 'angular momentum balance: H_N(t) ... (N m s)' -> 'angular momentum balance'
    key = name.split(' (')[0]
    return key if key.startswith('reference') else key.split(':')[0]


def test_laws_pass_on_a_commanded_session_with_gravity_gradient(gg_bag):
    """Momentum balance, work-energy, applied torque, DOP853 reference: all pass."""
    ctx, checks = _checks(gg_bag)
    failed = [c for c in checks.values() if c.failed]
    assert not failed, checker.format_table(list(checks.values()))
    mom = checks['angular momentum balance']
    energy = checks['work-energy']
    # the balance is not trivially met: the external impulse is far above the residual
    assert mom.tolerance > 0.0 and mom.error < mom.tolerance
    assert 'quadrature err' in mom.expected and 'quadrature err' in energy.expected
    assert 'reference DOP853: rate deviation' in checks
    # the session exercised what the checks are about
    inputs = ctx.inputs
    assert inputs.momentum_limited[:, 3].any()        # wheel 4 hit its limit
    assert (abs(inputs.u_held[:, 1]) > 0.1).any()     # wheel 2 commanded above max_torque
    assert not inputs.uniform.all()                   # timeout / limit inside a period
    assert abs(inputs.tau_B[:, 0]).max() == pytest.approx(0.002)


def test_internal_torques_keep_h_constant(internal_bag):
    """Gravity gradient off: only wheel torques act, the balance is H_N constant (to round-off)."""
    ctx, checks = _checks(internal_bag)
    mom = checks['angular momentum balance']
    assert mom.passed and 'only internal torques' in mom.expected
    # nothing to integrate: the tolerance is the round-off floor alone, about 1e-11 N m s
    assert mom.tolerance < 1e-10
    assert checker.verdict(checks.values()), checker.format_table(list(checks.values()))


def test_unknown_scenario_is_universal_and_laws_in_one_line(gg_bag, tmp_path):
    """A scenario name without book checks: one line says so, exit 0, no FAIL."""
    out = tamper.rewrite(gg_bag, tmp_path / 'named', params={'scenario': 'my_mission_case'})
    p = subprocess.run([sys.executable, '-m', 'attitude_sim.check.checker', str(out)],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stdout + p.stderr
    lines = [ln for ln in p.stdout.splitlines() if 'has no book checks' in ln]
    assert lines == ["scenario 'my_mission_case' has no book checks: universal and law "
                     'checks only']
    assert 'FAIL' not in p.stdout and 'angular momentum balance' in p.stdout


def _failed(path):
    _, checks = _checks(path)
    return {name for name, c in checks.items() if c.failed}


@pytest.mark.parametrize('bag', ['gg_bag', 'internal_bag'])
def test_body_rates_scaled_over_ten_seconds_fail(bag, request, tmp_path):
    """Body rates scaled by 1e-3 for t in [10, 20) s: momentum and energy balance FAIL."""
    def tf(topic, i, t, m):
        if topic.endswith('/body_rate') and 10e9 <= t < 20e9:
            m.vector.x *= 1e-3
            m.vector.y *= 1e-3
            m.vector.z *= 1e-3
        return t, m
    failed = _failed(tamper.rewrite(request.getfixturevalue(bag), tmp_path / 'rates', tf))
    assert {'angular momentum balance', 'work-energy',
            'reference DOP853: rate deviation'} <= failed, failed


@pytest.mark.parametrize('bag', ['gg_bag', 'internal_bag'])
def test_one_wheel_momentum_offset_fails(bag, request, tmp_path):
    """Wheel 1's momentum offset by 1e-4 N m s from t = 12 s on: the balances FAIL."""
    def tf(topic, i, t, m):
        if topic.endswith('/wheel_momentum') and t >= 12e9:
            m.data[0] += 1e-4
        return t, m
    failed = _failed(tamper.rewrite(request.getfixturevalue(bag), tmp_path / 'h', tf))
    assert {'angular momentum balance', 'work-energy',
            'wheel momentum dh = sum u dt over the steps'} <= failed, failed


def test_applied_torque_not_the_commanded_one_fails(gg_bag, tmp_path):
    """A recorded command that differs from what was applied (1e-6 N m) fails the check."""
    def tf(topic, i, t, m):
        if topic.endswith('/wheel_torque_cmd') and i == 40:
            m.data[2] += 1e-6
        return t, m
    failed = _failed(tamper.rewrite(gg_bag, tmp_path / 'cmd', tf))
    assert 'applied u = last valid command through the limits' in failed, failed


def test_a_reset_session_is_checked_up_to_the_reset(tmp_path):
    """~/reset puts the state back: the laws are checked before it, and a note says so."""
    bag = record(tmp_path / 'reset', {'gravity_gradient': True}, 200, reset_at=12.0)
    ctx, checks = _checks(bag)
    assert any('session reset (~/reset) at t = 12 s' in n for n in ctx.notes), ctx.notes
    assert checker.verdict(checks.values()), checker.format_table(list(checks.values()))
    assert len(ctx.law_series.t) == 121


MODELS = {
    'gravity_gradient': True, 'command_timeout': 3.025,
    # one integrator step (dt 0.05 s, two per period): a command switches inside a period
    'command_latency': 0.05,
    # Coulomb on wheel 1 only: its speed stays above 5 rad/s (never crosses zero, where RK4's
    # own error at the tanh turn is above the reference tolerance,
    # docs/checker.md#reference-re-integration)
    'wheels.coulomb_friction': [5e-4, 0.0, 0.0, 0.0],
    'wheels.viscous_friction': [2e-6, 2e-6, 2e-6, 2e-6],
    'wheels.torque_noise': [2e-5, 2e-5, 2e-5, 2e-5],
    # wheel 3 (u = -0.03 N m from 2 rad/s) reaches -10 rad/s at t ~ 20 s
    'wheels.max_speed': [0.0, 0.0, 10.0, 0.0],
    'sensors.seed': 5,
}


@pytest.fixture(scope='module')
def models_bag(tmp_path_factory):
    """Record the gg session with friction, torque noise, a speed limit, command latency."""
    out = tmp_path_factory.mktemp('laws') / 'models'
    return record(out, MODELS, 300, _body)


def test_laws_hold_with_friction_noise_speed_limit_and_latency(models_bag):
    """Every law, friction and reference check passes; the session exercised each model."""
    ctx, checks = _checks(models_bag)
    failed = [c for c in checks.values() if c.failed]
    assert not failed, checker.format_table(list(checks.values()))
    inputs = ctx.inputs
    assert inputs.latency_steps == 1 and inputs.mixed_body.any()   # body switch mid-period
    assert inputs.momentum_limited[:, 2].any()                      # wheel 3 at max_speed
    assert inputs.published_mean.all()
    assert 'sum (u - f) Omega' in checks['work-energy'].expected
    assert 'applied u - command' in checks                         # the chi-square row
    # friction is internal: the momentum balance needs nothing for it and holds to 1e-9
    assert checks['angular momentum balance'].error < 1e-9


def _with_params(src, dst, **params):
    return tamper.rewrite(src, dst, params={k.replace('__', '.'): v for k, v in params.items()})


def test_friction_stated_wrong_fails_work_energy(models_bag, tmp_path):
    """Coulomb friction of wheel 1 stated 1.2x: its dissipation (~0.09 J) is missed."""
    bad = _with_params(models_bag, tmp_path / 'f',
                       wheels__coulomb_friction=[6e-4, 0.0, 0.0, 0.0])
    failed = _failed(bad)
    assert {'work-energy', 'wheel momentum dh = sum u dt over the steps'} <= failed, failed


def test_latency_stated_wrong_fails_applied_torque(models_bag, tmp_path):
    """command_latency stated 0.1 s instead of 0.05 s: the replayed commands are late."""
    failed = _failed(_with_params(models_bag, tmp_path / 'lat', command_latency=0.1))
    assert 'applied u = last valid command through the limits' in failed, failed


def test_torque_noise_stated_wrong_fails_the_chi_square(models_bag, tmp_path):
    """wheels.torque_noise stated 1.5x: sum z^2 / N falls below its chi-square band."""
    failed = _failed(_with_params(models_bag, tmp_path / 'noise',
                                  wheels__torque_noise=[3e-5, 3e-5, 3e-5, 3e-5]))
    assert 'applied u - command' in failed, failed
