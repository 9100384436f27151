# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""Test-run isolation (own DDS domain, localhost only) and the ``ros`` fixture."""

import os
import random

import pytest

os.environ.setdefault('ROS_DOMAIN_ID', str(random.SystemRandom().randint(10, 99)))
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
