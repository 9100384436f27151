# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The ``attitude_sim`` node: the engine on ROS 2 topics, services, parameters and /clock.

The node only converts: parameters -> :func:`attitude_sim.config.build_config`, messages ->
:class:`attitude_sim.engine.Simulator` calls, samples -> messages. :class:`AttitudeSimNode`
wires its parts together: its parameters (:mod:`attitude_sim.node.parameters`), its pacing
(real time, k-times, as fast as possible, lockstep, pause: :mod:`attitude_sim.node.pacing`),
the run loop that drives the pacing (:mod:`attitude_sim.node.run_loop`), its ``/diagnostics``
(:mod:`attitude_sim.node.diagnostics`) and its recording (:mod:`attitude_sim.node.recorder`).
With an epoch it also publishes the environment's truth (:mod:`.environment_messages`).
:func:`main` is the console script ``attitude_sim_node``.
"""

import signal
import sys
import time
from typing import Callable, List, Optional, Sequence

from attitude_sim import config as cfg
from attitude_sim.cdr import exact as cdr
from attitude_sim.cdr.fastcdr import StatePacker
from attitude_sim.engine import CommandRejected, Sample, Simulator
from attitude_sim.node import cli
from attitude_sim.node import environment_messages
from attitude_sim.node import fastdds
from attitude_sim.node import magnetorquer_messages as rod_msgs
from attitude_sim.node import messages as msgs
from attitude_sim.node import parameters
from attitude_sim.node import rclpy_private
from attitude_sim.node import sensor_messages
from attitude_sim.node.diagnostics import Diagnostics
from attitude_sim.node.fastpath import make_state_packer
from attitude_sim.node.help_text import usage
from attitude_sim.node.messages import COMMAND_QOS, LATCHED_QOS, STATE_QOS
from attitude_sim.node.pacing import Pacing
from attitude_sim.node.recorder import NodeRecorder
from attitude_sim.node.run_loop import make_executor, RunLoop
from attitude_sim.orbit.circular import MU_EARTH, R_EARTH
from geometry_msgs.msg import Vector3Stamped
from rcl_interfaces.msg import SetParametersResult
import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.serialization import serialize_message
from rclpy.signals import install_signal_handlers, SignalHandlerOptions, uninstall_signal_handlers
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Float64MultiArray
from std_srvs.srv import SetBool, Trigger


class AttitudeSimNode(Pacing, RunLoop, Diagnostics, Node):
    """The simulated spacecraft on ROS 2: parameters, topics, services (docs/interfaces.md)."""

    def __init__(self, argv: Optional[Sequence[str]] = None, **kwargs):
        """``argv``: the command line, whose ``-p`` rules are checked against what rcl kept."""
        super().__init__('attitude_sim', **kwargs)
        # a string given with -p for a number the params file sets is dropped by rcl, silently
        for name, text, value in cli.dropped_string_rules(argv or (), self):
            spec = cfg.SPECS.get(name)
            kind = spec.type if spec is not None else type(value).__name__
            raise cfg.ConfigError(name, f'must be of type {kind} (got the string {text!r} from '
                                  f'-p, which rcl drops for the params file: {value!r} would '
                                  'act)')
        self.param_values = parameters.declare_parameters(self)
        # a misspelled override or params-file entry must not be silently ignored
        cli.refuse_undeclared(self)
        self.config = cfg.build_config(self.param_values)
        self.sim = Simulator(self.config)
        self._init_pacing()
        self._sample_observers = []
        self._command_observers = []
        self.rejected_commands = 0
        self.received_commands = 0
        self._held_msgs = {}        # the last valid command message of each kind
        self.published = 0
        self.recorder = None
        self._recording_failed = None
        self._recording_error_logged = False
        self._last_publish = time.monotonic()
        # state messages are packed straight to CDR (fastcdr) and published as bytes
        self._packer = StatePacker(self.sim.wheel_names)
        self._pubs = {name: self.create_publisher(t, name, STATE_QOS)
                      for name, t in msgs.STATE_TOPICS.items()}
        if self.config.publish_clock:
            self._pubs['/clock'] = self.create_publisher(Clock, '/clock', STATE_QOS)
        self._pubs['/diagnostics'] = self.create_publisher(msgs.DiagnosticArray, '/diagnostics',
                                                           STATE_QOS)
        for name, t in msgs.LATCHED_TOPICS.items():
            self._pubs[name] = self.create_publisher(t, name, LATCHED_QOS)
        # the environment's truth (with an epoch): packed to CDR like the state topics, in the
        # order of the engine's disturbance terms
        effects = self.sim.effects
        self._env_msgs = environment_messages.EnvironmentMessages(
            self.config.environment, () if effects is None else [t.name for t in effects.terms])
        self._env_topics = tuple(self._env_msgs.topics)
        for topic, cls in self._env_msgs.topics.items():
            self._pubs[topic] = self.create_publisher(cls, topic, STATE_QOS)
        # measured sensors (when enabled): published and recorded through _emit
        self._sensor_msgs = sensor_messages.SensorMessages(
            self.sim.sensor_names, self.sim.wheel_names, self.sim.gyro_variance(),
            magnetometer_variance=self.sim.magnetometer_variance())
        for topic, cls in self._sensor_msgs.topics.values():
            self._pubs[topic] = self.create_publisher(cls, topic, STATE_QOS)
        # the magnetorquers (with rods): their applied dipoles at every sample, their command
        self._rod_topics = rod_msgs.TOPICS if self.sim.rods is not None else {}
        for topic, cls in self._rod_topics.items():
            self._pubs[topic] = self.create_publisher(cls, topic, STATE_QOS)
        # body torque and magnetorquers first: a body or magnetorquer command and a wheel
        # command ready at once all act in the period the wheel command drives (CommandWait
        # takes them in this order)
        rods = () if self.sim.rods is None else (
            (self.create_subscription(rod_msgs.COMMAND_TYPE, rod_msgs.CMD, self._on_mtq_cmd,
                                      COMMAND_QOS), self._on_mtq_cmd),)
        self._command_subs = (
            (self.create_subscription(Vector3Stamped, 'body_torque_cmd', self._on_body_cmd,
                                      COMMAND_QOS), self._on_body_cmd),) + rods + (
            (self.create_subscription(Float64MultiArray, 'wheel_torque_cmd', self._on_wheel_cmd,
                                      COMMAND_QOS), self._on_wheel_cmd),)
        self._init_run_loop()
        self.create_service(Trigger, '~/reset', self._on_reset)
        self.create_service(SetBool, '~/pause', self._on_pause)
        self.create_service(Trigger, '~/step', self._on_step)
        self.add_on_set_parameters_callback(self._on_set_parameters)
        self.add_pre_set_parameters_callback(self._on_pre_set_parameters)
        if self.config.record_path:
            self.recorder = NodeRecorder(self, self._pubs)
        self._diag_timer = self.create_timer(1.0, self.publish_diagnostics)
        # the per-sample path: the generated state packer (gyrostat) straight from the state,
        # published as bytes (rclpy_private.raw_publisher); attitude_sim.testing observes each
        # sample through add_sample_observer
        self._fast = None
        self._state_topics = tuple(msgs.STATE_TOPICS) + (
            ('/clock',) if '/clock' in self._pubs else ())
        self._state_publish = tuple(
            rclpy_private.raw_publisher(self._pubs[k]) for k in self._state_topics)
        self._env_publish = tuple(
            rclpy_private.raw_publisher(self._pubs[k]) for k in self._env_topics)
        # recorded together, one group a sample: the state topics, the environment, /clock
        # (which a timer FSW's lockstep records at its ticks only)
        clock = '/clock' in self._pubs
        self._record_topics = (tuple(msgs.STATE_TOPICS) + self._env_topics
                               + (('/clock',) if clock and not self._timer_fsw else ()))
        self._data_pubs = tuple(self._pubs[k] for k in msgs.STATE_TOPICS) + tuple(
            self._pubs[k] for k in self._env_topics) + tuple(
            self._pubs[k] for k in self._rod_topics) + tuple(
            self._pubs[topic] for topic, _ in self._sensor_msgs.topics.values())
        self._publish = self._publish_state
        self._anchor()
        self._init_diagnostics()
        self.publish_descriptions()
        # lockstep_fsw 'timer': the first sample is recorded, not published; nobody answers it,
        # and a copy still queued at the first tick would be read in place of that tick's
        self._publish_state(to_topics=not self._timer_fsw)
        self._last_sample_wall = self._last_publish

    # --- commands ------------------------------------------------------------------------

    def _reject(self, what, err, msg):
        if msg is not None:
            self._record_command(what, msg, True)
        self.rejected_commands += 1
        self.get_logger().warning(f'rejected {what}: {err} ({self.rejected_commands} so far)',
                                  throttle_duration_sec=1.0)

    def _on_wheel_cmd(self, msg):
        self.received_commands += 1
        if self.config.lockstep:
            # taken in order of arrival; each answer drives its own period at once, so that
            # two commands arriving before the next update() each drive their own period
            self._inbox.append(('wheel_torque_cmd', msg))
            self._take_inbox()
        else:
            self._take_wheel(msg)

    def _on_body_cmd(self, msg):
        self.received_commands += 1
        if self.config.lockstep:
            self._inbox.append(('body_torque_cmd', msg))
            self._take_inbox()
        else:
            self._take_body(msg)

    def _on_mtq_cmd(self, msg):
        self.received_commands += 1
        if self.config.lockstep:
            self._inbox.append((rod_msgs.CMD, msg))
            self._take_inbox()
        else:
            self._take_mtq(msg)

    def _take_mtq(self, msg):
        """Hold a magnetorquer command (recorded); return False if it is rejected."""
        try:
            self.sim.set_magnetorquer_command(msg.data)
        except CommandRejected as e:
            self._reject(rod_msgs.CMD, e, msg)
            return False
        self._record_command(rod_msgs.CMD, msg, False)
        self._held_msgs[rod_msgs.CMD] = msg
        for observer in self._command_observers:
            observer(rod_msgs.CMD, tuple(msg.data), self.sim.t)
        return True

    def _take_wheel(self, msg):
        """Hold a wheel command (recorded); return False if it is rejected."""
        try:
            self.sim.set_wheel_command(msg.data)
        except CommandRejected as e:
            self._reject('wheel_torque_cmd', e, msg)
            return False
        self._record_command('wheel_torque_cmd', msg, False)
        self._held_msgs['wheel_torque_cmd'] = msg
        for observer in self._command_observers:
            observer('wheel_torque_cmd', tuple(msg.data), self.sim.t)
        return True

    def _take_body(self, msg):
        v = msg.vector
        try:
            self.sim.set_body_torque_command((v.x, v.y, v.z))
        except CommandRejected as e:
            self._reject('body_torque_cmd', e, msg)
            return False
        self._record_command('body_torque_cmd', msg, False)
        self._held_msgs['body_torque_cmd'] = msg
        for observer in self._command_observers:
            observer('body_torque_cmd', (v.x, v.y, v.z), self.sim.t)
        return True

    def add_sample_observer(self, observer: Callable[['AttitudeSimNode'], None]) -> None:
        """
        Call ``observer(node)`` after each recorded sample is published (not for repeats).

        The public hook of :mod:`attitude_sim.testing`: the sample is published by the same
        path as without observers; ``node.sim.sample()`` gives its quantities.
        """
        self._sample_observers.append(observer)

    @property
    def environment_topics(self) -> tuple:
        """Return the environment topics published at each sample, in order (none: no epoch)."""
        return self._env_topics

    def add_command_observer(self, observer: Callable[[str, tuple, float], None]) -> None:
        """Call ``observer(topic, values, t)`` for each valid command taken (t: simulated s)."""
        self._command_observers.append(observer)

    def _record_command(self, name, msg, rejected):
        if self.recorder is not None:
            self.recorder.record_command(name, msg, self.sim.t, rejected)

    # --- services and parameter changes --------------------------------------------------

    def _on_reset(self, request, response):
        self.sim.reset(self.config)
        self._anchor()
        self._publish()
        response.success = True
        response.message = f'reset to the initial state at t = {self.sim.t:.6f} s'
        return response

    def _on_pause(self, request, response):
        self.paused = bool(request.data)
        self._anchor()
        response.success = True
        response.message = 'paused' if self.paused else 'running'
        return response

    def _on_step(self, request, response):
        if not (self.paused or self.config.lockstep):
            response.success = False
            response.message = 'not paused and not in lockstep: nothing to step'
            return response
        self.pending_steps += 1
        response.success = True
        response.message = f'stepping one publish period ({self.period:g} s)'
        return response

    def _on_pre_set_parameters(self, params):
        """
        Give each run-time change its declared type, before rclpy's check.

        :func:`attitude_sim.node.parameters.as_declared_types`, with the values in force.
        """
        return parameters.as_declared_types(params, self.get_parameter)

    def _on_set_parameters(self, params):
        """
        Validate run-time changes (rate_factor, initial.*) as a whole; refuse with the reason.

        ``initial.*`` changes take effect at the next ``~/reset``.
        """
        reason = parameters.refusal(params)
        if reason is not None:
            return SetParametersResult(successful=False, reason=reason)
        initial = {p.name: parameters.plain(p.value) for p in params
                   if p.name.startswith('initial.')}
        if initial:
            values = dict(self.param_values, **initial)
            try:
                new = cfg.build_config(values)
            except cfg.ConfigError as e:
                return SetParametersResult(successful=False, reason=str(e))
            self.param_values = values
            self.config = new
        for p in params:
            if p.name == 'rate_factor':
                self.rate_factor = p.value
                self._anchor()
        return SetParametersResult(successful=True)

    # --- publishing ----------------------------------------------------------------------

    def publish_sample(self, record: bool = True) -> Sample:
        """
        Publish (and record, unless a repeat) every state topic, and /clock, now.

        The environment and sensor topics too, as at every sample.

        Returns the :class:`attitude_sim.engine.Sample` published (built for the caller: the
        node's own per-sample path, :meth:`_publish_state`, does not build one).
        """
        self._publish_state(record)
        return self.sim.sample()

    def _publish_state(self, record=True, to_topics=True):
        """
        Publish (and record, unless a repeat) the state topics, environment, sensors, /clock.

        /clock comes last, so that it never announces a time whose samples were not sent.
        The environment is a function of the time and state (a heartbeat or a reset publishes
        it again as it is).
        With ``lockstep_fsw`` 'timer' it is published at the ticks only, and held back until
        every reader has acknowledged what was published since the last tick
        (:meth:`_publish_clock_when_acked`). ``to_topics`` False: recorded only.
        """
        sim = self.sim
        fast = self._fast
        clock = '/clock' in self._pubs
        if fast is None or fast[0] is not sim.model or fast[1] is not sim.orbit:
            made = make_state_packer(sim, clock)
            fast = self._fast = (sim.model, sim.orbit, None if made is None else made[1])
        t = sim.t
        if fast[2] is not None:
            out = fast[2](t, sim.y, sim.u_applied)
        else:
            out = tuple(self._packer.pack(sim.sample(), clock=clock).values())
        # the engine's environment of this state (cached: the next period's torque is it)
        env = self._env_msgs.pack(t, sim.environment()) if self._env_topics else ()
        publishers = self._state_publish
        if to_topics:
            for publish, data in zip(publishers[:-1] if clock else publishers, out):
                publish(data)
            for publish, data in zip(self._env_publish, env):
                publish(data)
        if record and self.recorder is not None:
            if clock:
                # with a timer FSW, /clock is recorded when it is published (at the ticks)
                datas = out[:-1] + env if self._timer_fsw else out[:-1] + env + out[-1:]
            else:
                datas = out + env
            self.recorder.write_sample(self._record_topics, datas, msgs.stamp_ns(t))
        self.published += 1
        self._last_publish = time.monotonic()
        if self._rod_topics:
            self._emit({rod_msgs.STATE: rod_msgs.state_message(
                self.sim.rods.names, sim.m_applied, t)}, t, record, to_topics)
        if self._sensor_msgs.topics:
            self._publish_sensors(t, record, to_topics)
        if self.config.lockstep and not self._fsw_seen and not self._kick_due:
            self._kick_due = True   # published before any FSW was there (checked in update)
        if clock and to_topics:
            if self._timer_fsw:
                if self.config.is_fsw_tick(sim.steps // self.config.steps_per_publish):
                    self._clock_pending = out[-1]
                    self._clock_record = record
                    self._ack_pubs = self._data_pubs
                    self._ack_since = time.monotonic()
            else:
                publishers[-1](out[-1])
        if record:
            for observer in self._sample_observers:
                observer(self)

    def publish_descriptions(self) -> None:
        """Publish (and record) the latched orbit and wheel-set descriptions, stamp 0."""
        name = self.get_fully_qualified_name()
        self._emit({'orbit': msgs.orbit_message(self.config.orbit, name, R_EARTH, MU_EARTH,
                                                self.config.environment),
                    'wheel_set': msgs.wheel_set_message(self.config.wheels, name)}, 0.0)

    def _publish_sensors(self, t, record=True, to_topics=True):
        """Publish the sensor readings due at t (or, at a repeated t, the last ones again)."""
        readings = self.sim.read_sensors()
        out = (self._sensor_msgs.build(readings, t) if readings
               else self._sensor_msgs.repeat(t))
        if out:
            self._emit(out, t, record, to_topics)

    def _emit(self, out, t, record=True, to_topics=True):
        """Publish messages objects; when recording, serialize once, publish and record."""
        if self.recorder is None or not record:
            if to_topics:
                for name, m in out.items():
                    self._pubs[name].publish(m)
            return
        ns = msgs.stamp_ns(t)
        for name, m in out.items():
            data = cdr.exact(serialize_message(m), m)
            if to_topics:
                self._pubs[name].publish(data)
            self.recorder.write(name, data, ns)

    def finish(self) -> Optional[str]:
        """Flush and close the recording (idempotent); return its error or None."""
        if self.recorder is not None:
            self.recorder.close()
            self._recording_failed = self.recorder.error
            self.recorder = None
        return self._recording_failed


_STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)


class _Stops:
    """
    SIGINT and SIGTERM, to the node alone or to its process group, stop it alike and cleanly.

    rclpy's default (``rclpy.init``, Jazzy 7.1.6) installs one C handler for both signals: it
    shuts the contexts down from a thread of its own, then calls the handler that was there
    before it: for SIGTERM none (SIG_DFL is not called), for SIGINT Python's, which raises
    KeyboardInterrupt wherever the main thread is, in the middle of closing the recording
    too. Here both first get a Python handler that only notes the stop (no exception
    anywhere); rclpy's handler, which chains to it, is installed once the node is built (a
    signal during start-up stops the node after it is built, not halfway: entities made on a
    context shut down raise) and uninstalled when the run ends (a second signal while the
    recording is finished is noted, nothing more).
    """

    def __init__(self):
        self.requested = False
        self._before = {sig: signal.signal(sig, self._note) for sig in _STOP_SIGNALS}

    def _note(self, signum, frame):
        self.requested = True

    def restore(self):
        for sig, handler in self._before.items():
            signal.signal(sig, handler)


def main(args: Optional[List[str]] = None) -> int:
    """
    Console script ``attitude_sim_node``: exit 0 on stop_after, SIGINT or SIGTERM.

    Exit 0 only with a finished recording (if one was asked for). Exit 2: invalid parameters
    (nothing started). Exit 1: the run went on but its recording failed (a writing error such
    as a full disk, reported once with its cause, or the writing process died; the bag holds
    what was written before). ``-h``/``--help`` (outside ``--ros-args``): print the usage and
    the parameter table, exit 0, start nothing. SIGINT and SIGTERM: :class:`_Stops`.
    """
    argv = sys.argv if args is None else args
    doubles = {p.name for p in cfg.PARAMETERS if p.type in ('double', 'double[]')}
    with cli.integers_as_doubles(argv, doubles, cfg.as_double,
                                 'attitude_sim: invalid parameters') as ros_argv:
        if any(a in ('-h', '--help')
               for a in cli.non_ros_args(ros_argv, 'attitude_sim_node')[1:]):
            sys.stdout.write(usage())
            return 0
        fastdds.use_lockstep_profile()
        stops = _Stops()
        rclpy.init(args=ros_argv, signal_handler_options=SignalHandlerOptions.NO)
    try:
        node = AttitudeSimNode(argv=argv)
    except cfg.ConfigError as e:
        print(f'attitude_sim: invalid parameters: {e}', file=sys.stderr)
        rclpy.try_shutdown()
        stops.restore()
        return 2
    install_signal_handlers(SignalHandlerOptions.ALL)
    executor = make_executor()
    executor.add_node(node)
    try:
        if not stops.requested:  # else a signal came during start-up: stop at once
            node.run(executor)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        uninstall_signal_handlers()
        pacing = node.pacing_summary()
        if pacing is not None:
            print('attitude_sim: real-time pacing: {periods} periods, period error p50 '
                  '{p50_ms:.3f} ms, p99 {p99_ms:.3f} ms, max {max_ms:.3f} ms, drift (simulated '
                  'minus wall) {drift_ms:+.3f} ms, worst {worst_ms:+.3f} ms in the last second, '
                  '{overruns} overruns'.format(
                      p50_ms=pacing['p50'] * 1e3, p99_ms=pacing['p99'] * 1e3,
                      max_ms=pacing['max'] * 1e3, drift_ms=pacing['drift'] * 1e3,
                      worst_ms=pacing['worst_offset'] * 1e3, **pacing),
                  file=sys.stderr, flush=True)
        failed = node.finish()
        executor.remove_node(node)
        node.destroy_node()
        rclpy.try_shutdown()
    code = 0
    if failed is not None:
        if not node._recording_error_logged:  # reported once: during the run, or here
            print(f'attitude_sim: recording failed: {failed}', file=sys.stderr)
        code = 1
    if args is None:
        cli.exit_now(code)  # run as the program: everything is closed, skip the teardown
    stops.restore()
    return code


if __name__ == '__main__':
    sys.exit(main())
