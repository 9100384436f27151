# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""attitude_sim_replay: /clock, topic names, --lockstep with --record, --compare (regressions)."""

import json
import math
import pathlib
import signal
import subprocess
import sys
import threading
import time

from attitude_sim.check import reader
from attitude_sim.node import pacing, replay
from attitude_sim.node.sim_node import AttitudeSimNode
from attitude_sim.testing import load_params, stop_process
import fsw_shapes
from geometry_msgs.msg import QuaternionStamped
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.qos import HistoryPolicy, QoSProfile
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Float64MultiArray

# every test here runs attitude_sim_replay, which loads rclpy
pytestmark = pytest.mark.ros

ROOT = pathlib.Path(__file__).resolve().parents[2]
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
    (['--fsw', 'timer'], '--fsw needs --lockstep'),
    (['--timeout', '5'], '--timeout needs --lockstep'),
    (['--lockstep', '--fsw-period', '0.2'], 'it needs --fsw timer'),
    (['--lockstep', '--fsw', 'timer', '--fsw-period', '0.15'],
     '--fsw-period 0.15 is not a multiple of the recorded publish period 0.1 s'),
])
def test_bad_argument_combinations_exit_2(bag_with_clock, argv, rule):
    """Contradictory options are refused with a reason before anything starts."""
    p = _replay(bag_with_clock, *argv)
    _, err = p.communicate(timeout=60)
    assert p.returncode == 2 and rule in err


def test_use_lockstep_profile_sets_the_variable_unless_the_user_has():
    """The packaged profile: 0.2 ms writer heartbeat, readers answering at once."""
    import xml.etree.ElementTree as ET
    from attitude_sim.node import fastdds
    env = {}
    path = fastdds.use_lockstep_profile(env)
    assert env == {'FASTRTPS_DEFAULT_PROFILES_FILE': path} and path == fastdds.PROFILE
    ns = {'p': 'http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles'}
    root = ET.parse(path).getroot()
    assert root.find('p:publisher/p:times/p:heartbeatPeriod/p:nanosec', ns).text == '200000'
    assert root.find('p:subscriber/p:times/p:heartbeatResponseDelay/p:nanosec', ns).text == '0'
    for name in fastdds.ENV_VARS:
        env = {name: 'mine.xml'}
        assert fastdds.use_lockstep_profile(env) is None and env == {name: 'mine.xml'}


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
    wall = time.monotonic() - t0
    # the replay ends once every message is acknowledged, i.e. in the readers' caches, not yet
    # taken: take what is left (one callback per spin_once) until 1 s passes with nothing
    quiet, deadline = 0, time.monotonic() + 60.0
    while quiet < 10 and time.monotonic() < deadline:
        before = time.monotonic()
        ex.spin_once(timeout_sec=0.1)
        quiet = quiet + 1 if time.monotonic() - before >= 0.1 else 0
    out, err = proc.communicate(timeout=30)
    return wall, out, err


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
    # --rate 0, 0.1 to 0.5 s at --rate 20 depending on the machine's load
    # (docs/recording.md#replaying-a-recording)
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
    monkeypatch.setattr(pacing, 'LOCKSTEP_HEARTBEAT', 0.1)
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


# --- FSW shapes: --fsw callback|timer ---------------------------------------------------------
#
# test/fsw_shapes.py: the five shapes a team writes, each flying one law on the measured
# sensors. The golden session is recorded today by the node in lockstep (a process) driven by
# the callback shape (a process): the replay then drives each shape from its samples, twice.

SHAPES = ROOT / 'test' / 'fsw_shapes.py'
SENSORS = ROOT / 'test' / 'fixtures' / 'lockstep_sensors.yaml'   # 30 s at 10 Hz, sensors at 10 Hz
SAMPLES = 301
SAME_LAW = ('timer', 'multithreaded', 'sensor_only')  # the callback shape's law, on a timer


def _node_declares(name):
    from attitude_sim import config as cfg
    return any(p.name == name for p in cfg.PARAMETERS)


needs_lockstep_fsw = pytest.mark.skipif(
    not _node_declares('lockstep_fsw'),
    reason='the node does not declare lockstep_fsw yet (its timer mode, below)')


