# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The example controller with a raw tap on every stamped topic: the bytes an FSW receives.

``python tap_fsw.py --out FILE --ros-args -p ...`` runs it as a process until SIGINT, then
writes what it received as JSON; :class:`TappedController` is the same node for
``Simulation.add_node``. Each topic's messages are kept by header stamp (CDR: a 4-byte
encapsulation header, then ``int32 sec``, ``uint32 nanosec``) with every distinct payload seen
at that stamp: a sample republished when the FSW joins must arrive as the same bytes.
``wheel_momentum`` and ``environment/eclipse`` carry no stamp and are left out (the
recordings compare them). The stamped environment topics (:data:`ENVIRONMENT_TAPPED`, published
with an epoch) are tapped too.
"""

import argparse
import json
import struct
import sys

from attitude_sim.node.example_controller import ExampleController
from geometry_msgs.msg import PointStamped, QuaternionStamped, Vector3Stamped
import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import Imu, JointState, MagneticField

TAPPED = {
    'attitude': QuaternionStamped, 'attitude_inertial': QuaternionStamped,
    'attitude_rpy': Vector3Stamped, 'body_rate': Vector3Stamped,
    'body_rate_lvlh': Vector3Stamped, 'wheel_state': JointState,
    'angular_momentum': Vector3Stamped, 'imu': Imu, 'sensors/imu': Imu,
    'sensors/star_tracker': QuaternionStamped, 'sensors/wheel_speed': JointState,
}
"""Every stamped per-sample topic of the simulator without an epoch, with its type."""

ENVIRONMENT_TAPPED = {
    'environment/magnetic_field': MagneticField, 'environment/sun_direction': Vector3Stamped,
    'environment/position': PointStamped, 'environment/position_ecef': PointStamped,
    'environment/torques/residual_dipole': Vector3Stamped,
    'environment/torques/drag': Vector3Stamped, 'environment/torques/srp': Vector3Stamped,
    'environment/torques/total': Vector3Stamped,
}
"""The stamped environment topics (with an epoch, the field and every disturbance term)."""


class TappedController(ExampleController):
    """The example controller, plus raw subscriptions recording what arrives."""

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        tapped = dict(TAPPED, **ENVIRONMENT_TAPPED)
        self.received = {topic: {} for topic in tapped}
        qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
        for topic, msg_type in tapped.items():
            self.create_subscription(msg_type, topic, self._tap(topic), qos, raw=True)

    def _tap(self, topic):
        def on_bytes(data):
            sec, nanosec = struct.unpack_from('<iI', data, 4)
            payloads = self.received[topic].setdefault(sec * 1_000_000_000 + nanosec, [])
            if bytes(data) not in payloads:
                payloads.append(bytes(data))
        return on_bytes

    def as_json(self):
        """``{topic: {stamp_ns: [hex payload, ...]}}`` (stamps as strings)."""
        return {topic: {str(t): [p.hex() for p in ps] for t, ps in by_t.items()}
                for topic, by_t in self.received.items()}


def main(argv=None):
    """Run the tapped controller until SIGINT, then write what it received to ``--out``."""
    argv = sys.argv if argv is None else argv
    ap = argparse.ArgumentParser(prog='tap_fsw.py', description=__doc__.split('\n\n')[0])
    ap.add_argument('--out', required=True, metavar='FILE')
    args = ap.parse_args(rclpy.utilities.remove_ros_args(argv)[1:])
    from attitude_sim.node.fastdds import use_lockstep_profile
    use_lockstep_profile()
    rclpy.init(args=argv)
    node = TappedController()
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        with open(args.out, 'w') as f:
            json.dump(node.as_json(), f)
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
