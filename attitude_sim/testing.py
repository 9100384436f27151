# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Launch-free tests of flight software (FSW) against attitude_sim.

::

    from attitude_sim.testing import Simulation

    with Simulation('leo_slew', overrides={'stop_after': 0.0}) as sim:
        sim.add_node(lambda context: MyFsw(context=context))
        sim.run_until(lambda s: s.latest('attitude') is not None and ..., timeout=60.0)
        assert sim.check().passed

A :class:`Simulation` starts the simulator node in this process on its own rclpy ``Context``
initialised with its own ROS domain id (reserved with an exclusive lock file, see
:func:`reserve_domain`), so that concurrent simulations, in this process or in others on the
machine, never hear each other (``/clock`` and ``/diagnostics`` are absolute names: a
namespace alone would not isolate them). It runs in lockstep by default: one publish period per
``wheel_torque_cmd`` received (per ``magnetorquer_cmd`` on a spacecraft with magnetorquers and
no wheels). Several simulations may run one after another or side by side
in one process, also from a worker thread (no signal handlers are installed).

The pytest plugin (:mod:`attitude_sim.pytest_plugin`, entry point ``pytest11``) provides the
fixture ``attitude_sim``, a factory of simulations closed at the end of the test.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence
import math
import os
import pathlib
import shutil
import subprocess
import tempfile
import time
from types import TracebackType
from typing import Any, cast, Literal, NamedTuple, Self, TYPE_CHECKING, TypeVar

from attitude_sim import processes
from attitude_sim.contract import stamp_of
from attitude_sim.domains import DomainLease, DOMAINS_ENV, LOCK_DIR_ENV  # noqa: F401
from attitude_sim.node import fastdds
# the process control testing shares with the demo and the campaign runner, re-exported
from attitude_sim.processes import load_params, scenario_path, stop_process  # noqa: F401
import numpy as np
from numpy.typing import NDArray

if TYPE_CHECKING:
    import threading

    from attitude_sim.check.checker import Context as CheckContext
    from attitude_sim.check.verdict import Check
    from attitude_sim.config import SimConfig
    from attitude_sim.dynamics.sun_sensor import SunReading
    from attitude_sim.engine import Sample, Simulator
    from attitude_sim.engine.surroundings import EnvironmentState
    from attitude_sim.node.sim_node import AttitudeSimNode
    from rclpy.context import Context
    from rclpy.executors import Executor, SingleThreadedExecutor
    from rclpy.node import Node
    from rclpy.publisher import Publisher

N = TypeVar('N', bound='Node')
"""The type of an FSW node a factory makes."""
Command = tuple[float, tuple[float, ...]]
"""A command received: (simulated time s, values)."""

# before this process's first rclpy.init: fast DDS acknowledgements for the lockstep of a timer
# FSW (attitude_sim.node.fastdds; a profile file the user set is kept)
fastdds.use_lockstep_profile()


class SimulationError(RuntimeError):
    """The simulation cannot do what was asked (finished, closed, timed out, no recording)."""


class SimulationTimeout(SimulationError):
    """``run_until`` did not reach its goal within the wall-clock timeout."""


class SaturationEvent(NamedTuple):
    """
    A wheel limit starting to act: wheel name, simulated time (s), limit.

    ``limit``: ``'max_torque'`` or ``'max_momentum'``.
    """

    wheel: str
    t: float
    limit: str


def reserve_domain() -> DomainLease:
    """
    Reserve a free ROS domain id (:func:`attitude_sim.processes.reserve_domain`).

    Raises :class:`SimulationError` when every id is taken or the range is malformed.
    """
    try:
        return processes.reserve_domain()
    except processes.DomainsTaken as e:
        raise SimulationError(str(e)) from None


_FIELDS: dict[str, tuple[tuple[str, str], ...]] = {
    # topic -> (field, Sample attribute) beside 't'
    'attitude': (('q', 'q_AB'),),
    'attitude_inertial': (('q', 'q_NB'),),
    'attitude_rpy': (('rpy', 'rpy'),),
    'body_rate': (('omega', 'omega_BN_B'),),
    'wheel_momentum': (('h', 'h'),),
    'wheel_state': (('angle', 'wheel_angle'), ('speed', 'wheel_speed'),
                    ('u_applied', 'u_applied')),
    'angular_momentum': (('H', 'H_N'),),
    'imu': (('q', 'q_NB'), ('omega', 'omega_BN_B')),
    'state': (('q_NB', 'q_NB'), ('q_AB', 'q_AB'), ('rpy', 'rpy'), ('omega', 'omega_BN_B'),
              ('h', 'h'), ('wheel_angle', 'wheel_angle'), ('wheel_speed', 'wheel_speed'),
              ('u_applied', 'u_applied'), ('H', 'H_N'), ('saturated', 'saturated')),
    'magnetorquer_state': (('m_applied', 'm_applied'),),
}
MAGNETOMETER = 'sensors/magnetometer'
"""The measured topic :meth:`Simulation.history` keeps: ``B`` (T, body axes) per reading."""


