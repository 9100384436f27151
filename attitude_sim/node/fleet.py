# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
``attitude_sim_fleet``: several spacecraft in one process, on one ``/clock``, in one lockstep.

Each spacecraft is an :class:`attitude_sim.node.sim_node.AttitudeSimNode` in its own namespace
(``/sc1/attitude_sim``, topics ``/sc1/attitude`` ...), with its own parameters, recording and
``/diagnostics`` status (named after the node). The fleet publishes the one ``/clock``: the
time every spacecraft has reached (with ``lockstep_fsw`` 'timer': at the FSWs' ticks only),
once every reader has acknowledged their samples up to that time. Each spacecraft waits for
its own FSW as in the single-spacecraft lockstep, so every spacecraft's result is that of its
FSW alone, whatever the others do and however fast.
"""

import math
import sys
import time

from attitude_sim import config as cfg
from attitude_sim.contract import LOCKSTEP_HEARTBEAT
from attitude_sim.node import cli
from attitude_sim.node import fastdds
from attitude_sim.node import messages as msgs
import rclpy
from rclpy.duration import Duration
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.parameter import Parameter
from rosgraph_msgs.msg import Clock

ACK_SLICE = Duration(nanoseconds=2_000_000)
"""One wait for acknowledgements before the shared /clock, between event processing."""

USAGE = """usage: attitude_sim_fleet NS=PARAMS_FILE [NS=PARAMS_FILE ...] [--record DIR]
                          [--ros-args -p NAME:=VALUE ...]

Several spacecraft, each in namespace NS with the parameters of PARAMS_FILE (a scenario file),
in one process sharing one /clock and one lockstep. -p rules apply to every spacecraft (after
its file). Every spacecraft must be in lockstep with the same publish_rate and lockstep_fsw
mode; publish_clock is the fleet's. --record DIR records spacecraft NS to DIR/NS (else each
records to its own record.path, which must then differ). Exit 0 when every spacecraft reached
stop_after (or on SIGINT/SIGTERM) with its recording finished, 2 on invalid arguments or
parameters (one line naming the spacecraft, the parameter and the rule), 1 if a recording
failed.

example:
  attitude_sim_fleet sc1=config/scenarios/leo_slew.yaml sc2=config/scenarios/leo_slew.yaml \\
      --record out/fleet --ros-args -p stop_after:=300.0
"""


class FleetError(ValueError):
    """An argument or a spacecraft's parameters cannot make a fleet."""


def parse_args(argv):
    """Return ``([(namespace, params file)], record dir or None)`` of the non-ROS arguments."""
    members, record = [], None
    it = iter(argv)
    for a in it:
        if a == '--record':
            record = next(it, None)
            if not record:
                raise FleetError('--record needs a directory')
        elif '=' in a and not a.startswith('-'):
            ns, _, path = a.partition('=')
            ns = ns.strip('/')
            if not ns or not all(part.isidentifier() for part in ns.split('/')):
                raise FleetError(f'{a!r}: the namespace must be a ROS name such as sc1')
            if ns in (m[0] for m in members):
                raise FleetError(f'namespace {ns!r} given twice')
            members.append((ns, path))
        else:
            raise FleetError(f'unexpected argument {a!r} (NS=PARAMS_FILE, --record DIR)')
    if not members:
        raise FleetError('no spacecraft: give NS=PARAMS_FILE at least once')
    return members, record


def member_parameters(path, rules, record_dir, ns):
    """Return a spacecraft's parameters: its file, then the fleet's ``-p`` rules."""
    import yaml
    try:
        values = cfg.read_params_file(path)
    except (OSError, ValueError) as e:
        raise FleetError(f'spacecraft {ns}: cannot read {path}: {e}') from None
    for target, name, text in rules:
        if target in ('', 'attitude_sim', f'{ns}/attitude_sim', f'/{ns}/attitude_sim'):
            values[name] = yaml.safe_load(text)
    values['publish_clock'] = False   # the fleet's /clock
    if record_dir:
        values['record.path'] = f'{record_dir.rstrip("/")}/{ns}'
    return values


