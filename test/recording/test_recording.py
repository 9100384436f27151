# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""Recording, independent readers, crash safety, the checker's negative cases and replay."""

import json
import os
import pathlib
import re
import shutil
import signal
import struct
import subprocess
import sys
import time

from attitude_sim.check import reader
from attitude_sim.node.messages import rclpy_decoder
from attitude_sim.node.sim_node import AttitudeSimNode, COMMAND_QOS, LATCHED_QOS, STATE_QOS
from attitude_sim.recording import bag as bagmod
from attitude_sim.recording.writer_process import AsyncRecorder
from mcap.reader import make_reader
from mcap.records import Chunk, Message, MessageIndex
from mcap.stream_reader import StreamReader
from mcap_ros2.decoder import DecoderFactory
import pytest
import rclpy
from rclpy.duration import Duration
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.qos import HistoryPolicy, LivelinessPolicy, QoSProfile
from rosbags.highlevel import AnyReader
from std_msgs.msg import Float64MultiArray
import tamper
from writer import writer_pid
import yaml

pytestmark = pytest.mark.ros

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCENARIOS = ROOT / 'config' / 'scenarios'
INFINITE = {'sec': 9223372036, 'nsec': 854775807}  # rosbag2's infinite duration


def run_node(params_file, out, *params, timeout=300):
    """Run attitude_sim_node to completion with recording into ``out``."""
    cmd = [sys.executable, '-m', 'attitude_sim.node.sim_node', '--ros-args', '--params-file',
           str(params_file), '-p', f'record.path:={out}']
    for p in params:
        cmd += ['-p', p]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    assert p.returncode == 0, p.stderr
    return p


def run_check(path, *extra):
    """Run attitude_sim_check; return (exit code, stdout)."""
    p = subprocess.run([sys.executable, '-m', 'attitude_sim.check.checker', str(path),
                        *extra], capture_output=True, text=True, timeout=300)
    return p.returncode, p.stdout + p.stderr


@pytest.fixture(scope='module')
def principal_bag(tmp_path_factory):
    """Record principal_axes.yaml for 60 s at 10 Hz (a finished bag)."""
    out = tmp_path_factory.mktemp('bags') / 'principal'
    run_node(SCENARIOS / 'principal_axes.yaml', out, 'stop_after:=60.0', 'publish_clock:=true')
    return out


def test_bag_layout_and_metadata_yaml(principal_bag):
    """One .mcap plus metadata.yaml (rosbag2 v9) whose counts match the file."""
    files = sorted(os.listdir(principal_bag))
    assert files == ['metadata.yaml', 'principal_0.mcap']
    info = yaml.safe_load((principal_bag / 'metadata.yaml').read_text())
    info = info['rosbag2_bagfile_information']
    assert info['version'] == 9 and info['storage_identifier'] == 'mcap'
    assert info['ros_distro'] == 'jazzy'
    assert info['duration']['nanoseconds'] == 60_000_000_000
    counts = {t['topic_metadata']['name']: t['message_count']
              for t in info['topics_with_message_count']}
    # t = 0 .. 60 s at 10 Hz: 601 samples on every state topic and /clock
    for topic in ('/attitude', '/attitude_inertial', '/attitude_rpy', '/body_rate',
                  '/wheel_momentum', '/wheel_state', '/angular_momentum', '/imu', '/clock'):
        assert counts[topic] == 601, topic
    assert info['message_count'] == sum(counts.values())


