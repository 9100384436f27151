# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The Fast DDS profile of the lockstep: acknowledgements in a fraction of a millisecond.

``fastdds_lockstep.xml`` (package data) shortens the reliable writers' heartbeat to 0.2 ms
and makes readers answer it at once, so that ``Publisher.wait_for_all_acked`` returns as soon
as the readers have the samples (Fast DDS's default heartbeat is 3 s). Fast DDS reads the file
named by ``FASTRTPS_DEFAULT_PROFILES_FILE`` once per process, at the first participant: call
:func:`use_lockstep_profile` before the process's first ``rclpy.init``.
"""

import os

PROFILE = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'fastdds_lockstep.xml')
"""Path of the packaged profile."""
ENV_VARS = ('FASTRTPS_DEFAULT_PROFILES_FILE', 'FASTDDS_DEFAULT_PROFILES_FILE')
"""The variables Fast DDS reads a default profiles file from (a user's choice wins)."""


def use_lockstep_profile(env=os.environ) -> str | None:
    """Point ``FASTRTPS_DEFAULT_PROFILES_FILE`` at the profile unless one is set; return it."""
    if any(env.get(name) for name in ENV_VARS):
        return None
    env[ENV_VARS[0]] = PROFILE
    return PROFILE
