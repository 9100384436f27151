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


def state_messages(sample, wheel_names):
    """Return ``{topic: message}`` for one engine Sample (SPEC section 4)."""
    st = stamp(sample.t)
    out = {}
    m = QuaternionStamped()
    m.header.stamp, m.header.frame_id = st, 'lvlh'
    _quat(m.quaternion, sample.q_AB)
    out['attitude'] = m
    m = QuaternionStamped()
    m.header.stamp, m.header.frame_id = st, 'eci'
    _quat(m.quaternion, sample.q_NB)
    out['attitude_inertial'] = m
    m = Vector3Stamped()
    m.header.stamp, m.header.frame_id = st, 'lvlh'
    _vec(m.vector, sample.rpy)
    out['attitude_rpy'] = m
    m = Vector3Stamped()
    m.header.stamp, m.header.frame_id = st, 'body'
    _vec(m.vector, sample.omega_BN_B)
    out['body_rate'] = m
    m = Float64MultiArray()
    m.layout.dim = [MultiArrayDimension(label='wheels', size=len(sample.h), stride=len(sample.h))]
    m.data = [float(x) for x in sample.h]
    out['wheel_momentum'] = m
    m = JointState()
    m.header.stamp, m.header.frame_id = st, 'body'
    m.name = list(wheel_names)
    m.position = [float(x) for x in sample.wheel_angle]
    m.velocity = [float(x) for x in sample.wheel_speed]
    m.effort = [float(x) for x in sample.u_applied]
    out['wheel_state'] = m
    m = Vector3Stamped()
    m.header.stamp, m.header.frame_id = st, 'eci'
    _vec(m.vector, sample.H_N)
    out['angular_momentum'] = m
    m = Imu()
    m.header.stamp, m.header.frame_id = st, 'body'
    _quat(m.orientation, sample.q_NB)
    _vec(m.angular_velocity, sample.omega_BN_B)
    # ideal sensor: exact orientation and rate; an accelerometer at the centre of mass in a
    # free-falling orbit reads zero (covariances zero = known exactly)
    out['imu'] = m
    return out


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
