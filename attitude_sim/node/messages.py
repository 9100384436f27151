# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Conversions between engine samples and rclpy ROS messages.

The state topics and their types (:data:`STATE_TOPICS`; the node publishes the bytes of
:mod:`attitude_sim.cdr.fastcdr`), ``/clock``, ``diagnostics`` and the latched ``orbit`` and
``wheel_set``; the QoS of the node's topics (:data:`STATE_QOS`, :data:`COMMAND_QOS`,
:data:`LATCHED_QOS`). The sensor topics are built in :mod:`.sensor_messages`, the environment
topics in :mod:`.environment_messages`. Frame ids and time conversion come from
:mod:`attitude_sim.contract`.
"""

import importlib

from attitude_sim.contract import FRAMES, stamp_of
from attitude_sim.contract import time_ns as stamp_ns  # noqa: F401 (the node calls it so)
from attitude_sim.environment import time_frames
from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import QuaternionStamped, Vector3Stamped
from rclpy.qos import DurabilityPolicy, qos_profile_sensor_data, QoSProfile
from rclpy.serialization import deserialize_message
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu, JointState
from std_msgs.msg import Float64MultiArray

# topic name -> message type of everything the node publishes (relative names)
STATE_TOPICS = {
    'attitude': QuaternionStamped,
    'attitude_inertial': QuaternionStamped,
    'attitude_rpy': Vector3Stamped,
    'body_rate': Vector3Stamped,
    'body_rate_lvlh': Vector3Stamped,
    'wheel_momentum': Float64MultiArray,
    'wheel_state': JointState,
    'angular_momentum': Vector3Stamped,
    'imu': Imu,
}


# latched descriptions (reliable, transient local, depth 1), published once at start
LATCHED_TOPICS = {
    'orbit': DiagnosticArray,
    'wheel_set': DiagnosticArray,
}

STATE_QOS = QoSProfile(depth=10)
"""State topics: reliable, volatile, keep last 10."""
COMMAND_QOS = QoSProfile(depth=10, reliability=qos_profile_sensor_data.reliability,
                         durability=qos_profile_sensor_data.durability)
"""Command subscriptions: best effort, so that both reliable and sensor-data publishers match."""
LATCHED_QOS = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
"""Descriptions published once (orbit, wheel_set): reliable, transient local, keep last 1."""

LVLH_DEFINITION = (
    'lvlh = Wie frame A: a1 along the orbital velocity, a2 = -orbit normal, a3 toward the '
    'Earth (nadir); omega^{A/N} = -rate a2 (6.138); r_eci = R3(-raan) R1(-inclination) '
    '[radius cos u, radius sin u, 0], u = arg_latitude + rate t; attitude = q_AB, '
    'body_rate_lvlh = omega^{B/A} in body axes')


EARTH_ROTATION = 'GMST IAU 1982 (Vallado eq. 3-47), ECEF = R3(gmst) ECI'
"""The Earth's rotation of the environment (``orbit`` key ``earth_rotation``)."""


def stamp(t):
    """builtin_interfaces/Time of simulated time t (s, >= 0)."""
    sec, nanosec = stamp_of(t)
    return Time(sec=sec, nanosec=nanosec)


def clock_message(t):
    """rosgraph_msgs/Clock of simulated time."""
    return Clock(clock=stamp(t))


def diagnostics_message(t, node_name, level, summary, values):
    """One-status DiagnosticArray; ``values`` is a list of (key, value) pairs."""
    status = DiagnosticStatus(level=level, name=f'{node_name.lstrip("/")}: simulation',
                              message=summary,
                              hardware_id=node_name)
    status.values = [KeyValue(key=k, value=str(v)) for k, v in values]
    arr = DiagnosticArray()
    arr.header.stamp = stamp(t)
    arr.status = [status]
    return arr


def _number(x):
    """Text of a double that parses back to the same double (Python repr, C strtod)."""
    return repr(float(x))


