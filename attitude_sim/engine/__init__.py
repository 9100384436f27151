# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The simulation engine: model, state, simulated time and command semantics, without ROS.

Simulated time advances only in integrator steps (``t = k dt``, never by the wall clock). The
node converts messages to the calls of :class:`Simulator` and :class:`Sample` back to messages.
One job a module:

- :mod:`.plant`: the :class:`Plant` interface, one class per model kind, chosen from the
  configuration by :func:`plant_of` (the registry ``PLANTS``);
- :mod:`.commands`: validity, plausibility limits, latency, hold and timeout of commands
  (:class:`Schedule`);
- :mod:`.sensing`: the enabled sensors and when each is due;
- :mod:`.undo`: undoing a publish period that commands drove out of bounds;
- :mod:`.conservation`: the quantity a run conserves and its drift;
- :mod:`.outputs`: what is published (:class:`Sample`, :func:`published`);
- :mod:`.simulator`: the :class:`Simulator` that steps them together.
"""

from attitude_sim.engine.commands import (  # noqa: F401
    CommandRejected, MAX_ROTATION_PER_STEP, Schedule)
from attitude_sim.engine.outputs import published, Sample  # noqa: F401
from attitude_sim.engine.plant import Plant, plant_of, PLANTS  # noqa: F401
from attitude_sim.engine.simulator import Simulator  # noqa: F401
