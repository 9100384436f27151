# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Where a publish period of the node goes, in process: ``python bench/per_sample.py PARAMS N``.

Times N calls of each stage of the node's per-sample path on leo_gyrostat at 10 Hz (one RK4
step a period): the engine's period, the Sample, the CDR packing, the rclpy publications (no
subscriber), and prints microseconds per call as JSON.
"""

import json
import pathlib
import sys
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1]))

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
        t0 = time.perf_counter()
        for _ in range(n):
            sim.advance_period()
        t1 = time.perf_counter()
        for _ in range(n):
            s = sim.sample()
        t2 = time.perf_counter()
        for _ in range(n):
            out = packer.pack(s, clock=False)
        t3 = time.perf_counter()
        for _ in range(n):
            for name, data in out.items():
                pubs[name].publish(data)
        t4 = time.perf_counter()
        node.destroy_node()
    finally:
        rclpy.shutdown()
    us = 1e6 / n
    return {'advance_period': (t1 - t0) * us, 'sample': (t2 - t1) * us,
            'pack': (t3 - t2) * us, 'publish': (t4 - t3) * us, 'topics': len(out)}


if __name__ == '__main__':
    print(json.dumps(main(sys.argv[1], int(sys.argv[2]))))
