# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""Command-line plumbing shared by the executables: the ``--ros-args`` part, checked once."""

import re
import sys

import rclpy
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy


def non_ros_args(argv, program):
    """
    Return ``argv`` without its ROS arguments (``rclpy.utilities.remove_ros_args``).

    Malformed ROS arguments (a params file that cannot be opened or parsed, a ``-p`` rule that
    does not parse) stop the program here, before anything starts: one line on stderr naming
    the argument and what is wrong, then exit 2, as for invalid parameters.
    """
    try:
        return rclpy.utilities.remove_ros_args(list(argv))
    except _rclpy.RCLInvalidROSArgsError as e:
        # rcl appends the C source positions (", at /project/src/...c:NNN"): not for users
        why = re.sub(r', at [^,]*:\d+', '', str(e)).strip()
        print(f'{program}: invalid ROS arguments: {why}', file=sys.stderr)
        raise SystemExit(2) from None