_Getter = Callable[['EnvironmentState'], Sequence[float]]
_ENVIRONMENT: dict[str, tuple[tuple[str, _Getter | None], ...]] = {
    # environment topic -> (field, its value of an EnvironmentState; None: the shadow, a scalar)
    'environment/magnetic_field': (('B', lambda e: e.B_B),),
    'environment/sun_direction': (('sun', lambda e: e.sun_B),),
    'environment/eclipse': (('shadow', None),),
    'environment/position': (('r', lambda e: e.s.r_N),),
    'environment/position_ecef': (('r', lambda e: e.s.r_E),),
    'environment/torques/total': (('torque', lambda e: e.tau_B),),
    'environment': (('B', lambda e: e.B_B), ('sun', lambda e: e.sun_B), ('shadow', None),
                    ('r_N', lambda e: e.s.r_N), ('r_E', lambda e: e.s.r_E),
                    ('torque', lambda e: e.tau_B)),
}


_SUN: dict[str, str] = {
    # sun sensor topic -> its field beside 't' (a SunReading's s_B, readings)
    'sensors/sun': 's',
    'sensors/sun_heads': 'reading',
}


def _term(i: int) -> _Getter:
    """Return the getter of the torque of the i-th disturbance term."""
    return lambda e: e.terms[i]


class CheckResult:
    """
    The offline checker's verdict on a session: ``passed``, ``checks`` (rows), ``notes``.

    ``passed``: no judged check failed; the rows not judged (a precondition the session does
    not meet, e.g. too short for a sensor statistic) are listed in :attr:`not_judged`.
    """

    def __init__(self, path: str | os.PathLike[str], checks: Iterable[Check],
                 notes: Iterable[str]) -> None:
        self.path = str(path)
        self.checks = list(checks)
        self.notes = list(notes)
        self.passed = not any(c.failed for c in self.checks)

    @property
    def failed(self) -> list[Check]:
        """Return the rows that failed."""
        return [c for c in self.checks if c.failed]

    @property
    def not_judged(self) -> list[Check]:
        """Return the rows not judged (``reason`` says why)."""
        return [c for c in self.checks if not c.judged]

    def row(self, name_part: str) -> Check:
        """Return the first row whose name contains ``name_part`` (KeyError if none)."""
        for c in self.checks:
            if name_part in c.name:
                return c
        raise KeyError(name_part)

    def __str__(self) -> str:
        from attitude_sim.check.checker import format_table
        return '\n'.join(self.notes + [format_table(self.checks)])

    __repr__ = __str__


