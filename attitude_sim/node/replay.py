# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
``attitude_sim_replay``: republish a recording, drive an FSW from it, compare recordings.

Three modes (README, "Recording, checking, replaying"):

- ``attitude_sim_replay PATH [--rate R] [--loop] [--topics T ...]``: every message in log-time
  order with the original timing scaled by R (0 = as fast as possible). ``/clock`` is always
  published, once per recorded time, right after that time's messages and only once every
  matched subscriber has acknowledged them: it never runs ahead of the data, at any rate.
- ``--lockstep [--record DIR]``: one recorded sample (every state message of one recorded time,
  then ``/clock``) per ``wheel_torque_cmd`` received from the flight software under test; the
  commands it sends are recorded in DIR at the time of the sample they answer.
- ``--compare BAG_A BAG_B [--tolerance X]``: the largest difference per topic, messages paired
  by log time (exit 0 if every common topic matches within X).

Topic names may be absolute (``/attitude``) or relative (``attitude``: ``/attitude``, or the
one recorded topic ending in ``/attitude``); a name that is not in the recording is an error
naming the topics it has (exit 2).
"""

import argparse
import collections
from dataclasses import dataclass
import math
import sys
import time

from attitude_sim.check import reader
from attitude_sim.node import cli
from attitude_sim.node.messages import clock_message, rclpy_decoder
import rclpy
from rclpy.duration import Duration
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import (DurabilityPolicy, HistoryPolicy, qos_profile_sensor_data, QoSProfile,
                       ReliabilityPolicy)
from rosgraph_msgs.msg import Clock


FINAL_ACK_TIMEOUT = Duration(seconds=10.0)  # waited at most for the readers at the end
LOCKSTEP_HEARTBEAT = 1.0
"""Wall seconds without an answer after which --lockstep republishes the current sample."""
FINAL_ANSWER_WAIT = 1.0
"""Wall seconds --lockstep waits for the answer to the last sample (recorded if it comes)."""
COMMANDS = ('wheel_torque_cmd', 'body_torque_cmd')


class TopicError(ValueError):
    """A requested topic is not in the recording (or is ambiguous)."""


def is_command(topic):
    """Tell whether a recorded topic holds commands (``*_torque_cmd``, ``*/rejected``)."""
    parts = topic.strip('/').split('/')
    if parts[-1] == 'rejected' and len(parts) > 1:
        return parts[-2] in COMMANDS
    return parts[-1] in COMMANDS


def resolve_topics(requested, available):
    """
    Map requested names to recorded topics; raise TopicError naming what exists.

    An absolute name must be recorded as given; a relative one resolves to ``/name`` if it is
    recorded, else to the one recorded topic ending in ``/name`` (a namespaced recording).
    ``clock`` / ``/clock`` is always accepted (``/clock`` is always published).
    """
    out = []
    for name in requested:
        if name in ('clock', '/clock'):
            continue
        if name.startswith('/'):
            match = [name] if name in available else []
        elif '/' + name in available:
            match = ['/' + name]
        else:
            match = [t for t in available if t.endswith('/' + name)]
        if len(match) > 1:
            raise TopicError(f'topic {name!r} is ambiguous in the recording: '
                             f'{", ".join(match)}')
        if not match:
            raise TopicError(f'topic {name!r} is not in the recording; it has: '
                             f'{", ".join(sorted(available))}')
        if match[0] not in out:
            out.append(match[0])
    return out


def _sibling(rec, name):
    """Return the recorded topic ``<ns>/name`` beside the state topics (or ``/name``)."""
    for topic in rec.messages:
        if topic.split('/')[-1] == name:
            return topic
    for topic in rec.messages:
        if topic.endswith('/attitude'):
            return topic[:-len('attitude')] + name
    return '/' + name


class ReplayNode(Node):
    """Publishers for every replayed topic, and the pacing loops."""

    def __init__(self, rec, topics=None, rate=1.0, lockstep=False, recorder=None, **kwargs):
        super().__init__('attitude_sim_replay', **kwargs)
        self.rate = rate
        wanted = [t for t in rec.messages if (topics is None or t in topics)
                  and t != '/clock' and rec.messages[t]]
        if lockstep:
            wanted = [t for t in wanted if not is_command(t)]
        # every recorded time is one tick: that time's messages (recording order), then /clock
        by_time = {t: [] for msgs in rec.messages.values() for t, _ in msgs}
        for topic in wanted:
            for t, m in rec.messages[topic]:
                by_time[t].append((topic, m))
        self.ticks = sorted(by_time.items(), key=lambda kv: kv[0])
        # reliable, keep all: what a matched reader has not acknowledged is kept, never
        # overwritten (keep last 100 lost messages to a reader when replaying as fast as
        # possible); transient local where the recording says so (the latched descriptions)
        self.pubs = {}
        for topic in wanted:
            durability = (DurabilityPolicy.TRANSIENT_LOCAL
                          if 'transient_local' in rec.qos.get(topic, '')
                          else DurabilityPolicy.VOLATILE)
            qos = QoSProfile(history=HistoryPolicy.KEEP_ALL,
                             reliability=ReliabilityPolicy.RELIABLE, durability=durability,
                             depth=0)
            self.pubs[topic] = self.create_publisher(type(rec.messages[topic][0][1]), topic, qos)
        self.clock_pub = self.create_publisher(
            Clock, '/clock', QoSProfile(history=HistoryPolicy.KEEP_ALL,
                                        reliability=ReliabilityPolicy.RELIABLE, depth=0))
        self.published = 0
        self.clocks = 0
        self.heartbeats = 0
        self.answers = 0
        self.recorder = recorder
        self._pending = 0
        self._now_ns = self.ticks[0][0] if self.ticks else 0
        self.command_topics = {}
        if lockstep:
            from geometry_msgs.msg import Vector3Stamped
            from std_msgs.msg import Float64MultiArray
            qos = QoSProfile(depth=10, reliability=qos_profile_sensor_data.reliability)
            for name, t in (('wheel_torque_cmd', Float64MultiArray),
                            ('body_torque_cmd', Vector3Stamped)):
                topic = _sibling(rec, name)
                self.command_topics[name] = topic
                self.create_subscription(t, topic, self._command_callback(topic, name), qos)
                if recorder is not None:
                    from attitude_sim.recording import bag as bagmod, msgdefs
                    recorder.channel(topic, msgdefs.type_name(t),
                                     bagmod.qos_dict('best_effort', 10))

    def _command_callback(self, topic, name):
        def on_command(msg):
            if self.recorder is not None:
                self.recorder.write(topic, msg, self._now_ns)
            if name == 'wheel_torque_cmd':
                self.answers += 1
                self._pending += 1
        return on_command

    def _publish_tick(self, t, msgs):
        """Publish one recorded time: its messages, then (once acknowledged) /clock."""
        for topic, msg in msgs:
            self.pubs[topic].publish(msg)
            self.published += 1
        self.clock_pub.publish(clock_message(t * 1e-9))
        self.clocks += 1

    def play_once(self):
        """Publish every recorded time once with the scaled original timing."""
        if not self.ticks:
            return
        t0 = self.ticks[0][0]
        wall0 = time.monotonic()
        for t, msgs in self.ticks:
            if not rclpy.ok():
                return
            if self.rate > 0.0:
                delay = wall0 + (t - t0) * 1e-9 / self.rate - time.monotonic()
                if delay > 0.0:
                    time.sleep(delay)
            self._publish_tick(t, msgs)

    def play_lockstep(self, executor):
        """One recorded sample per wheel_torque_cmd received (the lockstep contract)."""
        samples = []
        for t, msgs in self.ticks:
            first, seen = [], set()
            for topic, msg in msgs:  # a sample's repeats (old heartbeats) are sent once
                if topic not in seen:
                    seen.add(topic)
                    first.append((topic, msg))
            if first:
                samples.append((t, first))
        for k, (t, msgs) in enumerate(samples):
            if not rclpy.ok():
                return
            self._now_ns = t
            self._publish_tick(t, msgs)
            last = k == len(samples) - 1
            sent = time.monotonic()
            while self._pending == 0 and rclpy.ok():
                executor.spin_once(timeout_sec=0.05)
                now = time.monotonic()
                if last and now - sent > FINAL_ANSWER_WAIT:
                    break
                if not last and now - sent > LOCKSTEP_HEARTBEAT and self._pending == 0:
                    self.heartbeats += 1
                    self._publish_tick(t, msgs)
                    sent = now
            self._pending = max(0, self._pending - 1)

    def wait_all_acked(self):
        """Wait until every matched reader has acknowledged everything (up to 10 s each)."""
        for pub in list(self.pubs.values()) + [self.clock_pub]:
            pub.wait_for_all_acked(FINAL_ACK_TIMEOUT)


# --- compare ---------------------------------------------------------------------------------

@dataclass
class TopicDiff:
    """Comparison of one topic: counts, pairs, the largest difference and where."""

    topic: str
    count_a: int
    count_b: int
    matched: int
    max_diff: float
    field: str
    t: float

    @property
    def unmatched(self):
        """Messages of either recording without a partner at the same log time."""
        return self.count_a + self.count_b - 2 * self.matched


def _leaves(msg, prefix=''):
    """Yield (field path, value) for every scalar of a ROS message, recursively."""
    if isinstance(msg, (str, bytes, int, float, bool)):
        yield prefix, msg
        return
    if hasattr(msg, 'get_fields_and_field_types'):  # an rclpy message
        names = list(msg.get_fields_and_field_types())
    else:  # a message of the ROS-free reader (its slots are the field names), or a sequence
        names = getattr(type(msg), '__slots__', None)
    if names is not None:
        for name in names:
            yield from _leaves(getattr(msg, name), f'{prefix}.{name}' if prefix else name)
    else:  # sequences, arrays (list, array.array, numpy)
        for i, x in enumerate(msg):
            yield from _leaves(x, f'{prefix}[{i}]')


def _difference(a, b):
    """Return (largest |difference|, field) between two messages of one type."""
    la, lb = list(_leaves(a)), list(_leaves(b))
    if [k for k, _ in la] != [k for k, _ in lb]:
        return math.inf, 'layout (sequence lengths differ)'
    worst, where = 0.0, ''
    for (k, x), (_, y) in zip(la, lb):
        if isinstance(x, (str, bytes)) or isinstance(y, (str, bytes)):
            d = 0.0 if x == y else math.inf
        else:
            x, y = float(x), float(y)
            if math.isnan(x) or math.isnan(y):
                d = 0.0 if math.isnan(x) and math.isnan(y) else math.inf
            else:
                d = abs(x - y)
        if d > worst:
            worst, where = d, k
    return worst, where


def compare(rec_a, rec_b, topics=None):
    """
    Compare two recordings topic by topic; return a list of :class:`TopicDiff`.

    Topics: ``topics`` (recorded names) or every topic that holds messages in both. Messages
    are paired by log time (the k-th message at time t with the k-th at time t); the largest
    absolute difference is taken over every numeric field (header stamps included); a string,
    a sequence length or NaN against a number that differs counts as infinite.
    """
    if topics is None:
        topics = [t for t in rec_a.messages if rec_a.messages[t] and rec_b.messages.get(t)]
    out = []
    for topic in topics:
        a, b = rec_a.messages.get(topic, []), rec_b.messages.get(topic, [])
        by_a, by_b = collections.defaultdict(list), collections.defaultdict(list)
        for t, m in a:
            by_a[t].append(m)
        for t, m in b:
            by_b[t].append(m)
        matched, worst, field, at = 0, 0.0, '-', float('nan')
        for t in sorted(set(by_a) & set(by_b)):
            for ma, mb in zip(by_a[t], by_b[t]):
                matched += 1
                d, f = _difference(ma, mb)
                if d > worst:
                    worst, field, at = d, f, t * 1e-9
        out.append(TopicDiff(topic, len(a), len(b), matched, worst, field, at))
    return out


def format_comparison(diffs):
    """Return the comparison as a plain-text table."""
    w = max([len('topic')] + [len(d.topic) for d in diffs])
    lines = [f'{"topic":<{w}}  {"A":>7}  {"B":>7}  {"matched":>7}  {"largest |a-b|":>14}  '
             f'{"at t (s)":>12}  field']
    for d in diffs:
        at = '-' if math.isnan(d.t) else f'{d.t:.6f}'
        lines.append(f'{d.topic:<{w}}  {d.count_a:>7}  {d.count_b:>7}  {d.matched:>7}  '
                     f'{d.max_diff:>14.6g}  {at:>12}  {d.field}')
    return '\n'.join(lines)


# --- command line ----------------------------------------------------------------------------

def _parser():
    ap = argparse.ArgumentParser(
        prog='attitude_sim_replay',
        description='Republish a recording, drive an FSW from it, or compare two recordings.',
        epilog='modes: PATH (timed replay), PATH --lockstep [--record DIR] (one sample per '
               'command of the FSW under test), --compare BAG_A BAG_B (largest difference per '
               'topic). Exit 2 on bad arguments or an unknown topic.')
    ap.add_argument('path', nargs='?', help='bag directory or .mcap file to replay')
    ap.add_argument('--rate', type=float, default=1.0, help='time scale (0 = as fast as possible)')
    ap.add_argument('--loop', action='store_true', help='start again at the end')
    ap.add_argument('--topics', nargs='+', metavar='TOPIC',
                    help='only these topics (absolute or relative names; /clock is always '
                         'published)')
    ap.add_argument('--wait-subscribers', type=float, default=0.0, metavar='S',
                    help='wait up to S wall seconds for a subscriber on every topic first '
                         '(--lockstep: for a publisher of wheel_torque_cmd)')
    ap.add_argument('--lockstep', action='store_true',
                    help='publish one recorded sample per wheel_torque_cmd received')
    ap.add_argument('--record', metavar='DIR',
                    help='with --lockstep: record the commands received (a new bag)')
    ap.add_argument('--compare', nargs=2, metavar=('BAG_A', 'BAG_B'),
                    help='print the largest difference per topic of two recordings')
    ap.add_argument('--tolerance', type=float, default=0.0,
                    help='with --compare: exit 1 if a difference exceeds this (default 0: '
                         'identical)')
    return ap


DISCOVERY_GRACE = 1.0
"""Wall seconds a timed replay waits for any subscriber when --wait-subscribers is not given."""


def _fail(msg):
    print(f'attitude_sim_replay: {msg}', file=sys.stderr)
    return 2


def _run_compare(args):
    try:
        a, b = reader.read(args.compare[0]), reader.read(args.compare[1])
    except OSError as e:
        return _fail(str(e))
    topics = None
    if args.topics:
        try:
            topics = resolve_topics(args.topics, set(a.messages) | set(b.messages))
        except TopicError as e:
            return _fail(str(e))
    diffs = compare(a, b, topics)
    if not diffs:
        return _fail('the recordings have no topic in common')
    print(format_comparison(diffs))
    ok = all(d.unmatched == 0 and d.max_diff <= args.tolerance for d in diffs)
    return 0 if ok else 1


def main(argv=None):
    """Console script ``attitude_sim_replay`` (exit 0 done, 1 compare differs, 2 bad input)."""
    argv = sys.argv[1:] if argv is None else argv
    args_ros = cli.non_ros_args(['replay'] + list(argv), 'attitude_sim_replay')[1:]
    args = _parser().parse_args(args_ros)
    if args.compare:
        return _run_compare(args)
    if args.path is None:
        return _fail('a recording PATH (or --compare BAG_A BAG_B) is required')
    if args.rate < 0.0:
        return _fail('--rate must be >= 0')
    if args.record and not args.lockstep:
        return _fail('--record records the FSW commands of --lockstep')
    if args.loop and args.lockstep:
        return _fail('--loop and --lockstep exclude each other')
    try:
        rec = reader.read(args.path, decoder=rclpy_decoder)
    except OSError as e:
        return _fail(str(e))
    topics = None
    if args.topics:
        try:
            topics = resolve_topics(args.topics, [t for t in rec.messages if rec.messages[t]]
                                    + ['/clock'])
        except TopicError as e:
            return _fail(str(e))
    recorder = None
    if args.record:
        from attitude_sim.recording import bag as bagmod
        try:
            recorder = bagmod.BagRecorder(args.record, custom_data={'source': args.path},
                                          metadata={'attitude_sim_replay': {
                                              'source': args.path, 'mode': 'lockstep'}})
        except bagmod.BagError as e:
            return _fail(str(e))
    rclpy.init(args=['replay'] + list(argv))
    node = ReplayNode(rec, set(topics) if topics is not None else None, args.rate,
                      lockstep=args.lockstep, recorder=recorder)
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    try:
        deadline = time.monotonic() + args.wait_subscribers
        if args.lockstep:  # wait for the FSW under test: a publisher of wheel_torque_cmd
            cmd = node.command_topics['wheel_torque_cmd']
            while time.monotonic() < deadline and node.count_publishers(cmd) == 0:
                time.sleep(0.05)
        while (not args.lockstep and time.monotonic() < deadline and
               any(p.get_subscription_count() == 0 for p in node.pubs.values())):
            time.sleep(0.05)
        if not args.lockstep:
            # discovery between processes takes a moment: without --wait-subscribers, a
            # subscriber already running would miss the start; wait up to DISCOVERY_GRACE for
            # any, then say who listens (a replay to nobody is not silent)
            grace = time.monotonic() + DISCOVERY_GRACE
            while (args.wait_subscribers <= 0.0 and time.monotonic() < grace
                   and not any(p.get_subscription_count() for p in node.pubs.values())):
                time.sleep(0.05)
            counts = {t: p.get_subscription_count() for t, p in node.pubs.items()}
            listened = sum(1 for c in counts.values() if c)
            print(f'attitude_sim_replay: {listened} of {len(counts)} topics have subscribers'
                  + ('' if listened else ' (none: use --wait-subscribers S to wait for them)'),
                  file=sys.stderr, flush=True)
        if args.lockstep:
            node.play_lockstep(executor)
        else:
            node.play_once()
            while args.loop and rclpy.ok():
                node.play_once()
        # the publishers are reliable, keep all: before they close, wait until every matched
        # reader has acknowledged everything (a burst lost in transport is only resent on the
        # writer's next heartbeat, which can take seconds)
        node.wait_all_acked()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if recorder is not None:
            recorder.close()
        executor.remove_node(node)
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
