# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Recordings decoded by Foxglove's own JavaScript readers (the code path of Foxglove / Lichtblick).

``test/js/package.json`` + ``package-lock.json`` pin ``@mcap/core``, ``@foxglove/rosmsg`` and
``@foxglove/rosmsg2-serialization`` (and everything they pull in); the set-up installs them with
``npm ci`` into ``.cache/foxglove-readers`` (git-ignored) once, and ``test/js/decode_mcap.mjs``
reads a file with them. Every message of every channel must decode, and the counts must equal
what the Python readers (this package's stream reader and ``mcap_ros2``'s decoder) find.
"""

import json
import os
import pathlib
import shutil
import signal
import subprocess
import sys
import time

from attitude_sim.check import reader
from attitude_sim.recording import msgdefs
from geometry_msgs.msg import Vector3Stamped
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import QoSProfile
from std_msgs.msg import Float64MultiArray
from writer import writer_pid

pytestmark = [pytest.mark.ros, pytest.mark.tools]

ROOT = pathlib.Path(__file__).resolve().parents[2]
JS = ROOT / 'test' / 'js'
CACHE = ROOT / '.cache' / 'foxglove-readers'
SCENARIOS = ROOT / 'config' / 'scenarios'


@pytest.fixture(scope='module')
def foxglove_modules():
    """Install the pinned npm packages into the cache folder (again when the lock changes)."""
    npm, node = shutil.which('npm'), shutil.which('node')
    assert npm and node, 'node and npm are needed for the Foxglove interop test'
    lock = (JS / 'package-lock.json').read_bytes()
    stamp = CACHE / 'installed.lock'
    if not (stamp.is_file() and stamp.read_bytes() == lock):
        CACHE.mkdir(parents=True, exist_ok=True)
        for name in ('package.json', 'package-lock.json'):
            shutil.copy(JS / name, CACHE / name)
        p = subprocess.run([npm, 'ci', '--no-audit', '--no-fund', '--loglevel=error'],
                           cwd=CACHE, capture_output=True, text=True, timeout=300)
        assert p.returncode == 0, p.stdout + p.stderr
        stamp.write_bytes(lock)
    return CACHE / 'node_modules'


def foxglove_decode(modules, bag):
    """Run decode_mcap.mjs on the bag's .mcap; return (exit code, parsed JSON)."""
    p = subprocess.run(['node', str(JS / 'decode_mcap.mjs'), str(modules),
                        reader.mcap_path(str(bag))], capture_output=True, text=True, timeout=120)
    assert p.stdout, p.stderr
    return p.returncode, json.loads(p.stdout)


def python_counts(bag, complete):
    """Messages per topic as the package's reader and (finished files) mcap_ros2 decode them."""
    ours = {t: len(m) for t, m in reader.read(str(bag)).messages.items()}
    if complete:
        dec = dict.fromkeys(ours, 0)
        with open(reader.mcap_path(str(bag)), 'rb') as f:
            for _, ch, _, _ in make_reader(f, decoder_factories=[DecoderFactory()]) \
                    .iter_decoded_messages():
                dec[ch.topic] += 1
        assert dec == ours
    return ours


def node_cmd(scenario, out, *params):
    """Command line of the node on a scenario file, recording into ``out``."""
    cmd = [sys.executable, '-m', 'attitude_sim.node.sim_node', '--ros-args', '--params-file',
           str(SCENARIOS / scenario), '-p', f'record.path:={out}']
    for p in params:
        cmd += ['-p', p]
    return cmd


def drive(proc, commands, until):
    """Spin a client beside the node process, sending ``commands`` while it runs, until(seen)."""
    node = rclpy.create_node('interop_client')
    wheel = node.create_publisher(Float64MultiArray, 'wheel_torque_cmd', 10)
    body = node.create_publisher(Vector3Stamped, 'body_torque_cmd', 10)
    seen = []
    node.create_subscription(Vector3Stamped, 'body_rate', seen.append, QoSProfile(depth=100))
    ex = SingleThreadedExecutor()
    ex.add_node(node)
    t0 = time.monotonic()
    try:
        while (wheel.get_subscription_count() == 0 or body.get_subscription_count() == 0 or
               not seen) and time.monotonic() - t0 < 30 and proc.poll() is None:
            ex.spin_once(timeout_sec=0.05)
        # best effort: the node's side of the match may come later than ours, so the commands
        # are sent again every half wall second until the end (held commands, same effect)
        last = 0.0
        while not until(seen) and time.monotonic() - t0 < 120 and proc.poll() is None:
            if time.monotonic() - last > 0.5:
                last = time.monotonic()
                for topic, msg in commands:
                    (wheel if topic == 'wheel' else body).publish(msg)
            ex.spin_once(timeout_sec=0.05)
    finally:
        node.destroy_node()


def body_cmd(x, y, z):
    """Return a body torque command."""
    m = Vector3Stamped()
    m.vector.x, m.vector.y, m.vector.z = x, y, z
    return m


COMMANDS = [
    ('wheel', Float64MultiArray(data=[0.001, -0.002, 0.0])),
    ('wheel', Float64MultiArray(data=[0.001])),                      # wrong length: rejected
    ('wheel', Float64MultiArray(data=[float('nan'), 0.0, 0.0])),     # NaN: rejected
    ('body', body_cmd(1e-4, 0.0, -1e-4)),
    ('body', body_cmd(float('inf'), 0.0, 0.0)),                      # Inf: rejected
]


