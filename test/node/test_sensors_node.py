# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""Sensor topics on the node: contents, rates, recording, determinism, checker, closed loop."""

import json
import math
import pathlib
import signal
import subprocess
import sys
import time

from attitude_sim.check import checker, reader
from attitude_sim.kinematics import quaternion as quat
from attitude_sim.node.sim_node import AttitudeSimNode
from geometry_msgs.msg import QuaternionStamped
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile
from sensor_msgs.msg import Imu, JointState
from std_msgs.msg import Float64MultiArray

pytestmark = pytest.mark.ros

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCENARIOS = ROOT / 'config' / 'scenarios'

PARAMS = {
    'inertia': [120.0, 0.0, 0.0, 0.0, 100.0, 0.0, 0.0, 0.0, 80.0],
    'wheels.names': ['wx', 'wy', 'wz'],
    'wheels.axes': [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
    'wheels.spin_inertia': [0.05, 0.05, 0.05],
    'wheels.initial_momentum': [0.5, -1.0, 0.0],
    'wheels.coulomb_friction': [5e-4, 5e-4, 5e-4],
    'wheels.viscous_friction': [2e-6, 2e-6, 2e-6],
    'wheels.torque_noise': [5e-5, 5e-5, 5e-5],
    'sensors.seed': 17,
    'sensors.gyro.rate': 10.0, 'sensors.gyro.arw': 2e-5, 'sensors.gyro.rrw': 1e-6,
    'sensors.gyro.bias': [1e-5, -1e-5, 0.0],
    'sensors.star_tracker.rate': 5.0, 'sensors.star_tracker.noise_cross': 3e-5,
    'sensors.star_tracker.noise_about': 2e-4, 'sensors.star_tracker.boresight': [0.0, 0.0, -1.0],
    'sensors.wheel_speed.rate': 2.0, 'sensors.wheel_speed.noise': 0.02,
    'command_latency': 0.2, 'rate_factor': 0.0,
}
TOPICS = {'sensors/imu': Imu, 'sensors/star_tracker': QuaternionStamped,
          'sensors/wheel_speed': JointState}


def run_in_process(out, params, commands=None):
    """
    Run the node to stop_after with recording; return what a subscriber received.

    ``commands``: lockstep, one wheel command per sample from this list (then zeros).
    """
    rclpy.init()
    try:
        node = AttitudeSimNode(parameter_overrides=[
            Parameter(k, value=v) for k, v in dict(params, **{'record.path': str(out)}).items()])
        client = rclpy.create_node('sensor_client')
        got = {name: [] for name in TOPICS}
        for name, cls in TOPICS.items():
            client.create_subscription(cls, name, got[name].append, QoSProfile(depth=10000))
        pub = client.create_publisher(Float64MultiArray, 'wheel_torque_cmd', 10)
        ex = SingleThreadedExecutor()
        ex.add_node(node)
        ex.add_node(client)
        t0 = time.monotonic()
        while (pub.get_subscription_count() == 0
               or any(p.get_subscription_count() == 0 for n, p in node._pubs.items()
                      if n in TOPICS)) and time.monotonic() - t0 < 10:
            ex.spin_once(timeout_sec=0.05)
        if commands is None:
            node.run(ex)
        else:
            for u in commands:
                n = node.received_commands
                pub.publish(Float64MultiArray(data=u))
                while node.received_commands == n and time.monotonic() - t0 < 60:
                    ex.spin_once(timeout_sec=0.02)
                node.update()
        end = time.monotonic() + 1.0
        while time.monotonic() < end:  # deliver the last messages to the client
            ex.spin_once(timeout_sec=0.02)
        node.finish()
        node.destroy_node()
        client.destroy_node()
    finally:
        rclpy.shutdown()
    return got


@pytest.fixture(scope='module')
def sensor_run(tmp_path_factory):
    """60 s with every model on, recorded; the subscriber's messages."""
    out = tmp_path_factory.mktemp('sensors') / 'bag'
    got = run_in_process(out, dict(PARAMS, stop_after=60.0))
    return out, got


def test_sensor_topics_contents_and_rates(sensor_run):
    """Each topic at its rate (t = 0 included), frames, covariances, velocity-only JointState."""
    out, got = sensor_run
    rec = reader.read(str(out))
    assert len(rec.topic('sensors/imu')) == 601
    assert len(rec.topic('sensors/star_tracker')) == 301
    assert len(rec.topic('sensors/wheel_speed')) == 121
    # the contents from the recording: what was received is what was recorded (next test),
    # and a reliable KEEP_LAST 10 writer may drop a slow reader's messages at rate_factor 0
    imu = recorded(rec, 'sensors/imu')[6]
    assert imu.header.frame_id == 'body'
    assert imu.orientation_covariance[0] == -1.0
    var = 2e-5 ** 2 / 0.1 + 1e-6 ** 2 * 0.1 / 12.0
    assert list(imu.angular_velocity_covariance) == pytest.approx(
        [var, 0, 0, 0, var, 0, 0, 0, var], rel=1e-12)
    st = recorded(rec, 'sensors/star_tracker')[4]
    assert st.header.frame_id == 'eci'
    assert st.header.stamp.sec + 1e-9 * st.header.stamp.nanosec == pytest.approx(0.8)  # 4th
    q = st.quaternion
    assert abs(math.sqrt(q.x ** 2 + q.y ** 2 + q.z ** 2 + q.w ** 2) - 1.0) < 1e-12 and q.w >= 0
    ws = recorded(rec, 'sensors/wheel_speed')[3]
    assert list(ws.name) == ['wx', 'wy', 'wz'] and len(ws.velocity) == 3
    assert len(ws.position) == 0 and len(ws.effort) == 0


def recorded(rec, name):
    """Return the decoded messages of one topic of a recording, in order."""
    return [m for _, m in rec.topic(name)]


def values(name, m):
    """Return the measured values of a sensor message (received or decoded from a recording)."""
    if name == 'sensors/imu':
        w = m.angular_velocity
        return (w.x, w.y, w.z, tuple(m.angular_velocity_covariance))
    if name == 'sensors/star_tracker':
        q = m.quaternion
        return (q.x, q.y, q.z, q.w)
    return (tuple(m.name), tuple(m.velocity))


def test_sensor_topics_recorded_as_published_and_checked(sensor_run):
    """
    What was received was recorded, value for value; the checker's sensor checks all pass.

    The subscriber gets the messages from t > 0 (the t = 0 ones are published in the node's
    constructor, before it is matched: volatile QoS), in order, each once, each equal to the
    recorded one of its stamp. Not necessarily all of them: at rate_factor 0 the node
    outpaces a reader in the same executor, and a reliable KEEP_LAST 10 writer may overwrite
    what the reader has not acknowledged (DDS does not promise those); the recording's counts
    are held in the test above.
    """
    out, got = sensor_run
    rec = reader.read(str(out))
    for name in TOPICS:
        by_stamp = {reader.stamp_s(m.header): m for m in recorded(rec, name)}
        stamps = [reader.stamp_s(m.header) for m in got[name]]
        assert stamps and stamps[0] > 0.0 and stamps == sorted(set(stamps)), name
        for m in got[name]:
            assert values(name, m) == values(name, by_stamp[reader.stamp_s(m.header)]), name
    assert rec.parameters['sensors.seed'] == 17
    _, checks = checker.run_checks(rec)
    sensors = [c for c in checks if c.family == 'sensors']
    names = ' '.join(c.name for c in sensors)
    for key in ('gyro x Allan', 'gyro z Allan', 'across boresight (e1)', 'about boresight',
                'wheel speed residual', 'friction dh/dt = u - f, wheel wy'):
        assert key in names
    assert checker.verdict(checks), checker.format_table([c for c in checks if c.failed])


@pytest.mark.parametrize('param,value,failing', [
    ('sensors.gyro.arw', 4e-5, 'gyro x Allan'),  # twice the recorded ARW
    ('sensors.star_tracker.noise_about', 2.6e-4, 'about boresight'),  # 1.3x
    ('sensors.wheel_speed.noise', 0.03, 'wheel speed residual'),
    ('wheels.coulomb_friction', [1e-3, 5e-4, 5e-4], 'friction dh/dt = u - f, wheel wx'),
    # the law checks with the actuator models (docs/checker.md#actuator-models-in-the-laws):
    # wheel wx's Coulomb dissipation (~0.3 J) is missed
    ('wheels.coulomb_friction', [1e-3, 5e-4, 5e-4], 'work-energy'),
    ('wheels.coulomb_friction', [1e-3, 5e-4, 5e-4], 'wheel momentum dh = sum u dt'),
    ('wheels.torque_noise', [7.5e-5, 7.5e-5, 7.5e-5], 'applied u - command'),  # 1.5x
])
def test_checker_fails_when_a_model_is_not_what_was_recorded(sensor_run, param, value, failing):
    """Claiming other model parameters than the run's makes the matching check fail."""
    out, _ = sensor_run
    rec = reader.read(str(out))
    params = rec.parameters
    params[param] = value
    rec.metadata['attitude_sim']['parameters'] = json.dumps(params)
    _, checks = checker.run_checks(rec)
    bad = [c.name for c in checks if c.failed]
    assert any(failing in n for n in bad), bad


def _payloads(path):
    """Return the recorded CDR payloads by topic (as written), /diagnostics left out."""
    from mcap.reader import make_reader
    out = {}
    with open(reader.mcap_path(str(path)), 'rb') as f:
        for _, channel, m in make_reader(f).iter_messages(log_time_order=False):
            if channel.topic != '/diagnostics':
                out.setdefault(channel.topic, []).append((m.log_time, bytes(m.data)))
    return out


def test_same_seed_same_commands_bit_identical_recording(tmp_path):
    """Lockstep, same command sequence, same seed: every recorded message identical."""
    cmds = [[0.01 * math.sin(0.1 * k), -0.005, 0.002 * k % 0.01] for k in range(60)]
    params = dict(PARAMS, lockstep=True)
    run_in_process(tmp_path / 'a', params, cmds)
    run_in_process(tmp_path / 'b', params, cmds)
    run_in_process(tmp_path / 'c', dict(params, **{'sensors.seed': 18}), cmds)
    a, b, c = _payloads(tmp_path / 'a'), _payloads(tmp_path / 'b'), _payloads(tmp_path / 'c')
    assert len(a['/sensors/imu']) == 61 and a['/wheel_torque_cmd']
    assert a == b
    assert a['/sensors/imu'] != c['/sensors/imu']


def test_example_controller_closes_the_loop_on_measured_topics(tmp_path):
    """
    use_measured: the PD loop on sensors/imu + sensors/star_tracker brings 10 deg below 0.1 deg.

    Lockstep at 2 Hz, gyro 2 Hz and star tracker 1 Hz of leo_sensors.yaml's noise levels; the
    truth attitude error after 400 s stays under 0.1 deg (noise ~0.01 deg, bias-free gyro).
    Coulomb friction off: the PD law has no integral action, and 0.5 mN m against
    kp = J wn^2 = 0.25 N m/rad would hold an offset of about 0.1 deg per axis.
    """
    q0 = quat.from_axis_angle((1.0, 1.0, 0.5), math.radians(10.0))
    out = tmp_path / 'loop'
    env_params = ['lockstep:=true', 'stop_after:=600.0', 'publish_rate:=2.0',
                  'sensors.gyro.rate:=2.0', 'sensors.star_tracker.rate:=1.0',
                  'sensors.wheel_speed.rate:=2.0',
                  'sensors.gyro.bias:=[0.0,0.0,0.0]', 'command_latency:=0.0',
                  'wheels.coulomb_friction:=[0.0,0.0,0.0]',
                  'initial.quaternion:=[%r,%r,%r,%r]' % q0, f'record.path:={out}']
    cmd = [sys.executable, '-m', 'attitude_sim.node.sim_node', '--ros-args', '--params-file',
           str(SCENARIOS / 'leo_sensors.yaml')]
    for p in env_params:
        cmd += ['-p', p]
    sim = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    ctl = subprocess.Popen([sys.executable, '-m', 'attitude_sim.node.example_controller',
                            '--ros-args', '-p', 'use_measured:=true',
                            '-p', 'inertia:=[100.0,0.0,0.0,0.0,120.0,0.0,0.0,0.0,80.0]',
                            '-p', 'orbit_inclination:=0.9', '-p', 'orbit_raan:=0.3',
                            '-p', 'wheel_spin_inertia:=[0.05,0.05,0.05]'],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        _, err = sim.communicate(timeout=300)
        assert sim.returncode == 0, err[-2000:]
    finally:
        for p in (sim, ctl):
            if p.poll() is None:
                p.send_signal(signal.SIGINT)
            p.communicate(timeout=30)
    rec = reader.read(str(out))
    errs = [(t * 1e-9, math.degrees(quat.angle_between(
        (m.quaternion.x, m.quaternion.y, m.quaternion.z, m.quaternion.w), quat.IDENTITY)))
        for t, m in rec.topic('attitude')]
    assert errs[-1][0] == pytest.approx(600.0)
    assert max(e for t, e in errs if t < 5.0) > 9.0
    late = [e for t, e in errs if t >= 400.0]
    assert late and max(late) < 0.1


def test_zero_model_parameters_leave_the_recording_bit_identical(tmp_path):
    """leo_gyrostat.yaml for 30 s: with every new parameter present at zero, same payloads."""
    import yaml
    params = yaml.safe_load((SCENARIOS / 'leo_gyrostat.yaml').read_text())['/**'][
        'ros__parameters']
    flat = {}
    for k, v in params.items():
        if isinstance(v, dict):
            for k2, v2 in v.items():
                if isinstance(v2, dict):
                    flat.update({f'{k}.{k2}.{k3}': v3 for k3, v3 in v2.items()})
                else:
                    flat[f'{k}.{k2}'] = v2
        else:
            flat[k] = v
    flat['stop_after'] = 30.0
    zero = dict(flat, **{'sensors.seed': 5, 'command_latency': 0.0,
                         'sensors.gyro.rate': 0.0, 'sensors.star_tracker.rate': 0.0,
                         'sensors.wheel_speed.rate': 0.0})
    zero.update({f'wheels.{x}': [0.0, 0.0, 0.0] for x in (
        'coulomb_friction', 'viscous_friction', 'max_speed', 'torque_noise')})
    run_in_process(tmp_path / 'a', flat)
    run_in_process(tmp_path / 'b', zero)
    a, b = _payloads(tmp_path / 'a'), _payloads(tmp_path / 'b')
    assert len(a['/attitude']) == 301 and a == b


def test_recorded_payloads_have_zero_padding():
    """
    cdr.exact zeroes rclpy's uninitialised alignment bytes: equal to the direct packer's bytes.

    wheel_state (strings then 8-byte sequences: padding after each name) built as a message
    and serialized by rclpy, against fastcdr's StatePacker encoding of the same values.
    """
    from attitude_sim.engine import Sample
    from attitude_sim.cdr.fastcdr import StatePacker
    from state_messages import StateMessages
    from attitude_sim.cdr import exact as cdr
    from rclpy.serialization import serialize_message
    names = ['wx', 'wheel_yy', 'z']
    s = Sample(t=12.3, q_NB=(0.0, 0.0, 0.0, 1.0), q_AB=(0.0, 0.0, 0.0, 1.0),
               rpy=(0.0, 0.0, 0.0), omega_BN_B=(0.1, 0.2, 0.3), h=(1.0, 2.0, 3.0),
               wheel_angle=(0.5, 0.6, 0.7), wheel_speed=(10.0, -20.0, 30.0),
               u_applied=(0.01, 0.02, -0.03), H_N=(1.0, 1.0, 1.0), saturated=(False,) * 3)
    packed = StatePacker(names).pack(s)['wheel_state']
    msg = StateMessages(names).fill(s)['wheel_state']
    for _ in range(5):
        assert cdr.exact(serialize_message(msg), msg) == packed
