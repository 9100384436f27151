# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""attitude_sim_replay: /clock, topic names, --lockstep with --record, --compare (regressions)."""

import math
import pathlib
import subprocess
import sys
import time

from attitude_sim.check import reader
from attitude_sim.node import replay, sim_node
from attitude_sim.node.sim_node import AttitudeSimNode
from geometry_msgs.msg import QuaternionStamped
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.qos import HistoryPolicy, QoSProfile
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Float64MultiArray

ROOT = pathlib.Path(__file__).resolve().parents[1]
SCENARIOS = ROOT / 'config' / 'scenarios'
PERIOD = 0.1  # s, publish period of principal_axes.yaml (10 Hz)


def _replay(*args, **kwargs):
    return subprocess.Popen([sys.executable, '-m', 'attitude_sim.node.replay',
                             *map(str, args)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kwargs)


@pytest.fixture(scope='module')
def bag_with_clock(tmp_path_factory):
    """principal_axes.yaml, 30 s at 10 Hz, recorded with its own /clock (301 samples)."""
    out = tmp_path_factory.mktemp('replay') / 'principal'
    p = subprocess.run([sys.executable, '-m', 'attitude_sim.node.sim_node', '--ros-args',
                        '--params-file', str(SCENARIOS / 'principal_axes.yaml'), '-p',
                        'stop_after:=30.0', '-p', 'publish_clock:=true', '-p',
                        f'record.path:={out}'], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    return out


# --- topic names (no ROS needed: refused before rclpy starts) --------------------------------

def test_resolve_relative_absolute_and_namespaced_names():
    """Relative names resolve to /name or the one namespaced topic; unknown ones name all."""
    have = ['/attitude', '/body_rate', '/sc1/imu', '/sc1/orbit', '/sc2/orbit']
    assert replay.resolve_topics(['attitude', '/body_rate', 'imu', 'clock'], have) == [
        '/attitude', '/body_rate', '/sc1/imu']
    assert replay.resolve_topics(['/clock', 'sc2/orbit'], have) == ['/sc2/orbit']
    with pytest.raises(replay.TopicError, match='ambiguous.*/sc1/orbit, /sc2/orbit'):
        replay.resolve_topics(['orbit'], have)
    with pytest.raises(replay.TopicError, match="'/imu' is not in the recording; it has: "
                                                '/attitude, /body_rate, /sc1/imu'):
        replay.resolve_topics(['/imu'], have)


def test_unknown_topic_is_an_error_naming_the_recorded_topics(bag_with_clock):
    """Regression: --topics with a topic not in the bag published nothing and exited 0."""
    p = _replay(bag_with_clock, '--rate', '0', '--topics', 'attitude', 'atitude')
    out, err = p.communicate(timeout=60)
    assert p.returncode == 2
    assert "'atitude' is not in the recording" in err
    for topic in ('/attitude', '/body_rate_lvlh', '/clock', '/orbit', '/wheel_set'):
        assert topic in err


@pytest.mark.parametrize('argv,rule', [
    (['--record', 'x'], '--record records'),
    (['--lockstep', '--loop'], 'exclude each other'),
    (['--rate', '-1'], '--rate must be >= 0'),
])
def test_bad_argument_combinations_exit_2(bag_with_clock, argv, rule):
    """Contradictory options are refused with a reason before anything starts."""
    p = _replay(bag_with_clock, *argv)
    _, err = p.communicate(timeout=60)
    assert p.returncode == 2 and rule in err


# --- /clock and pacing -----------------------------------------------------------------------

def _listen(node, sim_time_node=None):
    """Subscribe /attitude and /clock keep-all; track how far /clock leads the data seen."""
    st = {'attitude': [], 'clock': [], 'lead': 0.0, 'lead_ros': 0.0}
    qos = QoSProfile(history=HistoryPolicy.KEEP_ALL, depth=0)

    def on_attitude(m):
        t = m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec
        if sim_time_node is not None and st['attitude']:
            # the ROS time of a use_sim_time node against the latest data it has had
            now = sim_time_node.get_clock().now().nanoseconds * 1e-9
            st['lead_ros'] = max(st['lead_ros'], now - st['attitude'][-1])
        st['attitude'].append(t)

    def on_clock(m):
        c = m.clock.sec + 1e-9 * m.clock.nanosec
        st['clock'].append(c)
        latest = st['attitude'][-1] if st['attitude'] else -math.inf
        st['lead'] = max(st['lead'], c - latest)
    node.create_subscription(QuaternionStamped, '/attitude', on_attitude, qos)
    node.create_subscription(Clock, '/clock', on_clock, qos)
    return st


def _spin_until_exit(proc, ex, timeout=120.0):
    t0 = time.monotonic()
    while proc.poll() is None and time.monotonic() - t0 < timeout:
        ex.spin_once(timeout_sec=0.02)
    for _ in range(50):
        ex.spin_once(timeout_sec=0.02)
    out, err = proc.communicate(timeout=30)
    return time.monotonic() - t0, out, err


@pytest.mark.parametrize('rate', [0.0, 20.0])
def test_clock_always_published_and_never_ahead_of_the_data(ros, bag_with_clock, rate):
    """
    Regressions: --topics attitude (relative) in a bag holding /clock gave no /clock at all.

    And at --rate 0 /clock ran up to 269 s ahead. Now one /clock per recorded time, published
    right after that time's messages: a keep-all subscriber sees it at most one period ahead
    of the newest attitude it has processed (the executor may take the /clock of t before
    the attitude of t, which arrived just before it).
    """
    node = rclpy.create_node('replay_listener')
    fsw = rclpy.create_node('sim_time_listener',
                            parameter_overrides=[Parameter('use_sim_time', value=True)])
    st = _listen(node, fsw)
    ex = SingleThreadedExecutor()
    ex.add_node(node)
    ex.add_node(fsw)
    proc = _replay(bag_with_clock, '--rate', rate, '--topics', 'attitude',
                   '--wait-subscribers', 20)
    wall, _, err = _spin_until_exit(proc, ex)
    assert proc.returncode == 0, err
    rec = reader.read(str(bag_with_clock))
    stamps = [reader.stamp_s(m.header) for _, m in rec.messages['/attitude']]
    assert len(stamps) == 301
    assert st['attitude'] == stamps
    assert st['clock'] == pytest.approx(stamps, abs=1e-9)  # one per recorded time, in order
    assert st['lead'] <= PERIOD + 1e-9, st['lead']
    print(f'rate {rate}: {wall:.2f} s wall, /clock lead over the attitudes processed '
          f'{st["lead"]:.3f} s (keep-all), ROS time of a use_sim_time node {st["lead_ros"]:.3f} s')
    # not asserted: the ROS time of a use_sim_time node (its TimeSource keeps only the newest
    # /clock) runs ahead of the data backlog it has not processed yet; measured 28 s at
    # --rate 0, 0.1 to 0.5 s at --rate 20 depending on the machine's load (README)
    if rate > 0.0:
        # paced: 30 s of recording at 20x takes 1.5 s of wall time (plus start-up, discovery)
        assert wall >= 30.0 / rate
    fsw.destroy_node()
    node.destroy_node()


def test_a_running_subscriber_gets_the_replay_without_wait_subscribers(ros, bag_with_clock):
    """
    A subscriber already running receives every message without --wait-subscribers.

    It once got none: the replay started before discovery matched it, and said nothing. Now
    it waits up to DISCOVERY_GRACE for any subscriber and says how many topics have one.
    """
    node = rclpy.create_node('early_listener')
    got = []
    node.create_subscription(QuaternionStamped, '/attitude', got.append, QoSProfile(depth=1000))
    ex = SingleThreadedExecutor()
    ex.add_node(node)
    proc = _replay(bag_with_clock, '--rate', 0, '--topics', 'attitude')
    _, _, err = _spin_until_exit(proc, ex)
    assert proc.returncode == 0, err
    assert len(got) == 301
    assert 'attitude_sim_replay: 1 of 1 topics have subscribers' in err
    node.destroy_node()


# --- lockstep, record, compare ---------------------------------------------------------------

SIM = {
    'inertia': [120.0, 0.0, 0.0, 0.0, 100.0, 0.0, 0.0, 0.0, 80.0],
    'wheels.names': ['wx', 'wy', 'wz'],
    'wheels.axes': [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
    'wheels.spin_inertia': [0.05, 0.05, 0.05],
    'wheels.max_torque': [0.2, 0.2, 0.2],
    'initial.quaternion': [0.1, -0.05, 0.2, 1.0],
    'initial.body_rate': [0.001, 0.002, -0.001],
    'lockstep': True, 'publish_clock': True, 'stop_after': 2.0,
}


def _fsw(gain):
    """Make a minimal FSW: one wheel command per attitude stamp, u = -gain q_v (N m)."""
    fsw = rclpy.create_node('fsw_under_test')
    pub = fsw.create_publisher(Float64MultiArray, 'wheel_torque_cmd', QoSProfile(depth=10))
    answered = set()

    def on_attitude(m):
        key = (m.header.stamp.sec, m.header.stamp.nanosec)
        if key in answered:
            return
        answered.add(key)
        q = m.quaternion
        pub.publish(Float64MultiArray(data=[-gain * q.x, -gain * q.y, -gain * q.z]))
    fsw.create_subscription(QuaternionStamped, 'attitude', on_attitude, QoSProfile(depth=10))
    return fsw


@pytest.fixture
def lockstep_original(ros, tmp_path, monkeypatch):
    """Record a lockstep run of the simulator driven by the FSW (21 samples, 21 answers)."""
    monkeypatch.setattr(sim_node, 'LOCKSTEP_HEARTBEAT', 0.1)
    out = tmp_path / 'original'
    node = AttitudeSimNode(parameter_overrides=[
        Parameter(k, value=v) for k, v in dict(SIM, **{'record.path': str(out)}).items()])
    fsw = _fsw(0.5)
    ex = SingleThreadedExecutor()
    ex.add_node(node)
    ex.add_node(fsw)
    t0 = time.monotonic()
    while time.monotonic() - t0 < 30.0 and (not node.finished or node.received_commands < 21):
        node.update()
        ex.spin_once(timeout_sec=0.01)
    assert node.finished and node.received_commands == 21
    node.finish()
    ex.remove_node(fsw)
    ex.remove_node(node)
    fsw.destroy_node()
    node.destroy_node()
    return out


def _replay_lockstep(original, record, gain):
    fsw = _fsw(gain)
    ex = SingleThreadedExecutor()
    ex.add_node(fsw)
    proc = _replay(original, '--lockstep', '--record', record, '--wait-subscribers', 20)
    _, out, err = _spin_until_exit(proc, ex)
    assert proc.returncode == 0, err
    fsw.destroy_node()


def test_lockstep_replay_records_the_fsw_commands_and_compare_reports(lockstep_original,
                                                                      tmp_path):
    """Replaying to the same FSW reproduces its commands exactly; another gain is reported."""
    orig = reader.read(str(lockstep_original))
    cmds = [list(m.data) for _, m in orig.messages['/wheel_torque_cmd']]
    assert len(cmds) == 21 and any(abs(u) > 0.01 for c in cmds for u in c)
    _replay_lockstep(lockstep_original, tmp_path / 'same', 0.5)
    same = reader.read(str(tmp_path / 'same'))
    assert same.complete
    # one answer per replayed sample, recorded at the time of the sample it answers
    assert [t for t, _ in same.messages['/wheel_torque_cmd']] == [
        t for t, _ in orig.messages['/wheel_torque_cmd']]
    (d,) = replay.compare(orig, same)
    assert (d.topic, d.count_a, d.count_b, d.matched, d.max_diff) == (
        '/wheel_torque_cmd', 21, 21, 21, 0.0)
    p = _replay('--compare', lockstep_original, tmp_path / 'same')
    out, err = p.communicate(timeout=60)
    assert p.returncode == 0, err
    assert '/wheel_torque_cmd' in out
    _replay_lockstep(lockstep_original, tmp_path / 'other', 0.5 * 1.01)
    other = reader.read(str(tmp_path / 'other'))
    (d,) = replay.compare(orig, other)
    # the largest command difference is 1 % of the largest command (same attitudes replayed)
    largest = max(abs(u) for c in cmds for u in c)
    assert d.matched == 21 and d.max_diff == pytest.approx(0.01 * largest, rel=1e-9)
    assert d.field.startswith('data[')
    p = _replay('--compare', lockstep_original, tmp_path / 'other')
    out, err = p.communicate(timeout=60)
    assert p.returncode == 1 and f'{d.max_diff:.6g}' in out
    p = _replay('--compare', lockstep_original, tmp_path / 'other', '--tolerance', 0.011 * largest)
    p.communicate(timeout=60)
    assert p.returncode == 0


def test_compare_pairs_by_log_time_and_counts_unmatched():
    """compare(): differences per field, unmatched messages, strings, layouts."""
    from sensor_msgs.msg import JointState
    a = reader.Recording(path='a')
    b = reader.Recording(path='b')
    js = [JointState(name=['w1', 'w2'], velocity=[1.0, 2.0]) for _ in range(3)]
    a.messages['/wheel_state'] = [(0, js[0]), (100, js[1])]
    changed = JointState(name=['w1', 'w2'], velocity=[1.0, 2.5])
    b.messages['/wheel_state'] = [(0, js[0]), (100, changed), (200, js[2])]
    a.messages['/names'] = [(0, JointState(name=['a']))]
    b.messages['/names'] = [(0, JointState(name=['b']))]
    a.messages['/only_a'] = [(0, js[0])]
    diffs = {d.topic: d for d in replay.compare(a, b)}
    assert set(diffs) == {'/wheel_state', '/names'}
    d = diffs['/wheel_state']
    assert (d.count_a, d.count_b, d.matched, d.unmatched) == (2, 3, 2, 1)
    assert (d.max_diff, d.field) == (0.5, 'velocity[1]') and d.t == pytest.approx(100e-9)
    assert diffs['/names'].max_diff == math.inf and diffs['/names'].field == 'name[0]'
    b.messages['/names'] = [(0, JointState(name=['a', 'b']))]
    (d,) = replay.compare(a, b, ['/names'])
    assert d.max_diff == math.inf and d.field.startswith('layout')
    assert '/wheel_state' in replay.format_comparison(list(diffs.values()))
