# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The state topics' messages built with the rclpy types: the reference of the tests.

The node publishes the bytes of :mod:`attitude_sim.cdr.fastcdr` (and records them); the tests
decode those bytes and compare them with these messages, built field by field from the same
engine Sample.
"""

from attitude_sim.contract import FRAMES
from attitude_sim.node.messages import stamp, STATE_TOPICS
from std_msgs.msg import MultiArrayDimension


def _quat(msg_q, q):
    msg_q.x, msg_q.y, msg_q.z, msg_q.w = (float(a) for a in q)


def _vec(msg_v, v):
    msg_v.x, msg_v.y, msg_v.z = (float(a) for a in v)


class StateMessages:
    """The state topics' messages, allocated once and refilled for every sample."""

    # the stamped state topics (all but wheel_momentum) and their frame ids
    FRAMES = {name: FRAMES[name] for name in STATE_TOPICS if name in FRAMES}

    def __init__(self, wheel_names):
        self.msgs = {name: cls() for name, cls in STATE_TOPICS.items()}
        for name, frame in self.FRAMES.items():
            self.msgs[name].header.frame_id = frame
        n = len(wheel_names)
        self.msgs['wheel_state'].name = list(wheel_names)
        self.msgs['wheel_momentum'].layout.dim = [
            MultiArrayDimension(label='wheels', size=n, stride=n)]

    def fill(self, sample):
        """Return ``{topic: message}`` for one engine Sample (same objects every call)."""
        m = self.msgs
        st = stamp(sample.t)
        for name in self.FRAMES:
            m[name].header.stamp = st
        _quat(m['attitude'].quaternion, sample.q_AB)
        _quat(m['attitude_inertial'].quaternion, sample.q_NB)
        _vec(m['attitude_rpy'].vector, sample.rpy)
        _vec(m['body_rate'].vector, sample.omega_BN_B)
        _vec(m['body_rate_lvlh'].vector, sample.omega_BA_B)
        m['wheel_momentum'].data = sample.h
        js = m['wheel_state']
        js.position = sample.wheel_angle
        js.velocity = sample.wheel_speed
        js.effort = sample.u_applied
        _vec(m['angular_momentum'].vector, sample.H_N)
        imu = m['imu']
        _quat(imu.orientation, sample.q_NB)
        _vec(imu.angular_velocity, sample.omega_BN_B)
        # ideal sensor: exact orientation and rate; an accelerometer at the centre of mass in a
        # free-falling orbit reads zero (covariances zero = known exactly)
        return m