def _shape(shape, summary, *ros_args, profile=True):
    """Start an FSW shape as a process (stopped with _stop); stderr to a file beside it."""
    argv = [sys.executable, str(SHAPES), shape, '--summary', str(summary)]
    argv += ['--lockstep-profile'] if profile else []
    argv += ['--ros-args', '--params-file', str(SENSORS), *map(str, ros_args)]
    log = open(f'{summary}.log', 'w')
    proc = subprocess.Popen(argv, stdout=log, stderr=subprocess.STDOUT)
    proc.log = log
    return proc


def _stop(proc, summary):
    """SIGINT the shape, return its JSON summary."""
    stop_process(proc)
    proc.log.close()
    assert proc.returncode == 0, pathlib.Path(f'{summary}.log').read_text()
    return json.loads(pathlib.Path(summary).read_text())


def _commands(bag):
    rec = reader.read(str(bag))
    assert rec.complete, rec.error
    return {t: tuple(m.data) for t, m in rec.messages['/wheel_torque_cmd']}


@pytest.fixture(scope='module')
def sensors_golden(tmp_path_factory):
    """Record the node in lockstep driven by the callback shape, both processes: 301 samples."""
    d = tmp_path_factory.mktemp('golden')
    fsw = _shape('callback', d / 'fsw.json', profile=False)
    t0 = time.monotonic()
    p = subprocess.run([sys.executable, '-m', 'attitude_sim.node.sim_node', '--ros-args',
                        '--params-file', str(SENSORS), '-p', f'record.path:={d / "bag"}'],
                       capture_output=True, text=True, timeout=120)
    wall = time.monotonic() - t0
    summary = _stop(fsw, d / 'fsw.json')
    assert p.returncode == 0, p.stderr
    assert summary['commands'] >= SAMPLES - 1
    print(f'golden: {wall:.2f} s of wall time for the node')
    return d / 'bag'


DRIVE_TIMEOUT = 240  # s of wall time for one replay of 300 samples


def _drive(bag, shape, out, fsw, *replay_args, fsw_args=(), in_process=None):
    """Replay ``bag`` --lockstep to a shape (a process, or a node in process); return all."""
    summary = out.parent / f'{out.name}.json'
    proc = _shape(shape, summary, *fsw_args) if in_process is None else None
    t0 = time.monotonic()
    # --timeout guards against a hang, not a speed: on a loaded 2-core machine the slowest
    # shape (MultiThreadedExecutor) took 60 s of wall time for 28 of the 30 simulated seconds
    p = _replay(bag, '--lockstep', '--fsw', fsw, '--record', out, '--timeout', DRIVE_TIMEOUT,
                '--wait-subscribers', 20, *replay_args)
    _, err = p.communicate(timeout=DRIVE_TIMEOUT + 60)
    wall = time.monotonic() - t0
    if in_process is not None:
        result = in_process.summary()
    else:
        result = _stop(proc, summary)
    assert p.returncode == 0, err
    last = err.strip().splitlines()[-1]
    print(f'{shape} ({fsw}): {last} [{wall:.2f} s with start-up]')
    return result, last


def _compare_cli(a, b):
    p = _replay('--compare', a, b, '--topics', 'wheel_torque_cmd')
    out, err = p.communicate(timeout=60)
    return p.returncode, out + err


@pytest.mark.parametrize('shape', ['callback', 'timer', 'rate_groups', 'sensor_only'])
def test_replay_drives_each_fsw_shape_reproducibly(sensors_golden, tmp_path, shape):
    """
    Twice the same commands, bit for bit, and no tick of a timer FSW reads an older sample.

    The callback shape is replayed as today (--fsw callback); the timer shapes with --fsw
    timer: /clock follows the sample's messages once its readers have acknowledged them, one
    answer per tick t = k P (k >= 1). A timer shape with the callback shape's law commands
    exactly what the callback shape commanded in the node's closed loop, sample by sample.
    """
    fsw = 'callback' if shape == 'callback' else 'timer'
    runs = [_drive(sensors_golden, shape, tmp_path / f'run{i}', fsw) for i in (1, 2)]
    ticks = SAMPLES if fsw == 'callback' else SAMPLES - 1
    for summary, last in runs:
        assert summary['ticks'] == summary['commands'] == ticks, summary
        assert summary['stale_ticks'] == 0 and summary['older_inputs'] == [], summary
        assert f'({ticks} of {ticks} samples answered)' in last
        if shape == 'rate_groups':
            assert summary['slow_ticks'] == 30 and summary['slow_stale_ticks'] == 0, summary
    code, out = _compare_cli(tmp_path / 'run1', tmp_path / 'run2')
    assert code == 0, out
    golden, replayed = _commands(sensors_golden), _commands(tmp_path / 'run1')
    assert len(replayed) == ticks and (fsw == 'callback') == (0 in replayed)
    if shape == 'callback' or shape in SAME_LAW:
        common = set(golden) & set(replayed)
        assert len(common) == SAMPLES - 1 - (fsw == 'timer')   # the node records 0 .. 29.9 s
        assert all(golden[t] == replayed[t] for t in common)


