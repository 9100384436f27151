# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
``attitude_sim_replay``: republish a recording, drive an FSW from it, compare recordings.

Three modes (docs/recording.md#replaying-a-recording, docs/lockstep.md#lockstep-replay):

- ``attitude_sim_replay PATH [--rate R] [--loop] [--topics T ...]``: every message in log-time
  order with the original timing scaled by R (0 = as fast as possible). ``/clock`` is always
  published, once per recorded time, right after that time's messages: it is never published
  ahead of the data, at any rate.
- ``--lockstep [--record DIR] [--fsw callback|timer] [--fsw-period T] [--timeout S]``: the
  recording drives the flight software (FSW) under test as the node's lockstep would: one
  recorded sample (every state message of one recorded time, then ``/clock``) per
  ``wheel_torque_cmd`` received (``callback``; ``magnetorquer_cmd`` for a recording of a
  spacecraft with magnetorquers and no wheels: the node's driving command); or, for an FSW
  whose loop is a timer on ``/clock`` (``timer``), ``/clock`` published only once the
  sample's messages are
  acknowledged and one command awaited per tick t = k T (k >= 1). The commands are recorded in
  DIR at the time of the sample they answer.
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
from types import SimpleNamespace

from attitude_sim.check import reader
from attitude_sim.contract import LOCKSTEP_HEARTBEAT
from attitude_sim.engine.magnetorquers import driving_command
from attitude_sim.node import cli
from attitude_sim.node.fastdds import use_lockstep_profile
from attitude_sim.node.messages import clock_message, message_class
from attitude_sim.node.rclpy_private import RCLError
import rclpy
from rclpy.duration import Duration
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import (DurabilityPolicy, HistoryPolicy, qos_profile_sensor_data, QoSProfile,
                       ReliabilityPolicy)
from rosgraph_msgs.msg import Clock


FINAL_ACK_TIMEOUT = Duration(seconds=10.0)  # waited at most for the readers at the end
FINAL_ANSWER_WAIT = 1.0
"""Wall seconds --lockstep waits for the answer to the last sample (recorded if it comes)."""
COMMANDS = ('wheel_torque_cmd', 'body_torque_cmd', 'magnetorquer_cmd')
FSW_KINDS = ('callback', 'timer')
"""--fsw: the FSW answers every sample (callback) or runs its loop on a timer on /clock."""
LOCKSTEP_POLL = 0.05
"""Wall seconds of one wait for a command (the deadline and signals are checked in between)."""
ACK_POLL = Duration(seconds=0.05)
"""One wait for the acknowledgements of a sample (--fsw timer)."""
READY_POLL = 0.01
"""Wall seconds between two looks at the graph while waiting for the FSW."""
SAMPLE0_SETTLE = 0.1
"""--fsw timer: wall seconds between sample 0 (acknowledged) and the next sample."""
PROGRESS_PERIOD = 1.0
"""Wall seconds between two progress lines of --lockstep."""


class TopicError(ValueError):
    """A requested topic is not in the recording (or is ambiguous)."""


class ReplayTimeout(RuntimeError):
    """``--timeout`` passed: what the replay waited for, samples answered and to answer."""

    def __init__(self, what, answered, to_answer):
        super().__init__(what)
        self.what, self.answered, self.to_answer = what, answered, to_answer


def is_command(topic):
    """Tell whether a recorded topic holds commands (``*_cmd`` of the node, ``*/rejected``)."""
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


def driving(rec):
    """
    Return the command that answers a sample of the recording (the node's lockstep rule).

    ``magnetorquer_cmd`` when the recorded parameters have magnetorquers and no wheels, else
    ``wheel_torque_cmd`` (:func:`attitude_sim.engine.magnetorquers.driving_command`).
    """
    p = rec.parameters
    return driving_command(SimpleNamespace(magnetorquers=p.get('magnetorquers.names') or (),
                                           wheels=p.get('wheels.names') or ()))


def replayed_topics(rec, topics=None, lockstep=False):
    """Return the recorded topics a replay publishes (lockstep: not the commands)."""
    return [t for t in rec.messages if (topics is None or t in topics) and t != '/clock'
            and rec.messages[t] and not (lockstep and is_command(t))]


def by_time(rec, topics):
    """Return [(t_ns, [(topic, message), ...])]: every recorded time, its messages in order."""
    out = {t: [] for msgs in rec.messages.values() for t, _ in msgs}
    for topic in topics:
        for t, m in rec.messages[topic]:
            out[t].append((topic, m))
    return sorted(out.items(), key=lambda kv: kv[0])


def lockstep_samples(ticks):
    """Return the samples of :func:`by_time` that hold messages, each topic once per sample."""
    samples = []
    for t, msgs in ticks:
        first, seen = [], set()
        for topic, msg in msgs:  # a sample's repeats (old heartbeats) are sent once
            if topic not in seen:
                seen.add(topic)
                first.append((topic, msg))
        if first:
            samples.append((t, first))
    return samples


class ReplayNode(Node):
    """
    Publishers for every replayed topic, and the pacing loops.

    ``rec``: a :class:`attitude_sim.check.reader.Recording` whose messages are CDR bytes
    (``reader.RAW``, published as they are) or rclpy messages.
    """

    def __init__(self, rec, topics=None, rate=1.0, lockstep=False, recorder=None, **kwargs):
        super().__init__('attitude_sim_replay', **kwargs)
        self.rate = rate
        wanted = replayed_topics(rec, topics, lockstep)
        self.ticks = by_time(rec, wanted)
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
            self.pubs[topic] = self.create_publisher(message_class(rec.types[topic]), topic, qos)
        self.clock_pub = self.create_publisher(
            Clock, '/clock', QoSProfile(history=HistoryPolicy.KEEP_ALL,
                                        reliability=ReliabilityPolicy.RELIABLE, depth=0))
        self.published = 0
        self.clocks = 0
        self.heartbeats = 0
        self.answers = 0
        self.answered = 0           # samples whose answer has been taken
        self.started = time.monotonic()
        self.wall = 0.0
        self.to_answer = 0
        self.total_s = self.ticks[-1][0] * 1e-9 if self.ticks else 0.0
        self.deadline = math.inf
        self.recorder = recorder
        self._pending = 0
        self._now_ns = self.ticks[0][0] if self.ticks else 0
        self._last_progress = time.monotonic()
        self._waiting = (None, 0.0)
        self._unacked = {}
        self.command_topics = {}
        if lockstep:
            from attitude_sim.node.command_wait import CommandWait
            from geometry_msgs.msg import Vector3Stamped
            from std_msgs.msg import Float64MultiArray
            qos = QoSProfile(depth=10, reliability=qos_profile_sensor_data.reliability)
            subs = {}
            self.drive = driving(rec)
            rods = ((('magnetorquer_cmd', Float64MultiArray),)
                    if rec.parameters.get('magnetorquers.names') else ())
            for name, t in (('wheel_torque_cmd', Float64MultiArray),
                            ('body_torque_cmd', Vector3Stamped)) + rods:
                topic = _sibling(rec, name)
                self.command_topics[name] = topic
                callback = self._command_callback(topic, name)
                subs[name] = (self.create_subscription(t, topic, callback, qos), callback)
                if recorder is not None:
                    from attitude_sim.recording import bag as bagmod, msgdefs
                    recorder.channel(topic, msgdefs.type_name(t),
                                     bagmod.qos_dict('best_effort', 10))
            self._drive_sub = subs[self.drive][0]
            # between samples only the command subscriptions are waited on, in the node's
            # order: body torque, rods, wheels (a spin_once of the executor rebuilds its whole
            # wait set)
            self._command_wait = CommandWait(self.context, [
                subs[n] for n in ('body_torque_cmd', 'magnetorquer_cmd', 'wheel_torque_cmd')
                if n in subs])

    def _command_callback(self, topic, name):
        def on_command(msg):
            if self.recorder is not None:
                self.recorder.write(topic, msg, self._now_ns)
            if name == self.drive:
                self.answers += 1
                self._pending += 1
        return on_command

    def _publish_tick(self, t, msgs):
        """Publish one recorded time: its messages, then /clock."""
        for topic, msg in msgs:
            self.pubs[topic].publish(msg)
            self.published += 1
        self._publish_clock(t)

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

    # --- lockstep ------------------------------------------------------------------------

    def play_lockstep(self, fsw='callback', wanted=None, deadline=math.inf):
        """
        Drive the FSW under test through the recorded samples (the node's lockstep contract).

        ``fsw='callback'``: each sample's messages and /clock, then one driving command
        (:func:`driving`: wheel_torque_cmd, or magnetorquer_cmd without wheels) awaited, t = 0
        included. ``fsw='timer'`` (an FSW whose loop is a timer on /clock):
        sample 0 once the FSW is ready (:meth:`wait_ready`); at a tick t = k T (k >= 1) the
        sample's messages, /clock = t once every matched reliable reader has acknowledged
        them, then one driving command awaited; at t = 0 and between ticks the messages only
        (no /clock), the next sample at once. ``wanted``: per sample, whether it is a tick
        (:func:`answered_samples`; default: every sample). Raises :class:`ReplayTimeout` at
        ``deadline`` (``time.monotonic()``).
        """
        timer = fsw == 'timer'
        samples = lockstep_samples(self.ticks)
        wanted = [True] * len(samples) if wanted is None else wanted
        self.deadline = deadline
        self.total_s = samples[-1][0] * 1e-9 if samples else 0.0
        self.to_answer = sum(wanted)
        self.started = time.monotonic()
        for k, (t, msgs) in enumerate(samples):
            if not rclpy.ok():
                return
            self._now_ns = t
            if not timer:
                self._publish_tick(t, msgs)
                self._await_answer(t, msgs, timer, last=k == len(samples) - 1)
                continue
            if k == 0:
                # sample 0 only once the FSW is ready, and once: a copy it got earlier would
                # wait in its queues, and an executor takes one message per subscription and
                # wake-up, ready timers first: its first tick would read the copy of t = 0
                self.wait_ready()
            self._publish_messages(msgs)
            if k == 0:
                # and no answer comes to say it has been taken: time for the FSW's executor
                # to take it, lest sample 0 still waits in its queues at the first tick
                self._wait_acked(t)
                self._settle(SAMPLE0_SETTLE)
            if not wanted[k]:
                # t = 0 and between ticks: no /clock. The FSW's /clock subscription keeps the
                # newest message only (rclpy's TimeSource): a /clock arriving between its
                # executor's wake-up on an older /clock and the take would set the time of a
                # sample the executor has not seen ready yet, and the timer it makes ready
                # would run before that sample's callbacks
                self._command_wait.wait(0.0)  # take (and record) what has come, wait for none
                self._progress()
                continue
            self._wait_acked(t)
            self._publish_clock(t)
            self._await_answer(t, msgs, timer, last=k == len(samples) - 1)
        self.wall = time.monotonic() - self.started

    def _await_answer(self, t, msgs, timer, last):
        what = f'{self.drive} answering t = {t * 1e-9:g} s'
        if t == 0 and not timer:
            what += ' (an FSW whose loop is a timer on /clock never answers t = 0: --fsw timer)'
        sent = time.monotonic()
        while self._pending == 0 and rclpy.ok():
            self._check(what)
            self._command_wait.wait(LOCKSTEP_POLL)
            now = time.monotonic()
            self._progress(now, what)
            if self._pending:
                break
            if last and now - sent > FINAL_ANSWER_WAIT:
                return
            if not last and now - sent > LOCKSTEP_HEARTBEAT:
                # no answer: a callback FSW gets the sample again (same stamp; it may have
                # missed it, and answers a repeat); a timer FSW has it (acknowledged): only
                # /clock may have been lost (its readers are best effort), and a copy of the
                # sample would wait in its queues and be read at its next tick
                self.heartbeats += 1
                if timer:
                    self._publish_clock(t)
                else:
                    self._publish_tick(t, msgs)
                sent = now
        if self._pending:
            self._pending -= 1
            self.answered += 1

    def _publish_messages(self, msgs):
        """Publish a sample's messages; their publishers await acknowledgement."""
        for topic, msg in msgs:
            pub = self.pubs[topic]
            pub.publish(msg)
            self._unacked[topic] = pub
            self.published += 1

    def _wait_acked(self, t):
        """Wait until every matched reliable reader has acknowledged what was published."""
        for topic, pub in self._unacked.items():
            while not pub.wait_for_all_acked(ACK_POLL):
                if not rclpy.ok():
                    return
                self._check(f'the acknowledgement of the sample t = {t * 1e-9:g} s on {topic} '
                            f'({pub.get_subscription_count()} subscriptions matched)')
                self._progress()
        self._unacked.clear()

    def _settle(self, seconds):
        end = time.monotonic() + seconds
        while rclpy.ok() and time.monotonic() < end:
            self._command_wait.wait(end - time.monotonic())

    def _publish_clock(self, t):
        self.clock_pub.publish(clock_message(t * 1e-9))
        self.clocks += 1

    def wait_ready(self, until=math.inf):
        """
        Wait until the FSW is ready (or ``until``, ``time.monotonic()``); return whether it is.

        Ready: a publisher of the driving command (:func:`driving`: ``wheel_torque_cmd``, or
        ``magnetorquer_cmd`` without wheels) is discovered and matched, and every
        subscription the graph shows on the replayed topics and /clock is matched
        (``get_subscription_count() >= count_subscribers(topic)``).
        """
        cmd = self.command_topics[self.drive]
        sub = self._drive_sub
        pubs = dict(self.pubs, **{'/clock': self.clock_pub})
        while rclpy.ok():
            if self.count_publishers(cmd) == 0 or sub.get_publisher_count() == 0:
                what = f'the FSW: a publisher of {cmd}'
            else:
                late = [topic for topic, pub in pubs.items()
                        if pub.get_subscription_count() < self.count_subscribers(topic)]
                if not late:
                    return True
                what = (f'the subscriptions of the graph on {", ".join(sorted(late))} to '
                        'match')
            self._check(what)
            if time.monotonic() > until:
                return False
            self._progress(what=what)
            time.sleep(READY_POLL)
        return False

    def _check(self, what):
        """Raise :class:`ReplayTimeout` if the deadline has passed, naming what was awaited."""
        if time.monotonic() > self.deadline:
            raise ReplayTimeout(what, self.answered, self.to_answer)

    def _progress(self, now=None, what=None):
        """Print the progress line once a wall second."""
        now = time.monotonic() if now is None else now
        if now - self._last_progress < PROGRESS_PERIOD:
            return
        self._last_progress = now
        waiting = f', waiting for {what}' if what and now - self._wait_start(what) > 1.0 else ''
        print(f'attitude_sim_replay: replayed {self._now_ns * 1e-9:.1f} of {self.total_s:.1f} s, '
              f'{self.answers} commands{waiting}', file=sys.stderr, flush=True)

    def _wait_start(self, what):
        if what != self._waiting[0]:
            self._waiting = (what, time.monotonic())
        return self._waiting[1]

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
                         '(--lockstep: for the FSW, a publisher of wheel_torque_cmd, or of '
                         'magnetorquer_cmd without wheels, and for its subscriptions to match; '
                         '--fsw timer waits for it in any case)')
    ap.add_argument('--lockstep', action='store_true',
                    help='publish one recorded sample per wheel_torque_cmd received '
                         '(magnetorquer_cmd for a spacecraft with rods and no wheels)')
    ap.add_argument('--record', metavar='DIR',
                    help='with --lockstep: record the commands received (a new bag)')
    ap.add_argument('--fsw', choices=FSW_KINDS,
                    help='with --lockstep: callback (default: the FSW answers every sample, '
                         't = 0 included) or timer (its loop is a timer on /clock: /clock '
                         'follows the acknowledged sample, one answer per --fsw-period)')
    ap.add_argument('--fsw-period', type=float, metavar='T',
                    help='with --fsw timer: the period of its loop, s, a multiple of the '
                         'publish period (default 0: the publish period)')
    ap.add_argument('--timeout', type=float, metavar='S',
                    help='with --lockstep: end after S wall seconds with exit 1, naming what '
                         'was awaited (default: no limit)')
    ap.add_argument('--compare', nargs=2, metavar=('BAG_A', 'BAG_B'),
                    help='print the largest difference per topic of two recordings')
    ap.add_argument('--tolerance', type=float, default=0.0,
                    help='with --compare: exit 1 if a difference exceeds this (default 0: '
                         'identical)')
    return ap


DISCOVERY_GRACE = 5.0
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


def publish_period_ns(rec, samples):
    """Return the recording's publish period, ns: its ``publish_rate``, else the samples'."""
    rate = rec.parameters.get('publish_rate')
    if isinstance(rate, (int, float)) and rate > 0:
        return 1.0 / rate * 1e9
    gaps = [b - a for (a, _), (b, _) in zip(samples, samples[1:]) if b > a]
    return float(min(gaps)) if gaps else 0.0


def answered_samples(samples, fsw, period, publish_period_ns):
    """
    Return, per sample, whether the FSW answers it: every one (callback), or t = k T, k >= 1.

    ``period`` (s, 0 = the publish period) must be a multiple m of the publish period P; the
    ticks are the samples at t = k m P (k >= 1; the sample index of t is round(t / P)), as an
    rcl timer of period T started at t = 0 fires on /clock. Raises ValueError if T is not a
    multiple of P.
    """
    if fsw != 'timer':
        return [True] * len(samples)
    m = 1
    if period > 0.0 and publish_period_ns > 0.0:
        ratio = period * 1e9 / publish_period_ns
        m = round(ratio)
        if m < 1 or abs(ratio - m) > 1e-9 * max(1.0, ratio):
            raise ValueError(f'--fsw-period {period:g} is not a multiple of the '
                             f'recorded publish period {publish_period_ns * 1e-9:g} s')
    if publish_period_ns <= 0.0:
        return [t > samples[0][0] for t, _ in samples] if samples else []
    out = []
    for t, _ in samples:
        k = round(t / publish_period_ns)
        out.append(k >= 1 and k % m == 0)
    return out


def main(argv=None):
    """
    Console script ``attitude_sim_replay``.

    Exit 0 done (or SIGINT/SIGTERM), 1 compare differs or ``--timeout`` passed, 2 bad input.
    """
    started = time.monotonic()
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
    for name in ('fsw', 'fsw_period', 'timeout'):
        if getattr(args, name) is not None and not args.lockstep:
            return _fail(f'--{name.replace("_", "-")} needs --lockstep')
    if args.fsw_period is not None and args.fsw != 'timer':
        return _fail('--fsw-period is the period of an FSW timer: it needs --fsw timer')
    if args.fsw_period is not None and not args.fsw_period >= 0.0:
        return _fail('--fsw-period must be >= 0')
    if args.timeout is not None and not args.timeout > 0.0:
        return _fail('--timeout must be > 0')
    try:
        # the recorded CDR bytes are published as they are (no decoding, no serializing)
        rec = reader.read(args.path, decoder=reader.RAW)
    except OSError as e:
        return _fail(str(e))
    topics = None
    if args.topics:
        try:
            topics = resolve_topics(args.topics, [t for t in rec.messages if rec.messages[t]]
                                    + ['/clock'])
        except TopicError as e:
            return _fail(str(e))
    wanted = None
    if args.lockstep:
        samples = lockstep_samples(by_time(rec, replayed_topics(rec, topics, True)))
        try:
            wanted = answered_samples(samples, args.fsw, args.fsw_period or 0.0,
                                      publish_period_ns(rec, samples))
        except ValueError as e:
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
    if args.lockstep:
        # acknowledgements within a fraction of a millisecond, not on Fast DDS's 3 s heartbeat
        # (unless the user has a profile of their own): --fsw timer acknowledges each tick's
        # sample before its /clock, and both modes wait at the end until the FSW has every
        # message; before the process's first rclpy.init
        use_lockstep_profile()
    rclpy.init(args=['replay'] + list(argv))
    code, interrupted = 0, False
    node = executor = None
    try:
        node = ReplayNode(rec, set(topics) if topics is not None else None, args.rate,
                          lockstep=args.lockstep, recorder=recorder)
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        deadline = time.monotonic() + args.wait_subscribers
        if args.timeout is not None:
            deadline = min(deadline, started + args.timeout)
        if args.lockstep and args.fsw != 'timer':
            # wait for the FSW under test (--fsw timer waits for it anyway, before t = 0)
            node.deadline = math.inf if args.timeout is None else started + args.timeout
            node.wait_ready(deadline)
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
            node.play_lockstep(args.fsw or 'callback', wanted, math.inf if args.timeout is None
                               else started + args.timeout)
        else:
            node.play_once()
            while args.loop and rclpy.ok():
                node.play_once()
        # the publishers are reliable, keep all: before they close, wait until every matched
        # reader has acknowledged everything (a burst lost in transport is only resent on the
        # writer's next heartbeat)
        interrupted = not rclpy.ok()
        if not interrupted:
            node.wait_all_acked()
    except ReplayTimeout as e:
        print(f'attitude_sim_replay: timed out after {args.timeout:g} s waiting for {e.what} '
              f'({e.answered} of {e.to_answer} samples answered)', file=sys.stderr, flush=True)
        code = 1
    except (KeyboardInterrupt, ExternalShutdownException):
        interrupted = True
    except RCLError:
        if rclpy.ok():
            raise
        interrupted = True  # a signal shut the context down in the middle of a call
    finally:
        if recorder is not None:
            recorder.close()  # a finished bag, whatever ended the replay
        if node is not None:
            executor.remove_node(node)
            node.destroy_node()
        rclpy.try_shutdown()
    if args.lockstep and code == 0:
        what = (f'interrupted at t = {node._now_ns * 1e-9:g} s' if interrupted else
                f'replayed {node.total_s:.1f} s, {node.answers} commands in {node.wall:.2f} s '
                f'of wall time, {node.heartbeats} repeats')
        print(f'attitude_sim_replay: {what} ({node.answered} of {node.to_answer} samples '
              'answered)', file=sys.stderr, flush=True)
    return code


if __name__ == '__main__':
    sys.exit(main())
