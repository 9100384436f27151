# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""The node's own figures: period errors without paused time, /diagnostics says why it warns."""

import time

from attitude_sim.node.sim_node import AttitudeSimNode
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from std_srvs.srv import SetBool

pytestmark = pytest.mark.ros

RIGID = {'inertia': [100.0, 0.0, 0.0, 0.0, 120.0, 0.0, 0.0, 0.0, 80.0], 'publish_rate': 20.0,
         'integrator.dt': 0.05}


def _node(**params):
    return AttitudeSimNode(parameter_overrides=[Parameter(k, value=v) for k, v in
                                                dict(RIGID, **params).items()])


def _run(node, ex, seconds):
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        wait = node.update()
        ex.spin_once(timeout_sec=min(max(wait, 0.0), 0.01))


def test_paused_time_is_no_period_error(ros):
    """
    Real time (20 Hz) with a 1 s pause in the middle: no period error near the pause's length.

    The pause once counted as one period error as long as the pause (42 s reported). The bound
    0.5 s is far above any scheduling jitter of a 50 ms period and far below the 1 s paused.
    """
    node = _node(rate_factor=1.0)
    client = rclpy.create_node('pause_client')
    pause = client.create_client(SetBool, 'attitude_sim/pause')
    ex = SingleThreadedExecutor()
    ex.add_node(node)
    ex.add_node(client)
    try:
        assert pause.wait_for_service(timeout_sec=10.0)
        _run(node, ex, 0.6)
        for flag, seconds in ((True, 1.0), (False, 0.6)):
            future = pause.call_async(SetBool.Request(data=flag))
            ex.spin_until_future_complete(future, timeout_sec=5.0)
            assert future.result().success
            _run(node, ex, seconds)
        pacing = node.pacing_summary()
        assert pacing is not None and pacing['periods'] >= 10
        assert pacing['max'] < 0.5, pacing
    finally:
        ex.shutdown()
        client.destroy_node()
        node.destroy_node()


def test_diagnostics_warn_names_the_reason_and_the_determinism(ros):
    """A rejected command makes WARN with the count in the message; lockstep_timeout: 'no'."""
    node = _node(lockstep=True, lockstep_timeout=0.05, rate_factor=0.0, publish_clock=True)
    ex = SingleThreadedExecutor()
    ex.add_node(node)
    got = []
    try:
        from diagnostic_msgs.msg import DiagnosticArray
        from std_msgs.msg import Float64MultiArray
        node.create_subscription(DiagnosticArray, '/diagnostics', got.append, 10)
        node._on_wheel_cmd(Float64MultiArray(data=[float('nan')]))   # rigid body: wrong length
        _run(node, ex, 0.3)
        node.publish_diagnostics()
        _run(node, ex, 0.2)
        status = got[-1].status[0]
        values = {kv.key: kv.value for kv in status.values}
        assert status.level == b'\x01', status.message     # WARN
        assert '1 commands rejected' in status.message
        assert 'not reproducible: lockstep_timeout advanced' in status.message
        assert values['deterministic'].startswith('no: lockstep_timeout 0.05 s (wall clock)')
        assert status.name == 'attitude_sim: simulation'
    finally:
        ex.shutdown()
        node.destroy_node()
