# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Where a publish period of the node goes, in process: ``python bench/per_sample.py PARAMS N``.

Times N calls of each stage of the node's per-sample path on leo_gyrostat at 10 Hz (one RK4
step a period): the engine's period; the former path (the Sample, the CDR packing from it, the
rclpy ``Publisher.publish`` calls); the present one (the generated ``pack_state`` from the
state, the publishers' raw handles, ``rclpy_private.raw_publisher``; and the node's whole
``_publish_state``), all without a subscriber, and prints microseconds per call as JSON.
"""

import json
import pathlib
import sys
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1]))

from attitude_sim.node import rclpy_private  # noqa: E402
from attitude_sim.node.fastpath import make_state_packer  # noqa: E402
from attitude_sim.node.sim_node import AttitudeSimNode  # noqa: E402
import bench_core  # noqa: E402
import rclpy  # noqa: E402
from rclpy.parameter import Parameter  # noqa: E402


def main(path, n):
    """Measure the stages; return microseconds per call."""
    params = bench_core.params_file(path)
    rclpy.init()
    try:
        node = AttitudeSimNode(parameter_overrides=[Parameter(k, value=v)
                                                    for k, v in params.items()])
        sim, packer, pubs = node.sim, node._packer, node._pubs
        topics, pack_state = make_state_packer(sim, clock=False)
        t0, c0 = time.perf_counter(), time.thread_time()
        for _ in range(n):
            sim.advance_period()
        t1, c1 = time.perf_counter(), time.thread_time()
        for _ in range(n):
            s = sim.sample()
        t2, c2 = time.perf_counter(), time.thread_time()
        for _ in range(n):
            out = packer.pack(s, clock=False)
        t3, c3 = time.perf_counter(), time.thread_time()
        for _ in range(n):
            for name, data in out.items():
                pubs[name].publish(data)
        t4, c4 = time.perf_counter(), time.thread_time()
        for _ in range(n):
            fast = pack_state(sim.t, sim.y, sim.u_applied)
        t5, c5 = time.perf_counter(), time.thread_time()
        handles = [rclpy_private.raw_publisher(pubs[k]) for k in topics]
        for _ in range(n):
            for publish, data in zip(handles, fast):
                publish(data)
        t6, c6 = time.perf_counter(), time.thread_time()
        for _ in range(n):
            node._publish_state(record=False)
        t7, c7 = time.perf_counter(), time.thread_time()
        node.destroy_node()
    finally:
        rclpy.shutdown()
    us = 1e6 / n
    stages = ('advance_period', 'sample', 'pack', 'publish', 'pack_state', 'publish_raw',
              'node_publish_state')
    wall = (t0, t1, t2, t3, t4, t5, t6, t7)
    cpu = (c0, c1, c2, c3, c4, c5, c6, c7)
    out = {k: (wall[i + 1] - wall[i]) * us for i, k in enumerate(stages)}
    # CPU time of the thread (less sensitive to other processes on a loaded machine)
    out.update({k + '_cpu': (cpu[i + 1] - cpu[i]) * us for i, k in enumerate(stages)})
    out['topics'] = len(fast)
    return out


if __name__ == '__main__':
    print(json.dumps(main(sys.argv[1], int(sys.argv[2]))))
