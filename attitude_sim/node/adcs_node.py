# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The reference ADCS as a ROS 2 node: detumble, Sun acquisition, fine pointing, on sensors only.

Subscribes the measured sensor topics only (no truth): ``sensors/imu`` (the gyro: one control
tick per gyro sample, so in lockstep set the gyro rate to the publish rate), the latest
``sensors/magnetometer``, ``sensors/sun``, ``sensors/star_tracker`` and ``sensors/wheel_speed``
(those of a tick's stamp arrive before its gyro sample). Publishes per tick
``magnetorquer_cmd`` (A m^2 per rod), then ``wheel_torque_cmd`` (N m per wheel; when there are
wheels: it drives the lockstep period), and ``fsw/mode`` (std_msgs/String, the mode's name).
The modes, their entry and exit conditions and the laws: :mod:`attitude_sim.adcs.controller`;
the parameters: ``--help``. ``mode_log`` (a file path) receives the mode transitions as JSON
lines ``{"t": s, "mode": name}``, for a report.
"""

import json
import sys
import time

from attitude_sim.adcs.controller import Adcs, AdcsConfig, Measurements, PARAMETERS
from attitude_sim.contract import stamp_s
from attitude_sim.node import cli
from geometry_msgs.msg import QuaternionStamped, Vector3Stamped
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.node import Node
from rclpy.qos import QoSProfile
from sensor_msgs.msg import Imu, JointState, MagneticField
from std_msgs.msg import Float64MultiArray, String

NODE_PARAMETERS = PARAMETERS + (
    ('mode_log', '', 'file receiving the mode transitions as JSON lines; empty = none'),
)


def parameters_for(config) -> dict:
    """
    Return the ADCS's parameter values for a simulator configuration.

    As a flight computer is configured: the spacecraft's inertia, wheels, rods and orbit; the
    gains keep their defaults.
    """
    o = config.orbit
    values = {'inertia': [float(x) for x in config.inertia],
              'wheel_axes': [float(a) for w in config.wheels for a in w.axis],
              'wheel_spin_inertia': [float(w.spin_inertia) for w in config.wheels],
              'rod_axes': [float(a) for r in config.magnetorquers for a in r.axis],
              'rod_max_dipole': [float(r.max_dipole) for r in config.magnetorquers],
              'orbit_rate': float(o.rate), 'orbit_inclination': float(o.inclination),
              'orbit_raan': float(o.raan), 'orbit_arg_latitude': float(o.arg_latitude)}
    limits = [w.max_torque for w in config.wheels if w.max_torque > 0.0]
    if limits:
        values['wheel_max_torque'] = float(min(limits))
    return values


def overrides_for(config) -> list:
    """Return :func:`parameters_for` as rclpy Parameters (arrays typed, empty ones too)."""
    from rclpy.parameter import Parameter
    return [Parameter(k, Parameter.Type.DOUBLE_ARRAY, v) if isinstance(v, list)
            else Parameter(k, value=v) for k, v in parameters_for(config).items()]


def argv_for(config, mode_log: str = '') -> list:
    """Return the ``attitude_sim_adcs`` command line for a simulator configuration."""
    argv = [sys.executable, '-m', 'attitude_sim.node.adcs_node', '--ros-args']
    values = parameters_for(config)
    if mode_log:
        values['mode_log'] = mode_log
    for k, v in values.items():
        argv += ['-p', f'{k}:={v!r}']
    return argv


class AdcsNode(Node):
    """The reference ADCS on the attitude_sim sensor topics."""

    def __init__(self, **kwargs):
        super().__init__('adcs', **kwargs)
        # an empty array has no element type: from -p wheel_axes:=[] rcl leaves the parameter
        # unset, rclpy passes an empty override as a byte array; the arrays are typed
        # dynamically and an empty or unset one means []
        values = {}
        for name, default, desc in NODE_PARAMETERS:
            d = ParameterDescriptor(description=desc, dynamic_typing=isinstance(default, list))
            values[name] = self.declare_parameter(name, default, d).value
        values = {name: ([] if isinstance(default, list)
                         and (values[name] is None or len(values[name]) == 0)
                         else values[name])
                  for name, default, _ in NODE_PARAMETERS}
        cli.refuse_undeclared(self)
        self.mode_log = values.pop('mode_log')
        self.adcs = Adcs(AdcsConfig.of(values))
        qos = QoSProfile(depth=10)
        self._pub_m = self.create_publisher(Float64MultiArray, 'magnetorquer_cmd', qos)
        self._pub_u = (self.create_publisher(Float64MultiArray, 'wheel_torque_cmd', qos)
                       if self.adcs.c.n_wheels else None)
        self._pub_mode = self.create_publisher(String, 'fsw/mode', qos)
        self._B = None          # (stamp, B_B) of the latest magnetometer reading
        self._s = None
        self._q = None          # (t, q_NB)
        self._speeds = None
        self._done = (None, 0.0)
        self.ticks = 0
        self._logged = 0
        self.create_subscription(MagneticField, 'sensors/magnetometer', self._on_mag, qos)
        self.create_subscription(Vector3Stamped, 'sensors/sun', self._on_sun, qos)
        self.create_subscription(QuaternionStamped, 'sensors/star_tracker', self._on_star, qos)
        self.create_subscription(JointState, 'sensors/wheel_speed', self._on_speed, qos)
        self.create_subscription(Imu, 'sensors/imu', self._on_imu, qos)
        self._log_transitions()

    def _on_mag(self, msg):
        b = msg.magnetic_field
        self._B = ((msg.header.stamp.sec, msg.header.stamp.nanosec), (b.x, b.y, b.z))

    def _on_sun(self, msg):
        v = msg.vector
        self._s = (v.x, v.y, v.z)

    def _on_star(self, msg):
        q = msg.quaternion
        self._q = (stamp_s(msg.header.stamp.sec, msg.header.stamp.nanosec),
                   (q.x, q.y, q.z, q.w))

    def _on_speed(self, msg):
        if len(msg.velocity) == self.adcs.c.n_wheels:
            self._speeds = tuple(msg.velocity)

    def _on_imu(self, msg):
        stamp = (msg.header.stamp.sec, msg.header.stamp.nanosec)
        now = time.monotonic()
        if stamp == self._done[0] and now - self._done[1] < 0.5:
            return   # answered already; a repeat after 0.5 s is a lockstep heartbeat
        self._done = (stamp, now)
        w = msg.angular_velocity
        t = stamp_s(*stamp)
        B = self._B[1] if self._B is not None and self._B[0] == stamp else None
        q_t, q = self._q if self._q is not None else (float('-inf'), None)
        cmd = self.adcs.update(Measurements(t, (w.x, w.y, w.z), B, self._s, q, q_t,
                                            self._speeds))
        out = Float64MultiArray()
        out.data = [float(x) for x in cmd.dipoles]
        self._pub_m.publish(out)
        if self._pub_u is not None:
            out = Float64MultiArray()
            out.data = [float(x) for x in cmd.wheel_torques]
            self._pub_u.publish(out)
        self._pub_mode.publish(String(data=cmd.mode))
        self.ticks += 1
        self._log_transitions()

    def _log_transitions(self):
        new = self.adcs.transitions[self._logged:]
        if not new:
            return
        for t, mode in new:
            self.get_logger().info(f'mode {mode} at t = {t:g} s')
        self._logged = len(self.adcs.transitions)
        if self.mode_log:
            with open(self.mode_log, 'a') as f:
                for t, mode in new:
                    f.write(json.dumps({'t': t, 'mode': mode}) + '\n')


def main(args=None):
    """Console script ``attitude_sim_adcs``; ``--help`` starts nothing."""
    return cli.fsw_main(sys.argv if args is None else args, 'attitude_sim_adcs', __doc__,
                        NODE_PARAMETERS, AdcsNode)


if __name__ == '__main__':
    sys.exit(main())
