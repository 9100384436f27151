# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The node's run loop (:class:`RunLoop`): deadlines, event processing, garbage collection.

Between the pacing's deadlines (:meth:`attitude_sim.node.pacing.Pacing.update`) the loop
processes events with the executor that :func:`make_executor` chooses or, in lockstep between
full spins, waits on the command subscriptions alone (:class:`CommandWait`); it collects
garbage itself, right after a period.
"""

import gc
import os
import time

from attitude_sim.node.command_wait import CommandWait
from attitude_sim.node.rclpy_private import RCLError
import rclpy
from rclpy.executors import Executor, SingleThreadedExecutor

AFAP_SPIN_PERIOD = 0.02
"""Wall seconds between event processing while running as fast as possible."""
RT_SPIN_PERIOD = 0.005
"""Wall seconds between event processing in fast real time (deadlines under 2 ms apart)."""
RT_SPIN_MARGIN = 0.0005
"""Wall seconds that must be left before the next deadline for a spin_once in fast real
time: with less left the loop sleeps to the deadline (unless it has not processed events for
4 :data:`RT_SPIN_PERIOD`)."""
GC_YOUNG = 700
"""Allocations (net) after which the run loop collects the young generation, between periods."""
LOCKSTEP_FULL_SPIN_PERIOD = 0.01
"""Wall seconds between full event processing (services, parameters, timers) in lockstep;
in between, the node waits on its command subscriptions only (:class:`CommandWait`)."""


class RunLoop:
    """
    The run loop of :class:`attitude_sim.node.sim_node.AttitudeSimNode`.

    A part of the node (a base class of it), not a node of its own: the node calls
    :meth:`_init_run_loop` once its command subscriptions (``_command_subs``) exist, and
    :meth:`run`; the loop calls the pacing's ``update`` (and, at the end, its
    ``_publish_clock_when_acked``), the node's ``publish_diagnostics``, and hands the node's
    ``recorder`` its queued messages.
    """

    def _init_run_loop(self):
        """Set the loop's state: no command wait built yet, no full spin, no progress line."""
        self._command_wait = None
        self._last_full_spin = 0.0
        self._progress_cmds = 0     # received_commands at the last progress line

    def run(self, executor: Executor) -> None:
        """
        Spin until stop_after, shutdown or a signal; progress logged once a wall second.

        Garbage collection is kept out of the deadlines: what exists at start (modules, rclpy,
        the model) is frozen out of the collector (``gc.freeze``), automatic collection is off
        for the loop, and the loop collects itself right after a period, when the next
        deadline is furthest (:meth:`_collect`). Without this a collection of the older
        generations, which walks every object of the process, could stall a period past its
        deadline (bench/RESULTS.md).
        """
        # the first log line costs ~10 ms (rcutils sets up its outputs): written now, before
        # the first deadline, which is then anchored at the start of the loop
        self._log_progress()
        gc.collect()
        gc.freeze()
        was_enabled = gc.isenabled()
        gc.disable()
        if not self.paused:
            self._anchor()
        t_start, sim_start = time.monotonic(), self.sim.t
        try:
            self._run(executor)
        finally:
            if was_enabled:
                gc.enable()
            gc.unfreeze()
        if self._clock_pending is not None and rclpy.ok(context=self.context):
            # the last sample's /clock (timer FSW), once acknowledged (bounded: the FSW may
            # have gone)
            end = time.monotonic() + 1.0
            while not self._publish_clock_when_acked() and time.monotonic() < end:
                pass
        if rclpy.ok(context=self.context):
            # the end of the run in the log and in the recording (a run shorter than the
            # diagnostics period would otherwise have no /diagnostics at all)
            self.publish_diagnostics()
            wall = time.monotonic() - t_start
            self.get_logger().info(f'finished: simulated {self.sim.t - sim_start:.1f} s in '
                                   f'{wall:.2f} s of wall time, {self.published} samples')

    def _run(self, executor):
        last_log = time.monotonic()
        last_spin = 0.0
        get_count = gc.get_count
        ok = rclpy.ok
        # the context is checked where a shutdown shows, after processing events (a publish
        # into a context shut down in between raises RCLError, below): rclpy.ok() costs ~3 us,
        # a third of a period's RK4 step
        running = ok()
        while running and not self.finished:
            try:
                wait = self.update()
                deadline = time.monotonic() + wait
                # what waits for no deadline is done right after a period, when the next
                # deadline is furthest: the collection, the progress line (~0.6 ms in rcutils)
                if get_count()[0] >= GC_YOUNG:
                    self._collect()
                now = time.monotonic()
                if now - last_log >= 1.0:
                    last_log = now
                    self._log_progress()
                    now = time.monotonic()
                left = deadline - now
                if left > 0.002:
                    # far from the next deadline: wait for events, waking 1 ms early
                    last_spin = self._spin(executor, min(left - 0.001, 0.1))
                    running = ok()
                elif wait > 0.0 and (now - last_spin < RT_SPIN_PERIOD or (
                        left < RT_SPIN_MARGIN and now - last_spin < 4.0 * RT_SPIN_PERIOD)):
                    # close to a deadline (fast real time): sleep to it; a spin_once (~0.3 ms)
                    # is done every RT_SPIN_PERIOD, when RT_SPIN_MARGIN is left before the
                    # next deadline (else at the latest after 4 RT_SPIN_PERIOD)
                    time.sleep(max(0.0, deadline - time.monotonic()))
                elif wait > 0.0 or now - last_spin >= AFAP_SPIN_PERIOD:
                    # as fast as possible, events are processed every AFAP_SPIN_PERIOD of wall
                    # time: a spin_once costs more than a publish period of simulation
                    last_spin = self._spin(executor, 0.0)
                    running = ok()
            except RCLError:
                if rclpy.ok():
                    raise
                break  # a signal shut the context down in mid-publish: a clean stop

    @staticmethod
    def _collect():
        """
        Collect what the loop allocated, as the automatic collector would (same thresholds).

        The older generations only hold what was created after the start (``gc.freeze``),
        so even a full collection is short.
        """
        _, c1, c2 = gc.get_count()
        gc.collect(2 if c2 >= 10 else 1 if c1 >= 10 else 0)

    def _spin(self, executor, timeout):
        """
        Process events, then hand the recording its queued messages if due; return when.

        In lockstep (not paused) a period is one command's round trip, and a ``spin_once`` of
        the executor, which rebuilds its wait set from every publisher's, service's and
        timer's entities in Python, costs more than the rest of the period (bench/RESULTS.md):
        between full spins, every :data:`LOCKSTEP_FULL_SPIN_PERIOD`, the node waits on its two
        command subscriptions only and runs their callbacks (:class:`CommandWait`).
        """
        if self.config.lockstep and not self.paused:
            now = time.monotonic()
            left = self._last_full_spin + LOCKSTEP_FULL_SPIN_PERIOD - now
            if left > 0.0:
                if self._command_wait is None:
                    self._command_wait = CommandWait(self.context, self._command_subs)
                self._command_wait.wait(min(timeout, left))
                return self._after_spin()
            self._last_full_spin = now
            timeout = 0.0
        executor.spin_once(timeout_sec=timeout)
        return self._after_spin()

    def _after_spin(self):
        if self.recorder is not None:  # at least every 0.25 s: bounds what a kill loses
            self.recorder.maybe_send()
            if self.recorder.error is not None and not self._recording_error_logged:
                self._recording_error_logged = True
                self.get_logger().error(f'recording failed: {self.recorder.error}')
        return time.monotonic()

    def _log_progress(self):
        now = time.monotonic()
        w0, s0 = getattr(self, '_progress_window', (self._wall0, self._sim0))
        rtf = (self.sim.t - s0) / (now - w0) if now > w0 else float('nan')
        self._progress_window = (now, self.sim.t)
        stop = self.config.stop_after
        pct = f' ({100.0 * self.sim.t / stop:.1f} %)' if stop > 0 else ''
        waiting = ''
        if self.config.lockstep and self.received_commands == self._progress_cmds:
            waiting = f', lockstep: waiting for {self._drive} (one per sample)'
        self._progress_cmds = self.received_commands
        self.get_logger().info(f'simulated {self.sim.t:.1f} s{pct}, real-time factor '
                               f'{rtf:.1f}{waiting}')


def make_executor() -> Executor:
    """
    Return a single-threaded executor, or rclpy's EventsExecutor (ATTITUDE_SIM_EXECUTOR=events).

    The EventsExecutor (``rclpy.experimental``, in the Jazzy wheels) is measured against the
    default by ``make bench``; it is opt-in because it is experimental in Jazzy.
    """
    if os.environ.get('ATTITUDE_SIM_EXECUTOR', '') == 'events':
        from rclpy.experimental import EventsExecutor
        return EventsExecutor()
    return SingleThreadedExecutor()
