# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""In-process node tests: parameters, topics, commands, services, lockstep (launch-free)."""

import math

from attitude_sim import config as cfg
from attitude_sim.dynamics import invariants
from attitude_sim.kinematics import quaternion as quat
from attitude_sim.node.messages import LATCHED_TOPICS, STATE_TOPICS
from attitude_sim.node.sim_node import AttitudeSimNode, LATCHED_QOS
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import Vector3Stamped
import numpy as np
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.qos import qos_profile_sensor_data, QoSProfile
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Float64MultiArray
from std_srvs.srv import SetBool, Trigger

pytestmark = pytest.mark.ros

BASE = {
    'inertia': [120.0, 0.0, 0.0, 0.0, 100.0, 0.0, 0.0, 0.0, 80.0],
    'wheels.names': ['wx', 'wy', 'wz'],
    'wheels.axes': [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
    'wheels.spin_inertia': [0.05, 0.05, 0.05],
    'wheels.max_torque': [0.2, 0.2, 0.2],
    'wheels.max_momentum': [1.0, 1.0, 1.0],
    'integrator.dt': 0.1,
    'publish_rate': 10.0,
    'rate_factor': 0.0,
    'lockstep': True,
    'publish_clock': True,
}


class Harness:
    """A simulator node, a test node with subscriptions and publishers, one executor."""

    def __init__(self, **overrides):
        params = dict(BASE)
        params.update(overrides)
        self.node = AttitudeSimNode(parameter_overrides=[Parameter(k, value=v)
                                                         for k, v in params.items()])
        self.client = rclpy.create_node('test_client')
        self.received = {name: [] for name in STATE_TOPICS}
        self.received['/clock'] = []
        self.received['/diagnostics'] = []
        for name, t in STATE_TOPICS.items():
            self.client.create_subscription(t, name, self.received[name].append,
                                            QoSProfile(depth=1000))
        self.client.create_subscription(Clock, '/clock', self.received['/clock'].append,
                                        QoSProfile(depth=1000))
        for name, t in LATCHED_TOPICS.items():
            self.received[name] = []
            self.client.create_subscription(t, name, self.received[name].append, LATCHED_QOS)
        self.client.create_subscription(DiagnosticArray, '/diagnostics',
                                        self.received['/diagnostics'].append,
                                        QoSProfile(depth=100))
        self.cmd = self.client.create_publisher(Float64MultiArray, 'wheel_torque_cmd',
                                                QoSProfile(depth=100))
        self.cmd_be = self.client.create_publisher(Float64MultiArray, 'wheel_torque_cmd',
                                                   qos_profile_sensor_data)
        self.body_cmd = self.client.create_publisher(Vector3Stamped, 'body_torque_cmd',
                                                     QoSProfile(depth=10))
        self.ex = SingleThreadedExecutor()
        self.ex.add_node(self.node)
        self.ex.add_node(self.client)
        self.wait_for(lambda: self.cmd.get_subscription_count() > 0
                      and self.cmd_be.get_subscription_count() > 0
                      and all(p.get_subscription_count() > 0 for p in self.node._pubs.values()))

    def spin(self, n=20):
        """Process pending events (deliveries, callbacks) and let the node advance."""
        for _ in range(n):
            self.node.update()
            self.ex.spin_once(timeout_sec=0.01)

    def wait_for(self, cond, timeout=10.0):
        """Spin until cond() or fail after timeout (wall) seconds."""
        import time
        t0 = time.monotonic()
        while not cond():
            self.node.update()
            self.ex.spin_once(timeout_sec=0.01)
            assert time.monotonic() - t0 < timeout, 'timed out waiting'

    def command(self, values, publisher=None):
        """Publish a wheel command and wait until the node has handled it."""
        before = self.node.received_commands
        (publisher or self.cmd).publish(Float64MultiArray(data=[float(v) for v in values]))
        self.wait_for(lambda: self.node.received_commands > before
                      and self.node.pending_steps == 0)

    def wait_current(self, names):
        """Wait until each topic's latest message carries the node's current stamp."""
        def current(name):
            if not self.received[name]:
                return False
            st = self.received[name][-1].header.stamp
            return abs(st.sec + 1e-9 * st.nanosec - self.node.sim.t) < 1e-9
        self.wait_for(lambda: all(current(n) for n in names))

    def call(self, srv_type, name, request):
        """Call a service of the node and return the response."""
        cli = self.client.create_client(srv_type, name)
        assert cli.wait_for_service(timeout_sec=5.0)
        fut = cli.call_async(request)
        self.wait_for(fut.done)
        return fut.result()

    def close(self):
        """Destroy the nodes."""
        self.ex.shutdown()
        self.node.destroy_node()
        self.client.destroy_node()


@pytest.fixture
def harness(ros):
    """Yield a default lockstep harness."""
    h = Harness()
    yield h
    h.close()


def test_every_topic_type_stamp_and_frame(harness):
    """Every stamped topic arrives with sim-time stamps and its frame_id; /clock matches."""
    h = harness
    for _ in range(3):
        h.command([0.0, 0.0, 0.0])
    h.wait_current([n for n in STATE_TOPICS if n != 'wheel_momentum'])
    h.wait_for(lambda: h.received['/clock'] and h.received['/clock'][-1].clock.sec == 0
               and abs(h.received['/clock'][-1].clock.nanosec * 1e-9 - h.node.sim.t) < 1e-9)
    frames = {'attitude': 'lvlh', 'attitude_inertial': 'eci', 'attitude_rpy': 'lvlh',
              'body_rate': 'body', 'wheel_state': 'body', 'angular_momentum': 'eci',
              'imu': 'body'}
    for name, frame in frames.items():
        msg = h.received[name][-1]
        assert isinstance(msg, STATE_TOPICS[name])
        assert msg.header.frame_id == frame
        t = msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec
        assert t == pytest.approx(h.node.sim.t, abs=1e-9)
    stamps = [m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec for m in h.received['attitude']]
    # one publish period per lockstep command (the t = 0 sample predates the subscription)
    assert stamps[-3:] == pytest.approx([0.1, 0.2, 0.3], abs=1e-9)
    c = h.received['/clock'][-1].clock
    assert c.sec + 1e-9 * c.nanosec == pytest.approx(h.node.sim.t, abs=1e-9)
    js = h.received['wheel_state'][-1]
    assert list(js.name) == ['wx', 'wy', 'wz']
    assert len(h.received['wheel_momentum'][-1].data) == 3


def test_published_quaternions_unit_and_w_nonnegative_and_consistent(harness):
    """
    Quaternions: w >= 0, unit to 1e-12, attitude = q_NA^-1 attitude_inertial.

    As docs/conventions.md#quaternions and #frames define them.
    """
    h = harness
    for _ in range(5):
        h.command([0.05, -0.02, 0.01])
    h.wait_current(['attitude', 'attitude_inertial'])
    for m_a, m_i in zip(h.received['attitude'], h.received['attitude_inertial']):
        qa = (m_a.quaternion.x, m_a.quaternion.y, m_a.quaternion.z, m_a.quaternion.w)
        qi = (m_i.quaternion.x, m_i.quaternion.y, m_i.quaternion.z, m_i.quaternion.w)
        for q in (qa, qi):
            assert q[3] >= 0.0 and abs(quat.norm(q) - 1.0) < 1e-12
        t = m_a.header.stamp.sec + 1e-9 * m_a.header.stamp.nanosec
        q_NA = h.node.config.orbit.q_NA(t)
        assert quat.angle_between(quat.multiply(q_NA, qa), qi) < 1e-7


def test_wheel_momentum_ramps_at_commanded_torque(harness):
    """Momentum h = u t for a held torque below the limits (exact: RK4 integrates a constant)."""
    h = harness
    for _ in range(10):
        h.command([0.05, 0.0, -0.1])
    h.wait_current(['wheel_state'])
    h.wait_for(lambda: len(h.received['wheel_momentum']) >= 10
               and h.received['wheel_momentum'][-1].data[0] > 0.0499)
    data = h.received['wheel_momentum'][-1].data
    assert data[0] == pytest.approx(0.05 * 1.0, abs=1e-12)
    assert data[2] == pytest.approx(-0.1 * 1.0, abs=1e-12)
    effort = h.received['wheel_state'][-1].effort
    assert list(effort) == pytest.approx([0.05, 0.0, -0.1], abs=1e-15)


def test_command_with_sensor_data_qos_is_accepted(harness):
    """A best-effort (sensor-data QoS) publisher reaches the command subscription."""
    h = harness
    h.command([0.1, 0.0, 0.0], publisher=h.cmd_be)
    assert h.node.sim.u_cmd == (0.1, 0.0, 0.0)


def test_torque_and_momentum_saturation(harness):
    """|u| <= 0.2 N m; at |h| = 1 N m s no further increase; the applied torque is published."""
    h = harness
    h.command([5.0, 0.0, 0.0])
    assert h.node.sim.u_applied[0] == pytest.approx(0.2)
    for _ in range(60):  # 0.2 N m for 6 s would give 1.2 N m s: stops at 1.0
        h.command([5.0, 0.0, 0.0])
    assert h.node.sim.y[7] == pytest.approx(1.0, abs=1e-12)
    assert h.node.sim.u_applied[0] == 0.0
    assert h.node.sim.saturated[0]
    h.command([-5.0, 0.0, 0.0])  # decreasing |h| is allowed
    assert h.node.sim.u_applied[0] == pytest.approx(-0.2)


@pytest.mark.parametrize('bad', [
    [0.1, 0.2],                    # wrong length
    [0.1, 0.2, 0.3, 0.4],          # wrong length
    [float('nan'), 0.0, 0.0],
    [0.0, float('inf'), 0.0],
    [0.0, 0.0, -float('inf')],
])
def test_bad_wheel_command_rejected_counted_state_kept(ros, bad):
    """Bad commands never change the state or the held command; they are counted."""
    h = Harness(lockstep=False, start_paused=True)
    try:
        h.command([0.05, 0.0, 0.0])
        y_before, cmd_before = list(h.node.sim.y), h.node.sim.u_cmd
        h.command(bad)
        assert h.node.rejected_commands == 1
        assert h.node.sim.y == y_before and h.node.sim.u_cmd == cmd_before
        h.node.publish_diagnostics()
        h.wait_for(lambda: h.received['/diagnostics'])
        kv = {v.key: v.value for v in h.received['/diagnostics'][-1].status[0].values}
        assert kv['rejected_commands'] == '1'
    finally:
        h.close()


def test_body_torque_command_and_rejection(harness):
    """body_torque_cmd adds an external torque (dw = J^-1 tau dt); NaN is rejected."""
    h = harness
    m = Vector3Stamped()
    m.vector.x = 1.2
    h.body_cmd.publish(m)
    h.wait_for(lambda: h.node.sim.tau_cmd == (1.2, 0.0, 0.0))
    w0 = h.node.sim.y[4]
    h.command([0.0, 0.0, 0.0])
    # 1.2 N m on J'11 = 120 - 0.05 for 0.1 s (gyroscopic terms ~1e-9 here)
    assert h.node.sim.y[4] - w0 == pytest.approx(1.2 * 0.1 / 119.95, rel=1e-4)
    m.vector.y = float('nan')
    h.body_cmd.publish(m)
    h.wait_for(lambda: h.node.rejected_commands == 1)
    assert h.node.sim.tau_cmd == (1.2, 0.0, 0.0)


def test_command_timeout_drops_to_zero(ros):
    """command_timeout = 0.5 s: a command not renewed applies for 0.5 s, then zero."""
    h = Harness(lockstep=False, start_paused=True, command_timeout=0.5)
    try:
        h.command([0.1, 0.0, 0.0])
        for _ in range(10):
            h.call(Trigger, 'attitude_sim/step', Trigger.Request())
            h.spin(2)
        # held for t in [0, 0.5] (5 steps of 0.1 s), then zero
        assert h.node.sim.y[7] == pytest.approx(0.1 * 0.5, abs=1e-12)
        assert h.node.sim.u_applied == (0.0, 0.0, 0.0)
    finally:
        h.close()


def test_pause_step_reset_services(ros):
    """~/pause holds time, ~/step advances exactly one period, ~/reset restores the state."""
    h = Harness(lockstep=False, rate_factor=0.0)
    try:
        r = h.call(SetBool, 'attitude_sim/pause', SetBool.Request(data=True))
        assert r.success
        steps = h.node.sim.steps
        h.spin(20)
        assert h.node.sim.steps == steps
        h.command([0.1, 0.0, 0.0])
        r = h.call(Trigger, 'attitude_sim/step', Trigger.Request())
        assert r.success
        h.spin(5)
        assert h.node.sim.steps == steps + 1
        assert h.node.sim.y[7] != 0.0
        r = h.call(Trigger, 'attitude_sim/reset', Trigger.Request())
        assert r.success
        assert h.node.sim.y[7] == 0.0 and h.node.sim.u_cmd == (0.0, 0.0, 0.0)
        assert h.node.sim.steps == steps + 1  # simulated time does not jump back
        h.call(SetBool, 'attitude_sim/pause', SetBool.Request(data=False))
        h.spin(20)
        assert h.node.sim.steps > steps + 1
        r = h.call(Trigger, 'attitude_sim/step', Trigger.Request())
        assert not r.success  # stepping while running is refused, not ignored
    finally:
        h.close()


def test_start_paused_waits(ros):
    """start_paused: no advance until ~/pause false or ~/step."""
    h = Harness(lockstep=False, start_paused=True)
    try:
        h.spin(30)
        assert h.node.sim.steps == 0
    finally:
        h.close()


def _lockstep_run(commands):
    h = Harness()
    try:
        for c in commands:
            h.command(c)
        return list(h.node.sim.y)
    finally:
        h.close()


def test_lockstep_is_deterministic_bit_identical(ros):
    """Two lockstep runs fed the same command sequence give bit-identical states."""
    rng = np.random.default_rng(3)
    commands = [list(rng.uniform(-0.1, 0.1, 3)) for _ in range(25)]
    a = _lockstep_run(commands)
    b = _lockstep_run(commands)
    assert a == b
    assert a[7] != 0.0


def test_lockstep_command_wait_takes_body_then_wheel_command(harness):
    """
    The lockstep loop's command wait (between full spins) runs the commands' callbacks.

    A body torque command and a wheel command both waiting: the body command is taken first,
    so both act in the one period the wheel command drives (t 0 -> 0.1 s).
    """
    import time
    h = harness
    node = h.node
    tau = Vector3Stamped()
    tau.vector.x, tau.vector.y, tau.vector.z = 1e-3, -2e-3, 3e-3
    h.body_cmd.publish(tau)
    h.cmd.publish(Float64MultiArray(data=[0.01, -0.02, 0.03]))
    t0 = time.monotonic()
    while node.received_commands < 2:
        node._last_full_spin = time.monotonic()  # within the full-spin period: the lean wait
        node._spin(h.ex, 0.05)
        assert time.monotonic() - t0 < 10.0, 'commands not delivered'
    assert node._command_wait is not None
    assert node.sim.t == pytest.approx(0.1, abs=1e-12)   # one period, driven by the wheel cmd
    assert node.sim.tau_cmd == (1e-3, -2e-3, 3e-3)
    assert node.sim.tau_cmd_time == 0.0                  # received before that period
    assert node.sim.u_applied == pytest.approx((0.01, -0.02, 0.03), abs=0.0)


def test_lockstep_run_loop_serves_services_and_commands(ros):
    """node.run in lockstep: ~/step is answered and commands drive periods (another thread)."""
    import threading
    node = AttitudeSimNode(parameter_overrides=[Parameter(k, value=v) for k, v in BASE.items()])
    client = rclpy.create_node('test_step_client')
    ex_node, ex_client = SingleThreadedExecutor(), SingleThreadedExecutor()
    ex_node.add_node(node)
    ex_client.add_node(client)
    runner = threading.Thread(target=node.run, args=(ex_node,), daemon=True)
    runner.start()
    try:
        cli = client.create_client(Trigger, '~/step'.replace('~', '/attitude_sim'))
        assert cli.wait_for_service(timeout_sec=10.0)
        fut = cli.call_async(Trigger.Request())
        ex_client.spin_until_future_complete(fut, timeout_sec=10.0)
        assert fut.done() and fut.result().success
        pub = client.create_publisher(Float64MultiArray, 'wheel_torque_cmd', QoSProfile(depth=10))
        import time
        t0 = time.monotonic()
        while pub.get_subscription_count() == 0:
            ex_client.spin_once(timeout_sec=0.01)
            assert time.monotonic() - t0 < 10.0
        for k in range(5):
            before = node.received_commands
            pub.publish(Float64MultiArray(data=[0.0, 0.0, 0.0]))
            while node.received_commands == before:
                ex_client.spin_once(timeout_sec=0.01)
                assert time.monotonic() - t0 < 20.0, 'command not taken by the run loop'
        # the ~/step period and one period per command
        t1 = time.monotonic()
        while abs(node.sim.t - 0.6) > 1e-9:
            time.sleep(0.01)
            assert time.monotonic() - t1 < 5.0, f'at t = {node.sim.t}'
    finally:
        node.finished = True
        runner.join(timeout=10.0)
        ex_node.shutdown()
        ex_client.shutdown()
        node.destroy_node()
        client.destroy_node()
    assert not runner.is_alive()


def test_stop_after_finishes(ros):
    """stop_after: the node marks itself finished exactly at the requested simulated time."""
    h = Harness(lockstep=False, stop_after=2.0)
    try:
        h.wait_for(lambda: h.node.finished)
        assert h.node.sim.t == pytest.approx(2.0)
        n = h.node.sim.steps
        h.spin(10)
        assert h.node.sim.steps == n
    finally:
        h.close()


def test_jacobi_invariant_in_diagnostics(ros):
    """Idle wheels with gravity gradient: diagnostics report the Jacobi energy drift < 1e-9."""
    h = Harness(lockstep=False, stop_after=600.0,
                **{'initial.quaternion': [0.01, 0.02, -0.01, 1.0]})
    try:
        h.wait_for(lambda: h.node.finished, timeout=60)
        assert h.node.sim.invariant_name() == 'jacobi_energy'
        assert h.node.sim.invariant_drift() < 1e-9
        h.node.publish_diagnostics()
        h.wait_for(lambda: h.received['/diagnostics'])
        st = h.received['/diagnostics'][-1].status[0]
        kv = {v.key: v.value for v in st.values}
        assert kv['invariant'] == 'jacobi_energy'
        assert float(kv['invariant_relative_drift']) < 1e-9
    finally:
        h.close()


def test_physical_parameters_read_only_rate_factor_writable(ros):
    """Physical parameters are read-only; rate_factor can change and is validated."""
    h = Harness(lockstep=False, start_paused=True)
    try:
        for name, value in (('orbit.altitude', 600000.0), ('inertia', [1.0] * 9),
                            ('wheels.initial_momentum', [0.1, 0.0, 0.0]), ('lockstep', False)):
            res = h.node.set_parameters([Parameter(name, value=value)])
            assert not res[0].successful, name
        res = h.node.set_parameters([Parameter('rate_factor', value=-1.0)])
        assert not res[0].successful
        res = h.node.set_parameters([Parameter('rate_factor', value=5.0)])
        assert res[0].successful and h.node.rate_factor == 5.0
    finally:
        h.close()


@pytest.mark.parametrize('override,param', [
    ({'inertia': [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 3.0]}, 'inertia'),
    ({'inertia': [1.0, 0.2, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]}, 'inertia'),
    ({'inertia': [1.0, 2.0, 0.0, 2.0, 1.0, 0.0, 0.0, 0.0, 1.0]}, 'inertia'),
    ({'inertia': [1.0, 0.0, 0.0]}, 'inertia'),
    ({'wheels.axes': [1.0, 0.0, 0.0]}, 'wheels.axes'),
    ({'wheels.spin_inertia': [0.05, 0.05]}, 'wheels.spin_inertia'),
    ({'wheels.max_torque': [0.1]}, 'wheels.max_torque'),
    ({'integrator.dt': 0.03}, 'integrator.dt'),
    ({'integrator.dt': 0.0}, 'integrator.dt'),
    ({'initial.frame': 'ecef'}, 'initial.frame'),
    ({'initial.rate_frame': 'body'}, 'initial.rate_frame'),
    ({'initial.quaternion': [0.0, 0.0, 0.0, 0.0]}, 'initial.quaternion'),
    ({'integrator.method': 'euler'}, 'integrator.method'),
    ({'orbit.altitude': 'low'}, 'orbit.altitude'),
    ({'stop_after': 2 ** 53 + 1}, 'stop_after'),
    ({'publish_rate': -1.0}, 'publish_rate'),
])
def test_invalid_parameters_refuse_to_start(ros, override, param):
    """Each invalid parameter class raises ConfigError naming the parameter."""
    params = dict(BASE)
    params.update(override)
    with pytest.raises(cfg.ConfigError) as e:
        AttitudeSimNode(parameter_overrides=[Parameter(k, value=v) for k, v in params.items()])
    assert e.value.name == param
    assert f"'{param}'" in str(e.value) and '\n' not in str(e.value)


def test_missing_inertia_is_an_error_not_a_default(ros):
    """No silent physical default: a node without inertia refuses to start."""
    with pytest.raises(cfg.ConfigError, match='inertia'):
        AttitudeSimNode(parameter_overrides=[Parameter('rate_factor', value=0.0)])


def test_lvlh_initial_rate_holds_lvlh(ros):
    """initial.rate_frame lvlh with zero rate: omega^{B/N} = -n a2 and H along the normal."""
    h = Harness(gravity_gradient=False)
    try:
        n = h.node.config.orbit.rate
        assert h.node.sim.y[4:7] == pytest.approx([0.0, -n, 0.0], abs=1e-15)
        H = invariants.angular_momentum_N(h.node.sim.model, h.node.sim.y)
        assert math.isclose(invariants.norm3(H), (100.0 - 0.05) * n, rel_tol=1e-12)
    finally:
        h.close()


@pytest.mark.parametrize('names', [['wx', 'wy', 'wz'], [], ['pitch_wheel']])
def test_fast_cdr_packing_equals_rclpy_messages(names):
    """Directly packed CDR decodes (rclpy) to exactly the topics' messages, of exact length."""
    from attitude_sim.engine import Sample
    from attitude_sim.cdr.fastcdr import StatePacker
    from attitude_sim.node.messages import clock_message
    from state_messages import StateMessages
    from attitude_sim.cdr.exact import payload_length
    from rclpy.serialization import deserialize_message
    n = len(names)
    s = Sample(t=12.3456789, q_NB=(0.1, 0.2, 0.3, 0.9), q_AB=(0.01, -0.02, 0.03, 0.99),
               rpy=(0.1, 0.2, 0.3), omega_BN_B=(1e-3, -2e-3, 3e-3),
               omega_BA_B=(2e-3, -1e-3, 4e-3),
               h=tuple(0.1 * i for i in range(n)), wheel_angle=tuple(1.0 + i for i in range(n)),
               wheel_speed=tuple(2.0 + i for i in range(n)),
               u_applied=tuple(0.01 * i for i in range(n)), H_N=(4.0, 5.0, 6.0),
               saturated=(False,) * n)
    packed = StatePacker(names).pack(s, clock=True)
    expected = dict(StateMessages(names).fill(s))
    expected['/clock'] = clock_message(s.t)
    assert set(packed) == set(expected)
    for name, msg in expected.items():
        assert deserialize_message(packed[name], type(msg)) == msg, name
        assert len(packed[name]) == payload_length(msg), name


def _kv(status):
    return {v.key: v.value for v in status.values}


def test_body_rate_lvlh_is_omega_BA_in_body_axes(ros):
    """body_rate_lvlh = omega^{B/N} - C^{B/A} (0, -n, 0) (6.138), from the same-stamp topics."""
    h = Harness(**{'initial.quaternion': [0.3, -0.2, 0.1, 0.9],
                   'initial.body_rate': [0.01, -0.02, 0.005], 'initial.rate_frame': 'lvlh'})
    try:
        for _ in range(20):
            h.command([0.02, -0.01, 0.03])
        h.wait_current(['attitude', 'body_rate', 'body_rate_lvlh'])
        n = h.node.config.orbit.rate
        by_stamp = {}
        for name in ('attitude', 'body_rate', 'body_rate_lvlh'):
            for m in h.received[name]:
                by_stamp.setdefault((m.header.stamp.sec, m.header.stamp.nanosec), {})[name] = m
        checked = 0
        for key, group in by_stamp.items():
            if len(group) < 3:
                continue
            assert group['body_rate_lvlh'].header.frame_id == 'body'
            q = group['attitude'].quaternion
            x, y, z, w = q.x, q.y, q.z, q.w
            # C^{B/A} = R(q_AB)^T written out (independent of the quaternion module)
            r = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                          [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                          [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
            v = group['body_rate'].vector
            expected = np.array([v.x, v.y, v.z]) - r.T @ np.array([0.0, -n, 0.0])
            got = group['body_rate_lvlh'].vector
            # 1e-15 rad/s: a few roundings of rates of 2e-2 rad/s (unit-norm q to 1e-12)
            assert np.max(np.abs(np.array([got.x, got.y, got.z]) - expected)) < 1e-15
            checked += 1
        assert checked >= 10
    finally:
        h.close()
    # at t = 0 an lvlh initial rate comes back as given (to rounding)
    h0 = Harness(**{'initial.body_rate': [0.01, -0.02, 0.005], 'initial.rate_frame': 'lvlh'})
    try:
        s = h0.node.sim.sample()
        assert s.omega_BA_B == pytest.approx((0.01, -0.02, 0.005), abs=1e-17)
    finally:
        h0.close()


def test_latched_orbit_and_wheel_set_reach_a_late_subscriber(ros):
    """The orbit and wheel_set descriptions are latched: a late subscriber gets them, exact."""
    h = Harness(**{'wheels.axes': [2.0, 0.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 3.0],
                   'orbit.altitude': 700000.0, 'orbit.inclination': 0.9,
                   'orbit.raan': 0.3, 'orbit.arg_latitude': -1.2})
    try:
        for _ in range(5):
            h.command([0.01, 0.0, 0.0])
        late = {name: [] for name in LATCHED_TOPICS}
        for name, t in LATCHED_TOPICS.items():
            h.client.create_subscription(t, name, late[name].append, LATCHED_QOS)
        h.wait_for(lambda: all(late.values()))
        h.spin(20)
        assert [len(v) for v in late.values()] == [1, 1]
        orbit = late['orbit'][0]
        assert orbit.header.frame_id == 'eci' and orbit.header.stamp.sec == 0
        st = orbit.status[0]
        assert st.name == 'orbit' and 'a3 toward the Earth' in st.message
        kv = {k: float(v) for k, v in _kv(st).items()}
        r = 6378137.0 + 700000.0
        assert kv['radius'] == r
        assert kv['rate'] == math.sqrt(3.986004418e14 / r ** 3)  # exact: repr round-trips
        assert kv['period'] == 2 * math.pi / kv['rate']
        assert (kv['inclination'], kv['raan'], kv['arg_latitude']) == (0.9, 0.3, -1.2)
        ws = late['wheel_set'][0]
        assert ws.header.frame_id == 'body'
        assert [s.name for s in ws.status] == ['wx', 'wy', 'wz']
        axes = [[float(_kv(s)[k]) for k in ('axis_x', 'axis_y', 'axis_z')] for s in ws.status]
        assert axes == [[1.0, 0.0, 0.0], [0.0, 1 / math.sqrt(2.0), 1 / math.sqrt(2.0)],
                        [0.0, 0.0, 1.0]]
        assert [float(_kv(s)['spin_inertia']) for s in ws.status] == [0.05] * 3
        assert [float(_kv(s)['max_torque']) for s in ws.status] == [0.2] * 3
        assert [float(_kv(s)['max_momentum']) for s in ws.status] == [1.0] * 3
        assert [int(_kv(s)['index']) for s in ws.status] == [0, 1, 2]
    finally:
        h.close()


def test_wheel_momentum_follows_from_stamped_topics_and_wheel_set(harness):
    """h_i = Js_i (Omega_i + g_i . omega) from wheel_state, body_rate, wheel_set: exact."""
    h = harness
    for _ in range(10):
        h.command([0.05, -0.03, 0.02])
    h.wait_current(['wheel_state', 'body_rate'])
    h.wait_for(lambda: h.received['wheel_set'] and len(h.received['wheel_momentum']) >= 10)
    ws = h.received['wheel_set'][0]
    g = np.array([[float(_kv(s)[k]) for k in ('axis_x', 'axis_y', 'axis_z')] for s in ws.status])
    js = np.array([float(_kv(s)['spin_inertia']) for s in ws.status])
    rates = {(m.header.stamp.sec, m.header.stamp.nanosec): m.vector
             for m in h.received['body_rate']}
    # wheel_momentum (unstamped) is published right after wheel_state of the same sample
    states = h.received['wheel_state'][-10:]
    momenta = h.received['wheel_momentum'][-10:]
    for st, hm in zip(states, momenta):
        v = rates[(st.header.stamp.sec, st.header.stamp.nanosec)]
        derived = js * (np.array(st.velocity) + g @ np.array([v.x, v.y, v.z]))
        # 1e-15 N m s: h ~ 0.05, one rounding of Omega = h/Js - g.omega and back
        assert np.max(np.abs(derived - np.array(hm.data))) < 1e-15


def test_two_commands_before_an_update_each_drive_their_own_period(harness):
    """Lockstep: one period per command, with that command, even if both arrive together."""
    h = harness
    h.cmd.publish(Float64MultiArray(data=[0.1, 0.0, 0.0]))
    h.cmd.publish(Float64MultiArray(data=[0.0, 0.0, -0.05]))
    import time
    t0 = time.monotonic()
    while h.node.received_commands < 2:   # no node.update() in between
        h.ex.spin_once(timeout_sec=0.01)
        assert time.monotonic() - t0 < 10.0
    assert h.node.sim.steps == 2 and h.node.pending_steps == 0
    # exact: RK4 integrates the constant torque of each 0.1 s period exactly
    assert h.node.sim.y[7] == pytest.approx(0.1 * 0.1, abs=1e-15)
    assert h.node.sim.y[9] == pytest.approx(-0.05 * 0.1, abs=1e-15)


def test_lockstep_heartbeat_is_published_but_not_recorded(ros, tmp_path, monkeypatch):
    """A controller joining late: the t = 0 sample is republished, yet recorded only once."""
    import time
    from attitude_sim.node import pacing
    from attitude_sim.check import reader
    monkeypatch.setattr(pacing, 'LOCKSTEP_HEARTBEAT', 0.05)
    h = Harness(**{'record.path': str(tmp_path / 'late')})
    try:
        t0 = time.monotonic()
        while time.monotonic() - t0 < 0.8:  # nobody answers: ~15 heartbeats of t = 0
            h.spin(1)
        assert h.node.heartbeats >= 5
        h.wait_for(lambda: len([m for m in h.received['attitude']
                                if m.header.stamp.nanosec == 0]) >= 5)
        for _ in range(5):  # the controller joins
            h.command([0.01, 0.0, 0.0])
        h.spin(5)
        assert h.node.sim.steps == 5
    finally:
        h.node.finish()
        h.close()
    rec = reader.read(str(tmp_path / 'late'))
    for topic in ('/attitude', '/body_rate', '/clock', '/wheel_state'):
        stamps = [t for t, _ in rec.messages[topic]]
        assert stamps == [int(round(k * 1e8)) for k in range(6)], topic


def _sim_time_fsw(period):
    """Make an FSW on sim time: a create_timer answers with a wheel command every period."""
    fsw = rclpy.create_node('timer_fsw', parameter_overrides=[
        Parameter('use_sim_time', value=True)])
    pub = fsw.create_publisher(Float64MultiArray, 'wheel_torque_cmd', QoSProfile(depth=10))
    fsw.sent = []

    def tick():
        fsw.sent.append(fsw.get_clock().now().nanoseconds)
        pub.publish(Float64MultiArray(data=[0.001, 0.0, 0.0]))
    fsw.create_timer(period, tick)
    return fsw, pub


@pytest.mark.parametrize('timeout', [0.0, 0.3])
def test_lockstep_timeout_unblocks_an_fsw_on_sim_time_timers(ros, timeout):
    """Timer-driven FSW with use_sim_time: deadlock at lockstep_timeout 0, runs with 0.3 s."""
    import time
    h = Harness(lockstep_timeout=timeout)
    fsw, pub = _sim_time_fsw(0.1)
    h.ex.add_node(fsw)
    try:
        h.wait_for(lambda: pub.get_subscription_count() > 0)
        t0 = time.monotonic()
        limit = 2.0 if timeout == 0.0 else 30.0
        while time.monotonic() - t0 < limit and h.node.sim.t < 3.0 - 1e-9:
            h.spin(1)
        print(f'lockstep_timeout {timeout}: t = {h.node.sim.t:.1f} s after '
              f'{time.monotonic() - t0:.2f} s wall, {len(fsw.sent)} FSW commands, '
              f'{h.node.lockstep_timeouts} timeouts')
        if timeout == 0.0:
            # the FSW's timer waits for /clock to reach 0.1 s, the node for a command
            assert fsw.sent == [] and h.node.sim.t == 0.0
        else:
            assert h.node.sim.t == pytest.approx(3.0)
            # after the first timeout the FSW's timer answers every sample (a few more
            # timeouts only if a load spike delays an answer past 0.3 s)
            assert h.node.lockstep_timeouts <= 3
            assert h.node.received_commands == len(fsw.sent)
            # every period was advanced by exactly one answer or one timeout
            assert h.node.received_commands + h.node.lockstep_timeouts == h.node.sim.steps
    finally:
        h.ex.remove_node(fsw)
        fsw.destroy_node()
        h.close()


def _q(m):
    return np.array([m.x, m.y, m.z, m.w])


def _v(m):
    return np.array([m.x, m.y, m.z])


def test_initial_conditions_set_at_run_time_applied_by_reset(harness):
    """Several initial conditions without a restart: set initial.*, call ~/reset, check."""
    h = harness
    cases = [
        # frame, quaternion, rate frame, rate
        ('lvlh', [0.1, -0.2, 0.3, 0.9], 'lvlh', [0.01, -0.002, 0.003]),
        ('eci', [0.5, 0.5, -0.5, 0.5], 'eci', [0.0, 0.02, -0.01]),
        ('lvlh', [0.0, 0.0, 0.0, -1.0], 'eci', [0.0, 0.0, 0.0]),
    ]
    for frame, q, rate_frame, rate in cases:
        for _ in range(3):
            h.command([0.02, 0.0, -0.01])
        y_before = list(h.node.sim.y)
        res = h.node.set_parameters([Parameter('initial.frame', value=frame),
                                     Parameter('initial.quaternion', value=q),
                                     Parameter('initial.rate_frame', value=rate_frame),
                                     Parameter('initial.body_rate', value=rate)])
        assert all(r.successful for r in res)
        assert h.node.sim.y == y_before  # applied by ~/reset only
        t = h.node.sim.t
        assert h.call(Trigger, 'attitude_sim/reset', Trigger.Request()).success
        assert h.node.sim.t == t  # time keeps running
        h.wait_current(['attitude', 'attitude_inertial', 'body_rate', 'body_rate_lvlh'])
        qn = np.array(q) / np.linalg.norm(q)
        qn = qn if qn[3] >= 0 else -qn
        got_q = _q(h.received['attitude' if frame == 'lvlh' else 'attitude_inertial'][-1]
                   .quaternion)
        # 1e-12: the quaternion product with q_NA(t) and back, unit norm to 1e-12
        assert np.max(np.abs(got_q - qn)) < 1e-12
        got_w = _v(h.received['body_rate_lvlh' if rate_frame == 'lvlh' else 'body_rate'][-1]
                   .vector)
        # 1e-15 rad/s: omega^{A/N} (n ~ 1e-3) added at reset and subtracted when published,
        # a few roundings of rates <= 2e-2 rad/s
        assert np.max(np.abs(got_w - np.array(rate))) < 1e-15
        assert list(h.node.sim.y[7:10]) == [0.0, 0.0, 0.0] and h.node.sim.u_cmd == (0.0, 0.0, 0.0)


@pytest.mark.parametrize('name,value,rule', [
    ('initial.quaternion', [0.0, 0.0, 0.0, 0.0], 'non-zero norm'),
    ('initial.quaternion', [0.0, 0.0, 1.0], 'must have 4 elements'),
    ('initial.quaternion', [0.0, 0.0, float('nan'), 1.0], 'finite'),
    ('initial.frame', 'ecef', "'lvlh' or 'eci'"),
    ('initial.rate_frame', 'body', "'lvlh' or 'eci'"),
    ('initial.body_rate', [0.1, 0.0], 'must have 3 elements'),
    ('initial.body_rate', [0.1, float('inf'), 0.0], 'finite'),
])
def test_invalid_initial_conditions_rejected_with_reason(harness, name, value, rule):
    """An invalid initial.* is refused with the rule; the value and the next reset keep."""
    h = harness
    before = h.node.get_parameter(name).value
    res = h.node.set_parameters([Parameter(name, value=value)])
    assert not res[0].successful
    assert f"'{name}'" in res[0].reason and rule in res[0].reason
    after = h.node.get_parameter(name).value
    assert list(after) == list(before) if isinstance(before, (list, tuple)) or hasattr(
        before, 'tolist') else after == before
    h.command([0.05, 0.0, 0.0])
    assert h.call(Trigger, 'attitude_sim/reset', Trigger.Request()).success
    assert h.node.sim.y == h.node.sim.initial_state(h.node.sim.t)
    assert h.node.sim.y[4:7] == pytest.approx([0.0, -h.node.config.orbit.rate, 0.0], abs=1e-18)
