# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""attitude_sim: spacecraft attitude simulation after Wie, Space Vehicle Dynamics, Chapter 6."""

__version__ = '0.1.0'