def test_mcap_profile_schemas_and_metadata(principal_bag):
    """Profile ros2, ros2msg schemas with full definitions, cdr, parameters as metadata."""
    with open(principal_bag / 'principal_0.mcap', 'rb') as f:
        r = make_reader(f)
        assert r.get_header().profile == 'ros2'
        summary = r.get_summary()
        assert summary.chunk_indexes, 'not chunked'
        for sch in summary.schemas.values():
            assert sch.encoding == 'ros2msg'
        for ch in summary.channels.values():
            assert ch.message_encoding == 'cdr'
            assert 'offered_qos_profiles' in ch.metadata
        qs = [s for s in summary.schemas.values()
              if s.name == 'geometry_msgs/msg/QuaternionStamped'][0]
        text = qs.data.decode()
        assert 'MSG: std_msgs/Header' in text and 'MSG: builtin_interfaces/Time' in text
        meta = {m.name: m.metadata for m in r.iter_metadata()}
    params = json.loads(meta['attitude_sim']['parameters'])
    assert params['inertia'] == [1500.0, 0.0, -1000.0, 0.0, 2700.0, 0.0, -1000.0, 0.0, 3000.0]
    assert meta['attitude_sim']['scenario'] == 'principal_axes'
    import attitude_sim
    assert meta['attitude_sim']['package_version'] == attitude_sim.__version__


def test_two_independent_readers_agree_message_for_message(principal_bag):
    """mcap_ros2's decoder and rosbags (through metadata.yaml) read the same values."""
    ours = reader.read(str(principal_bag))
    with open(principal_bag / 'principal_0.mcap', 'rb') as f:
        dec = {}
        for _, ch, m, d in make_reader(f, decoder_factories=[DecoderFactory()]) \
                .iter_decoded_messages():
            dec.setdefault(ch.topic, []).append((m.log_time, d))
    with AnyReader([principal_bag]) as rd:
        rb = {}
        for con, ts, raw in rd.messages():
            rb.setdefault(con.topic, []).append((ts, rd.deserialize(raw, con.msgtype)))
    # channels without messages (commands never sent) are in the summary but yield nothing
    assert set(dec) == set(rb) == {k for k, v in ours.messages.items() if v}
    for topic in ('/attitude_inertial', '/body_rate'):
        assert len(dec[topic]) == len(rb[topic]) == len(ours.messages[topic])
        for (t1, a), (t2, b), (t3, c) in zip(dec[topic], rb[topic], ours.messages[topic]):
            assert t1 == t2 == t3
            if topic == '/body_rate':
                assert (a.vector.x, a.vector.y, a.vector.z) == (b.vector.x, b.vector.y,
                                                                b.vector.z) == \
                    (c.vector.x, c.vector.y, c.vector.z)
            else:
                assert a.quaternion.w == b.quaternion.w == c.quaternion.w


def test_checker_passes_and_writes_report_and_json(principal_bag, tmp_path):
    """The checker prints the table, exits 0, writes Markdown with PNGs and JSON."""
    code, out = run_check(principal_bag, '--report', str(tmp_path / 'rep'), '--json',
                          str(tmp_path / 'r.json'), '--reference')
    assert code == 0, out
    assert 'principal moment J1' in out and 'PASS' in out and 'FAIL' not in out
    assert 'reference DOP853' in out
    md = (tmp_path / 'rep' / 'report.md').read_text()
    assert '(6.35)' in md
    assert (tmp_path / 'rep' / 'states.png').stat().st_size > 1000
    res = json.loads((tmp_path / 'r.json').read_text())
    assert res['passed'] and res['scenario'] == 'principal_axes'


# A child interpreter in which no ROS Python package can be imported: rclpy, the rosidl and rcl
# layers and every message/service package are refused by a finder put first on sys.meta_path.
_NO_ROS = """
import importlib.abc, runpy, sys
ROS = ('rclpy', 'rpyutils', 'rosidl', 'rcl_', 'rmw', 'ament_index', 'builtin_interfaces')


def ros(name):
    top = name.split('.')[0]
    return top.startswith(ROS) or top.endswith(('_msgs', '_srvs', '_interfaces'))


class NoRos(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if ros(name):
            raise ImportError(f'{name}: no ROS on this machine (test shim)')
        return None


sys.meta_path.insert(0, NoRos())
try:
    import rclpy  # noqa: F401
except ImportError:
    pass
else:
    sys.exit('the shim did not block rclpy')
sys.argv = ['attitude_sim_check'] + sys.argv[1:]
try:
    runpy.run_module('attitude_sim.check.checker', run_name='__main__')
finally:
    loaded = sorted(m for m in sys.modules if ros(m))
    print('ROS modules loaded:', loaded)
"""


