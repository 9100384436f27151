# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The five shapes of flight software (FSW) a team writes, for the lockstep tests.

All five fly the same law on the measured topics (:class:`PointingLaw`); they differ only in
what makes them compute a command:

- ``callback``: answers each sample: waits for ``sensors/imu``, ``sensors/star_tracker`` and
  ``sensors/wheel_speed`` of one stamp, then publishes one ``wheel_torque_cmd``.
- ``timer``: ``use_sim_time``; one ``create_timer(period)`` (the publish period) reads the
  newest gyro, star tracker and wheel speed samples and commands. It also watches the true
  attitude (``attitude``) to report the true pointing error: it reads a truth topic too.
- ``rate_groups``: ``use_sim_time``; a 10 Hz control timer and a 1 Hz momentum-management
  timer, which estimates the wheel momentum (from the newest wheel speeds and gyro) and
  integrates the attitude error: the control law uses both.
- ``multithreaded``: the ``timer`` node on a ``MultiThreadedExecutor``.
- ``sensor_only``: the ``timer`` node subscribed to ``sensors/*`` only (no truth topic).

A timer tick is *stale* when the newest gyro sample the node has is not stamped with the
tick's time (``now()``): it commands from an older sample than the one of its time.

In process (``attitude_sim.testing``)::

    sim.add_node(lambda context: TimerFsw(
        context=context, parameter_overrides=overrides(sim.parameters)))

As a process, configured like the spacecraft from the scenario file itself (its ``/**``
parameters reach every node; the FSW declares the simulator's names it needs)::

    python test/fsw_shapes.py timer --summary out.json --ros-args --params-file scenario.yaml

It runs until SIGINT/SIGTERM and then writes the JSON summary: ``shape``, ``ticks``,
``stale_ticks``, ``stale_at`` (the stale tick times), ``older_inputs`` (``[t, names]`` of each
tick at which any input, gyro, star tracker or wheel speed, was older than t), ``commands``,
``first_tick``, ``last_tick``, ``true_error_deg``. ``--lockstep-profile`` loads the lockstep's
Fast DDS profile (:func:`attitude_sim.node.fastdds.use_lockstep_profile`) before
``rclpy.init``: the FSW then acknowledges samples at once (0.3 ms instead of ~6 ms).
"""

import argparse
import json
import math
import os
import sys
import threading
import time

from attitude_sim.contract import stamp_ns
from attitude_sim.kinematics import quaternion as quat
from attitude_sim.orbit.circular import CircularOrbit
from geometry_msgs.msg import QuaternionStamped
import numpy as np
import rclpy
from rclpy.executors import (ExternalShutdownException, MultiThreadedExecutor,
                             SingleThreadedExecutor)
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile
from sensor_msgs.msg import Imu, JointState
from std_msgs.msg import Float64MultiArray

SIM_PARAMETERS = {
    # the simulator's parameters the FSW is configured with (same names, same meaning)
    'inertia': [100.0, 0.0, 0.0, 0.0, 120.0, 0.0, 0.0, 0.0, 80.0],
    'wheels.axes': [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
    'wheels.spin_inertia': [0.05, 0.05, 0.05],
    'wheels.max_torque': [0.2, 0.2, 0.2],
    'orbit.altitude': 500000.0,
    'orbit.rate': 0.0,
    'orbit.inclination': 0.0,
    'orbit.raan': 0.0,
    'orbit.arg_latitude': 0.0,
    'publish_rate': 10.0,
}
FSW_PARAMETERS = {
    'bandwidth': 0.05,          # closed-loop natural frequency, rad/s
    'damping_ratio': 0.9,
    'integral_rate': 0.01,      # rate_groups: integral gain / proportional gain, 1/s
    'control_period': 0.0,      # timer shapes: s; 0 = 1 / publish_rate
    'slow_period': 1.0,         # rate_groups: the momentum-management timer, s
    'depth': 10,                # history depth of the subscriptions (keep last)
}
STALE_KEPT = 1000
"""How many stale tick times the summary lists (the first ones)."""


def overrides(params, **fsw):
    """Return the ``parameter_overrides`` of a shape from simulator parameters (dotted names)."""
    out = [Parameter(k, value=_double(params[k])) for k in SIM_PARAMETERS if k in params]
    return out + [Parameter(k, value=_double(v)) for k, v in fsw.items()]


def _double(v):
    if isinstance(v, (list, tuple)):
        return [float(x) for x in v]
    return float(v) if isinstance(v, int) and not isinstance(v, bool) else v


def _ns(header):
    return stamp_ns(header.stamp.sec, header.stamp.nanosec)


class PointingLaw:
    """
    LVLH hold from measured data: PD on the attitude error, gyroscopic and momentum terms.

    ``q_AB = q_NA(t)* q_NB`` (star tracker, orbit model), ``omega^{B/A} = omega - R(q_AB)^T
    (0, -n, 0)`` (gyro), wheel momenta ``h = Js (Omega + G^T omega)`` (wheel speeds)::

        T = -2 kp sign(w) q_v - kd omega^{B/A} - 2 ki integral + omega x (J omega + G h)
        u = -pinv(G) T, clipped to the smallest max_torque

    ``kp = J wn^2``, ``kd = 2 zeta wn J`` per axis, ``ki = integral_rate kp``. Every input
    enters the command: a command from a stale sample differs from the one of its time.
    """

    def __init__(self, value):
        j = np.array(value('inertia'), dtype=float).reshape(3, 3)
        axes = np.array(value('wheels.axes'), dtype=float).reshape(-1, 3)
        self.G = (axes / np.linalg.norm(axes, axis=1)[:, None]).T
        self.alloc = -np.linalg.pinv(self.G)
        self.J = j
        self.js = np.array(value('wheels.spin_inertia'), dtype=float)
        limits = [x for x in value('wheels.max_torque') if x > 0.0]
        self.max_torque = min(limits) if limits else math.inf
        wn, zeta = value('bandwidth'), value('damping_ratio')
        self.kp = np.diag(j) * wn * wn
        self.kd = 2.0 * zeta * wn * np.diag(j)
        self.ki = value('integral_rate') * self.kp
        self.orbit = CircularOrbit.from_altitude(
            value('orbit.altitude'), value('orbit.rate'), value('orbit.inclination'),
            value('orbit.raan'), value('orbit.arg_latitude'))

    def error(self, t, q_NB):
        """Return the attitude error q_AB (w >= 0) at time t (s) from a measured q_NB."""
        q = quat.multiply(quat.conjugate(self.orbit.q_NA(t)), q_NB)
        return q if q[3] >= 0.0 else tuple(-x for x in q)

    def momentum(self, omega, speeds):
        """Return the wheel momenta h_i = Js_i (Omega_i + g_i . omega)."""
        return self.js * (np.asarray(speeds, dtype=float) + self.G.T @ np.asarray(omega))

    def command(self, t, omega, q_NB, h, integral=(0.0, 0.0, 0.0)):
        """Return the wheel torques (list, N m) for the measurements of time t."""
        q_AB = self.error(t, q_NB)
        w = np.asarray(omega, dtype=float)
        w_BA = w - np.array(quat.rotate_inverse(q_AB, (0.0, -self.orbit.rate, 0.0)))
        torque = (-2.0 * self.kp * np.array(q_AB[:3]) - self.kd * w_BA
                  - 2.0 * self.ki * np.asarray(integral) + np.cross(w, self.J @ w + self.G @ h))
        u = np.clip(self.alloc @ torque, -self.max_torque, self.max_torque)
        return [float(x) for x in u]


class _Shape(Node):
    """What every shape has: its parameters, the law, the command publisher, the counters."""

    shape = '?'
    sim_time = True

    def __init__(self, name, **kwargs):
        if self.sim_time:  # a timer FSW runs on the simulator's /clock
            kwargs['parameter_overrides'] = list(kwargs.get('parameter_overrides') or []) + [
                Parameter('use_sim_time', value=True)]
        super().__init__(name, **kwargs)
        values = {k: self.declare_parameter(k, v).value
                  for k, v in {**SIM_PARAMETERS, **FSW_PARAMETERS}.items()}
        self.law = PointingLaw(lambda k: values[k])
        period = values['control_period'] or 1.0 / values['publish_rate']
        self.period = period
        self.slow_period = values['slow_period']
        self.qos = QoSProfile(depth=values['depth'])
        self.pub = self.create_publisher(Float64MultiArray, 'wheel_torque_cmd', self.qos)
        self.gyro = self.star = self.speeds = None   # newest (stamp ns, value)
        self.ticks = self.stale_ticks = self.commands = 0
        self.stale_at = []
        self.older_inputs = []   # (t, names): ticks at which any input was older than t
        self.first_tick = self.last_tick = None
        self.true_error_deg = None

    # --- inputs ------------------------------------------------------------------------

    def subscribe_sensors(self):
        """Keep the newest gyro, star tracker and wheel speed samples."""
        self.create_subscription(Imu, 'sensors/imu', self._on_gyro, self.qos)
        self.create_subscription(QuaternionStamped, 'sensors/star_tracker', self._on_star,
                                 self.qos)
        self.create_subscription(JointState, 'sensors/wheel_speed', self._on_speeds, self.qos)

    def subscribe_truth(self):
        """Watch the true attitude (LVLH): the pointing error the summary reports."""
        self.create_subscription(QuaternionStamped, 'attitude', self._on_truth, self.qos)

    def _on_gyro(self, m):
        v = m.angular_velocity
        self.gyro = (_ns(m.header), (v.x, v.y, v.z))
        self.on_sample()

    def _on_star(self, m):
        q = m.quaternion
        self.star = (_ns(m.header), (q.x, q.y, q.z, q.w))
        self.on_sample()

    def _on_speeds(self, m):
        self.speeds = (_ns(m.header), tuple(m.velocity))
        self.on_sample()

    def _on_truth(self, m):
        q = m.quaternion
        self.true_error_deg = math.degrees(quat.angle_between((q.x, q.y, q.z, q.w),
                                                              quat.IDENTITY))

    def on_sample(self):
        """Call after each sensor message (the callback shape answers from here)."""

    # --- output ------------------------------------------------------------------------

    def publish(self, u):
        """Publish one wheel_torque_cmd."""
        self.pub.publish(Float64MultiArray(data=u))
        self.commands += 1

    def control(self, t_ns, integral=(0.0, 0.0, 0.0), h=None):
        """Command from the newest samples at t_ns; count the tick (stale: older gyro)."""
        self.ticks += 1
        if self.first_tick is None:
            self.first_tick = t_ns * 1e-9
        self.last_tick = t_ns * 1e-9
        if self.gyro is None or self.gyro[0] != t_ns:
            self.stale_ticks += 1
            if len(self.stale_at) < STALE_KEPT:
                self.stale_at.append(t_ns * 1e-9)
        older = [name for name, got in (('gyro', self.gyro), ('star_tracker', self.star),
                                        ('wheel_speed', self.speeds))
                 if got is None or got[0] != t_ns]
        if older and len(self.older_inputs) < STALE_KEPT:
            self.older_inputs.append((t_ns * 1e-9, older))
        if self.gyro is None or self.star is None or self.speeds is None:
            self.publish([0.0] * self.law.G.shape[1])  # one answer per tick, always
            return
        omega = self.gyro[1]
        if h is None:
            h = self.law.momentum(omega, self.speeds[1])
        self.publish(self.law.command(t_ns * 1e-9, omega, self.star[1], h, integral))

    def summary(self):
        """Return the counters as a dict (the JSON summary)."""
        return {'shape': self.shape, 'ticks': self.ticks, 'stale_ticks': self.stale_ticks,
                'stale_at': self.stale_at, 'older_inputs': self.older_inputs,
                'commands': self.commands,
                'first_tick': self.first_tick, 'last_tick': self.last_tick,
                'true_error_deg': self.true_error_deg}


class CallbackFsw(_Shape):
    """(a) Answers each sample once its gyro, star tracker and wheel speeds have arrived."""

    shape = 'callback'
    sim_time = False

    def __init__(self, **kwargs):
        super().__init__('fsw_callback', **kwargs)
        self.subscribe_sensors()
        self._answered = (None, 0.0)

    def on_sample(self):
        got = (self.gyro, self.star, self.speeds)
        if any(g is None for g in got) or len({g[0] for g in got}) != 1:
            return  # wait until the three of one stamp have arrived
        stamp, now = self.gyro[0], time.monotonic()
        if stamp == self._answered[0] and now - self._answered[1] < 0.5:
            return  # answered; a repeat after 0.5 s is a lockstep heartbeat: answer again
        self._answered = (stamp, now)
        self.control(stamp)


class TimerFsw(_Shape):
    """(b) One timer on sim time at the publish period; reads the newest samples."""

    shape = 'timer'
    truth = True

    def __init__(self, name='fsw_timer', **kwargs):
        super().__init__(name, **kwargs)
        self.subscribe_sensors()
        if self.truth:
            self.subscribe_truth()
        self.create_timer(self.period, self._tick)

    def _tick(self):
        self.control(self.get_clock().now().nanoseconds)


class MultithreadedFsw(_Shape):
    """
    (d) A timer FSW for a MultiThreadedExecutor (:func:`spin_in_thread`).

    rclpy's MultiThreadedExecutor runs ready timers before ready subscriptions and one
    callback of a mutually exclusive group at a time, so a tick can overtake the sample
    callbacks of its own time even though every sample is delivered before its /clock. The
    MT-safe form: the sample callbacks in a reentrant group, and the tick waits (on a
    condition) until the samples of its time have been taken, which the lockstep guarantees
    will happen (a wall-clock bound only guards against a broken simulator: a tick that hits
    it counts as stale).
    """

    shape = 'multithreaded'
    WAIT = 10.0

    def __init__(self, **kwargs):
        from rclpy.callback_groups import ReentrantCallbackGroup
        super().__init__('fsw_multithreaded', **kwargs)
        self._cond = threading.Condition()
        group = ReentrantCallbackGroup()
        self.create_subscription(Imu, 'sensors/imu', self._locked(self._on_gyro), self.qos,
                                 callback_group=group)
        self.create_subscription(QuaternionStamped, 'sensors/star_tracker',
                                 self._locked(self._on_star), self.qos, callback_group=group)
        self.create_subscription(JointState, 'sensors/wheel_speed',
                                 self._locked(self._on_speeds), self.qos, callback_group=group)
        self.subscribe_truth()
        self.create_timer(self.period, self._tick)

    def _locked(self, callback):
        def on_message(m):
            with self._cond:
                callback(m)
                self._cond.notify_all()
        return on_message

    def _tick(self):
        t_ns = self.get_clock().now().nanoseconds
        with self._cond:
            self._cond.wait_for(lambda: all(
                x is not None and x[0] == t_ns for x in (self.gyro, self.star, self.speeds)),
                timeout=self.WAIT)
            self.control(t_ns)


class SensorOnlyFsw(TimerFsw):
    """(e) The timer node on ``sensors/*`` only: no truth topic at all."""

    shape = 'sensor_only'
    truth = False

    def __init__(self, **kwargs):
        super().__init__('fsw_sensor_only', **kwargs)


class RateGroupsFsw(_Shape):
    """(c) A control timer (publish period) and a slow momentum-management timer (1 s)."""

    shape = 'rate_groups'

    def __init__(self, **kwargs):
        super().__init__('fsw_rate_groups', **kwargs)
        self.subscribe_sensors()
        self.subscribe_truth()
        self.h = None                     # wheel momentum estimate, renewed at 1 Hz
        self.integral = np.zeros(3)       # integral of the attitude error, renewed at 1 Hz
        self.slow_ticks = self.slow_stale_ticks = 0
        # created first: at a common time (t = 1 s, 2 s, ...) the executor runs it first, so
        # that the control tick of that time uses the estimate of that time
        self.create_timer(self.slow_period, self._slow_tick)
        self.create_timer(self.period, self._tick)

    def _slow_tick(self):
        t_ns = self.get_clock().now().nanoseconds
        self.slow_ticks += 1
        if self.gyro is None or self.gyro[0] != t_ns:
            self.slow_stale_ticks += 1
        if self.gyro is None or self.star is None or self.speeds is None:
            return
        self.h = self.law.momentum(self.gyro[1], self.speeds[1])
        self.integral = self.integral + self.slow_period * np.array(
            self.law.error(t_ns * 1e-9, self.star[1])[:3])

    def _tick(self):
        self.control(self.get_clock().now().nanoseconds, self.integral, self.h)

    def summary(self):
        """Return the counters, with the slow timer's."""
        return dict(super().summary(), slow_ticks=self.slow_ticks,
                    slow_stale_ticks=self.slow_stale_ticks)


SHAPES = {cls.shape: cls for cls in (CallbackFsw, TimerFsw, RateGroupsFsw, MultithreadedFsw,
                                     SensorOnlyFsw)}


def spin_in_thread(node, executor=None):
    """Spin ``node`` on its own executor (default multithreaded) in a thread; return both."""
    executor = executor or MultiThreadedExecutor(context=node.context)
    executor.add_node(node)
    thread = threading.Thread(target=executor.spin, daemon=True)
    thread.start()
    return executor, thread


def write_summary(path, summary):
    """Write the JSON summary atomically (a reader never sees half a file)."""
    tmp = f'{path}.tmp'
    with open(tmp, 'w') as f:
        json.dump(summary, f, indent=1)
    os.replace(tmp, path)


def main(argv=None):
    """Run one shape until SIGINT/SIGTERM, then write its summary."""
    argv = sys.argv if argv is None else argv
    ap = argparse.ArgumentParser(prog='fsw_shapes.py', description=__doc__.split('\n\n')[0])
    ap.add_argument('shape', choices=sorted(SHAPES))
    ap.add_argument('--summary', metavar='FILE', help='JSON summary written at exit')
    ap.add_argument('--lockstep-profile', action='store_true',
                    help="load the lockstep's Fast DDS profile (fast acknowledgements)")
    args = ap.parse_args(rclpy.utilities.remove_ros_args(argv)[1:])
    if args.lockstep_profile:
        from attitude_sim.node.fastdds import use_lockstep_profile
        use_lockstep_profile()
    rclpy.init(args=argv)
    node = SHAPES[args.shape]()
    executor = (MultiThreadedExecutor() if args.shape == 'multithreaded'
                else SingleThreadedExecutor())
    executor.add_node(node)
    try:
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if args.summary:
            write_summary(args.summary, node.summary())
        executor.remove_node(node)
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