class Simulation:
    """
    One simulated spacecraft on its own rclpy Context and ROS domain, for tests.

    ``scenario``: a name in ``config/scenarios/`` or a params file path. ``overrides``: parameter
    values (dict) on top of it; the simulation sets ``lockstep: true``, ``rate_factor: 0.0``
    and ``publish_clock: true`` unless overridden. ``record``: the bag directory to keep; None
    records to a temporary directory (removed at close) so that :meth:`check` works.
    ``namespace``: ROS namespace of every node of the simulation (``-r __ns:=...`` on its
    context and on spawned processes). Invalid parameters raise
    :class:`attitude_sim.config.ConfigError` naming the parameter and the rule.
    """

    node: AttitudeSimNode
    """The simulator node (``node.sim``: its engine)."""
    config: SimConfig
    """The node's validated configuration."""
    executor: SingleThreadedExecutor
    """The executor of the simulator and the FSW nodes added by :meth:`add_node`."""
    context: Context
    """The simulation's rclpy Context (its own ROS domain, :attr:`domain_id`)."""
    check_context: CheckContext
    """The checker's view of the recording, after :meth:`check`."""
    _test_node: Node

    def __init__(self, scenario: str | os.PathLike[str],
                 overrides: Mapping[str, object] | None = None,
                 record: str | os.PathLike[str] | None = None,
                 namespace: str | None = None) -> None:
        import rclpy
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.parameter import Parameter
        from rclpy.signals import SignalHandlerOptions

        self.scenario_file = scenario_path(scenario)
        params = load_params(self.scenario_file)
        params.setdefault('scenario', pathlib.Path(self.scenario_file).stem)
        params.update({'lockstep': True, 'rate_factor': 0.0, 'publish_clock': True})
        params.update(overrides or {})
        self._tmp: str | None = None
        if record is None:
            self._tmp = tempfile.mkdtemp(prefix='attitude_sim_')
            record = os.path.join(self._tmp, 'session')
        self.record_path = str(record)
        params['record.path'] = self.record_path
        self.parameters = params
        self.namespace = namespace
        self._closed = False
        self._finished = False
        self._fsw: list[Node] = []
        self._procs: list[subprocess.Popen[Any]] = []
        self._threads: list[tuple[threading.Event, threading.Thread, Executor, Node]] = []
        self._pred: Callable[[Simulation], bool] | None = None
        self._samples: list[Sample] = []
        self._environments: list[EnvironmentState | None] = []   # beside each sample
        self._sun: list[tuple[float, SunReading]] = []   # each sun sensor sample published
        self._commands: dict[str, list[Command]] = {'wheel_torque_cmd': [],
                                                    'body_torque_cmd': [],
                                                    'magnetorquer_cmd': []}
        self._magnetometer: list[tuple[float, tuple[float, ...]]] = []
        self._events: list[SaturationEvent] = []
        self._sat_state: dict[tuple[str, str], bool] = {}
        self._cmd_pub: Publisher | None = None
        self._body_pub: Publisher | None = None
        self._mtq_pub: Publisher | None = None
        self._lease = reserve_domain()
        self.domain_id = self._lease.domain_id
        os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
        self.context = rclpy.Context()
        args = ['attitude_sim.testing']
        if namespace:
            args += ['--ros-args', '-r', f'__ns:={namespace}']
        try:
            rclpy.init(args=args, context=self.context, domain_id=self.domain_id,
                       signal_handler_options=SignalHandlerOptions.NO)
            from attitude_sim.node.sim_node import AttitudeSimNode
            self.node = AttitudeSimNode(context=self.context, parameter_overrides=[
                Parameter(k, value=_param_value(k, v)) for k, v in params.items()])
            self.config = self.node.config
            # observed through the node's public hooks: the node publishes and records by the
            # same path as a deployed one (the generated packer, the command inbox)
            self.node.add_sample_observer(self._on_sample)
            self.node.add_command_observer(self._observe_command)
            self._on_sample(self.node)   # the first sample, published by the constructor
            self._test_node = rclpy.create_node('attitude_sim_testing', context=self.context)
            self.executor = SingleThreadedExecutor(context=self.context)
            self.executor.add_node(self.node)
            self.executor.add_node(self._test_node)
        except BaseException:
            self.close()
            raise

    # --- context manager -----------------------------------------------------------------

    def __enter__(self) -> Self:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> Literal[False]:
        self.close()
        return False

    # --- FSW -----------------------------------------------------------------------------

    def add_node(self, node_factory: Callable[[Context], N]) -> N:
        """
        Run an FSW node in this simulation's executor: ``node_factory(context)`` -> Node.

        The node must be created on the given ``context`` (``MyNode(context=context)``); the
        simulation's namespace, if any, applies to it. Returns the node.
        """
        self._require_open()
        fsw = node_factory(self.context)
        self.executor.add_node(fsw)
        self._fsw.append(fsw)
        return fsw

    def child_env(self) -> dict[str, str]:
        """Return the environment that places a process in this simulation's ROS graph."""
        env = dict(os.environ)
        env['ROS_DOMAIN_ID'] = str(self.domain_id)
        env['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
        env.pop('ROS_STATIC_PEERS', None)
        fastdds.use_lockstep_profile(env)
        return env

    def spawn(self, argv: Iterable[object], **popen_kwargs: Any) -> subprocess.Popen[Any]:
        """
        Run an FSW executable in another process that reaches this simulation.

        The child gets ``ROS_DOMAIN_ID`` of this simulation, ``ROS_AUTOMATIC_DISCOVERY_RANGE=
        LOCALHOST`` and, with a namespace, ``--ros-args -r __ns:=NS`` appended to ``argv``. It
        is stopped (SIGINT, then SIGKILL after 5 s) at close. Returns the ``Popen``.
        """
        self._require_open()
        args = [str(a) for a in argv]
        if self.namespace:
            args += ['--ros-args', '-r', f'__ns:={self.namespace}']
        proc = subprocess.Popen(args, env=self.child_env(), **popen_kwargs)
        self._procs.append(proc)
        return proc

    # --- running -------------------------------------------------------------------------

    @property
    def t(self) -> float:
        """Return the simulated time, s."""
        return self.node.sim.t

    @property
    def finished(self) -> bool:
        """Tell whether the simulation has ended (``stop_after`` reached or :meth:`check`)."""
        return self._finished or self.node.finished

    def _require_open(self) -> None:
        if self._closed:
            raise SimulationError('the simulation is closed')

    def _require_running(self) -> None:
        self._require_open()
        if self.finished:
            raise SimulationError(f'the simulation has ended at t = {self.t:g} s '
                                  '(stop_after reached or check() called)')

    def _spin(self, timeout: float) -> None:
        """Process one event; in lockstep (or paused) advance by the steps it brought."""
        self.executor.spin_once(timeout_sec=timeout)
        if self.config.lockstep or self.node.paused:
            self.node.update()

    def _drain(self, rounds: int = 50) -> None:
        """Process what is ready (deliveries to the FSW and to the simulator), no waiting."""
        for _ in range(rounds):
            self._spin(0.0)

    def step(self, n: int = 1) -> float:
        """Advance ``n`` publish periods with the held commands; return the simulated time."""
        self._require_running()
        self.node.horizon = math.inf   # an explicit request to advance
        self._step(n)
        return self.t

    def _step(self, n: int = 1) -> None:
        for _ in range(int(n)):
            if self.node.finished:
                break
            self.node._advance()
            self._drain(5)

    def add_fsw_executor(self, executor_factory: Callable[[Context], Executor],
                         node_factory: Callable[[Context], N]) -> N:
        """
        Run an FSW node on an executor of its own, in a thread: for FSWs built around one.

        ``executor_factory(context)`` gives the executor (e.g. ``lambda c:
        MultiThreadedExecutor(context=c)``), ``node_factory(context)`` the node. The thread
        spins until :meth:`close`. Returns the node.
        """
        import threading
        self._require_open()
        fsw = node_factory(self.context)
        executor = executor_factory(self.context)
        executor.add_node(fsw)
        stop = threading.Event()

        def spin() -> None:
            while not stop.is_set():
                try:
                    executor.spin_once(timeout_sec=0.05)
                except Exception:  # noqa: B902 - the context is going down at close
                    if stop.is_set():
                        return
                    raise
        thread = threading.Thread(target=spin, name=f'fsw-{fsw.get_name()}', daemon=True)
        thread.start()
        self._fsw.append(fsw)
        self._threads.append((stop, thread, executor, fsw))
        return fsw

    def _command_publisher(self, attr: str, msg_type: type[Any], topic: str) -> Publisher:
        from attitude_sim.node.sim_node import COMMAND_QOS
        pub = getattr(self, attr)
        if pub is None:
            pub = self._test_node.create_publisher(msg_type, topic, COMMAND_QOS)
            setattr(self, attr, pub)
            deadline = time.monotonic() + 10.0
            while pub.get_subscription_count() == 0:
                if time.monotonic() > deadline:
                    raise SimulationError(f'the simulator did not subscribe to {topic} within '
                                          '10 s')
                self._spin(0.01)
        return pub

    def command_wheels(self, u: Iterable[float], timeout: float = 10.0) -> float:
        """
        Send one ``wheel_torque_cmd`` (N m per wheel) as an FSW would, and wait until handled.

        In lockstep this advances one publish period with ``u``; otherwise ``u`` is held from
        now on. A rejected command (wrong length, NaN) is counted and changes nothing.
        """
        from std_msgs.msg import Float64MultiArray
        self._require_running()
        self.node.horizon = math.inf
        pub = self._command_publisher('_cmd_pub', Float64MultiArray, 'wheel_torque_cmd')
        before = self.node.received_commands
        pub.publish(Float64MultiArray(data=[float(x) for x in u]))
        self._wait(lambda: self.node.received_commands > before and not self.node._inbox
                   and self.node.pending_steps == 0,
                   timeout, 'the simulator to receive the wheel_torque_cmd')
        self._drain(5)
        return self.t

    def command_magnetorquers(self, m: Iterable[float], timeout: float = 10.0) -> float:
        """
        Send one ``magnetorquer_cmd`` (A m^2 per rod) as an FSW would, and wait until handled.

        In lockstep on a spacecraft without wheels this advances one publish period with
        ``m``; otherwise ``m`` is held from now on (send it before the wheel command of the
        same period). A rejected command (wrong length, NaN) is counted and changes nothing.
        """
        from std_msgs.msg import Float64MultiArray
        self._require_running()
        if not self.config.magnetorquers:
            raise SimulationError('this spacecraft has no magnetorquers (magnetorquers.names '
                                  'is empty)')
        self.node.horizon = math.inf
        pub = self._command_publisher('_mtq_pub', Float64MultiArray, 'magnetorquer_cmd')
        before = self.node.received_commands
        pub.publish(Float64MultiArray(data=[float(x) for x in m]))
        self._wait(lambda: self.node.received_commands > before and not self.node._inbox
                   and self.node.pending_steps == 0,
                   timeout, 'the simulator to receive the magnetorquer_cmd')
        self._drain(5)
        return self.t

    def command_body_torque(self, torque: Iterable[float], timeout: float = 10.0) -> float:
        """Send one ``body_torque_cmd`` (N m, body axes) and wait until it is handled."""
        from geometry_msgs.msg import Vector3Stamped
        self._require_running()
        self.node.horizon = math.inf
        pub = self._command_publisher('_body_pub', Vector3Stamped, 'body_torque_cmd')
        before = self.node.received_commands
        m = Vector3Stamped()
        m.header.stamp.sec, m.header.stamp.nanosec = stamp_of(self.t)
        m.vector.x, m.vector.y, m.vector.z = (float(x) for x in torque)
        pub.publish(m)
        self._wait(lambda: self.node.received_commands > before, timeout,
                   'the simulator to receive the body_torque_cmd')
        return self.t

    def _wait(self, cond: Callable[[], bool], timeout: float, what: str) -> None:
        deadline = time.monotonic() + timeout
        while not cond():
            if time.monotonic() > deadline:
                raise SimulationTimeout(f'timed out after {timeout:g} s (wall) waiting for '
                                        f'{what} (simulated time {self.t:g} s)')
            self._spin(0.01)

    def run_until(self, until: float | Callable[[Simulation], bool],
                  timeout: float = 60.0) -> float:
        """
        Advance simulated time until ``until`` (s) is reached or ``until(sim)`` is true.

        With an FSW attached (:meth:`add_node`, :meth:`add_fsw_executor`, :meth:`spawn`) in
        lockstep, its commands drive the periods (the node waits until the FSW has joined:
        :meth:`attitude_sim.node.sim_node.AttitudeSimNode.fsw_ready`); without one, the
        simulation steps itself with the held commands; with ``lockstep: false`` the node
        paces itself by ``rate_factor``. It never goes past ``until``: the node holds at that
        time (commands arriving there wait for the next call), and a predicate is evaluated
        after every sample, the run stopping at the first one where it holds. Raises
        :class:`SimulationTimeout` after ``timeout`` wall seconds, naming what was awaited and
        what the simulator waits for, and :class:`SimulationError` if ``stop_after`` ends the
        run first. Returns the simulated time.
        """
        self._require_running()
        node = self.node
        if callable(until):
            pred = until
            what = f'predicate {getattr(until, "__name__", repr(until))}'
            node.horizon = math.inf
        else:
            target = float(until)
            if target < self.t - 1e-9 * max(1.0, abs(target)):
                raise SimulationError(f'simulated time {target:g} s has passed (t = {self.t:g} s)')

            def pred(sim: Simulation) -> bool:
                return node._at_horizon()
            what = f'simulated time {target:g} s'
            node.horizon = target
        deadline = time.monotonic() + timeout
        lockstep = self.config.lockstep
        driven = bool(self._fsw or self._procs) and lockstep
        self._pred = None if not callable(until) else pred
        try:
            if pred(self):
                return self.t
            if driven and node._inbox:
                node._take_inbox()   # commands that waited at the previous horizon
            while not (pred(self) or node._at_horizon()):
                if node.finished:
                    raise SimulationError(f'stop_after ({self.config.stop_after:g} s) ended the '
                                          f'run at t = {self.t:g} s before {what}')
                if time.monotonic() > deadline:
                    raise SimulationTimeout(self._timeout_message(what, timeout))
                if not lockstep and not node.paused:
                    # free running: the node's own pacing (rate_factor; 0 = as fast as possible)
                    wait = node.update()
                    self.executor.spin_once(timeout_sec=min(max(wait, 0.0), 0.05))
                    continue
                if not driven:
                    self._step()
                    continue
                for p in self._procs:
                    if p.poll() is not None:
                        raise SimulationError(f'FSW process {p.args!r} exited with code '
                                              f'{p.returncode} at simulated time {self.t:g} s')
                self._spin(0.05)
        finally:
            self._pred = None
            node.horizon = math.inf if callable(until) else node.horizon
        return self.t

    def _timeout_message(self, what: str, timeout: float) -> str:
        node = self.node
        drive = node._drive
        cmds = self._commands[drive]
        last = (f'the last {drive} arrived at simulated time {cmds[-1][0]:g} s'
                if cmds else f'no {drive} has arrived')
        fsw = [n.get_name() for n in self._fsw]
        fsw += [' '.join(map(str, p.args)) if isinstance(p.args, list) else str(p.args)
                for p in self._procs]
        who = f'FSW: {", ".join(fsw)}' if fsw else 'no FSW attached'
        if not self.config.lockstep:
            waits = 'the simulator runs free (lockstep false)'
        elif not node._fsw_seen:
            waits = f'the simulator waits for the FSW to join: {node.fsw_missing() or "ready"}'
        elif node._clock_pending is not None:
            waits = ('the simulator waits for every reader to acknowledge the sample at '
                     f't = {self.t:g} s before publishing /clock')
        else:
            waits = (f'the simulator waits for the {drive} answering the sample at '
                     f't = {self.t:g} s')
        return (f'timed out after {timeout:g} s (wall) waiting for {what}: {waits}; '
                f'{last} ({node.received_commands} received, {node.rejected_commands} '
                f'rejected; {who})')

    # --- observations --------------------------------------------------------------------

    def _on_sample(self, node: AttitudeSimNode) -> None:
        self._observe(node.sim.sample(), node.sim)
        last = node._sensor_msgs.last.get(MAGNETOMETER)
        if last is not None and last[0] == node.sim.t:
            b = last[1].magnetic_field
            row = (last[0], (b.x, b.y, b.z))   # the published reading, bit for bit
            if self._magnetometer and self._magnetometer[-1][0] == row[0]:
                self._magnetometer[-1] = row
            else:
                self._magnetometer.append(row)
        if self._pred is not None and self._pred(self):
            node.horizon = node.sim.t   # the first sample where the predicate holds: stop here

    def _observe(self, sample: Sample, sim: Simulator) -> None:
        env = sim.environment()   # what the node published (cached by the engine)
        if self._samples and self._samples[-1].t == sample.t:
            self._samples[-1] = sample   # a republished sample (heartbeat, reset)
            self._environments[-1] = env
        else:
            self._samples.append(sample)
            self._environments.append(env)
        sun = sim.sensors.reading_at('sun', sim.steps)
        if sun is not None:
            row = (sample.t, cast('SunReading', sun))
            if self._sun and self._sun[-1][0] == sample.t:
                self._sun[-1] = row
            else:
                self._sun.append(row)
        wheels = self.config.wheels if hasattr(self, 'config') else sim.config.wheels
        if not wheels:
            return
        held = sim.held_wheel_command()
        for j, w in enumerate(wheels):
            for limit, on in (('max_torque', w.max_torque > 0.0 and abs(held[j]) > w.max_torque),
                              ('max_momentum', bool(sample.saturated[j]))):
                key = (w.name, limit)
                if on and not self._sat_state.get(key):
                    self._events.append(SaturationEvent(w.name, sample.t, limit))
                self._sat_state[key] = on

    def _observe_command(self, name: str, data: Iterable[float], t: float) -> None:
        self._commands[name].append((t, tuple(float(x) for x in data)))

    def history(self, topic: str) -> NDArray[np.void]:
        """
        Return what the simulation published on a state topic, as a numpy structured array.

        Fields: ``t`` (s) and, by topic: ``attitude`` / ``attitude_inertial``: ``q`` (x, y, z,
        w); ``attitude_rpy``: ``rpy``; ``body_rate``: ``omega``; ``wheel_momentum``: ``h``;
        ``wheel_state``: ``angle``, ``speed``, ``u_applied``; ``angular_momentum``: ``H``;
        ``imu``: ``q``, ``omega``; ``state``: all of them (``q_NB``, ``q_AB``, ``rpy``,
        ``omega``, ``h``, ``wheel_angle``, ``wheel_speed``, ``u_applied``, ``H``,
        ``saturated``). Commands received (valid ones): ``wheel_torque_cmd``: ``u``;
        ``body_torque_cmd``: ``torque``; ``magnetorquer_cmd``: ``m`` (A m^2 per rod), stamped
        with the simulated time of receipt. One row per simulated instant (a republished
        sample replaces the earlier one).

        With magnetorquers: ``magnetorquer_state``: ``m_applied`` (A m^2 per rod, the dipoles
        the rods held at the last integrator step before ``t``, through ``max_dipole``). With
        a magnetometer: ``sensors/magnetometer``: ``B`` (T, body axes), one row per reading.

        The environment topics (with ``orbit.epoch``; only those the node publishes):
        ``environment/magnetic_field``: ``B`` (T, body axes); ``environment/sun_direction``:
        ``sun`` (unit, body axes); ``environment/eclipse``: ``shadow`` (0 lit .. 1 umbra, a
        scalar column); ``environment/position``, ``environment/position_ecef``: ``r`` (m,
        ECI, ECEF); ``environment/torques/<name>`` and ``environment/torques/total``:
        ``torque`` (N m, body axes, held over the period from ``t``); ``environment``: all of
        them (``B``, ``sun``, ``shadow``, ``r_N``, ``r_E``, ``torque`` the total). The values
        are the published ones, bit for bit.

        The sun sensor (``sensors.sun.rate`` > 0), one row per sample it published:
        ``sensors/sun``: ``s`` (the measured unit Sun vector, body axes; zeros when none was
        solved); ``sensors/sun_heads``: ``reading`` (each head's normalised reading, in the
        order of ``sensors.sun.normals``).
        """
        return self._table(topic, self._samples, self._commands, self._environments, self._sun)

    def _table(self, topic: str, samples: Sequence[Sample],
               commands: Mapping[str, Sequence[Command]],
               environments: Sequence[EnvironmentState | None],
               sun: Sequence[tuple[float, SunReading]] = ()) -> NDArray[np.void]:
        name = topic
        ns = self.node.get_namespace().rstrip('/')
        if name.startswith(ns + '/'):
            name = name[len(ns) + 1:]   # a fully qualified name in this namespace
        env_fields = self._environment_fields()
        if name in env_fields:
            return self._environment_table(env_fields[name], samples, environments)
        if name == MAGNETOMETER and self.config.magnetometer is not None:
            table = np.zeros(len(self._magnetometer), dtype=[('t', 'f8'), ('B', 'f8', (3,))])
            for i, (t, b) in enumerate(self._magnetometer):
                table[i] = (t, b)
            return table
        if name in _SUN and self.config.sensors is not None and self.config.sensors.sun:
            return self._sun_table(_SUN[name], sun, len(self.config.sensors.sun.normals))
        if name in commands:
            width = {'body_torque_cmd': 3, 'magnetorquer_cmd': len(self.config.magnetorquers)
                     }.get(name, len(self.config.wheels))
            field = {'body_torque_cmd': 'torque', 'magnetorquer_cmd': 'm'}.get(name, 'u')
            rows = commands[name]
            out = np.zeros(len(rows), dtype=[('t', 'f8'), (field, 'f8', (width,))])
            for i, (t, v) in enumerate(rows):
                out[i] = (t, v)
            return out
        if name not in _FIELDS or (name == 'magnetorquer_state'
                                   and not self.config.magnetorquers):
            available = list(_FIELDS) + list(self._commands) + list(env_fields) + (
                [MAGNETOMETER] if self.config.magnetometer is not None else [])
            if self.config.sensors is not None and self.config.sensors.sun:
                available += list(_SUN)
            raise KeyError(f'no history of {topic!r}; available: '
                           f'{", ".join(sorted(available))}')
        fields = _FIELDS[name]
        dtype: list[tuple[str, str] | tuple[str, str, tuple[int]]] = [('t', 'f8')]
        for field, attr in fields:
            width = len(getattr(samples[0], attr)) if samples else 0
            dtype.append((field, '?' if attr == 'saturated' else 'f8', (width,)))
        out = np.zeros(len(samples), dtype=dtype)
        out['t'] = [s.t for s in samples]
        for field, attr in fields:
            out[field] = np.array([getattr(s, attr) for s in samples]).reshape(
                out[field].shape)
        return out

    def _environment_fields(self) -> dict[str, tuple[tuple[str, _Getter | None], ...]]:
        """Return the environment tables of the topics the node publishes, by name."""
        published = set(self.node.environment_topics)
        if not published:
            return {}
        out = {k: v for k, v in _ENVIRONMENT.items() if k in published or k == 'environment'}
        prefix = 'environment/torques/'
        terms = [k for k in self.node.environment_topics
                 if k.startswith(prefix) and k != prefix + 'total']
        for i, k in enumerate(terms):
            out[k] = (('torque', _term(i)),)
        return out

    @staticmethod
    def _environment_table(fields: tuple[tuple[str, _Getter | None], ...],
                           samples: Sequence[Sample],
                           environments: Sequence[EnvironmentState | None]) -> NDArray[np.void]:
        dtype: list[tuple[str, str] | tuple[str, str, tuple[int]]] = [('t', 'f8')]
        for field, get in fields:
            dtype.append((field, 'f8') if get is None else (field, 'f8', (3,)))
        out = np.zeros(len(samples), dtype=dtype)
        out['t'] = [s.t for s in samples]
        for i, e in enumerate(environments):
            if e is None:
                continue
            for field, get in fields:
                out[field][i] = e.s.shadow if get is None else tuple(get(e))
        return out

    @staticmethod
    def _sun_table(field: str, rows: Sequence[tuple[float, SunReading]],
                   heads: int) -> NDArray[np.void]:
        width = 3 if field == 's' else heads
        out = np.zeros(len(rows), dtype=[('t', 'f8'), (field, 'f8', (width,))])
        for i, (t, r) in enumerate(rows):
            out[i] = (t, r.s_B if field == 's' else r.readings)
        return out

    def latest(self, topic: str) -> np.void | None:
        """Return the last row of :meth:`history` (a numpy record), or None before any."""
        last = {k: v[-1:] for k, v in self._commands.items()}
        h = self._table(topic, self._samples[-1:], last, self._environments[-1:],
                        self._sun[-1:])
        return h[-1] if len(h) else None

    def saturation_events(self) -> list[SaturationEvent]:
        """Return the wheel limits that started to act: [SaturationEvent(wheel, t, limit)]."""
        return list(self._events)

    # --- verdict and shutdown ------------------------------------------------------------

    def finish(self) -> None:
        """End the session: stop advancing, finish the recording (idempotent)."""
        if not self._finished:
            self._finished = True
            failed = self.node.finish()
            if failed is not None:
                raise SimulationError(f'recording failed: {failed}')

    def check(self, reference: bool | None = None) -> CheckResult:
        """
        End the session and return the offline checker's verdict on its recording.

        ``result.passed`` is True only if every check passes; ``str(result)`` is the table.
        ``reference``: the DOP853 re-integration (None: for commanded sessions, the default).
        """
        from attitude_sim.check import checker
        self._require_open()
        self.finish()
        ctx, checks = checker.check_recording(self.record_path, reference=reference)
        self.check_context = ctx
        return CheckResult(self.record_path, checks, getattr(ctx, 'notes', []))

    def close(self) -> None:
        """Stop spawned processes, finish the recording, shut the context down (idempotent)."""
        if self._closed:
            return
        self._closed = True
        # the constructor may have failed before the node, the executor or the test node
        node = getattr(self, 'node', None)
        executor = getattr(self, 'executor', None)
        errors: list[Exception] = []
        for p in self._procs:
            stop_process(p)
        for stop, thread, executor, fsw in self._threads:
            stop.set()
            thread.join(2.0)
            try:
                executor.remove_node(fsw)
                executor.shutdown(timeout_sec=1.0)
            except Exception:  # noqa: B902 - a user's executor failing to stop must not leak
                pass
        try:
            if node is not None and not self._finished:
                self._finished = True
                node.finish()
        except Exception as e:  # noqa: B902 - report after the cleanup below
            errors.append(e)
        for n in list(self._fsw) + [getattr(self, '_test_node', None), node]:
            if n is None:
                continue
            try:
                if executor is not None:
                    executor.remove_node(n)
                n.destroy_node()
            except Exception:  # noqa: B902 - a user's node failing to die must not leak more
                pass
        if executor is not None:
            executor.shutdown(timeout_sec=1.0)
        import rclpy
        if hasattr(self, 'context'):
            rclpy.try_shutdown(context=self.context)
        if hasattr(self, '_lease'):
            self._lease.release()
        if self._tmp is not None:
            shutil.rmtree(self._tmp, ignore_errors=True)
        if errors:
            raise errors[0]

    def __del__(self) -> None:
        try:
            self.close()
        except Exception:  # noqa: B902 - nothing to report to at interpreter exit
            pass


def _param_value(name: str, v: object) -> object:
    """Return ``v`` as rclpy wants it (:func:`attitude_sim.config.parameter_value`)."""
    from attitude_sim import config as cfg
    return cfg.parameter_value(name, v)
