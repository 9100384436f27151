# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
A deterministic FSW for the campaign tests: PD on the LVLH attitude, one command per sample.

Each command is a function of the ``attitude`` and ``body_rate`` samples of one stamp only (a
smaller law than the example controller's, without its gyroscopic feed-forward, so that a
campaign test does not depend on it). Three wheels on the body axes (u = -T):

    T_B = -2 kp sign(w) q_v - kd omega^{B/A},  omega^{B/A} = omega - R(q_AB)^T (0, -n, 0)

``crash_at`` > 0: exit with code 3 at the first sample at or after that simulated time (the
failure on purpose of the tests).
"""

import sys
import time

from attitude_sim.kinematics import quaternion as quat
from geometry_msgs.msg import QuaternionStamped, Vector3Stamped
import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import QoSProfile
from std_msgs.msg import Float64MultiArray


class CampaignFsw(Node):
    """PD attitude controller answering each lockstep sample once."""

    def __init__(self):
        super().__init__('campaign_fsw')
        self.kp = self.declare_parameter('kp', 0.25).value
        self.kd = self.declare_parameter('kd', 9.0).value
        self.max_torque = self.declare_parameter('max_torque', 0.2).value
        self.n = self.declare_parameter('orbit_rate', 0.0011067).value
        self.crash_at = self.declare_parameter('crash_at', 0.0).value
        self._att, self._rate = {}, {}
        self._answered = (None, 0.0)
        qos = QoSProfile(depth=10)
        self._pub = self.create_publisher(Float64MultiArray, 'wheel_torque_cmd', qos)
        self.create_subscription(QuaternionStamped, 'attitude', self._on_att, qos)
        self.create_subscription(Vector3Stamped, 'body_rate', self._on_rate, qos)

    @staticmethod
    def _key(m):
        return (m.header.stamp.sec, m.header.stamp.nanosec)

    def _on_att(self, m):
        q = m.quaternion
        self._att = {self._key(m): (q.x, q.y, q.z, q.w)}
        self._answer(self._key(m))

    def _on_rate(self, m):
        self._rate = {self._key(m): (m.vector.x, m.vector.y, m.vector.z)}
        self._answer(self._key(m))

    def _answer(self, key):
        if key not in self._att or key not in self._rate:
            return
        now = time.monotonic()
        if self._answered[0] == key and now - self._answered[1] < 0.5:
            return  # answered; a repeat after 0.5 s is the lockstep heartbeat
        self._answered = (key, now)
        t = key[0] + 1e-9 * key[1]
        if self.crash_at > 0.0 and t >= self.crash_at:
            print(f'campaign_fsw: crashing on purpose at t = {t:g} s', file=sys.stderr,
                  flush=True)
            sys.exit(3)
        q = self._att[key]
        w = self._rate[key]
        w_AN_B = quat.rotate_inverse(q, (0.0, -self.n, 0.0))
        sign = 1.0 if q[3] >= 0.0 else -1.0
        u = []
        for k in range(3):
            torque = -2.0 * self.kp * sign * q[k] - self.kd * (w[k] - w_AN_B[k])
            u.append(max(-self.max_torque, min(self.max_torque, -torque)))
        self._pub.publish(Float64MultiArray(data=u))


def main():
    """Run the node until stopped."""
    rclpy.init()
    node = CampaignFsw()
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
