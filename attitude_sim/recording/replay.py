# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
``attitude_sim_replay PATH``: republish a recording on its original topics.

Messages go out in log-time order with the original timing scaled by ``--rate`` (0 = as fast as
possible); ``/clock`` is published from the recorded time (unless the recording has its own
``/clock``), so that nodes with ``use_sim_time`` follow it. The way to replay on a machine
without rosbag2.
"""

import argparse
import sys
import time

from attitude_sim.check import reader
from attitude_sim.node.messages import clock_message, rclpy_decoder
import rclpy
from rclpy.duration import Duration
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock


FINAL_ACK_TIMEOUT = Duration(seconds=10.0)  # waited at most for the readers at the end


class ReplayNode(Node):
    """Publishers for every replayed topic, and the pacing loop."""

    def __init__(self, rec, topics=None, rate=1.0, **kwargs):
        super().__init__('attitude_sim_replay', **kwargs)
        self.rate = rate
        wanted = [t for t in rec.messages if topics is None or t in topics]
        self.events = sorted(((t, i, topic, m) for topic in wanted
                              for i, (t, m) in enumerate(rec.messages[topic])),
                             key=lambda e: (e[0], wanted.index(e[2]), e[1]))
        # reliable, keep all: what a matched reader has not acknowledged is kept, never
        # overwritten (keep last 100 lost messages to a reader when replaying as fast as possible)
        qos = QoSProfile(history=HistoryPolicy.KEEP_ALL, reliability=ReliabilityPolicy.RELIABLE,
                         depth=0)
        self.pubs = {topic: self.create_publisher(type(rec.messages[topic][0][1]), topic, qos)
                     for topic in wanted if rec.messages[topic]}
        self.clock_pub = None
        if '/clock' not in rec.messages:
            self.clock_pub = self.create_publisher(Clock, '/clock', QoSProfile(depth=10))
        self.published = 0

    def play_once(self):
        """Publish every event once with the scaled original timing."""
        if not self.events:
            return
        t0 = self.events[0][0]
        wall0 = time.monotonic()
        last_clock = None
        for t, _, topic, msg in self.events:
            if not rclpy.ok():
                return
            if self.rate > 0.0:
                due = wall0 + (t - t0) * 1e-9 / self.rate
                delay = due - time.monotonic()
                if delay > 0.0:
                    time.sleep(delay)
            if self.clock_pub is not None and t != last_clock:
                self.clock_pub.publish(clock_message(t * 1e-9))
                last_clock = t
            self.pubs[topic].publish(msg)
            self.published += 1


def main(argv=None):
    """Console script ``attitude_sim_replay``."""
    argv = sys.argv[1:] if argv is None else argv
    args_ros = rclpy.utilities.remove_ros_args(['replay'] + list(argv))[1:]
    ap = argparse.ArgumentParser(prog='attitude_sim_replay', description=__doc__.split('\n')[1])
    ap.add_argument('path', help='bag directory or .mcap file')
    ap.add_argument('--rate', type=float, default=1.0, help='time scale (0 = as fast as possible)')
    ap.add_argument('--loop', action='store_true', help='start again at the end')
    ap.add_argument('--topics', nargs='+', help='only these topics')
    ap.add_argument('--wait-subscribers', type=float, default=0.0, metavar='S',
                    help='wait up to S wall seconds for a subscriber on every topic first')
    args = ap.parse_args(args_ros)
    if args.rate < 0.0:
        print('attitude_sim_replay: --rate must be >= 0', file=sys.stderr)
        return 2
    try:
        rec = reader.read(args.path, decoder=rclpy_decoder)
    except OSError as e:
        print(f'attitude_sim_replay: {e}', file=sys.stderr)
        return 2
    rclpy.init(args=['replay'] + list(argv))
    node = ReplayNode(rec, set(args.topics) if args.topics else None, args.rate)
    try:
        deadline = time.monotonic() + args.wait_subscribers
        while (time.monotonic() < deadline and
               any(p.get_subscription_count() == 0 for p in node.pubs.values())):
            time.sleep(0.05)
        node.play_once()
        while args.loop and rclpy.ok():
            node.play_once()
        # the publishers are reliable, keep all: before they close, wait until every matched
        # reader has acknowledged everything (a burst lost in transport is only resent on the
        # writer's next heartbeat, which can take seconds)
        for pub in list(node.pubs.values()) + [node.clock_pub]:
            if pub is not None:
                pub.wait_for_all_acked(FINAL_ACK_TIMEOUT)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
