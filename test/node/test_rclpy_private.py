# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
What attitude_sim.node.rclpy_private relies on in rclpy still holds (a point release may not).

Each wrapped private use is exercised as the package uses it (the wait set, the wait and the
take together), each test on an rclpy Context of its own, initialized and shut down there: a
change of rclpy fails here, by name, before it shows as a node that hangs or publishes
something else.
"""

import time

from attitude_sim.node import rclpy_private
import pytest
import rclpy
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile
from rclpy.serialization import deserialize_message, serialize_message
from rclpy.utilities import remove_ros_args
from std_msgs.msg import Float64MultiArray, String

pytestmark = pytest.mark.ros

QOS = QoSProfile(depth=10)
WAIT = 10.0   # wall seconds allowed for a match or a delivery on this machine


@pytest.fixture
def context():
    """Yield an initialized rclpy Context of the test's own; shut it down after."""
    ctx = Context()
    rclpy.init(context=ctx)
    try:
        yield ctx
    finally:
        rclpy.try_shutdown(context=ctx)


def _matched(pub, count=1):
    """Wait until ``pub`` has ``count`` subscriptions matched (DDS discovery)."""
    end = time.monotonic() + WAIT
    while pub.get_subscription_count() < count:
        assert time.monotonic() < end, f'no subscription matched on {pub.topic_name}'
        time.sleep(0.01)


def test_rcl_error_is_what_a_publish_raises_on_a_context_shut_down():
    """Publishing into a context shut down raises RCLError, a RuntimeError (the loops' stop)."""
    assert issubclass(rclpy_private.RCLError, RuntimeError)
    ctx = Context()
    rclpy.init(context=ctx)
    try:
        node = rclpy.create_node('private_rcl_error', context=ctx)
        publish = rclpy_private.raw_publisher(node.create_publisher(String, 'rcl_error', QOS))
        ctx.shutdown()
        with pytest.raises(rclpy_private.RCLError):
            publish(serialize_message(String(data='late')))
    finally:
        rclpy.try_shutdown(context=ctx)


def test_invalid_ros_args_error_is_what_remove_ros_args_raises():
    """A -p rule that does not parse raises RCLInvalidROSArgsError (cli.non_ros_args)."""
    assert issubclass(rclpy_private.RCLInvalidROSArgsError, rclpy_private.RCLError)
    with pytest.raises(rclpy_private.RCLInvalidROSArgsError, match='-p bad'):
        remove_ros_args(['prog', '--ros-args', '-p', 'bad'])
    assert remove_ros_args(['prog', 'x', '--ros-args', '-p', 'a:=1']) == ['prog', 'x']


def test_parameter_overrides_hold_every_override_declared_or_not(tmp_path):
    """Params file, -p rules and parameter_overrides, undeclared too, by name, with values."""
    params = tmp_path / 'params.yaml'
    params.write_text('/**:\n  ros__parameters:\n    from_file: [1.0, 2.5]\n    both: 1.0\n'
                      'other_node:\n  ros__parameters:\n    elsewhere: 7\n')
    ctx = Context()
    rclpy.init(context=ctx, args=['prog', '--ros-args', '--params-file', str(params),
                                  '-p', 'from_rule:=abc', '-p', 'both:=2.0',
                                  '-p', 'other_node:not_mine:=1'])
    try:
        node = rclpy.create_node('private_overrides', context=ctx, parameter_overrides=[
            Parameter('in_process', value=3), Parameter('both', value=4.0)])
        overrides = rclpy_private.parameter_overrides(node)
        assert set(overrides) >= {'from_file', 'from_rule', 'both', 'in_process'}
        assert 'elsewhere' not in overrides and 'not_mine' not in overrides
        assert all(isinstance(p, Parameter) and p.name == n for n, p in overrides.items())
        assert list(overrides['from_file'].value) == [1.0, 2.5]
        assert overrides['from_rule'].value == 'abc'
        assert overrides['in_process'].value == 3
        assert overrides['both'].value == 4.0   # parameter_overrides win over the command line
        # what a declaration takes, and still there once declared
        assert node.declare_parameter('from_rule', 'default').value == 'abc'
        assert rclpy_private.parameter_overrides(node)['from_rule'].value == 'abc'
        node.destroy_node()
    finally:
        rclpy.try_shutdown(context=ctx)


def test_raw_publisher_sends_the_bytes_as_given(context):
    """raw_publisher's bytes arrive unchanged, as Publisher.publish(bytes) sends them too."""
    node = rclpy.create_node('private_raw_publisher', context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    try:
        pub = node.create_publisher(Float64MultiArray, 'raw_bytes', QOS)
        raw, typed = [], []
        node.create_subscription(Float64MultiArray, 'raw_bytes', raw.append, QOS, raw=True)
        node.create_subscription(Float64MultiArray, 'raw_bytes', typed.append, QOS)
        _matched(pub, 2)
        data = serialize_message(Float64MultiArray(data=[0.1, -2.0, 1e-300]))
        rclpy_private.raw_publisher(pub)(data)
        pub.publish(data)   # the public alternative
        end = time.monotonic() + WAIT
        while (len(raw) < 2 or len(typed) < 2) and time.monotonic() < end:
            executor.spin_once(timeout_sec=0.05)
        assert raw == [data, data]
        assert [list(m.data) for m in typed] == [[0.1, -2.0, 1e-300]] * 2
    finally:
        executor.remove_node(node)
        executor.shutdown()
        node.destroy_node()


def test_wait_for_subscriptions_and_take_message(context):
    """The wait set waits (seconds), reports the ready subscriptions in order; take takes one."""
    node = rclpy.create_node('private_wait_set', context=context)
    try:
        pub_a = node.create_publisher(String, 'wait_a', QOS)
        pub_b = node.create_publisher(Float64MultiArray, 'wait_b', QOS)
        sub_a = node.create_subscription(String, 'wait_a', lambda m: None, QOS)
        sub_b = node.create_subscription(Float64MultiArray, 'wait_b', lambda m: None, QOS,
                                         raw=True)
        subs = (sub_a, sub_b)
        wait_set = rclpy_private.subscription_wait_set(context, len(subs))
        _matched(pub_a)
        _matched(pub_b)

        t0 = time.monotonic()
        assert rclpy_private.wait_for_subscriptions(wait_set, subs, 0.2) == []
        assert 0.15 <= time.monotonic() - t0 < WAIT   # the timeout is in seconds
        assert rclpy_private.take_message(sub_a) is None

        data = serialize_message(Float64MultiArray(data=[1.0, 2.0]))
        pub_b.publish(data)
        ready = rclpy_private.wait_for_subscriptions(wait_set, subs, WAIT)
        assert ready == [sub_b]
        assert rclpy_private.take_message(sub_b) == data   # raw: the bytes as published
        assert rclpy_private.take_message(sub_b) is None
        assert rclpy_private.take_message(sub_a) is None

        pub_a.publish(String(data='one'))
        pub_b.publish(data)
        end = time.monotonic() + WAIT
        ready = []
        while len(ready) < 2 and time.monotonic() < end:   # the two may arrive apart
            ready = rclpy_private.wait_for_subscriptions(wait_set, subs, 0.05)
        assert ready == [sub_a, sub_b]   # in the order given, the wait set reused
        got = rclpy_private.take_message(sub_a)
        assert isinstance(got, String) and got.data == 'one'
        assert deserialize_message(rclpy_private.take_message(sub_b),
                                   Float64MultiArray).data.tolist() == [1.0, 2.0]
        assert rclpy_private.wait_for_subscriptions(wait_set, subs, 0.0) == []
    finally:
        node.destroy_node()