def orbit_message(orbit, node_name, r_earth, mu, environment=None):
    """
    Latched description of the circular orbit and of LVLH (topic ``orbit``).

    One DiagnosticStatus named ``orbit``: ``message`` is :data:`LVLH_DEFINITION`, ``values``
    are ``rate`` (n, rad/s), ``radius`` (m), ``altitude`` (radius - r_earth, m), ``period``
    (s), ``inclination``, ``raan``, ``arg_latitude`` (u at t = 0) in rad, ``r_earth`` (m),
    ``mu`` (m^3/s^2), each as the shortest text that parses back to the same double. Header:
    stamp 0 (the epoch of ``arg_latitude``), frame_id ``eci``.

    With an epoch (``environment``: an EnvironmentConfig whose ``enabled``), then: ``epoch``
    (the UTC string of t = 0, as given), ``epoch_days_j2000`` (days since J2000.0),
    ``earth_rotation`` (:data:`EARTH_ROTATION`), ``gmst_at_epoch`` (rad) and
    ``magnetic_field`` (the field model: none, dipole or igrf).
    """
    values = [('rate', orbit.rate), ('radius', orbit.radius),
              ('altitude', orbit.radius - r_earth), ('period', orbit.period),
              ('inclination', orbit.inclination), ('raan', orbit.raan),
              ('arg_latitude', orbit.arg_latitude), ('r_earth', r_earth), ('mu', mu)]
    texts = [(k, _number(v)) for k, v in values]
    if environment is not None and environment.enabled:
        days0 = environment.days0
        texts += [('epoch', environment.epoch), ('epoch_days_j2000', _number(days0)),
                  ('earth_rotation', EARTH_ROTATION),
                  ('gmst_at_epoch', _number(time_frames.gmst(days0))),
                  ('magnetic_field', environment.magnetic_field)]
    status = DiagnosticStatus(level=DiagnosticStatus.OK, name='orbit',
                              message=LVLH_DEFINITION, hardware_id=node_name)
    status.values = [KeyValue(key=k, value=v) for k, v in texts]
    arr = DiagnosticArray(status=[status])
    arr.header.stamp = stamp(0.0)
    arr.header.frame_id = FRAMES['orbit']
    return arr


def wheel_set_message(wheels, node_name):
    """
    Latched description of the wheel set (topic ``wheel_set``), one status per wheel.

    Status i (in ``wheels.names`` order, the order of every wheel array on the other topics):
    ``name`` = the wheel's name, ``message`` = ``wheel i of N``, ``values`` = ``index``,
    ``axis_x``, ``axis_y``, ``axis_z`` (unit spin axis g_i, body axes), ``spin_inertia``
    (Js_i, kg m^2), ``max_torque`` (N m), ``max_momentum`` (N m s; for both 0 = no limit),
    ``initial_momentum`` (N m s). No wheels: an empty status list. Header: stamp 0,
    frame_id ``body``.
    """
    arr = DiagnosticArray()
    arr.header.stamp = stamp(0.0)
    arr.header.frame_id = FRAMES['wheel_set']
    n = len(wheels)
    for i, w in enumerate(wheels):
        status = DiagnosticStatus(level=DiagnosticStatus.OK, name=w.name,
                                  message=f'wheel {i} of {n}', hardware_id=node_name)
        values = [('axis_x', w.axis[0]), ('axis_y', w.axis[1]), ('axis_z', w.axis[2]),
                  ('spin_inertia', w.spin_inertia), ('max_torque', w.max_torque),
                  ('max_momentum', w.max_momentum), ('initial_momentum', w.initial_momentum)]
        status.values = [KeyValue(key='index', value=str(i))] + [
            KeyValue(key=k, value=_number(v)) for k, v in values]
        arr.status.append(status)
    return arr


OK = DiagnosticStatus.OK
WARN = DiagnosticStatus.WARN
ERROR = DiagnosticStatus.ERROR


def message_class(type_name):
    """Return the rclpy message class of a ROS type name ``pkg/msg/Name``."""
    pkg, kind, name = type_name.split('/')
    return getattr(importlib.import_module(f'{pkg}.{kind}'), name)


def rclpy_decoder(schema):
    """
    Return a decoder (CDR bytes to rclpy message) for :func:`attitude_sim.check.reader.read`.

    ``schema``: the recorded MCAP ``Schema`` (its ``name`` is ``pkg/msg/Name``). For replay
    and for tests that write decoded messages back; the checker uses the ROS-free default.
    """
    cls = message_class(schema.name)
    return lambda data: deserialize_message(data, cls)
