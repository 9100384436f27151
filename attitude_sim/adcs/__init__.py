# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""A small reference ADCS, ROS-free: its control laws, its modes and the controller."""