def test_replay_drives_a_multithreaded_fsw(ros, sensors_golden, tmp_path):
    """
    The timer node on a MultiThreadedExecutor, in this process (its own thread) and alone.

    The two runs, and the callback shape's golden commands, agree at every tick at which
    neither run read an older sample. That such ticks are rare but possible is the executor's:
    it takes /clock and a sample acknowledged before it in one wake-up, runs the callbacks in
    its threads in no set order, and a sensor callback refused by the node's mutually
    exclusive group is run again after the timer the new /clock made ready.
    """
    node = fsw_shapes.MultithreadedFsw(
        parameter_overrides=fsw_shapes.overrides(load_params(SENSORS)))
    executor, thread = fsw_shapes.spin_in_thread(node)
    try:
        first, _ = _drive(sensors_golden, 'multithreaded', tmp_path / 'run1', 'timer',
                          in_process=node)
    finally:
        executor.shutdown()
        thread.join(10)
        node.destroy_node()
    second, _ = _drive(sensors_golden, 'multithreaded', tmp_path / 'run2', 'timer')
    stale = set()
    for summary in (first, second):
        assert summary['ticks'] == summary['commands'] == SAMPLES - 1, summary
        stale |= {round(t * 1e9) for t, _ in summary['older_inputs']}
    golden, a, b = (_commands(p) for p in (sensors_golden, tmp_path / 'run1',
                                           tmp_path / 'run2'))
    assert set(a) == set(b)
    differ = {t for t in a if a[t] != b[t]}
    assert differ <= stale, (first['older_inputs'], second['older_inputs'])
    fresh = set(a) & set(golden) - stale
    assert len(fresh) >= SAMPLES - 2 - len(stale)
    assert all(a[t] == golden[t] == b[t] for t in fresh)
    print(f'multithreaded: stale ticks {first["stale_ticks"]} in process, '
          f'{second["stale_ticks"]} as a process; ticks with an older input: '
          f'{first["older_inputs"]}, {second["older_inputs"]}; {len(differ)} commands differ')


def test_a_timer_slower_than_the_samples_reads_fresh_data_keeping_only_the_newest(
        sensors_golden, tmp_path):
    """
    --fsw-period 0.5 at 10 Hz: one answer per 5 samples; the others follow at once.

    The shape's subscriptions keep the newest sample only (depth 1): at its tick the executor
    has that sample to take, not a queue of the four before it (it takes one message per
    subscription per wake-up, and runs ready timers first: with depth 10 a tick read an older
    sample in about half of them, measured).
    """
    summary, last = _drive(sensors_golden, 'timer', tmp_path / 'slow', 'timer',
                           '--fsw-period', 0.5,
                           fsw_args=('-p', 'control_period:=0.5', '-p', 'depth:=1'))
    assert summary['ticks'] == summary['commands'] == 60, summary
    assert summary['older_inputs'] == [], summary
    assert '(60 of 60 samples answered)' in last
    golden, replayed = _commands(sensors_golden), _commands(tmp_path / 'slow')
    assert sorted(replayed) == [k * 500_000_000 for k in range(1, 61)]
    assert all(replayed[t] == golden[t] for t in replayed if t in golden)


