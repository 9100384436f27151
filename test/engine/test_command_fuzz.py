# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
No finite (or non-finite) command crashes the simulation or corrupts its state.

Thousands of random commands (wrong lengths, NaN, +-Inf, +-1e308, subnormals, -0.0, values about
the plausibility limit) go straight to the engine of every model kind, one publish period
after each; a smaller run sends them to an in-process node through its real topics.
"""

import math
import pathlib
import random
import time

from attitude_sim import config as cfg
from attitude_sim.check import reader
from attitude_sim.engine import CommandRejected, MAX_ROTATION_PER_STEP, Simulator
from attitude_sim.node.sim_node import AttitudeSimNode
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import Vector3Stamped
import numpy as np
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile
from std_msgs.msg import Float64MultiArray

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCENARIOS = ROOT / 'config' / 'scenarios'
RK4_STABILITY = 2.8
"""rad per step: RK4 on a rotation is stable below about 2.83 (|1 + z + ... + z^4/24| <= 1)."""


def scenario_values(name, **changes):
    """Parameter values of a scenario file (flattened), with ``changes`` ('a.b' keys)."""
    values = cfg.defaults()
    values.update(cfg.read_params_file(SCENARIOS / name))
    values.update(changes)
    return values


UNLIMITED = {'wheels.max_torque': [], 'wheels.max_momentum': []}
MODELS = {
    'gyrostat_limited': scenario_values('leo_gyrostat.yaml'),
    'gyrostat_unlimited': scenario_values('leo_gyrostat.yaml', **UNLIMITED),
    'gyrostat_dop853': scenario_values('leo_gyrostat.yaml', **UNLIMITED,
                                       **{'integrator.method': 'dop853'}),
    'rigid_body': scenario_values('principal_axes.yaml'),
    'fuel_slug': scenario_values('fuel_slug_6_8e.yaml'),
    'dual_spinner': scenario_values('dual_spinner_damper.yaml'),
}


def random_value(rng, limit):
    """One command element: special floats, huge, tiny, or about the plausibility limit."""
    kind = rng.randrange(10)
    if kind == 0:
        return rng.choice([math.nan, math.inf, -math.inf, -0.0, 0.0])
    if kind == 1:
        return rng.choice([1e308, -1e308, 1.7976931348623157e308, -1e200, 1e200])
    if kind == 2:
        return rng.choice([5e-324, -5e-324, 2.2e-308, -1e-310])
    if kind in (3, 4):
        return rng.uniform(-1.2, 1.2) * limit          # about the limit, both sides
    if kind == 5:
        return rng.uniform(-0.3, 0.3) * limit
    return rng.uniform(-1.0, 1.0) * 10.0 ** rng.uniform(-6, 1)   # ordinary commands


def random_command(rng, n, limit):
    """Return a command, mostly of the right length n; sometimes empty, short or long."""
    length = n if rng.random() < 0.8 else rng.choice([0, 1, 2, 4, 5, 9])
    return [random_value(rng, limit) for _ in range(length)]


@pytest.mark.slow
@pytest.mark.parametrize('model', sorted(MODELS))
def test_engine_survives_random_commands(model):
    """Every period advances, the state stays finite and resolvable, the limits hold."""
    count = 2000
    sim = Simulator(cfg.build_config(MODELS[model]))
    rng = random.Random(f'fuzz-{model}')
    lim = sim.command_torque_limit
    j_min = np.linalg.eigvalsh(np.reshape(MODELS[model]['inertia'], (3, 3)))[0]
    k = sim.config.steps_per_publish
    wheels = sim.config.wheels
    accepted = rejected = 0
    for i in range(count):
        try:
            if sim.n_wheels and rng.random() < 0.5:
                sim.set_wheel_command(random_command(rng, sim.n_wheels, lim))
            else:
                sim.set_body_torque_command(random_command(rng, 3, lim))
            accepted += 1
        except CommandRejected:
            rejected += 1
        steps = sim.steps
        undone = sim.advance_period()
        # time moves one period, whether or not the period had to be run again
        assert sim.steps == steps + k
        if undone:
            assert sim.rejected_periods >= 1 and sim.last_rejection
        y = sim.y
        assert all(math.isfinite(x) for x in y), (i, y)
        assert abs(math.sqrt(sum(x * x for x in y[:4])) - 1.0) < 1e-12
        # commands never take |omega| or |H|/J_min past omega_max (0.5 rad per step); free
        # motion afterwards keeps |H| and the body's energy, so it stays far inside RK4's
        # stable region (the inertia ratio here is at most 3.5, the bound 2.8 rad per step)
        h = sim.model.angular_momentum_B(y)
        rate = max(math.hypot(*y[4:7]), math.hypot(*h) / j_min)
        assert rate * sim.config.dt < RK4_STABILITY / 2, (i, y[4:7], h)
        if sim.kind == 'gyrostat':
            for j, w in enumerate(wheels):
                if w.max_torque > 0.0:
                    assert abs(sim.u_applied[j]) <= w.max_torque
                if w.max_momentum > 0.0:
                    assert abs(y[7 + j]) <= w.max_momentum * (1.0 + 1e-12)
    assert accepted > count / 10 and rejected > count / 10
    assert sim.rejected_periods > 0      # the undo path ran
    # a clean stop: the outputs and the invariant are computed from the final state
    s = sim.sample()
    assert all(math.isfinite(x) for x in s.q_NB + s.omega_BN_B + s.H_N + s.h)
    sim.invariant_drift()


def test_undone_period_equals_the_period_without_the_command():
    """A period that goes past omega_max is undone and rerun without it: bit for bit."""
    values = MODELS['rigid_body']
    sim, twin = Simulator(cfg.build_config(values)), Simulator(cfg.build_config(values))
    tau = (0.99 * sim.command_torque_limit, 0.0, 0.0)
    sim.set_body_torque_command(tau)
    twin.set_body_torque_command(tau)
    n = 0
    while not sim.advance_period():
        twin.advance_period()
        n += 1
        assert n < 100
    assert n >= 1 and sim.rejected_periods == 1
    # the twin drops the command before the same period
    twin.set_body_torque_command((0.0, 0.0, 0.0))
    twin.advance_period()
    assert sim.y == twin.y and sim.steps == twin.steps
    # the command is no longer held: the next period is torque-free
    assert sim.advance_period() == () and sim.tau_cmd == (0.0, 0.0, 0.0)


@pytest.mark.parametrize('model', sorted(MODELS))
def test_plausibility_limit_is_the_documented_rule(model):
    """|tau| limit = J_min 0.5 rad / dt^2 with J_min the smallest principal moment."""
    values = MODELS[model]
    sim = Simulator(cfg.build_config(values))
    j_min = np.linalg.eigvalsh(np.reshape(values['inertia'], (3, 3)))[0]
    dt = values['integrator.dt']
    assert sim.command_torque_limit == pytest.approx(j_min * MAX_ROTATION_PER_STEP / dt ** 2,
                                                     rel=1e-12)
    with pytest.raises(CommandRejected, match='plausibility limit'):
        sim.set_body_torque_command((1e308, 0.0, 0.0))
    with pytest.raises(CommandRejected, match='plausibility limit'):
        sim.set_body_torque_command((0.0, -1.01 * sim.command_torque_limit, 0.0))
    sim.set_body_torque_command((0.0, 0.0, 0.99 * sim.command_torque_limit))


@pytest.mark.ros
def test_node_survives_random_commands_on_its_topics(tmp_path):
    """Random commands through the real topics: node alive, rejections counted and recorded."""
    out = tmp_path / 'fuzz'
    values = MODELS['gyrostat_unlimited']
    rclpy.init()
    try:
        node = AttitudeSimNode(parameter_overrides=[
            Parameter('inertia', value=values['inertia']),
            Parameter('wheels.names', value=values['wheels.names']),
            Parameter('wheels.axes', value=values['wheels.axes']),
            Parameter('wheels.spin_inertia', value=values['wheels.spin_inertia']),
            Parameter('rate_factor', value=0.0), Parameter('lockstep', value=True),
            Parameter('record.path', value=str(out))])
        lim = node.sim.command_torque_limit
        client = rclpy.create_node('fuzz_client')
        wheel = client.create_publisher(Float64MultiArray, 'wheel_torque_cmd', 10)
        body = client.create_publisher(Vector3Stamped, 'body_torque_cmd', 10)
        levels = []
        client.create_subscription(DiagnosticArray, '/diagnostics',
                                   lambda m: levels.extend(s.level for s in m.status),
                                   QoSProfile(depth=100))
        ex = SingleThreadedExecutor()
        ex.add_node(node)
        ex.add_node(client)
        t0 = time.monotonic()
        while (wheel.get_subscription_count() == 0 or body.get_subscription_count() == 0) \
                and time.monotonic() - t0 < 10:
            ex.spin_once(timeout_sec=0.05)
        rng = random.Random('fuzz-node')
        sent = 0
        # a held body torque just below the limit: some period must be undone (ERROR)
        cmds = [('body', [0.99 * lim, 0.0, 0.0]), ('body', [1e308, 0.0, 0.0])]
        cmds += [(rng.choice(['wheel', 'body']), None) for _ in range(300)]
        for kind, data in cmds:
            n = node.received_commands
            if kind == 'wheel':
                wheel.publish(Float64MultiArray(data=data or random_command(rng, 3, lim)))
            else:
                m = Vector3Stamped()
                v = data or random_command(rng, 3, lim)
                if len(v) == 3:   # a Vector3 has three fields: fuzz the values only
                    m.vector.x, m.vector.y, m.vector.z = v
                body.publish(m)
            sent += 1
            while node.received_commands == n and time.monotonic() - t0 < 60:
                ex.spin_once(timeout_sec=0.01)
            node.update()
            # one valid wheel command more to step the lockstep node a period
            n = node.received_commands
            wheel.publish(Float64MultiArray(data=[0.0, 0.0, 0.0]))
            while node.received_commands == n and time.monotonic() - t0 < 60:
                ex.spin_once(timeout_sec=0.01)
            node.update()
        node.publish_diagnostics()
        for _ in range(20):
            ex.spin_once(timeout_sec=0.02)
        assert node.sim.rejected_periods >= 1
        assert all(math.isfinite(x) for x in node.sim.y)
        rejected, received, t_end = (node.rejected_commands, node.received_commands,
                                     node.sim.t)
        assert node.finish() is None
        node.destroy_node()
        client.destroy_node()
    finally:
        rclpy.shutdown()
    assert received == 2 * sent and rejected > 10
    assert DiagnosticStatus.ERROR in levels
    rec = reader.read(str(out))
    assert rec.complete
    n_rej = len(rec.messages['/wheel_torque_cmd/rejected']) + \
        len(rec.messages['/body_torque_cmd/rejected'])
    assert n_rej == rejected
    assert any(m.vector.x == 1e308 for _, m in rec.messages['/body_torque_cmd/rejected'])
    assert rec.messages['/attitude'][-1][0] == round(t_end * 1e9)
