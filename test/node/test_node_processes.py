# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""Cross-process tests: the node started from the command line, the test as a client."""

import math
import os
import pathlib
import signal
import subprocess
import sys
import time

from attitude_sim.kinematics import quaternion as quat
from geometry_msgs.msg import QuaternionStamped
from node_cmd import node_cmd
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import QoSProfile
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

pytestmark = pytest.mark.ros

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCENARIOS = ROOT / 'config' / 'scenarios'


def start(cmd):
    """Start a process with the test's environment (its DDS domain, localhost only)."""
    return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=dict(os.environ, PYTHONUNBUFFERED='1'))


@pytest.mark.parametrize('param,rule', [
    ('inertia:=[1.0,0.0,0.0,0.0,1.0,0.0,0.0,0.0,3.0]', 'triangle inequality'),
    ('inertia:=[1.0,0.1,0.0,0.0,1.0,0.0,0.0,0.0,1.0]', 'symmetric'),
    ('wheels.spin_inertia:=[0.05,0.05]', 'one value per wheel'),
    ('integrator.dt:=0.0', 'integrator.dt'),
    ('initial.frame:=body', "'lvlh' or 'eci'"),
    ('orbit.altitude:=9007199254740993', 'not exactly a double (|n| > 2**53'),
])
def test_invalid_parameters_exit_nonzero_with_one_line(param, rule):
    """The node exits non-zero at start with one line naming the parameter, no traceback."""
    p = subprocess.run(node_cmd(param), capture_output=True, text=True, timeout=60)
    assert p.returncode == 2
    lines = [ln for ln in p.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1, p.stderr
    assert 'Traceback' not in p.stderr
    name = param.split(':=')[0]
    assert f"'{name}'" in lines[0] and rule in lines[0]


@pytest.mark.parametrize('module', ['attitude_sim.node.sim_node',
                                    'attitude_sim.node.example_controller',
                                    'attitude_sim.node.replay'])
@pytest.mark.parametrize('ros_args,what', [
    (['--params-file', 'no/such/params.yaml'], "params file: '--params-file no/such/params.yaml'"),
    (['-p', 'stop_after'], "parameter override rule: '-p stop_after'"),
])
def test_malformed_ros_args_exit_2_with_one_line(module, ros_args, what):
    """A params file that cannot be opened, a -p rule that does not parse: one line, exit 2."""
    pre = ['no-such.mcap'] if module.endswith('replay') else []
    p = subprocess.run([sys.executable, '-m', module, *pre, '--ros-args', *ros_args],
                       capture_output=True, text=True, timeout=60)
    assert p.returncode == 2
    lines = [ln for ln in p.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and 'Traceback' not in p.stderr, p.stderr
    assert 'invalid ROS arguments' in lines[0] and what in lines[0]
    assert '/project/src' not in lines[0]  # no C source positions


@pytest.mark.parametrize('name', ['stop_after', 'orbit.altitude'])
def test_a_string_for_a_number_the_params_file_sets_is_refused(name):
    """
    ``-p stop_after:=abc`` beside a params file that sets stop_after: exit 2, one line.

    rcl drops such a rule in favour of the file's value, silently (the run went on with it).
    """
    p = subprocess.run(node_cmd(f'{name}:=abc', 'rate_factor:=0.0',
                                params_file=ROOT / 'config' / 'scenarios' / 'leo_gyrostat.yaml'),
                       capture_output=True, text=True, timeout=60)
    assert p.returncode == 2
    lines = [ln for ln in p.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and 'Traceback' not in p.stderr, p.stderr
    assert f"parameter '{name}': must be of type double (got the string 'abc'" in lines[0]


@pytest.mark.parametrize('param,rule', [
    ('bandwidth:=abc', "'bandwidth'"),
    ('bandwidht:=0.1', "'bandwidht': no such parameter; closest declared name: 'bandwidth'"),
    ('wheel_axes:=[1.0,0.0]', "'wheel_axes': needs 3 values per wheel"),
])
def test_example_controller_refuses_bad_parameters_with_one_line(param, rule):
    """The example controller, like the node: exit 2, one line naming the parameter."""
    p = subprocess.run([sys.executable, '-m', 'attitude_sim.node.example_controller',
                        '--ros-args', '-p', param], capture_output=True, text=True, timeout=60)
    assert p.returncode == 2
    lines = [ln for ln in p.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and 'Traceback' not in p.stderr, p.stderr
    assert rule in lines[0]


@pytest.mark.parametrize('sig', [signal.SIGINT, signal.SIGTERM], ids=['SIGINT', 'SIGTERM'])
def test_signals_stop_cleanly_exit_zero(ros, sig):
    """SIGINT and SIGTERM: exit code 0 once the node is running."""
    proc = start(node_cmd('rate_factor:=1.0'))
    node = rclpy.create_node('sig_probe')
    got = []
    node.create_subscription(QuaternionStamped, 'attitude', got.append, 10)
    ex = SingleThreadedExecutor()
    ex.add_node(node)
    t0 = time.monotonic()
    while len(got) < 5 and time.monotonic() - t0 < 30:
        ex.spin_once(timeout_sec=0.1)
    assert got, 'the node never published'
    proc.send_signal(sig)
    out, err = proc.communicate(timeout=30)
    assert proc.returncode == 0, err
    node.destroy_node()


def test_stop_after_exits_zero_from_command_line():
    """A plain run with stop_after ends by itself with exit 0."""
    p = subprocess.run(node_cmd('rate_factor:=0.0', 'stop_after:=30.0'), capture_output=True,
                       text=True, timeout=120)
    assert p.returncode == 0, p.stderr


def test_recording_works_from_a_directory_that_shadows_the_package(tmp_path):
    """
    The writing process imports the package even where the working directory shadows it.

    The console script runs where the working directory has folders ``attitude_sim`` and
    ``config`` (the parent of a clone). The writer once started as ``python -m`` with the
    working directory first on its path, imported the folder as a namespace package and died:
    a 0-byte bag and exit 1.
    """
    exe = pathlib.Path(sys.executable).parent / 'attitude_sim_node'
    if not exe.exists():
        pytest.skip('console script not installed in this environment')
    (tmp_path / 'attitude_sim').mkdir()
    (tmp_path / 'config').mkdir()
    cmd = [str(exe), *node_cmd('rate_factor:=0.0', 'stop_after:=5.0',
                               f'record.path:={tmp_path / "out"}')[3:]]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=120, cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    bags = list((tmp_path / 'out').glob('*.mcap'))
    assert len(bags) == 1 and bags[0].stat().st_size > 10000, p.stderr


def test_client_drives_wheels_across_processes(ros):
    """A separate process sees the wheel momentum ramp at the commanded torque (lockstep)."""
    proc = start(node_cmd('lockstep:=true', 'rate_factor:=0.0'))
    try:
        node = rclpy.create_node('client')
        h, stamps = [], []
        node.create_subscription(Float64MultiArray, 'wheel_momentum', h.append, 100)
        node.create_subscription(JointState, 'wheel_state', lambda m: stamps.append(
            m.header.stamp.sec * 10**9 + m.header.stamp.nanosec), 100)
        pub = node.create_publisher(Float64MultiArray, 'wheel_torque_cmd', 10)
        ex = SingleThreadedExecutor()
        ex.add_node(node)
        t0 = time.monotonic()
        while (pub.get_subscription_count() == 0 or not stamps) and time.monotonic() - t0 < 30:
            ex.spin_once(timeout_sec=0.1)
        # the lockstep contract: one command per sample; a sample repeated (the node's heartbeat
        # after 1 s without a command: the best-effort command was lost) is answered again
        answered = 0
        while time.monotonic() - t0 < 60 and stamps[-1] < 2 * 10**9:
            if len(stamps) > answered:
                answered = len(stamps)
                pub.publish(Float64MultiArray(data=[0.1, 0.0, -0.05]))
            ex.spin_once(timeout_sec=0.05)
        while len(h) < len(stamps) and time.monotonic() - t0 < 60:
            ex.spin_once(timeout_sec=0.05)   # the same sample's wheel_momentum
        # 20 lockstep periods of 0.1 s at 0.1 N m: h = 0.2 N m s at t = 2 s
        assert stamps[-1] == 2 * 10**9
        assert h[-1].data[0] == pytest.approx(0.2, abs=1e-12)
        assert h[-1].data[2] == pytest.approx(-0.1, abs=1e-12)
        node.destroy_node()
    finally:
        proc.send_signal(signal.SIGINT)
        proc.communicate(timeout=30)
    assert proc.returncode == 0


def test_two_namespaces_no_crosstalk(ros):
    """Two nodes in /sc1 and /sc2: commands to one leave the other's wheels idle."""
    procs = [start(node_cmd('lockstep:=true', 'rate_factor:=0.0', ns=ns))
             for ns in ('/sc1', '/sc2')]
    try:
        node = rclpy.create_node('client')
        h = {ns: [] for ns in ('sc1', 'sc2')}
        for ns in h:
            node.create_subscription(Float64MultiArray, f'/{ns}/wheel_momentum',
                                     h[ns].append, 100)
        pubs = {ns: node.create_publisher(Float64MultiArray, f'/{ns}/wheel_torque_cmd', 10)
                for ns in h}
        ex = SingleThreadedExecutor()
        ex.add_node(node)
        t0 = time.monotonic()
        while (any(p.get_subscription_count() == 0 for p in pubs.values())
               or not all(h.values())) and time.monotonic() - t0 < 30:
            ex.spin_once(timeout_sec=0.1)
        for k in range(5):
            n1, n2 = len(h['sc1']), len(h['sc2'])
            pubs['sc1'].publish(Float64MultiArray(data=[0.1, 0.0, 0.0]))
            pubs['sc2'].publish(Float64MultiArray(data=[0.0, 0.0, 0.0]))
            while (len(h['sc1']) == n1 or len(h['sc2']) == n2) and time.monotonic() - t0 < 60:
                ex.spin_once(timeout_sec=0.05)
        assert h['sc1'][-1].data[0] == pytest.approx(0.05, abs=1e-12)
        assert h['sc2'][-1].data[0] == 0.0
        node.destroy_node()
    finally:
        for p in procs:
            p.send_signal(signal.SIGINT)
            p.communicate(timeout=30)


def test_closed_loop_example_controller_from_20_degrees(ros):
    """The example controller brings a 20 deg error below 0.1 deg and holds it (lockstep)."""
    q0 = quat.from_axis_angle((1.0, 1.0, 0.5), math.radians(20.0))
    node = rclpy.create_node('observer')
    err = []

    def on_att(m):
        q = (m.quaternion.x, m.quaternion.y, m.quaternion.z, m.quaternion.w)
        t = m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec
        err.append((t, math.degrees(quat.angle_between(q, quat.IDENTITY))))

    sim = start(node_cmd('lockstep:=true', 'rate_factor:=0.0', 'stop_after:=900.0',
                         'publish_rate:=2.0', 'initial.quaternion:=[%r,%r,%r,%r]' % q0,
                         params_file=SCENARIOS / 'leo_gyrostat.yaml'))
    ctl = None
    try:
        # the controller starts once the observer has the t = 0 sample (the lockstep node
        # republishes it every second until a command arrives)
        ex = SingleThreadedExecutor()
        ex.add_node(node)
        node.create_subscription(QuaternionStamped, 'attitude', on_att, QoSProfile(depth=1000))
        t0 = time.monotonic()
        while not err and time.monotonic() - t0 < 60:
            ex.spin_once(timeout_sec=0.1)
        ctl = start([sys.executable, '-m', 'attitude_sim.node.example_controller',
                     '--ros-args', '-p', 'inertia:=[100.0,0.0,0.0,0.0,120.0,0.0,0.0,0.0,80.0]'])
        t0 = time.monotonic()
        while sim.poll() is None and time.monotonic() - t0 < 300:
            ex.spin_once(timeout_sec=0.1)
        # what arrived before the node exited may still wait in this process's queue
        t1 = time.monotonic()
        while not (err and err[-1][0] >= 900.0 - 1e-6) and time.monotonic() - t1 < 5.0:
            ex.spin_once(timeout_sec=0.05)
        assert sim.returncode == 0
        assert err and err[-1][0] == pytest.approx(900.0)
        assert max(e for t, e in err if t < 5.0) > 19.0
        late = [e for t, e in err if t >= 400.0]
        assert late and max(late) < 0.1
        node.destroy_node()
    finally:
        for p in (sim, ctl):
            if p is not None:
                if p.poll() is None:
                    p.send_signal(signal.SIGINT)
                p.communicate(timeout=30)
