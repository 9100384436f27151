# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The node's pacing: when it advances a publish period, in each mode (:class:`Pacing`).

Real time scaled by ``rate_factor``; as fast as possible (``rate_factor`` 0); paused, a period
per ``~/step``; lockstep, a period per answer of the flight software (FSW) to the current
sample, once the FSW has joined (:meth:`Pacing.fsw_ready`). With ``lockstep_fsw`` 'timer' the
FSW answers at its ticks only: the periods in between advance at once, and /clock is published
at the ticks, once every reader has acknowledged the samples before it.
"""

import collections
import math
import time
from typing import Optional

from attitude_sim.contract import LOCKSTEP_HEARTBEAT
from attitude_sim.engine.commands import BODY, MTQ, WHEEL
from attitude_sim.engine.magnetorquers import driving_command
from attitude_sim.node import messages as msgs
from attitude_sim.node import rclpy_private
from rclpy.duration import Duration

FSW_READY_POLL = 0.01
"""Wall seconds between checks, in lockstep, whether an FSW has joined (graph queries)."""
FSW_READY_SETTLE = 0.25
"""Wall seconds an FSW must have looked ready before the node counts it as joined: a node that
creates its command publisher before its subscriptions is seen half-built in between."""
ACK_SLICE = 0.005
"""Wall seconds of one wait for acknowledgements (lockstep_fsw 'timer'), between event
processing."""
ACK_WARN = 5.0
"""Wall seconds after which a wait for acknowledgements is logged (a reader that does not
acknowledge: a stopped process, until DDS drops it)."""
_ACK_SLICE = Duration(nanoseconds=int(ACK_SLICE * 1e9))


class Pacing:
    """
    The pacing state machine of :class:`attitude_sim.node.sim_node.AttitudeSimNode`.

    A part of the node (a base class of it), not a node of its own: the node calls
    :meth:`_init_pacing` once its simulator is built, and :meth:`update` from its run loop;
    the pacing calls back the node's ``_publish`` (a sample), ``_take_wheel``, ``_take_body``
    and ``_take_mtq`` (a command held), ``_reject`` and its graph queries, and reads its
    ``sim``, ``config``, ``recorder``, ``_pubs``, ``_data_pubs``, ``_held_msgs`` and
    ``_last_publish``.
    """

    def _init_pacing(self):
        """Set the pacing's state from ``self.config``: nothing advanced, nothing waited for."""
        self.rate_factor = self.config.rate_factor
        self.period = self.config.steps_per_publish * self.config.dt
        self.paused = self.config.start_paused
        self.pending_steps = 0
        self.horizon = math.inf
        """Simulated time (s) the node does not advance past (attitude_sim.testing's
        ``run_until``); commands that arrive there wait in the inbox."""
        self._inbox = collections.deque()   # lockstep: commands not yet taken (order kept)
        # the command that answers a sample (wheel_torque_cmd; magnetorquer_cmd on a
        # spacecraft with rods and no wheels); the others are held when taken
        self._drive = driving_command(self.config)
        self._takers = {WHEEL: self._take_wheel, BODY: self._take_body, MTQ: self._take_mtq}
        self._timer_fsw = self.config.lockstep and self.config.lockstep_fsw == 'timer'
        self._clock_pending = None          # timer FSW: /clock bytes waiting for the acks
        self._clock_record = True
        self._clock_out = None              # ... the last /clock published
        self._ack_pubs = ()                 # ... and the publishers that must be acknowledged
        self._ack_since = 0.0
        self._fsw_seen = False              # an FSW has been ready (lockstep)
        self._ready_since = None
        self._kick_due = False              # it joined after the current sample: republish
        self._next_ready_poll = 0.0
        self.shared_clock = None
        """The /clock publisher of a fleet (attitude_sim.node.fleet), which this node's FSW
        must hear too; None for a node on its own."""
        self.overruns = 0
        self.heartbeats = 0
        self.lockstep_timeouts = 0
        self.finished = False
        self._pace_times = collections.deque(maxlen=200000)

    def _anchor(self):
        """Re-anchor wall-clock pacing at the current simulated time (after pause/changes)."""
        self._wall0 = time.monotonic()
        self._sim0 = self.sim.t
        self._epoch = getattr(self, '_epoch', -1) + 1   # period errors never span an anchor

    def update(self) -> float:
        """Advance as the pacing mode allows; return seconds to wait for events."""
        if self.finished:
            return 0.0
        if self.paused or self.config.lockstep:
            self._run_pending_steps()
            if not self.config.lockstep or self.finished:
                return 0.1
            if self._clock_pending is not None and not self._publish_clock_when_acked():
                return 0.0
            if self._inbox:
                self._take_inbox()
            now = time.monotonic()
            if not self._fsw_seen and now >= self._next_ready_poll:
                self._next_ready_poll = now + FSW_READY_POLL
                if not self.fsw_ready():
                    self._ready_since = None
                elif self._ready_since is None:
                    self._ready_since = now
                elif now - self._ready_since >= FSW_READY_SETTLE:
                    self._fsw_seen = True
                    if self._kick_due and not self._timer_fsw:
                        # it joined after the current sample was published: publish it again
                        # (same stamp, not recorded) so that the loop starts
                        self._kick_due = False
                        self._publish(record=False)
                        return 0.0
            if self._timer_fsw and self._fsw_seen and not self.paused \
                    and not self._at_horizon() and not self._awaiting_tick() \
                    and self._clock_pending is None:
                # not a tick (t = 0, or between ticks): nobody answers, advance with the held
                # command
                self._advance()
                return 0.0
            timeout = self.config.lockstep_timeout
            if timeout > 0.0 and not self.paused and not self._at_horizon():
                left = self._last_sample_wall + timeout - now
                if left <= 0.0:
                    # no answer within lockstep_timeout: advance with the held command (a
                    # wall-clock deadline: the run is no longer reproducible)
                    self.lockstep_timeouts += 1
                    self._advance()
                    return min(timeout, 0.1)
            if now - self._last_publish > LOCKSTEP_HEARTBEAT:
                # nobody answered the last sample (a lost message): publish it again, same
                # stamp, so that the loop can go on; not recorded again (the bag holds each
                # sample once). A timer FSW gets the tick's /clock again, not a copy of the
                # sample (which its next tick would read)
                self.heartbeats += 1
                if not self._timer_fsw:
                    self._publish(record=False)
                elif self._clock_out is not None and self._awaiting_tick():
                    rclpy_private.raw_publisher(self._pubs['/clock'])(self._clock_out)
                    self._last_publish = now
            if timeout > 0.0 and not self.paused:
                return max(0.0, min(0.1, self._last_sample_wall + timeout - time.monotonic()))
            return 0.1 if self._fsw_seen else FSW_READY_POLL
        if self.rate_factor <= 0.0:
            self._advance()
            return 0.0
        due = self._wall0 + (self.sim.t + self.period - self._sim0) / self.rate_factor
        now = time.monotonic()
        if now < due:
            return due - now
        if now - due > self.period / self.rate_factor:
            self.overruns += 1
        self._pace_times.append((time.monotonic(), self.sim.t + self.period, self._epoch))
        self._advance()
        due_next = self._wall0 + (self.sim.t + self.period - self._sim0) / self.rate_factor
        return max(0.0, due_next - time.monotonic())

    def _run_pending_steps(self):
        while self.pending_steps > 0 and not self.finished and not self._at_horizon():
            self.pending_steps -= 1
            self._advance()

    def _advance(self):
        for name in self.sim.advance_period():
            # the period was undone: the held command would have made the state non-finite or
            # unresolved (engine.MAX_ROTATION_PER_STEP); rejected like a NaN command
            self._reject(name, self.sim.last_rejection, self._held_msgs.get(name))
        self._publish()
        self._last_sample_wall = self._last_publish
        stop = self.config.stop_after
        if stop > 0.0 and self.sim.t >= stop - 1e-9 * max(1.0, stop):
            self.finished = True

    def pacing_summary(self) -> Optional[dict]:
        """
        Real-time pacing measured at the node (s): period errors and the drift.

        Period error: each interval between the starts of consecutive publish periods minus
        the nominal period / rate_factor, for consecutive periods between the same two anchors
        (start, pause, reset, rate change: time spent paused is no period error). Offset of a
        period: its deadline (scaled simulated time) minus the wall time it started at,
        relative to the last anchor. Drift: the median offset over the last wall second (what
        has accumulated), and the worst offset in that second (transient stalls included).
        """
        paces = [p for p in self._pace_times if p[2] == self._epoch]
        pairs = [(a[0], b[0]) for a, b in zip(self._pace_times, list(self._pace_times)[1:])
                 if a[2] == b[2]]
        if len(paces) < 3 or not pairs or self.rate_factor <= 0.0:
            return None
        times = [p[0] for p in paces]
        nominal = self.period / self.rate_factor
        err = sorted(abs((b - a) - nominal) for a, b in pairs)
        offsets = [(s - self._sim0) / self.rate_factor - (w - self._wall0) for w, s, _ in paces]
        last = [o for o, t in zip(offsets, times) if t >= times[-1] - 1.0]
        return {'periods': len(self._pace_times), 'p50': err[len(err) // 2],
                'p99': err[min(len(err) - 1, int(0.99 * len(err)))], 'max': err[-1],
                'drift': sorted(last)[len(last) // 2], 'worst_offset': min(last),
                'overruns': self.overruns}

    # --- lockstep: the commands' inbox, the FSW's joining, /clock at the ticks ------------

    def _at_horizon(self):
        h = self.horizon
        return self.sim.t >= h - 1e-9 * max(1.0, abs(h))

    def _take_inbox(self):
        """
        Take the commands received in lockstep, in order, up to the horizon.

        A body torque is held, and so is a magnetorquer command beside wheels. The driving
        command (:data:`_drive`: the wheel command, or the magnetorquer command of a
        spacecraft without wheels) is held and, if it answers the current sample, drives one
        period with it: every valid one with ``lockstep_fsw`` 'callback'; with 'timer' the one
        that comes while the node waits at a tick whose /clock is out (one that comes at
        another time is held from then on).
        """
        inbox = self._inbox
        while inbox:
            # at the horizon, commands wait; after the end they are still taken (recorded)
            if self._at_horizon() and not self.finished:
                return
            name, msg = inbox.popleft()
            if name != self._drive:
                self._takers[name](msg)
                continue
            # steps asked for before this command (~/step) run with the command held before it
            self._run_pending_steps()
            if self._at_horizon() and not self.finished:
                inbox.appendleft((name, msg))
                return
            answers = not self.finished and (not self._timer_fsw or self._awaiting_tick())
            if self._takers[name](msg) and answers:
                self._advance()

    def _awaiting_tick(self):
        """lockstep_fsw 'timer': the current sample is a tick whose /clock is published."""
        return self._clock_pending is None and self.config.is_fsw_tick(
            self.sim.steps // self.config.steps_per_publish)

    def fsw_ready(self) -> bool:
        """
        Tell whether a flight software has joined: it can answer and hears every sample.

        True when a node publishing the driving command (``wheel_torque_cmd``; without wheels
        but with magnetorquers ``magnetorquer_cmd``) is in the graph, subscribes to at
        least one topic this node publishes (whatever it reads: truth, sensors, /clock), and
        every subscription the graph shows on those topics is matched. The node counts an FSW
        as joined once this has held for :data:`FSW_READY_SETTLE`.
        """
        return self.fsw_missing() is None

    def fsw_missing(self) -> Optional[str]:
        """Return what the FSW's joining still lacks (a sentence), or None (:meth:`fsw_ready`)."""
        ns = self.get_namespace().rstrip('/')
        cmd = f'{ns}/{self._drive}'
        fsws = [(i.node_name, i.node_namespace) for i in self.get_publishers_info_by_topic(cmd)]
        if not fsws:
            return f'no publisher of {cmd}'
        ours = {pub.topic_name: pub for pub in self._data_pubs + self._clock_pubs()}
        unmatched = [t for t, pub in ours.items()
                     if pub.get_subscription_count() < self.count_subscribers(t)]
        if unmatched:
            return 'subscriptions not yet matched on ' + ', '.join(unmatched)
        for name, node_ns in fsws:
            if name == self.get_name() and node_ns == self.get_namespace():
                continue
            try:
                topics = self.get_subscriber_names_and_types_by_node(name, node_ns)
            except Exception:  # noqa: B902 - a node that left the graph in between
                continue
            if any(t in ours for t, _ in topics):
                return None
        who = ', '.join(name for name, _ in fsws)
        return f"the publisher(s) of {cmd} ({who}) subscribe to none of the simulator's topics"

    def _clock_pubs(self):
        if '/clock' in self._pubs:
            return (self._pubs['/clock'],)
        return () if self.shared_clock is None else (self.shared_clock,)

    def _publish_clock_when_acked(self):
        """lockstep_fsw 'timer': publish the pending /clock once the sample is acknowledged."""
        for pub in self._ack_pubs:
            if not pub.wait_for_all_acked(_ACK_SLICE):
                now = time.monotonic()
                if now - self._ack_since > ACK_WARN:
                    self._ack_since = now
                    self.get_logger().warning(
                        f'lockstep: waiting for every reader of {pub.topic_name} to acknowledge '
                        f'the sample at t = {self.sim.t:g} s before publishing /clock')
                return False
        data = self._clock_pending
        rclpy_private.raw_publisher(self._pubs['/clock'])(data)
        if self._clock_record and self.recorder is not None:
            self.recorder.write('/clock', data, msgs.stamp_ns(self.sim.t))
        self._clock_out = data
        self._clock_pending = None
        self._ack_pubs = ()
        return True
