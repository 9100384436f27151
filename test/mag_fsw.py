# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
A detumbling flight software (B-dot on the magnetometer) for the magnetorquer lockstep tests.

It answers each ``sensors/magnetometer`` reading (one stamp once: a republished sample is not
answered again) with one ``magnetorquer_cmd``: ``m_B = -gain dB/dt`` from the last two readings
(zero at the first), each rod's command the projection ``a_i . m_B`` clipped to its
``max_dipole``. With ``wheel_count`` > 0 it then publishes a ``wheel_torque_cmd`` of zeros:
the rods' command of a sample first, the wheel command (which drives the period) after it.

It reads the simulator's own names for the rods (``magnetorquers.axes``,
``magnetorquers.max_dipole``), so the scenario file configures it too. In process::

    sim.add_node(lambda context: BdotFsw(context=context))

As a process (``--summary FILE``: ``commands``, ``first``, ``last`` stamps answered, at
SIGINT/SIGTERM)::

    python test/mag_fsw.py --summary out.json --ros-args --params-file scenario.yaml
"""

import argparse
import json
import os
import sys

from attitude_sim.contract import stamp_ns
import numpy as np
import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import QoSProfile
from sensor_msgs.msg import MagneticField
from std_msgs.msg import Float64MultiArray

DEFAULTS = {
    'magnetorquers.axes': [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
    'magnetorquers.max_dipole': [0.2, 0.2, 0.2],
    'bdot_gain': 2e5,       # A m^2 per T/s
    'wheel_count': 0,
}


class BdotFsw(Node):
    """B-dot detumbling on ``sensors/magnetometer``: one ``magnetorquer_cmd`` per reading."""

    def __init__(self, **kwargs):
        super().__init__('bdot_fsw', **kwargs)
        v = {k: self.declare_parameter(k, d).value for k, d in DEFAULTS.items()}
        self.axes = np.array(v['magnetorquers.axes'], dtype=float).reshape(-1, 3)
        self.limit = np.array(v['magnetorquers.max_dipole'], dtype=float)
        self.gain = float(v['bdot_gain'])
        self.wheel_count = int(v['wheel_count'])
        qos = QoSProfile(depth=10)
        self.rods = self.create_publisher(Float64MultiArray, 'magnetorquer_cmd', qos)
        self.wheels = (self.create_publisher(Float64MultiArray, 'wheel_torque_cmd', qos)
                       if self.wheel_count else None)
        self.create_subscription(MagneticField, 'sensors/magnetometer', self._on_field, qos)
        self.previous = None     # (stamp ns, B)
        self.commands = 0
        self.sent = []           # (stamp ns, command) in order
        self.first = self.last = None

    def command(self, ns, b):
        """Return the rods' dipoles (A m^2) answering the reading b (T) at stamp ns."""
        if self.previous is None or ns <= self.previous[0]:
            return np.zeros(len(self.limit))
        bdot = (b - self.previous[1]) / ((ns - self.previous[0]) * 1e-9)
        return np.clip(self.axes @ (-self.gain * bdot), -self.limit, self.limit)

    def _on_field(self, msg):
        ns = stamp_ns(msg.header.stamp.sec, msg.header.stamp.nanosec)
        if self.last is not None and ns <= self.last:
            return   # a republished sample: answered already
        f = msg.magnetic_field
        b = np.array([f.x, f.y, f.z])
        m = self.command(ns, b)
        self.previous = (ns, b)
        self.rods.publish(Float64MultiArray(data=[float(x) for x in m]))
        if self.wheels is not None:
            self.wheels.publish(Float64MultiArray(data=[0.0] * self.wheel_count))
        self.commands += 1
        self.sent.append((ns, tuple(float(x) for x in m)))
        self.first = ns if self.first is None else self.first
        self.last = ns

    def summary(self):
        """Return the counters as a dict (the JSON summary)."""
        return {'commands': self.commands, 'first': self.first, 'last': self.last}


def main(argv=None):
    """Run until SIGINT/SIGTERM, then write the summary."""
    argv = sys.argv if argv is None else argv
    ap = argparse.ArgumentParser(prog='mag_fsw.py', description=__doc__.split('\n\n')[0])
    ap.add_argument('--summary', metavar='FILE', help='JSON summary written at exit')
    args = ap.parse_args(rclpy.utilities.remove_ros_args(argv)[1:])
    rclpy.init(args=argv)
    node = BdotFsw()
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    try:
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if args.summary:
            tmp = f'{args.summary}.tmp'
            with open(tmp, 'w') as f:
                json.dump(node.summary(), f)
            os.replace(tmp, args.summary)
        executor.remove_node(node)
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
