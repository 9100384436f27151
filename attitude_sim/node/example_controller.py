# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Example flight-software prototype: quaternion-feedback PD control of the LVLH attitude.

Subscribes ``attitude`` (q_AB, body in LVLH), ``body_rate`` (omega^{B/N}),
``attitude_inertial`` (q_NB) and ``angular_momentum`` (H in ECI); publishes exactly one
``wheel_torque_cmd`` per sample, once all four of the same stamp have arrived (so that it
drives a ``lockstep`` simulator, and its commands depend on nothing but the samples: runs are
reproducible bit for bit). Control law (body axes, target q_AB = identity, LVLH hold):

    T_B = -2 kp sign(w) q_v - kd omega^{B/A} + omega x H_B     (gyroscopic feed-forward)
    u = -pinv(G) T_B      (the wheels' reaction on the body is -G u), clipped to max_torque

with ``kp = J wn^2``, ``kd = 2 zeta wn J`` per axis and ``H_B = R(q_NB)^T H_N`` the total
momentum (body and wheels). It needs the inertia, the wheel axes and the orbit rate, as a flight
computer would be configured: :func:`parameters_for` derives them from a simulator config.

``use_measured: true`` feeds back the measured topics instead: ``sensors/imu`` (rate; one
command per gyro sample, so in lockstep set the gyro rate to the publish rate) and the latest
``sensors/star_tracker`` q_NB, turned into q_AB with the configured orbit (``orbit_*``); the
feed-forward's momentum is then ``J omega + sum h g`` with the wheel momenta from
``sensors/wheel_speed`` (``h = Js (Omega + g . omega)``) when ``wheel_spin_inertia`` is given,
else from ``wheel_momentum``.
"""

import math
import sys
import time

from attitude_sim import config as cfg
from attitude_sim.contract import stamp_s
from attitude_sim.kinematics import quaternion as quat
from attitude_sim.node import cli
from attitude_sim.orbit.circular import CircularOrbit
from geometry_msgs.msg import QuaternionStamped, Vector3Stamped
import numpy as np
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile
from sensor_msgs.msg import Imu, JointState
from std_msgs.msg import Float64MultiArray

TOPICS = ('attitude', 'body_rate', 'attitude_inertial', 'angular_momentum')
"""The stamped state topics one command is computed from."""

PARAMETERS = (
    ('inertia', [120.0, 0.0, 0.0, 0.0, 100.0, 0.0, 0.0, 0.0, 80.0],
     'spacecraft inertia model, kg m^2, row-major'),
    ('wheel_axes', [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
     'wheel spin axes, body, 3 per wheel (one command element per wheel: as many wheels as '
     'the simulator has)'),
    ('bandwidth', 0.05, 'closed-loop natural frequency, rad/s'),
    ('damping_ratio', 0.9, 'closed-loop damping ratio'),
    ('orbit_altitude', 500000.0, 'orbit altitude for the LVLH rate, m'),
    ('orbit_rate', 0.0, 'orbit rate, rad/s (> 0 overrides the altitude)'),
    ('max_torque', 0.2, 'command saturation per wheel, N m'),
    ('use_measured', False, 'feed back sensors/imu and sensors/star_tracker (measured) '
     'instead of the truth topics'),
    ('orbit_inclination', 0.0, 'orbit inclination, rad (use_measured)'),
    ('orbit_raan', 0.0, 'orbit RAAN, rad (use_measured)'),
    ('orbit_arg_latitude', 0.0, 'argument of latitude at t = 0, rad (use_measured)'),
    ('wheel_spin_inertia', [0.0], 'wheel spin inertias, kg m^2 (use_measured: to use '
     'sensors/wheel_speed; [0.0] = use wheel_momentum)'),
)
"""The controller's parameters: (name, default, description), declared and listed by --help."""
_DEFAULTS = {name: (default, desc) for name, default, desc in PARAMETERS}


def parameters_for(config, bandwidth=None, damping_ratio=None):
    """
    Return the controller's parameters (rclpy ``Parameter`` list) for a simulator config.

    ``config`` is an :class:`attitude_sim.config.Config` (e.g. ``Simulation.config``): inertia,
    wheel axes, the smallest wheel torque limit and the orbit rate are taken from it.
    """
    wheels = config.wheels
    limits = [w.max_torque for w in wheels if w.max_torque > 0.0]
    values = {'inertia': [float(x) for x in config.inertia],
              'wheel_axes': [float(a) for w in wheels for a in w.axis],
              'orbit_rate': float(config.orbit.rate)}
    if limits:
        values['max_torque'] = float(min(limits))
    if bandwidth is not None:
        values['bandwidth'] = float(bandwidth)
    if damping_ratio is not None:
        values['damping_ratio'] = float(damping_ratio)
    return [Parameter(k, value=v) for k, v in values.items()]


class ExampleController(Node):
    """Quaternion-feedback PD attitude controller on the attitude_sim topics."""

    def __init__(self, **kwargs):
        super().__init__('attitude_controller', **kwargs)

        values = {name: self.declare_parameter(name, default,
                                               ParameterDescriptor(description=desc)).value
                  for name, default, desc in PARAMETERS}
        # a misspelled name must not be silently ignored (as the simulator node)
        cli.refuse_undeclared(self)

        def p(name):
            return values[name]

        if len(p('inertia')) != 9:
            raise cfg.ConfigError('inertia', f'needs 9 values (row-major 3x3), got '
                                  f'{len(p("inertia"))}')
        if not p('wheel_axes') or len(p('wheel_axes')) % 3:
            raise cfg.ConfigError('wheel_axes', f'needs 3 values per wheel, got '
                                  f'{len(p("wheel_axes"))}')
        self.inertia = np.array(p('inertia')).reshape(3, 3)
        axes = np.array(p('wheel_axes'))
        if not np.all(np.linalg.norm(axes.reshape(-1, 3), axis=1) > 0.0):
            raise cfg.ConfigError('wheel_axes', 'every axis must be non-zero')
        self.G = (axes.reshape(-1, 3) / np.linalg.norm(axes.reshape(-1, 3), axis=1)[:, None]).T
        self.G_pinv = np.linalg.pinv(self.G)
        wn = p('bandwidth')
        zeta = p('damping_ratio')
        altitude = p('orbit_altitude')
        rate = p('orbit_rate')
        self.max_torque = p('max_torque')
        self.n = CircularOrbit.from_altitude(altitude, rate).rate
        self.kp = np.diag(self.inertia) * wn * wn
        self.kd = 2.0 * zeta * wn * np.diag(self.inertia)
        # the per-sample law runs in plain floats (numpy costs more than the arithmetic on
        # 3-vectors: ~0.1 ms a command); the gains and the allocation as tuples
        self._kp2 = tuple(float(2.0 * k) for k in self.kp)
        self._kd = tuple(float(k) for k in self.kd)
        self._alloc = tuple(tuple(float(-x) for x in row) for row in self.G_pinv)
        self._latest = dict.fromkeys(TOPICS)
        self._done_stamp = None
        self._done_wall = 0.0
        self.commands = 0
        self.last_error_deg = float('nan')
        qos = QoSProfile(depth=10)
        self._pub = self.create_publisher(Float64MultiArray, 'wheel_torque_cmd', qos)
        self.use_measured = p('use_measured')
        if self.use_measured:
            self._setup_measured(p, altitude, rate, qos)
            return
        for name, msg_type in (('attitude', QuaternionStamped), ('body_rate', Vector3Stamped),
                               ('attitude_inertial', QuaternionStamped),
                               ('angular_momentum', Vector3Stamped)):
            self.create_subscription(msg_type, name, self._on_sample(name), qos)

    # --- measured feedback (use_measured) --------------------------------------------------

    def _setup_measured(self, p, altitude, rate, qos):
        self.orbit = CircularOrbit.from_altitude(
            altitude, rate, p('orbit_inclination'),
            p('orbit_raan'),
            p('orbit_arg_latitude'))
        self._q_NB = None
        self.h = np.zeros(self.G.shape[1])
        self.js = np.array(p('wheel_spin_inertia'))
        self._speeds = None
        self.create_subscription(QuaternionStamped, 'sensors/star_tracker', self._on_star, qos)
        self.create_subscription(Imu, 'sensors/imu', self._on_imu, qos)
        self.create_subscription(Float64MultiArray, 'wheel_momentum', self._on_h, qos)
        if self.js.size == self.G.shape[1] and np.all(self.js > 0.0):
            self.create_subscription(JointState, 'sensors/wheel_speed', self._on_speed, qos)

    def _on_star(self, msg):
        q = msg.quaternion
        self._q_NB = (q.x, q.y, q.z, q.w)

    def _on_speed(self, msg):
        if len(msg.velocity) == self.G.shape[1]:
            self._speeds = np.array(msg.velocity)

    def _on_h(self, msg):
        if len(msg.data) == self.h.size:
            self.h = np.array(msg.data)

    def _on_imu(self, msg):
        if self._q_NB is None:
            return
        stamp = (msg.header.stamp.sec, msg.header.stamp.nanosec)
        t = stamp_s(*stamp)
        w = np.array((msg.angular_velocity.x, msg.angular_velocity.y, msg.angular_velocity.z))
        if self._speeds is not None:
            self.h = self.js * (self._speeds + self.G.T @ w)
        q_AB = quat.multiply(quat.conjugate(self.orbit.q_NA(t)), self._q_NB)
        self._command(stamp, q_AB, tuple(w), self.inertia @ w + self.G @ self.h)

    # --- truth feedback ------------------------------------------------------------------

    def _on_sample(self, name):
        def callback(msg):
            stamp = (msg.header.stamp.sec, msg.header.stamp.nanosec)
            if hasattr(msg, 'quaternion'):
                q = msg.quaternion
                value = (q.x, q.y, q.z, q.w)
            else:
                value = (msg.vector.x, msg.vector.y, msg.vector.z)
            self._latest[name] = (stamp, value)
            self._try_command()
        return callback

    def _try_command(self):
        got = self._latest
        if any(v is None for v in got.values()):
            return
        stamp = got['attitude'][0]
        if any(v[0] != stamp for v in got.values()):
            return  # wait until the four topics of one sample have arrived
        H = quat.rotate_inverse(got['attitude_inertial'][1], got['angular_momentum'][1])
        self._command(stamp, got['attitude'][1], got['body_rate'][1], np.array(H))

    def _command(self, stamp, q_AB, omega, H_B):
        """Publish the command for one sample (once per stamp): PD + gyroscopic feed-forward."""
        now = time.monotonic()
        if stamp == self._done_stamp and now - self._done_wall < 0.5:
            return  # answered already; a repeat after 0.5 s is a lockstep heartbeat
        self._done_stamp = stamp
        self._done_wall = now
        self.omega = omega
        self.last_error_deg = math.degrees(quat.angle_between(q_AB, quat.IDENTITY))
        w_AN_B = quat.rotate_inverse(q_AB, (0.0, -self.n, 0.0))
        sign = 1.0 if q_AB[3] >= 0.0 else -1.0
        wx, wy, wz = (float(x) for x in omega)
        hx, hy, hz = (float(x) for x in H_B)
        gyro = (wy * hz - wz * hy, wz * hx - wx * hz, wx * hy - wy * hx)     # omega x H_B
        torque = [-self._kp2[k] * sign * q_AB[k] - self._kd[k] * (w - w_AN_B[k]) + gyro[k]
                  for k, w in enumerate((wx, wy, wz))]
        lim = self.max_torque
        u = [max(-lim, min(lim, row[0] * torque[0] + row[1] * torque[1] + row[2] * torque[2]))
             for row in self._alloc]
        out = Float64MultiArray()
        out.data = u
        self._pub.publish(out)
        self.commands += 1


def main(args=None):
    """Console script ``attitude_sim_example_controller``; ``--help`` starts nothing."""
    return cli.fsw_main(sys.argv if args is None else args, 'attitude_sim_example_controller',
                        __doc__, PARAMETERS, ExampleController)


if __name__ == '__main__':
    sys.exit(main())
