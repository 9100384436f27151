# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The least a lockstep controller does: ``python bench/lockstep_responder.py``.

One subscription (``imu``, the last state topic of a sample the node publishes), one zero
wheel command per sample, published from the callback; a plain ``rclpy.spin`` of a plain node.
What a lockstep period costs with it is the simulator's side of the round trip, DDS both ways
and the least an rclpy controller costs; a real flight-software node adds its own work.
"""

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import QoSProfile
from sensor_msgs.msg import Imu
from std_msgs.msg import Float64MultiArray


def main():
    """Answer every sample until interrupted."""
    rclpy.init()
    node = Node('lockstep_responder')
    pub = node.create_publisher(Float64MultiArray, 'wheel_torque_cmd', QoSProfile(depth=10))
    zero = [0.0, 0.0, 0.0]

    def answer(_msg):
        out = Float64MultiArray()
        out.data = zero
        pub.publish(out)
    node.create_subscription(Imu, 'imu', answer, QoSProfile(depth=10))
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == '__main__':
    main()
