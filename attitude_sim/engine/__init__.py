# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The simulation engine: model, state, simulated time and command semantics, without ROS.

Simulated time advances only in integrator steps (``t = k dt``, never by the wall clock). The
node converts messages to the calls of :class:`Simulator` and :class:`Sample` back to messages.
"""

from attitude_sim.engine.simulator import (  # noqa: F401
    CommandRejected, MAX_ROTATION_PER_STEP, published, Sample, Simulator)
