# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The magnetorquers and the magnetometer on the node: topics, rejected commands, lockstep.

- a spacecraft without wheels advances one period per ``magnetorquer_cmd``: a B-dot FSW
  (test/mag_fsw.py) in process, and node and FSW as two processes, twice, with identical
  recordings;
- with wheels and rods the rods' command of a sample lands in the period its wheel command
  drives; one sent after the wheel command acts a period later; commands waiting at once are
  taken body torque, rods, wheels;
- bad commands are rejected, counted and recorded, never fatal; the message contents.
"""

import json
import math
import pathlib
import signal
import subprocess
import sys
import time

from attitude_sim import config as cfg
from attitude_sim.check import checker, reader
from attitude_sim.node import rclpy_private
from attitude_sim.node.command_wait import CommandWait
from attitude_sim.node.sim_node import AttitudeSimNode
from attitude_sim.testing import Simulation
from mag_fsw import BdotFsw
from magnetic_params import cubesat, MAX_DIPOLE, WHEELS
import numpy as np
import pytest
import rclpy
from rclpy.parameter import Parameter
from std_msgs.msg import Float64MultiArray
import yaml

pytestmark = pytest.mark.ros

HERE = pathlib.Path(__file__).resolve().parents[1]
FSW = HERE / 'mag_fsw.py'
METER = {'sensors.seed': 4, 'sensors.magnetometer.rate': 1.0,
         'sensors.magnetometer.noise': 2e-9}
TUMBLE = {'initial.body_rate': [0.02, -0.03, 0.04]}


def scenario(tmp_path, name, params):
    """Write ``params`` as a ROS params file (``/**``) and return its path."""
    path = tmp_path / f'{name}.yaml'
    path.write_text(yaml.safe_dump({'/**': {'ros__parameters': cfg.unflatten(params)}}))
    return path


def clamp(m):
    return tuple(float(x) for x in np.clip(m, -np.array(MAX_DIPOLE), np.array(MAX_DIPOLE)))


def kinetic_energy(config, omega):
    J = np.array(config.inertia).reshape(3, 3)
    return 0.5 * np.einsum('ni,ij,nj->n', omega, J, omega)


def test_a_bdot_fsw_drives_one_period_per_magnetorquer_command(tmp_path):
    """
    No wheels: 120 commands, one per sample t = 0 .. 119 s, reach t = 120 s; each acts there.

    The rods' dipole at t + 1 is the command answering t, clamped (magnetorquer_state); the
    detumbling takes energy out (B-dot: dT/dt = -gain |B x w|^2 <= 0 up to the field's own
    turning; measured: 20 % in 120 s); the checker passes the session.
    """
    path = scenario(tmp_path, 'bdot', cubesat(**METER, **TUMBLE))
    with Simulation(path) as sim:
        fsw = sim.add_node(lambda context: BdotFsw(context=context))
        sim.run_until(120.0, timeout=120.0)
        cmds = sim.history('magnetorquer_cmd')
        state = sim.history('magnetorquer_state')
        rates = sim.history('body_rate')
        assert sim.t == pytest.approx(120.0) and len(cmds) == 120
        assert np.array_equal(cmds['t'], np.arange(120.0))
        assert sim.node.received_commands == 120 and sim.node.rejected_commands == 0
        assert fsw.commands >= 120
        for i in range(120):
            assert tuple(state['m_applied'][i + 1]) == clamp(cmds['m'][i])
        T = kinetic_energy(sim.config, rates['omega'])
        assert T[-1] < 0.9 * T[0], (T[0], T[-1])
        print(f'B-dot: T from {T[0]:.4e} J to {T[-1]:.4e} J in 120 s')
        result = sim.check()
    assert result.passed, str(result)


def _node_and_fsw(tmp_path, name, path, stop):
    """Run the node and the B-dot FSW as two processes; return (bag, FSW summary)."""
    bag = tmp_path / name
    summary = tmp_path / f'{name}.json'
    ros = ['--ros-args', '--params-file', str(path)]
    fsw = subprocess.Popen([sys.executable, str(FSW), '--summary', str(summary)] + ros,
                           stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        node = subprocess.run([sys.executable, '-m', 'attitude_sim.node.sim_node'] + ros
                              + ['-p', f'stop_after:={stop}', '-p', f'record.path:={bag}',
                                 '-p', 'lockstep:=true'],
                              capture_output=True, text=True, timeout=240)
    finally:
        fsw.send_signal(signal.SIGINT)
        _, fsw_err = fsw.communicate(timeout=30)
    assert node.returncode == 0, node.stderr
    assert summary.exists(), fsw_err
    return bag, json.loads(summary.read_text())


@pytest.fixture(scope='module')
def process_runs(tmp_path_factory):
    """Node and B-dot FSW as two processes, 30 s at 1 Hz, twice; the two bag paths."""
    tmp = tmp_path_factory.mktemp('bdot_processes')
    path = scenario(tmp, 'bdot', cubesat(**METER, **TUMBLE))
    out = []
    for run in ('a', 'b'):
        bag, summary = _node_and_fsw(tmp, run, path, 30.0)
        assert summary['commands'] >= 30
        out.append(bag)
    return out


def test_an_fsw_process_drives_the_lockstep_and_two_runs_are_identical(process_runs):
    """
    Node and B-dot FSW as processes: 30 commands each run, and the same recordings.

    Every topic but /diagnostics bit for bit (the magnetometer's noise is seeded; the
    commands depend on the readings only), and the checker passes.
    """
    from attitude_sim.node import replay
    bags = []
    for bag in process_runs:
        rec = reader.read(str(bag))
        assert len(rec.topic('magnetorquer_cmd')) == 30
        assert len(rec.topic('magnetorquer_state')) == 31
        bags.append(rec)
    topics = sorted(t for t in bags[0].messages if not t.endswith('/diagnostics'))
    assert '/magnetorquer_cmd' in topics and '/sensors/magnetometer' in topics
    assert topics == sorted(t for t in bags[1].messages if not t.endswith('/diagnostics'))
    diffs = replay.compare(bags[0], bags[1], topics)
    text = replay.format_comparison(diffs)
    for d in diffs:
        assert d.count_a == d.count_b == d.matched and d.max_diff == 0.0, text
    _, checks = checker.check_recording(str(process_runs[0]))
    assert checker.verdict(checks), checker.format_table(checks)


def test_a_lockstep_replay_drives_the_fsw_by_its_magnetorquer_commands(process_runs, tmp_path):
    """
    attitude_sim_replay --lockstep on the recording without wheels: one sample per rods' command.

    The FSW process answers each replayed sample with the commands it gave the node, bit for
    bit (the recorded commands themselves are not replayed); the answer to the last sample
    (t = 30 s, which the node's run did not wait for) is recorded too.
    """
    from attitude_sim.node import replay
    golden = process_runs[0]
    summary = tmp_path / 'fsw.json'
    path = scenario(tmp_path, 'bdot', cubesat(**METER, **TUMBLE))
    fsw = subprocess.Popen([sys.executable, str(FSW), '--summary', str(summary), '--ros-args',
                            '--params-file', str(path)],
                           stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        p = subprocess.run([sys.executable, '-m', 'attitude_sim.node.replay', str(golden),
                            '--lockstep', '--record', str(tmp_path / 'new'),
                            '--wait-subscribers', '20', '--timeout', '120'],
                           capture_output=True, text=True, timeout=180)
    finally:
        fsw.send_signal(signal.SIGINT)
        fsw.communicate(timeout=30)
    assert p.returncode == 0, p.stdout + p.stderr
    orig, new = reader.read(str(golden)), reader.read(str(tmp_path / 'new'))
    assert '/magnetorquer_cmd' not in replay.replayed_topics(orig, lockstep=True)
    (d,) = replay.compare(orig, new, ['/magnetorquer_cmd'])
    assert (d.count_a, d.count_b, d.matched, d.max_diff) == (30, 31, 30, 0.0), d


def test_with_wheels_the_rods_command_goes_before_the_wheel_command(tmp_path):
    """
    Wheels and rods: the wheel command drives; the rods' command is held.

    m1 sent before the wheel command answering t = 0 acts over [0, 1] (and goes on); the
    sample at t = 1 answered wheel command first, then m2: the period [1, 2] runs on m1, m2
    acts only from t = 2.
    """
    path = scenario(tmp_path, 'both', cubesat(**METER, **WHEELS))
    m1, m2 = (0.1, -0.05, 0.3), (-0.02, 0.04, 0.01)
    with Simulation(path) as sim:
        assert sim.command_magnetorquers(m1) == 0.0        # held: no period advanced
        assert sim.command_wheels([0.0, 0.0, 0.0]) == 1.0
        assert sim.command_wheels([0.0, 0.0, 0.0]) == 2.0    # answers t = 1 ...
        assert sim.command_magnetorquers(m2) == 2.0          # ... and m2 after it
        assert sim.command_wheels([0.0, 0.0, 0.0]) == 3.0
        state = sim.history('magnetorquer_state')
        want = [(0.0, 0.0, 0.0), clamp(m1), clamp(m1), clamp(m2)]
        assert [tuple(x) for x in state['m_applied']] == want
        cmds = sim.history('magnetorquer_cmd')
        assert list(cmds['t']) == [0.0, 2.0]
        assert sim.latest('magnetorquer_state')['t'] == 3.0


def test_an_fsw_with_wheels_gets_its_rods_command_into_the_period(tmp_path):
    """The B-dot FSW with wheel_count 3: rods, then wheels, each sample; each acts at once."""
    path = scenario(tmp_path, 'both', cubesat(**METER, **WHEELS, **TUMBLE))
    with Simulation(path) as sim:
        sim.add_node(lambda context: BdotFsw(context=context, parameter_overrides=[
            Parameter('wheel_count', value=3)]))
        sim.run_until(30.0, timeout=60.0)
        cmds = sim.history('magnetorquer_cmd')
        state = sim.history('magnetorquer_state')
        assert len(cmds) == 30 and len(sim.history('wheel_torque_cmd')) == 30
        assert np.array_equal(cmds['t'], np.arange(30.0))
        for i in range(30):
            assert tuple(state['m_applied'][i + 1]) == clamp(cmds['m'][i])
        assert np.any(np.abs(cmds['m']) > 0.0)
        result = sim.check()
    assert result.passed, str(result)


def _ready(wait_set, subs, want):
    """Poll until the subscriptions ``want`` have a message waiting (nothing taken)."""
    deadline = time.monotonic() + 10.0
    while time.monotonic() < deadline:
        ready = rclpy_private.wait_for_subscriptions(wait_set, subs, 0.05)
        if all(s in ready for s in want):
            return
    raise AssertionError('the commands did not arrive within 10 s')


def test_commands_waiting_at_once_are_taken_rods_before_wheels(tmp_path):
    """
    Take the rods' command first when it waits beside a wheel command sent before it.

    Both waiting at once, the command wait takes body torque, rods, wheels in that order, so
    both act in the period the wheel command drives.
    """
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    try:
        params = cubesat(**WHEELS, lockstep=True)
        node = AttitudeSimNode(context=ctx, parameter_overrides=[
            Parameter(k, value=cfg.parameter_value(k, v)) for k, v in params.items()])
        sender = rclpy.create_node('sender', context=ctx)
        from attitude_sim.node.messages import COMMAND_QOS
        wheel = sender.create_publisher(Float64MultiArray, 'wheel_torque_cmd', COMMAND_QOS)
        rods = sender.create_publisher(Float64MultiArray, 'magnetorquer_cmd', COMMAND_QOS)
        deadline = time.monotonic() + 10.0
        while (wheel.get_subscription_count() == 0 or rods.get_subscription_count() == 0) \
                and time.monotonic() < deadline:
            time.sleep(0.01)
        wheel.publish(Float64MultiArray(data=[0.0, 0.0, 0.0]))
        rods.publish(Float64MultiArray(data=[0.05, 0.1, -0.1]))
        subs = tuple(s for s, _ in node._command_subs)
        names = [s.topic_name for s in subs]
        assert names == ['/body_torque_cmd', '/magnetorquer_cmd', '/wheel_torque_cmd']
        _ready(rclpy_private.subscription_wait_set(ctx, len(subs)), subs, subs[1:])
        assert CommandWait(ctx, node._command_subs).wait(1.0) == 2
        assert node.sim.t == 1.0 and node.sim.m_applied == (0.05, 0.1, -0.1)
        sender.destroy_node()
        node.destroy_node()
    finally:
        rclpy.shutdown(context=ctx)


def test_bad_commands_are_rejected_counted_and_recorded(tmp_path):
    """Wrong length, NaN, Inf: rejected, counted on /diagnostics, on /rejected; no period."""
    path = scenario(tmp_path, 'rods', cubesat(**METER))
    with Simulation(path) as sim:
        for bad in ([0.1, 0.1], [0.1, math.nan, 0.0], [math.inf, 0.0, 0.0]):
            sim.command_magnetorquers(bad)
        assert sim.t == 0.0 and sim.node.rejected_commands == 3
        assert sim.node.received_commands == 3
        pub = next(p for p in sim.node.publishers if p.topic_name == '/diagnostics')
        sent = []
        pub.publish = sent.append
        try:
            sim.node.publish_diagnostics()
        finally:
            del pub.publish
        from diagnostic_msgs.msg import DiagnosticArray
        from rclpy.serialization import deserialize_message
        status = deserialize_message(sent[0], DiagnosticArray).status[0]  # recorded: bytes
        values = {kv.key: kv.value for kv in status.values}
        assert values['rejected_commands'] == '3' and '3 commands rejected' in status.message
        sim.command_magnetorquers([0.1, 0.0, 0.0])           # a valid one goes on
        assert sim.t == 1.0
        sim.finish()
        rec = reader.read(sim.record_path)
    assert len(rec.topic('magnetorquer_cmd/rejected')) == 3
    assert len(rec.topic('magnetorquer_cmd')) == 1


def test_message_contents(tmp_path):
    """magnetorquer_state and sensors/magnetometer: frames, names, covariance, recorded."""
    params = cubesat(**METER, **{'sensors.magnetometer.quantization': 1e-9})
    path = scenario(tmp_path, 'rods', params)
    with Simulation(path) as sim:
        sim.command_magnetorquers([0.5, 0.0, -0.1])
        sim.command_magnetorquers([0.0, 0.0, 0.0])
        readings = sim.history('sensors/magnetometer')
        assert len(readings) == 3 and list(readings['t']) == [0.0, 1.0, 2.0]
        sim.finish()
        rec = reader.read(sim.record_path)
    assert rec.types['/magnetorquer_state'] == 'sensor_msgs/msg/JointState'
    assert rec.types['/sensors/magnetometer'] == 'sensor_msgs/msg/MagneticField'
    states = [m for _, m in rec.topic('magnetorquer_state')]
    assert states[1].name == ['rod_x', 'rod_y', 'rod_yz'] and states[1].header.frame_id == 'body'
    assert list(states[1].effort) == [0.2, 0.0, -0.1] and not states[1].position
    fields = [m for _, m in rec.topic('sensors/magnetometer')]
    v = 2e-9 ** 2 + 1e-9 ** 2 / 12.0
    assert fields[0].header.frame_id == 'body'
    assert list(fields[0].magnetic_field_covariance) == [v, 0.0, 0.0, 0.0, v, 0.0, 0.0, 0.0, v]
    assert [(m.magnetic_field.x, m.magnetic_field.y, m.magnetic_field.z) for m in fields] == [
        tuple(b) for b in readings['B']]


def test_no_rods_no_rod_topics(tmp_path):
    """Without magnetorquers.names the node neither subscribes nor publishes rod topics."""
    p = cubesat(**METER)
    for k in ('magnetorquers.names', 'magnetorquers.axes', 'magnetorquers.max_dipole'):
        del p[k]
    with Simulation(scenario(tmp_path, 'plain', p)) as sim:
        topics = {s.topic_name for s in sim.node.subscriptions} | {
            q.topic_name for q in sim.node.publishers}
        assert '/magnetorquer_cmd' not in topics and '/magnetorquer_state' not in topics
        assert '/sensors/magnetometer' in topics
        with pytest.raises(Exception, match='no magnetorquers'):
            sim.command_magnetorquers([0.1])
