# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The offline checker: read a recording and hold it to the book (no rclpy, no ROS messages).

:mod:`.reader` (MCAP to messages), :mod:`.verdict` (a row of the table), :mod:`.checker`
(``attitude_sim_check``), :mod:`.laws`, :mod:`.sensor_checks`, :mod:`.report`.
"""