@pytest.fixture(scope='module')
def recordings(tmp_path_factory):
    """Record a gyrostat with commands, a rigid body (empty wheel arrays), a SIGKILLed run."""
    base = tmp_path_factory.mktemp('interop')
    rclpy.init()
    try:
        gyro = base / 'gyrostat'
        proc = subprocess.Popen(node_cmd('leo_gyrostat.yaml', gyro, 'rate_factor:=10.0',
                                         'stop_after:=40.0'),
                                stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        drive(proc, COMMANDS, lambda seen: False)
        assert proc.wait(timeout=120) == 0, proc.stderr.read()
        rigid = base / 'rigid'
        subprocess.run(node_cmd('principal_axes.yaml', rigid, 'rate_factor:=20.0',
                                'stop_after:=40.0'), check=True, capture_output=True, timeout=120)
        killed = base / 'killed'
        # its own session, so that the kill takes the node and its writer together
        proc = subprocess.Popen(node_cmd('leo_gyrostat.yaml', killed, 'rate_factor:=10.0'),
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                start_new_session=True)
        writer = writer_pid(proc)
        drive(proc, COMMANDS,
              lambda seen: seen and reader.stamp_s(seen[-1].header) > 35.0)
        # the writing process runs in a session of its own (a signal to the node's group
        # leaves it to finish the bag): killed too, for a file cut short
        os.killpg(proc.pid, signal.SIGKILL)
        if writer is not None:
            os.kill(writer, signal.SIGKILL)
        proc.wait(timeout=10)
    finally:
        rclpy.shutdown()
    return {'gyrostat': gyro, 'rigid': rigid, 'killed': killed}


@pytest.mark.parametrize('name', ['gyrostat', 'rigid', 'killed'])
def test_foxglove_readers_decode_every_message(foxglove_modules, recordings, name):
    """Every channel's schema parses and every message decodes; counts equal the Python ones."""
    bag = recordings[name]
    code, out = foxglove_decode(foxglove_modules, bag)
    errors = {t: v['error'] for t, v in out['topics'].items() if v['error'] or v['failed']}
    assert code == 0 and not errors and not out['stream_error'], errors or out['stream_error']
    assert out['complete'] == (name != 'killed')
    ours = python_counts(bag, out['complete'])
    assert {t: v['decoded'] for t, v in out['topics'].items()} == ours
    if out['complete']:
        # Foxglove opens a finished file through its summary and index: same counts
        assert out['indexed'] == {t: n for t, n in ours.items() if n}
    # no payload longer than its schema says (CDR readers ignore trailing bytes silently)
    assert all(v['trailing_bytes'] == 0 for v in out['topics'].values())
    # the values decoded by JavaScript are the values the Python reader decodes
    rec = reader.read(str(bag))
    for topic in ('/body_rate', '/wheel_state', '/attitude_inertial'):
        last = out['topics'][topic]['last']
        _, msg = rec.messages[topic][-1]
        assert last['header']['stamp'] == {'sec': msg.header.stamp.sec,
                                           'nanosec': msg.header.stamp.nanosec}
        if topic == '/body_rate':
            assert [last['vector'][k] for k in 'xyz'] == [msg.vector.x, msg.vector.y,
                                                          msg.vector.z]
        elif topic == '/wheel_state':
            assert last['name'] == list(msg.name)
            assert last['velocity'] == list(msg.velocity)
        else:
            assert last['quaternion']['w'] == msg.quaternion.w
    if name == 'rigid':
        assert out['topics']['/wheel_state']['last']['effort'] == []
        assert out['topics']['/wheel_momentum']['last']['data'] == []
    else:
        # the commands arrived, valid and rejected, and decode
        for topic in ('/wheel_torque_cmd', '/wheel_torque_cmd/rejected', '/body_torque_cmd',
                      '/body_torque_cmd/rejected'):
            assert out['topics'][topic]['decoded'] >= 1, topic
    assert out['topics']['/diagnostics']['decoded'] >= 1


def test_schema_text_is_rosbag2s(monkeypatch, tmp_path):
    """
    The text of rosbag2's own unit test (jazzy, test_local_message_definition_source.cpp).

    ``can_find_msg_deps``: ComplexMsg = 'rosbag2_test_msgdefs/BasicMsg b', BasicMsg =
    'float32 c' gives exactly the string below (the expected value is copied from that test).
    """
    share = tmp_path / 'share' / 'rosbag2_test_msgdefs' / 'msg'
    share.mkdir(parents=True)
    (share / 'ComplexMsg.msg').write_text('rosbag2_test_msgdefs/BasicMsg b\n')
    (share / 'BasicMsg.msg').write_text('float32 c\n')
    monkeypatch.setenv('AMENT_PREFIX_PATH', str(tmp_path))
    assert msgdefs.full_definition('rosbag2_test_msgdefs/ComplexMsg') == (
        'rosbag2_test_msgdefs/BasicMsg b\n'
        '\n'
        '================================================================================\n'
        'MSG: rosbag2_test_msgdefs/BasicMsg\n'
        'float32 c\n')


def test_schema_dependencies_sorted_depth_first_once():
    """DiagnosticArray: Header's Time comes right after Header, KeyValue before Header (sorted)."""
    text = msgdefs.full_definition('diagnostic_msgs/msg/DiagnosticArray')
    heads = [line for line in text.splitlines() if line.startswith('MSG: ')]
    assert heads == ['MSG: diagnostic_msgs/DiagnosticStatus', 'MSG: diagnostic_msgs/KeyValue',
                     'MSG: std_msgs/Header', 'MSG: builtin_interfaces/Time']
    assert text.count('=' * 80 + '\n') == 4
    assert text.startswith(msgdefs.msg_text('diagnostic_msgs', 'DiagnosticArray'))
