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
