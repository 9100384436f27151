# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""Test-run isolation (a leased DDS domain of its own, localhost only), the ``ros`` fixture."""

import os

from attitude_sim import domains
import pytest

# the test run takes a ROS domain of its own, whatever the shell has exported (a developer's
# own nodes may run there): leased like a Simulation's (attitude_sim.domains), held until the
# run ends, so that concurrent test runs, simulations and campaign cases on this machine never
# share one; the nodes the tests start inherit it
_LEASE = domains.DomainLease(*domains.domain_range(), wait=600.0, spread=True)
os.environ['ROS_DOMAIN_ID'] = str(_LEASE.acquire())
os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'


@pytest.fixture
def ros():
    """
    Init and shut down rclpy's default context around one test (Jazzy: no context manager).

    The node tests build nodes and executors on the default context; rclpy is imported here,
    not at the top, so that the tests without ROS stay ROS-free.
    """
    import rclpy
    rclpy.init()
    try:
        yield
    finally:
        rclpy.shutdown()


# `make test-fast` (ATTITUDE_SIM_TEST_FAST=1) runs the tests marked neither ros, tools nor slow,
# each with an RMW name that does not exist: a node started by such a test in a child process
# fails (rcl exits at load, naming the RMW), and so does rclpy.init in this process (the fixture
# below), so the markers cannot drift from what a test does. rclpy is loaded here, before the
# name is set: rcl checks it when its library loads
FAST = os.environ.get('ATTITUDE_SIM_TEST_FAST') == '1'
NO_ROS_RMW = 'rmw_none_in_make_test_fast'
if FAST:
    import rclpy.context  # noqa: F401


@pytest.fixture(autouse=True)
def _no_ros_unless_marked(request, monkeypatch):
    """Under ``make test-fast``: a test that initialises rclpy fails, naming the marker."""
    if not FAST:
        yield
        return
    import rclpy  # noqa: F811 - loaded above; the name is bound here

    def refuse(*args, **kwargs):
        pytest.fail(f'{request.node.nodeid} initialises rclpy: mark it ros', pytrace=False)

    monkeypatch.setenv('RMW_IMPLEMENTATION', NO_ROS_RMW)
    monkeypatch.setattr(rclpy, 'init', refuse)
    monkeypatch.setattr(rclpy.context.Context, 'init', refuse)
    yield


@pytest.fixture
def help_env():
    """
    Return the environment of a child that loads rclpy but refuses rclpy.init (``--help``).

    Under ``make test-fast`` the RMW name is restored for it: such a child guards rclpy.init
    itself, and rcl's check at load would stop it before it could.
    """
    env = dict(os.environ)
    if env.get('RMW_IMPLEMENTATION') == NO_ROS_RMW:
        del env['RMW_IMPLEMENTATION']
    return env
