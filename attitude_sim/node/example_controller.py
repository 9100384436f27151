# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Example flight-software prototype: quaternion-feedback PD control of the LVLH attitude.

Subscribes ``attitude`` (q_AB, body in LVLH), ``body_rate`` (omega^{B/N}) and
``wheel_momentum``; publishes one ``wheel_torque_cmd`` per sample, once the attitude and the rate
of the same stamp have both arrived (so that it also drives a ``lockstep`` simulator).
Control law (body axes, target q_AB = identity):

    T_B = -2 kp sign(w) q_v - kd omega^{B/A} + omega x (J omega + sum h g)   (gyroscopic FF)
    u = -pinv(G) T_B      (the wheels' reaction on the body is -G u)

with ``kp = J wn^2``, ``kd = 2 zeta wn J`` per axis. It needs the wheel axes and the orbit rate,
as a flight computer would be configured.

``use_measured: true`` feeds back the measured topics instead: ``sensors/imu`` (rate; one
command per gyro sample, so in lockstep set the gyro rate to the publish rate) and the latest
``sensors/star_tracker`` q_NB, turned into q_AB with the configured orbit (``orbit_*``); with
``wheel_spin_inertia`` given, the feed-forward's wheel momenta come from
``sensors/wheel_speed`` (``h = Js (Omega + g . omega)``), else from ``wheel_momentum``.
"""

import math
import sys
import time

from attitude_sim.kinematics import quaternion as quat
from attitude_sim.orbit.circular import CircularOrbit
from geometry_msgs.msg import QuaternionStamped, Vector3Stamped
import numpy as np
from rcl_interfaces.msg import ParameterDescriptor
import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import QoSProfile
from sensor_msgs.msg import Imu, JointState
from std_msgs.msg import Float64MultiArray


class ExampleController(Node):
    """Quaternion-feedback PD attitude controller on the attitude_sim topics."""

    def __init__(self, **kwargs):
        super().__init__('attitude_controller', **kwargs)

        def p(name, default, desc):
            return self.declare_parameter(name, default,
                                          ParameterDescriptor(description=desc)).value

        self.inertia = np.array(p('inertia', [120.0, 0.0, 0.0, 0.0, 100.0, 0.0, 0.0, 0.0, 80.0],
                                  'spacecraft inertia model, kg m^2, row-major')).reshape(3, 3)
        axes = np.array(p('wheel_axes', [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
                          'wheel spin axes, body, 3 per wheel'))
        self.G = (axes.reshape(-1, 3) / np.linalg.norm(axes.reshape(-1, 3), axis=1)[:, None]).T
        self.G_pinv = np.linalg.pinv(self.G)
        wn = p('bandwidth', 0.05, 'closed-loop natural frequency, rad/s')
        zeta = p('damping_ratio', 0.9, 'closed-loop damping ratio')
        altitude = p('orbit_altitude', 500000.0, 'orbit altitude for the LVLH rate, m')
        rate = p('orbit_rate', 0.0, 'orbit rate, rad/s (> 0 overrides the altitude)')
        self.max_torque = p('max_torque', 0.2, 'command saturation per wheel, N m')
        self.n = CircularOrbit.from_altitude(altitude, rate).rate
        self.kp = np.diag(self.inertia) * wn * wn
        self.kd = 2.0 * zeta * wn * np.diag(self.inertia)
        self.h = np.zeros(self.G.shape[1])
        self._rate = None
        self._att = None
        self._done_stamp = None
        self._done_wall = 0.0
        self.commands = 0
        self.last_error_deg = float('nan')
        qos = QoSProfile(depth=10)
        self._pub = self.create_publisher(Float64MultiArray, 'wheel_torque_cmd', qos)
        self.use_measured = p('use_measured', False, 'feed back sensors/imu and '
                              'sensors/star_tracker (measured) instead of the truth topics')
        if self.use_measured:
            self._setup_measured(p, altitude, rate, qos)
        else:
            self.create_subscription(Vector3Stamped, 'body_rate', self._on_rate, qos)
            self.create_subscription(QuaternionStamped, 'attitude', self._on_attitude, qos)
        self.create_subscription(Float64MultiArray, 'wheel_momentum', self._on_h, qos)

    # --- measured feedback (use_measured) --------------------------------------------------

    def _setup_measured(self, p, altitude, rate, qos):
        self.orbit = CircularOrbit.from_altitude(
            altitude, rate, p('orbit_inclination', 0.0, 'orbit inclination, rad'),
            p('orbit_raan', 0.0, 'orbit RAAN, rad'),
            p('orbit_arg_latitude', 0.0, 'argument of latitude at t = 0, rad'))
        self._q_NB = None
        self.js = np.array(p('wheel_spin_inertia', [0.0], 'wheel spin inertias, kg m^2 (to '
                             'use sensors/wheel_speed; [0.0] = use wheel_momentum)'))
        self._speeds = None
        self.create_subscription(QuaternionStamped, 'sensors/star_tracker', self._on_star, qos)
        self.create_subscription(Imu, 'sensors/imu', self._on_imu, qos)
        if self.js.size == self.G.shape[1] and np.all(self.js > 0.0):
            self.create_subscription(JointState, 'sensors/wheel_speed', self._on_speed, qos)

    def _on_star(self, msg):
        q = msg.quaternion
        self._q_NB = (q.x, q.y, q.z, q.w)

    def _on_speed(self, msg):
        if len(msg.velocity) == self.G.shape[1]:
            self._speeds = np.array(msg.velocity)

    def _on_imu(self, msg):
        if self._q_NB is None:
            return
        key = self._key(msg.header)
        t = key[0] + 1e-9 * key[1]
        w = (msg.angular_velocity.x, msg.angular_velocity.y, msg.angular_velocity.z)
        if self._speeds is not None:
            self.h = self.js * (self._speeds + self.G.T @ np.array(w))
        q_AB = quat.multiply(quat.conjugate(self.orbit.q_NA(t)), self._q_NB)
        self._rate = (key, w)
        self._att = (key, q_AB)
        self._try_command()

    @staticmethod
    def _key(header):
        return (header.stamp.sec, header.stamp.nanosec)

    def _on_h(self, msg):
        if len(msg.data) == self.h.size:
            self.h = np.array(msg.data)

    def _on_rate(self, msg):
        self._rate = (self._key(msg.header), (msg.vector.x, msg.vector.y, msg.vector.z))
        self._try_command()

    def _on_attitude(self, msg):
        q = msg.quaternion
        self._att = (self._key(msg.header), (q.x, q.y, q.z, q.w))
        self._try_command()

    def _try_command(self):
        if self._rate is None or self._att is None or self._rate[0] != self._att[0]:
            return
        now = time.monotonic()
        if self._att[0] == self._done_stamp and now - self._done_wall < 0.5:
            return  # answered already; a repeat after 0.5 s is a lockstep heartbeat
        self._done_stamp = self._att[0]
        self._done_wall = now
        self.omega = self._rate[1]
        q_AB = self._att[1]
        self.last_error_deg = math.degrees(quat.angle_between(q_AB, quat.IDENTITY))
        w_AN_B = quat.rotate_inverse(q_AB, (0.0, -self.n, 0.0))
        w_BA = np.array(self.omega) - np.array(w_AN_B)
        sign = 1.0 if q_AB[3] >= 0.0 else -1.0
        qv = sign * np.array(q_AB[:3])
        w = np.array(self.omega)
        H = self.inertia @ w + self.G @ self.h
        torque = -2.0 * self.kp * qv - self.kd * w_BA + np.cross(w, H)
        u = -self.G_pinv @ torque
        u = np.clip(u, -self.max_torque, self.max_torque)
        out = Float64MultiArray()
        out.data = [float(x) for x in u]
        self._pub.publish(out)
        self.commands += 1


def main(args=None):
    """Console script ``attitude_sim_example_controller``."""
    rclpy.init(args=args)
    node = ExampleController()
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
