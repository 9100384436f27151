# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""The Fast DDS profile of the lockstep (fast acknowledgements), loaded through the environment."""

import os
import pathlib

PROFILE = str(pathlib.Path(__file__).with_name('fastdds_lockstep.xml'))
"""The packaged profile: writer heartbeat 0.2 ms, reader heartbeat response delay 0."""
ENV_NAMES = ('FASTRTPS_DEFAULT_PROFILES_FILE', 'FASTDDS_DEFAULT_PROFILES_FILE')
ENV_VARS = ENV_NAMES


def use_lockstep_profile(env=os.environ):
    """
    Point Fast DDS at :data:`PROFILE` unless a profile file is already set; return its path.

    Must run before the process's first ``rclpy.init`` (Fast DDS reads the file once). A
    profile the user set is left alone (None is returned): acknowledgements then follow it.
    """
    if any(env.get(name) for name in ENV_NAMES):
        return None
    env[ENV_NAMES[0]] = str(PROFILE)
    return str(PROFILE)