def test_checker_runs_without_ros(principal_bag, tmp_path):
    """attitude_sim_check (reader, checks, report) works where rclpy and messages are absent."""
    p = subprocess.run([sys.executable, '-c', _NO_ROS, str(principal_bag), '--report',
                        str(tmp_path / 'rep'), '--reference'],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stdout + p.stderr
    assert 'principal moment J1' in p.stdout and 'FAIL' not in p.stdout
    assert 'ROS modules loaded: []' in p.stdout
    assert (tmp_path / 'rep' / 'report.md').is_file()


def test_published_equals_recorded_in_process(tmp_path):
    """A clean stop records every published message: count published == count recorded."""
    rclpy.init()
    try:
        out = tmp_path / 'inproc'
        node = AttitudeSimNode(parameter_overrides=[
            Parameter('inertia', value=[120.0, 0.0, 0.0, 0.0, 100.0, 0.0, 0.0, 0.0, 80.0]),
            Parameter('rate_factor', value=0.0), Parameter('stop_after', value=50.0),
            Parameter('record.path', value=str(out))])
        ex = SingleThreadedExecutor()
        ex.add_node(node)
        node.run(ex)
        published = node.published
        node.finish()
        node.destroy_node()
    finally:
        rclpy.shutdown()
    rec = reader.read(str(out))
    assert rec.complete
    assert published == 501
    for topic in ('/attitude', '/imu', '/wheel_state', '/angular_momentum', '/body_rate_lvlh'):
        assert len(rec.messages[topic]) == published
    # the latched descriptions are written once, at t = 0, with their transient-local QoS
    assert [t for t, _ in rec.messages['/orbit']] == [0]
    assert [t for t, _ in rec.messages['/wheel_set']] == [0]
    assert rec.messages['/orbit'][0][1].status[0].name == 'orbit'
    meta = yaml.safe_load((out / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    qos = {t['topic_metadata']['name']: t['topic_metadata']['offered_qos_profiles']
           for t in meta['topics_with_message_count']}
    assert 'transient_local' in str(qos['/orbit']) and 'volatile' in str(qos['/attitude'])
    # each recorded entry is the node's QoS object of that topic (the MCAP channel says the same)
    assert qos['/attitude'] == [bagmod.offered_qos(STATE_QOS)]
    assert qos['/orbit'] == [bagmod.offered_qos(LATCHED_QOS)]
    assert qos['/wheel_torque_cmd'] == [bagmod.offered_qos(COMMAND_QOS)]
    with open(reader.mcap_path(str(out)), 'rb') as f:
        channels = make_reader(f).get_summary().channels.values()
        by_topic = {c.topic: yaml.safe_load(c.metadata['offered_qos_profiles']) for c in channels}
    assert all(by_topic[t] == qos[t] for t in qos)


def test_offered_qos_follows_the_profile_objects():
    """rosbag2's offered-QoS dict read off an rclpy QoSProfile, policy by policy."""
    assert bagmod.offered_qos(STATE_QOS) == {
        'history': 'keep_last', 'depth': 10, 'reliability': 'reliable', 'durability': 'volatile',
        'deadline': INFINITE, 'lifespan': INFINITE, 'liveliness': 'automatic',
        'liveliness_lease_duration': INFINITE, 'avoid_ros_namespace_conventions': False}
    assert bagmod.offered_qos(COMMAND_QOS)['reliability'] == 'best_effort'
    latched = bagmod.offered_qos(LATCHED_QOS)
    assert (latched['durability'], latched['depth']) == ('transient_local', 1)
    other = QoSProfile(history=HistoryPolicy.KEEP_ALL, depth=3, deadline=Duration(seconds=1.5),
                       liveliness=LivelinessPolicy.MANUAL_BY_TOPIC)
    d = bagmod.offered_qos(other)
    assert d['history'] == 'keep_all' and d['liveliness'] == 'manual_by_topic'
    assert d['deadline'] == {'sec': 1, 'nsec': 500_000_000} and d['lifespan'] == INFINITE


def test_commands_recorded_as_received_rejected_on_their_own_topic(tmp_path):
    """Valid commands on wheel_torque_cmd, rejected ones on wheel_torque_cmd/rejected."""
    rclpy.init()
    try:
        out = tmp_path / 'cmds'
        node = AttitudeSimNode(parameter_overrides=[
            Parameter('inertia', value=[120.0, 0.0, 0.0, 0.0, 100.0, 0.0, 0.0, 0.0, 80.0]),
            Parameter('wheels.names', value=['a', 'b']),
            Parameter('wheels.axes', value=[1.0, 0.0, 0.0, 0.0, 1.0, 0.0]),
            Parameter('wheels.spin_inertia', value=[0.05, 0.05]),
            Parameter('rate_factor', value=0.0), Parameter('lockstep', value=True),
            Parameter('record.path', value=str(out))])
        client = rclpy.create_node('cmd_client')
        pub = client.create_publisher(Float64MultiArray, 'wheel_torque_cmd', 10)
        ex = SingleThreadedExecutor()
        ex.add_node(node)
        ex.add_node(client)
        t0 = time.monotonic()
        while pub.get_subscription_count() == 0 and time.monotonic() - t0 < 10:
            ex.spin_once(timeout_sec=0.05)
        sent = [[0.01, 0.02], [float('nan'), 0.0], [0.03], [0.04, -0.01]]
        for data in sent:
            n = node.received_commands
            pub.publish(Float64MultiArray(data=data))
            while node.received_commands == n and time.monotonic() - t0 < 20:
                ex.spin_once(timeout_sec=0.05)
            node.update()
        node.finish()
        node.destroy_node()
        client.destroy_node()
    finally:
        rclpy.shutdown()
    rec = reader.read(str(out))
    ok = [list(m.data) for _, m in rec.messages['/wheel_torque_cmd']]
    bad = [list(m.data) for _, m in rec.messages['/wheel_torque_cmd/rejected']]
    assert ok == [[0.01, 0.02], [0.04, -0.01]]
    assert len(bad) == 2 and bad[1] == [0.03]
    assert all(t >= 0 for t, _ in rec.messages['/wheel_torque_cmd'])


def test_sigkill_leaves_a_file_readable_to_the_last_second(ros, tmp_path):
    """SIGKILL: messages up to at most the last wall second before the kill are readable."""
    out = tmp_path / 'killed'
    rate = 20.0
    cmd = [sys.executable, '-m', 'attitude_sim.node.sim_node', '--ros-args', '--params-file',
           str(ROOT / 'config' / 'attitude_sim.yaml'), '-p', f'rate_factor:={rate}',
           '-p', f'record.path:={out}']
    # the kill takes the node and its writing process together (the writer runs in a session
    # of its own, and alone would finish the file when the node's pipe closes): the harshest
    # case
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    writer = writer_pid(proc)
    assert writer is not None
    node = rclpy.create_node('kill_observer')
    seen = []
    from geometry_msgs.msg import QuaternionStamped
    node.create_subscription(QuaternionStamped, 'attitude', seen.append, QoSProfile(depth=100))
    ex = SingleThreadedExecutor()
    ex.add_node(node)
    t0 = time.monotonic()
    while (not seen or reader.stamp_s(seen[-1].header) < 60.0) and time.monotonic() - t0 < 60:
        ex.spin_once(timeout_sec=0.05)
    t_seen = reader.stamp_s(seen[-1].header)
    os.kill(writer, signal.SIGKILL)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait(timeout=10)
    time.sleep(0.5)
    node.destroy_node()
    rec = reader.read(str(out))
    assert not rec.complete
    att = rec.messages['/attitude']
    assert att, rec.error
    last = att[-1][0] * 1e-9
    # at most one wall second (rate x 1 s simulated) is lost, plus the publish period (0.1 s)
    # and the 0.05 s spin of this observer (1 s simulated) as slack
    assert last >= t_seen - rate * 1.0 - 1.1, (last, t_seen)
    code, outtext = run_check(out)
    assert 'unfinished' in outtext
    assert code == 0, outtext


def test_a_dead_writer_is_a_clear_error_not_a_crash(tmp_path):
    """
    The writing process killed mid-run: the node logs it, keeps simulating, and exits 1.

    The bag holds what was written before (the checker reads it as unfinished).
    """
    out = tmp_path / 'writer_killed'
    cmd = [sys.executable, '-m', 'attitude_sim.node.sim_node', '--ros-args', '--params-file',
           str(SCENARIOS / 'leo_gyrostat.yaml'), '-p', 'stop_after:=4000.0',
           '-p', 'rate_factor:=500.0', '-p', f'record.path:={out}']
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    writer = writer_pid(proc)
    assert writer is not None
    time.sleep(2.0)  # about 1000 s simulated, a few flushes
    os.kill(writer, signal.SIGKILL)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 1, err
    assert 'recording failed: the writing process exited with code -9' in err
    assert 'Traceback' not in err
    rec = reader.read(str(out))
    assert not rec.complete
    assert rec.messages['/attitude']
    # the simulation went on after the writer died: its progress log passes the recorded end
    # by far more than the one wall second (500 s simulated) a kill may lose
    recorded_end = rec.messages['/attitude'][-1][0] * 1e-9
    logged = max(float(v) for v in re.findall(r'simulated ([0-9.]+) s', err))
    assert logged > recorded_end + 1000.0, (logged, recorded_end)


def test_checker_reads_a_truncated_file(tmp_path):
    """
    A .mcap cut at 60 % is read up to its last complete chunk and still checked.

    The full 600 s scenario (6 MB, several 1 MiB chunks), so that complete chunks remain.
    """
    run_node(SCENARIOS / 'principal_axes.yaml', tmp_path / 'long')
    data = (tmp_path / 'long' / 'long_0.mcap').read_bytes()
    cut = tmp_path / 'cut.mcap'
    cut.write_bytes(data[:int(0.6 * len(data))])
    rec = reader.read(str(cut))
    assert not rec.complete and rec.messages['/attitude']
    code, out = run_check(cut)
    assert 'unfinished' in out
    assert code == 0, out


def _fails(path, name_part):
    code, out = run_check(path)
    assert code == 1, out
    failed = [ln for ln in out.splitlines() if ln.rstrip().endswith('FAIL')]
    assert any(name_part in ln for ln in failed), out
    return out


def test_checker_fails_on_non_unit_quaternion(principal_bag, tmp_path):
    """Universal family: a quaternion scaled by 1 + 1e-9 fails 'unit quaternions'."""
    def tf(topic, i, t, m):
        if topic == '/attitude' and i == 100:
            m.quaternion.w *= 1.0 + 1e-9
        return t, m
    _fails(tamper.rewrite(principal_bag, tmp_path / 'q', tf), 'unit quaternions')


def test_checker_fails_on_stamps_out_of_order(principal_bag, tmp_path):
    """Universal family: a header stamp that disagrees with its log time fails."""
    def tf(topic, i, t, m):
        if topic == '/body_rate' and i == 50:
            m.header.stamp.sec += 1
        return t, m
    _fails(tamper.rewrite(principal_bag, tmp_path / 's', tf), 'header stamp = log time')


def test_checker_fails_on_inconsistent_lvlh_attitude(principal_bag, tmp_path):
    """Universal family: attitude not equal to q_NA^-1 attitude_inertial fails."""
    def tf(topic, i, t, m):
        if topic == '/attitude' and i == 10:
            m.quaternion.x, m.quaternion.y = m.quaternion.y, m.quaternion.x
        return t, m
    _fails(tamper.rewrite(principal_bag, tmp_path / 'c', tf), 'attitude = q_NA^-1')


def test_checker_fails_on_momentum_drift(principal_bag, tmp_path):
    """Invariant family: H_N changed by 1e-8 fails the angular momentum check."""
    def tf(topic, i, t, m):
        if topic == '/angular_momentum' and i > 300:
            m.vector.x *= 1.0 + 1e-8
            m.vector.y *= 1.0 + 1e-8
        return t, m
    _fails(tamper.rewrite(principal_bag, tmp_path / 'h', tf), 'angular momentum')


def test_checker_fails_on_misconfigured_recording(principal_bag, tmp_path):
    """Book family: recorded parameters that are not the book's inertia fail (6.31)-(6.35)."""
    out = tamper.rewrite(principal_bag, tmp_path / 'p', params={
        'inertia': [1500.0, 0.0, -900.0, 0.0, 2700.0, 0.0, -900.0, 0.0, 3000.0]})
    _fails(out, 'principal moment')


def test_checker_fails_when_book_result_is_not_reproduced(tmp_path):
    """Book family: a rocket run with a different spin than recorded fails (6.104)."""
    src = tmp_path / 'rocket'
    run_node(SCENARIOS / 'spinning_rocket_6_9a.yaml', src, 'stop_after:=20.0')
    # claim a larger torque than was simulated: Ap, An of (6.104) scale with it
    out = tamper.rewrite(src, tmp_path / 'rocket_bad', params={'body_torque': [25.0, 0.0, 0.0]})
    _fails(out, 'amplitude')


def test_replay_delivers_identical_messages_in_order(ros, principal_bag):
    """attitude_sim_replay republishes every message, per topic identical and in order."""
    node = rclpy.create_node('replay_listener')
    topics = ['/attitude', '/body_rate', '/imu']
    got = {t: [] for t in topics}
    rec = reader.read(str(principal_bag), decoder=rclpy_decoder)
    for t in topics:
        node.create_subscription(type(rec.messages[t][0][1]), t, got[t].append,
                                 QoSProfile(depth=1000))
    clock = []
    from rosgraph_msgs.msg import Clock
    node.create_subscription(Clock, '/clock', clock.append, QoSProfile(depth=1000))
    proc = subprocess.Popen([sys.executable, '-m', 'attitude_sim.node.replay',
                             str(principal_bag), '--rate', '0', '--topics', *topics, '/clock',
                             '--wait-subscribers', '20'],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    ex = SingleThreadedExecutor()
    ex.add_node(node)
    t0 = time.monotonic()
    while proc.poll() is None and time.monotonic() - t0 < 120:
        ex.spin_once(timeout_sec=0.05)
    # the replay ends once every message is acknowledged, i.e. in this reader's cache, not
    # yet taken: take them all (one callback per spin_once), bounded by a generous deadline
    want_n = {t: len(rec.messages[t]) for t in topics}
    deadline = time.monotonic() + 30.0
    while time.monotonic() < deadline and (
            any(len(got[t]) < want_n[t] for t in topics)
            or len(clock) < len(rec.messages['/clock'])):
        ex.spin_once(timeout_sec=0.05)
    assert proc.returncode == 0, proc.stderr.read()
    for t in topics:
        # compare the messages (rclpy's serializer leaves the CDR padding bytes uninitialised,
        # so equal messages need not serialize to equal bytes)
        want = [m for _, m in rec.messages[t]]
        assert len(got[t]) == len(want), t
        assert all(a == b for a, b in zip(got[t], want)), t
    assert len(clock) == len(rec.messages['/clock'])
    node.destroy_node()


def test_bag_refuses_to_overwrite(tmp_path):
    """A non-empty record.path is an error, not an overwrite."""
    (tmp_path / 'x').mkdir()
    (tmp_path / 'x' / 'file').write_text('keep me')
    with pytest.raises(bagmod.BagError, match='not empty'):
        bagmod.BagRecorder(str(tmp_path / 'x'))
    assert (tmp_path / 'x' / 'file').read_text() == 'keep me'
    shutil.rmtree(tmp_path / 'x')


def test_async_recorder_runs_and_message_indexes(tmp_path):
    """
    Grouped samples and single messages, interleaved, come out in order and indexed.

    Every MessageIndex entry must point at a Message record of its channel with its log time
    inside its chunk (the index of a run is computed by arithmetic, not per message).
    """
    out = tmp_path / 'bag'
    rec = AsyncRecorder(str(out), batch_bytes=4096)
    a = rec.channel('/a', 'std_msgs/msg/String', None)
    b = rec.channel('/b', 'std_msgs/msg/String', None)
    c = rec.channel('/c', 'std_msgs/msg/String', None)
    gid = rec.group([a, b], [12, 7])
    expected = []
    for k in range(3000):
        t = 1_000_000 * k
        pa, pb = bytes([k % 251]) * 12, bytes([k % 13]) * 7
        rec.write_group(gid, (pa, pb), t)
        expected += [(1 + a, t, pa), (1 + b, t, pb)]
        if k % 97 == 0:
            pc = b'single %d' % k
            rec.write(c, t, pc)
            expected.append((1 + c, t, pc))
    rec.close()
    files = list(out.glob('*.mcap'))
    with open(files[0], 'rb') as f:
        got = [(m.channel_id, m.log_time, m.data) for m in StreamReader(f).records
               if isinstance(m, Message)]
    assert got == expected  # the order of the calls, every byte
    with open(files[0], 'rb') as f:
        recs = list(StreamReader(f, emit_chunks=True).records)
    checked = 0
    for i, r in enumerate(recs):
        if not isinstance(r, Chunk):
            continue
        j = i + 1
        while j < len(recs) and isinstance(recs[j], MessageIndex):
            for t, off in recs[j].records:
                body = r.data[off:]
                (opcode,) = body[:1]
                assert opcode == 0x05  # Message
                channel, _, log_time, publish_time = struct.unpack_from('<HIQQ', body, 9)
                assert (channel, log_time, publish_time) == (recs[j].channel_id, t, t)
                checked += 1
            j += 1
    assert checked == len(expected)


def test_async_recorder_does_not_wait_for_a_stalled_writer_and_loses_nothing(tmp_path):
    """
    The node's writes do not block while the writing process is stopped.

    SIGSTOP stands for a child still starting; what the pipe could not take waits in the node
    and is all written once the child runs again (SIGCONT), in order.
    """
    out = tmp_path / 'bag'
    rec = AsyncRecorder(str(out), batch_bytes=1 << 16)
    a = rec.channel('/a', 'std_msgs/msg/String', None)
    os.kill(rec._proc.pid, signal.SIGSTOP)
    try:
        expected = []
        payload = bytes(range(256)) * 16           # 4 KiB: 1,024 of them, 4 MiB > the pipe
        for k in range(1024):
            rec.write(a, k, payload)
            expected.append((1 + a, k))
        rec.send()
        # the pipe holds at most 1 MiB: the rest waits in the node, nothing blocked
        assert rec._unsent_bytes > 2 << 20
    finally:
        os.kill(rec._proc.pid, signal.SIGCONT)
    rec.close()
    assert rec.error is None
    with open(next(out.glob('*.mcap')), 'rb') as f:
        got = [(m.channel_id, m.log_time) for m in StreamReader(f).records
               if isinstance(m, Message) and m.data == payload]
    assert got == expected


def test_async_recorder_refuses_a_group_whose_lengths_change(tmp_path):
    """A payload of another length in a fixed-layout group is a bug: refused, not garbled."""
    rec = AsyncRecorder(str(tmp_path / 'bag'))
    gid = rec.group([rec.channel('/a', 'std_msgs/msg/String', None)], [8])
    rec.write_group(gid, (bytes(8),), 0)
    rec.write_group(gid, (bytes(9),), 1)
    with pytest.raises(ValueError, match='payload lengths changed'):
        rec.send()
    rec.close()