class Fleet:
    """The spacecraft nodes, their executor and the shared /clock."""

    def __init__(self, members, record_dir=None, rules=(), context=None):
        from attitude_sim.node.sim_node import AttitudeSimNode
        self.nodes = []
        try:
            for ns, path in members:
                values = member_parameters(path, rules, record_dir, ns)
                try:
                    node = AttitudeSimNode(
                        namespace=ns, context=context, use_global_arguments=False,
                        parameter_overrides=[Parameter(k, value=cfg.parameter_value(k, v))
                                             for k, v in values.items()])
                except cfg.ConfigError as e:
                    raise FleetError(f'spacecraft {ns}: invalid parameters: {e}') from None
                self.nodes.append(node)
            self._check_compatible()
        except BaseException:
            self.finish()
            raise
        first = self.nodes[0]
        self.clock = first.create_publisher(Clock, '/clock', first._pubs['attitude'].qos_profile)
        for node in self.nodes:
            node.shared_clock = self.clock
        self.clock_t = -math.inf
        self._clock_wall = time.monotonic()
        self.executor = SingleThreadedExecutor(context=context)
        for node in self.nodes:
            self.executor.add_node(node)

    def _check_compatible(self):
        ref = self.nodes[0]
        paths = {}
        for node in self.nodes:
            ns = node.get_namespace().strip('/')
            c = node.config
            if not c.lockstep:
                raise FleetError(f"spacecraft {ns}: parameter 'lockstep': must be true in a "
                                 'fleet (one lockstep on one /clock)')
            for name, attr in (('publish_rate', 'publish_rate'),
                               ('lockstep_fsw', 'lockstep_fsw'),
                               ('lockstep_fsw_period', 'lockstep_tick')):
                if getattr(c, attr) != getattr(ref.config, attr):
                    raise FleetError(f'spacecraft {ns}: parameter {name!r}: must equal the '
                                     f"first spacecraft's ({getattr(ref.config, attr)!r}; "
                                     f'got {getattr(c, attr)!r})')
            if c.record_path:
                if c.record_path in paths:
                    raise FleetError(f"spacecraft {ns}: parameter 'record.path': "
                                     f'{c.record_path} is also that of spacecraft '
                                     f'{paths[c.record_path]} (use --record DIR)')
                paths[c.record_path] = ns

    @property
    def finished(self):
        """Tell whether every spacecraft has reached its stop_after."""
        return all(n.finished for n in self.nodes)

    def update(self):
        """Advance every spacecraft as its FSW allows; publish /clock; return the wait (s)."""
        waits = [n.update() for n in self.nodes if not n.finished]
        t = min(n.sim.t for n in self.nodes)
        now = time.monotonic()
        if t > self.clock_t and self._announces(t):
            for node in self.nodes:
                for pub in node._data_pubs:
                    if not pub.wait_for_all_acked(ACK_SLICE):
                        return 0.0
            self.clock.publish(msgs.clock_message(t))
            self.clock_t, self._clock_wall = t, now
            return 0.0
        if self.clock_t > 0.0 and now - self._clock_wall > LOCKSTEP_HEARTBEAT:
            # no spacecraft moved for a while: the same /clock again, for an FSW that missed it
            self.clock.publish(msgs.clock_message(self.clock_t))
            self._clock_wall = now
        return min(waits + [0.01])

    def _announces(self, t):
        """Whether /clock = t is published: every sample, or with 'timer' the ticks only."""
        c = self.nodes[0].config
        return c.lockstep_fsw != 'timer' or c.is_fsw_tick(round(t * c.publish_rate))

    def run(self):
        """Run until every spacecraft finished or the context is shut down."""
        while not self.finished and rclpy.ok(context=self.executor.context):
            wait = self.update()
            self.executor.spin_once(timeout_sec=min(max(wait, 0.0), 0.01))
        for node in self.nodes:
            if rclpy.ok(context=self.executor.context):
                node.publish_diagnostics()

    def finish(self):
        """Close every recording; return ``[(namespace, error)]`` of those that failed."""
        failed = []
        for node in self.nodes:
            error = node.finish()
            if error is not None:
                failed.append((node.get_namespace().strip('/'), error))
        return failed


def main(args=None):
    """Console script ``attitude_sim_fleet``: see :data:`USAGE`."""
    argv = sys.argv if args is None else args
    rest = cli.non_ros_args(argv, 'attitude_sim_fleet')[1:]
    if any(a in ('-h', '--help') for a in rest):
        sys.stdout.write(USAGE)
        return 0
    try:
        members, record = parse_args(rest)
    except FleetError as e:
        print(f'attitude_sim_fleet: {e}', file=sys.stderr)
        return 2
    fastdds.use_lockstep_profile()
    rclpy.init(args=argv)
    try:
        fleet = Fleet(members, record, cli.parameter_rules(argv))
    except FleetError as e:
        print(f'attitude_sim_fleet: {e}', file=sys.stderr)
        rclpy.try_shutdown()
        return 2
    try:
        fleet.run()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        failed = fleet.finish()
        for node in fleet.nodes:
            node.destroy_node()
        rclpy.try_shutdown()
    for ns, error in failed:
        print(f'attitude_sim_fleet: spacecraft {ns}: recording failed: {error}', file=sys.stderr)
    code = 1 if failed else 0
    if args is None:
        cli.exit_now(code)
    return code


if __name__ == '__main__':
    sys.exit(main())
