# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""Conversions between engine samples and ROS messages (the only place that builds them)."""

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import QuaternionStamped, Vector3Stamped
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu, JointState
from std_msgs.msg import Float64MultiArray, MultiArrayDimension

# topic name -> message type of everything the node publishes (relative names, SPEC 4)
STATE_TOPICS = {
    'attitude': QuaternionStamped,
    'attitude_inertial': QuaternionStamped,
    'attitude_rpy': Vector3Stamped,
    'body_rate': Vector3Stamped,
    'wheel_momentum': Float64MultiArray,
    'wheel_state': JointState,
    'angular_momentum': Vector3Stamped,
    'imu': Imu,
}


def stamp(t):
    """builtin_interfaces/Time of simulated time t (s, >= 0)."""
    ns = int(round(t * 1e9))
    return Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


def stamp_ns(t):
    """Return simulated time as integer ns (the recording's log and publish time)."""
    return int(round(t * 1e9))


def _quat(msg_q, q):
    msg_q.x, msg_q.y, msg_q.z, msg_q.w = (float(a) for a in q)


def _vec(msg_v, v):
    msg_v.x, msg_v.y, msg_v.z = (float(a) for a in v)


class StateMessages:
    """
    The messages of SPEC section 4, allocated once and refilled for every sample.

    Publishing serializes synchronously, so one instance per topic can be reused; this halves
    the per-sample cost of building messages in Python.
    """

    FRAMES = {'attitude': 'lvlh', 'attitude_inertial': 'eci', 'attitude_rpy': 'lvlh',
              'body_rate': 'body', 'wheel_state': 'body', 'angular_momentum': 'eci',
              'imu': 'body'}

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


def clock_message(t):
    """rosgraph_msgs/Clock of simulated time."""
    return Clock(clock=stamp(t))


def diagnostics_message(t, node_name, level, summary, values):
    """One-status DiagnosticArray; ``values`` is a list of (key, value) pairs."""
    status = DiagnosticStatus(level=level, name='attitude_sim: simulation', message=summary,
                              hardware_id=node_name)
    status.values = [KeyValue(key=k, value=str(v)) for k, v in values]
    arr = DiagnosticArray()
    arr.header.stamp = stamp(t)
    arr.status = [status]
    return arr


OK = DiagnosticStatus.OK
WARN = DiagnosticStatus.WARN
ERROR = DiagnosticStatus.ERROR
