# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The magnetorquers' topics: the command subscribed to and the applied dipoles published.

- ``magnetorquer_cmd`` (``std_msgs/Float64MultiArray``, best effort like ``wheel_torque_cmd``):
  one dipole per rod, A m^2, in ``magnetorquers.names`` order;
- ``magnetorquer_state`` (``sensor_msgs/JointState``, like ``wheel_state``): ``name`` = the rod
  names, ``effort`` = the dipole each rod applied at the last integrator step before the
  stamp (A m^2, through ``max_dipole``), ``position`` and ``velocity`` empty; frame_id
  ``body``. Published at every sample, after the environment topics and before the sensors.

Both exist only with rods (``magnetorquers.names`` not empty).
"""

from typing import Sequence

from attitude_sim.contract import FRAMES
from attitude_sim.engine.commands import MTQ
from attitude_sim.node.messages import stamp
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

CMD = MTQ
STATE = 'magnetorquer_state'
TOPICS = {STATE: JointState}
"""The published topic and its type."""
COMMAND_TYPE = Float64MultiArray


def state_message(names: Sequence[str], m_applied: Sequence[float], t: float) -> JointState:
    """Return the ``magnetorquer_state`` of the dipoles applied (A m^2 per rod) at t (s)."""
    m = JointState()
    m.header.stamp = stamp(t)
    m.header.frame_id = FRAMES[STATE]
    m.name = list(names)
    m.effort = [float(x) for x in m_applied]
    return m
