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
        self.create_subscription(Vector3Stamped, 'body_rate', self._on_rate, qos)
        self.create_subscription(QuaternionStamped, 'attitude', self._on_attitude, qos)
        self.create_subscription(Float64MultiArray, 'wheel_momentum', self._on_h, qos)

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
    """Console script ``attitude_sim_example_controller``; ``--help`` starts nothing."""
    argv = sys.argv if args is None else args
    if any(a in ('-h', '--help') for a in rclpy.utilities.remove_ros_args(list(argv))[1:]):
        print('usage: attitude_sim_example_controller [-h] [--ros-args [-p NAME:=VALUE ...] '
              '[-r __ns:=/NAMESPACE]]\n\n' + __doc__.strip() + '\n\nIts parameters (with '
              'descriptions) are listed by `ros2 param describe /attitude_controller ...` once '
              'it runs; set them with -p NAME:=VALUE.')
        return 0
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
