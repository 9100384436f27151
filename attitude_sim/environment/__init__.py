# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""The space environment: time and Earth rotation, the geomagnetic field, the Sun and eclipse."""
