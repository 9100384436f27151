# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The offline checker: read a recording and hold it to the book (no rclpy, no ROS messages).

:mod:`.reader` (MCAP to messages), :mod:`.verdict` (a row of the table), :mod:`.context` (a
recording with its configuration, plant and arrays), :mod:`.universal`, :mod:`.laws`,
:mod:`.book`, :mod:`.sensor_checks` and :mod:`.reference` (the checks), :mod:`.table` (the
printed table), :mod:`.checker` (``run_checks`` and ``attitude_sim_check``), :mod:`.report`.
"""
