# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
In-process FSW entry points for campaigns (``fsw: {python: 'module:function'}``).

An entry point is called as ``function(sim, **parameters)`` with the case's
:class:`attitude_sim.testing.Simulation` (lockstep, its own rclpy Context and ROS domain) and
the campaign's ``fsw.parameters`` (dispersed ones included); it attaches the FSW with
``sim.add_node(...)`` (in this process) or ``sim.spawn(...)`` (a process). The campaign then
runs the session to ``stop.after`` and checks and measures the recording.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from attitude_sim.node.example_controller import ExampleController
    from attitude_sim.testing import Simulation


def example_controller(sim: Simulation, **parameters: object) -> ExampleController:
    """Attach ``attitude_sim_example_controller`` in process, with ``parameters``."""
    from attitude_sim.node.example_controller import ExampleController
    from rclpy.parameter import Parameter
    overrides = [Parameter(k, value=v) for k, v in parameters.items()]
    return sim.add_node(lambda context: ExampleController(context=context,
                                                          parameter_overrides=overrides))
