# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Messages of the measured sensor topics, from the engine's sensor readings.

``sensors/imu``, ``sensors/star_tracker``, ``sensors/wheel_speed`` and
``sensors/magnetometer`` are built from :meth:`attitude_sim.engine.Simulator.read_sensors`;
the sun sensor's one reading gives two messages, ``sensors/sun_heads`` (each head's
normalised reading as the ``effort`` of a JointState named ``head_0``, ``head_1``, ... in the
order of ``sensors.sun.normals``) and then ``sensors/sun`` (the measured unit Sun vector, body
axes; zero when none is solved).
"""

from attitude_sim.contract import FRAMES
from attitude_sim.node.messages import stamp
from geometry_msgs.msg import QuaternionStamped, Vector3Stamped
from sensor_msgs.msg import Imu, JointState, MagneticField

# sensor name of the engine -> (relative topic, message type)
TOPICS = {
    'gyro': ('sensors/imu', Imu),
    'star_tracker': ('sensors/star_tracker', QuaternionStamped),
    'wheel_speed': ('sensors/wheel_speed', JointState),
    'magnetometer': ('sensors/magnetometer', MagneticField),
    'sun': ('sensors/sun', Vector3Stamped),
}
SUN_HEADS = ('sensors/sun_heads', JointState)
"""The second topic of the sun sensor: its heads' readings (published before ``sensors/sun``)."""


def head_names(n):
    """Return the names of n sun sensor heads in ``sensors/sun_heads``: head_0, head_1, ..."""
    return [f'head_{i}' for i in range(n)]


class SensorMessages:
    """Build the messages of the enabled sensors; remember the last one of each topic."""

    def __init__(self, sensor_names, wheel_names, gyro_variance, magnetometer_variance=None):
        self.topics = {name: TOPICS[name] for name in sensor_names}
        if 'sun' in self.topics:
            self.topics['sun_heads'] = SUN_HEADS
        self.wheel_names = list(wheel_names)
        self.gyro_variance = gyro_variance
        self.magnetometer_variance = magnetometer_variance
        self.last = {}  # topic -> (t, message)

    def build(self, readings, t):
        """Return ``{topic: message}`` for the readings taken at simulated time t (s)."""
        out = {}
        st = stamp(t)
        # the gyro last: a controller that answers each gyro sample has the attitude already
        for name in sorted(readings, key=lambda n: n == 'gyro'):
            value = readings[name]
            if name == 'sun':
                heads = self._message(SUN_HEADS, st)
                heads.name = head_names(len(value.readings))
                heads.effort = [float(x) for x in value.readings]
                out[SUN_HEADS[0]] = heads
                self.last[SUN_HEADS[0]] = (t, heads)
            topic, cls = self.topics[name]
            m = cls()
            m.header.stamp = st
            m.header.frame_id = FRAMES[topic]
            if name == 'gyro':
                m.angular_velocity.x, m.angular_velocity.y, m.angular_velocity.z = value
                v = self.gyro_variance
                m.angular_velocity_covariance = [v, 0.0, 0.0, 0.0, v, 0.0, 0.0, 0.0, v]
                # no orientation and no accelerometer in this sensor (REP 145: -1 = unknown)
                m.orientation_covariance[0] = -1.0
                m.linear_acceleration_covariance[0] = -1.0
            elif name == 'star_tracker':
                q = m.quaternion
                q.x, q.y, q.z, q.w = value
            elif name == 'magnetometer':
                m.magnetic_field.x, m.magnetic_field.y, m.magnetic_field.z = value
                v = self.magnetometer_variance
                m.magnetic_field_covariance = [v, 0.0, 0.0, 0.0, v, 0.0, 0.0, 0.0, v]
            elif name == 'sun':
                m.vector.x, m.vector.y, m.vector.z = value.s_B
            else:
                m.name = self.wheel_names
                m.velocity = [float(x) for x in value]
            out[topic] = m
            self.last[topic] = (t, m)
        return out

    @staticmethod
    def _message(topic_type, st):
        topic, cls = topic_type
        m = cls()
        m.header.stamp = st
        m.header.frame_id = FRAMES[topic]
        return m

    def repeat(self, t):
        """Return the last messages stamped t (a lockstep heartbeat republishes them)."""
        return {topic: m for topic, (tm, m) in self.last.items() if tm == t}