class _Mute:
    """An FSW that reads the gyro and never answers (in this process, spun by the test)."""

    def __init__(self):
        from sensor_msgs.msg import Imu
        self.node = rclpy.create_node('mute_fsw')
        self.node.create_publisher(Float64MultiArray, 'wheel_torque_cmd', QoSProfile(depth=10))
        self.node.create_subscription(Imu, 'sensors/imu', lambda m: None, QoSProfile(depth=10))


@pytest.mark.parametrize('end', ['timeout', 'SIGINT', 'SIGTERM'])
def test_a_replay_whose_fsw_never_answers_ends_with_a_finished_bag(
        ros, sensors_golden, tmp_path, end):
    """--timeout ends it with exit 1 and one line naming what it awaited; a signal, exit 0."""
    mute = _Mute()
    ex = SingleThreadedExecutor()
    ex.add_node(mute.node)
    args = ('--timeout', 6) if end == 'timeout' else ()  # discovery takes seconds when loaded
    proc = _replay(sensors_golden, '--lockstep', '--fsw', 'timer', '--record', tmp_path / 'rec',
                   *args)
    lines = []
    th = threading.Thread(target=lambda: lines.extend(proc.stderr), daemon=True)
    th.start()
    waiting = 'waiting for wheel_torque_cmd answering t = 0.1 s'
    t0 = time.monotonic()
    while proc.poll() is None and time.monotonic() - t0 < 60.0:
        ex.spin_once(timeout_sec=0.05)
        if end != 'timeout' and any(waiting in line for line in lines):
            proc.send_signal(getattr(signal, end))
            break
    proc.wait(30)
    th.join(10)
    err = ''.join(lines)
    if end == 'timeout':
        assert proc.returncode == 1, err
        assert err.strip().splitlines()[-1] == (
            'attitude_sim_replay: timed out after 6 s waiting for wheel_torque_cmd answering '
            't = 0.1 s (0 of 300 samples answered)')
    else:
        assert proc.returncode == 0, err
        assert 'attitude_sim_replay: interrupted at t = 0.1 s (0 of 300 samples answered)' in err
    assert 'attitude_sim_replay: replayed 0.1 of 30.0 s, 0 commands' in err  # progress
    rec = reader.read(str(tmp_path / 'rec'))
    assert rec.complete and rec.error == ''
    assert rec.messages['/wheel_torque_cmd'] == []
    ex.remove_node(mute.node)
    mute.node.destroy_node()


# --- the node's own timer mode (lockstep_fsw) and the replay's agree --------------------------
#
# The node's side of the rule (docs/lockstep.md#the-contract): sample 0 recorded, not published;
# /clock at the ticks only, after the acknowledgements of everything published since the last
# tick; a heartbeat republishes the tick's /clock only.

@needs_lockstep_fsw
@pytest.mark.parametrize('shape', ['timer', 'rate_groups', 'sensor_only'])
def test_the_node_and_the_replay_drive_a_timer_fsw_alike(sensors_golden, tmp_path, shape):
    """
    A golden session of the node with lockstep_fsw timer, replayed: the same commands.

    The node's recording holds the commands answering t = 0.1 .. 29.9 s (it ends at 30 s);
    the replay's those and the answer to 30 s. Neither run reads an older sample.
    """
    summary = tmp_path / 'golden.json'
    fsw = _shape(shape, summary)
    p = subprocess.run([sys.executable, '-m', 'attitude_sim.node.sim_node', '--ros-args',
                        '--params-file', str(SENSORS), '-p', 'lockstep_fsw:=timer',
                        '-p', f'record.path:={tmp_path / "golden"}'],
                       capture_output=True, text=True, timeout=120)
    first = _stop(fsw, summary)
    assert p.returncode == 0, p.stderr
    assert first['older_inputs'] == [] and first['ticks'] >= SAMPLES - 2, first
    golden = _commands(tmp_path / 'golden')
    assert min(golden) == 100_000_000 and len(golden) >= SAMPLES - 2
    second, _ = _drive(tmp_path / 'golden', shape, tmp_path / 'replayed', 'timer')
    assert second['older_inputs'] == [], second
    replayed = _commands(tmp_path / 'replayed')
    assert set(golden) <= set(replayed)
    assert all(golden[t] == replayed[t] for t in golden)
    # (not compared with the callback-driven golden: its answer to t = 0, which a timer FSW
    # does not give, acts from t = 0.2 s, so the two trajectories part there)
