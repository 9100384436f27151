# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Contract facts of the published and recorded messages, each defined once.

Frame ids and time stamps: docs/conventions.md#frames, docs/conventions.md#time-and-stamps.

ROS-free: used by the message builders and the CDR packer of the node, by the recorder and by
the offline checker. The QoS profiles are rclpy objects and live with the node's messages
(``attitude_sim.node.messages.STATE_QOS``, ``COMMAND_QOS``, ``LATCHED_QOS``); the recording
derives its offered-QoS entries from them (:func:`attitude_sim.recording.bag.offered_qos`).
"""

NS_PER_S = 1_000_000_000

LOCKSTEP_HEARTBEAT = 1.0
"""
Wall seconds without an answer after which a lockstep driver publishes again.

The node and the replay republish the sample awaiting its command (to a timer FSW, only the
/clock of its tick); the fleet republishes its /clock (docs/lockstep.md).
"""

# header frame_id of every stamped topic the node publishes (relative topic names):
# lvlh = Wie's frame A, eci = the inertial frame N, body = B, earth = ECEF (REP 105's name;
# ECEF = R3(GMST) ECI, the orbit description's earth_rotation); 'environment/torques/' is the
# frame of every topic under it (one per disturbance term, and their total)
FRAMES = {
    'attitude': 'lvlh',
    'attitude_inertial': 'eci',
    'attitude_rpy': 'lvlh',
    'body_rate': 'body',
    'body_rate_lvlh': 'body',
    'wheel_state': 'body',
    'angular_momentum': 'eci',
    'imu': 'body',
    'orbit': 'eci',
    'wheel_set': 'body',
    'sensors/imu': 'body',
    'sensors/star_tracker': 'eci',
    'sensors/wheel_speed': 'body',
    'sensors/sun': 'body',
    'sensors/sun_heads': 'body',
    'environment/magnetic_field': 'body',
    'environment/sun_direction': 'body',
    'environment/position': 'eci',
    'environment/position_ecef': 'earth',
    'environment/torques/': 'body',
    'magnetorquer_state': 'body',
    'sensors/magnetometer': 'body',
}


def time_ns(t):
    """
    Return simulated time t (s, >= 0) as integer ns, rounded to the nearest.

    The one conversion of the contract: header stamps, ``/clock``, and the recording's log and
    publish times are all this value.
    """
    return int(round(t * 1e9))


def stamp_of(t):
    """Return ``(sec, nanosec)`` of a header stamp for simulated time t (s, >= 0)."""
    return divmod(time_ns(t), NS_PER_S)


def stamp_ns(sec, nanosec):
    """Return a header stamp ``(sec, nanosec)`` as integer ns."""
    return sec * NS_PER_S + nanosec


def stamp_s(sec, nanosec):
    """Return a header stamp ``(sec, nanosec)`` in seconds (float)."""
    return sec + 1e-9 * nanosec
