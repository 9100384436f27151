# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""Test-run isolation: every run gets its own DDS domain and stays on localhost."""

import os
import random

os.environ.setdefault('ROS_DOMAIN_ID', str(random.SystemRandom().randint(10, 99)))
os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
