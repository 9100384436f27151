# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Micro-benchmark of the generated RK4 step (the hot path): microseconds per step.

``python bench/step_micro.py [ROOT]`` times ``Simulator._fast_step`` of three scenarios
(rigid body, leo_gyrostat: 3 wheels + gravity gradient, leo_sensors: + friction), best of 15
runs of 20000 steps each in CPU time of this process (``time.process_time``: on a shared machine
the wall clock also counts other processes), and counts the bytecode instructions of the
generated function (deterministic, load-independent). ``ROOT`` (default: this checkout) is put
first on ``sys.path``, so the same script times another checkout side by side (before/after
comparisons).
"""

import dis
import pathlib
import sys
import time

ROOT = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).parents[1])
sys.path.insert(0, str(ROOT.resolve()))
sys.path.insert(1, str(ROOT.resolve() / 'test' / 'fixtures'))

from attitude_sim import config as cfg  # noqa: E402
from attitude_sim.engine import Simulator  # noqa: E402
import state_hashes  # noqa: E402

CASES = ('principal_axes', 'leo_gyrostat', 'leo_sensors')
STEPS = 20000


def time_step(name, repeats=15):
    """Best CPU microseconds per generated step of one scenario, and its instruction count."""
    sim = Simulator(cfg.build_config(state_hashes.scenario_values(name)))
    step, dt = sim._fast_step, sim.config.dt
    u, tau = (0.0,) * sim.n_wheels, (0.0, 0.0, 0.0)
    best = float('inf')
    for _ in range(repeats):
        y = list(sim.y)
        t0 = time.process_time()
        for k in range(STEPS):
            y = step(k * dt, y, dt, u, tau)
        best = min(best, (time.process_time() - t0) / STEPS * 1e6)
    return best, len(list(dis.get_instructions(step)))


if __name__ == '__main__':
    import attitude_sim
    print(f'# {attitude_sim.__file__}')
    for case in CASES:
        us, n = time_step(case)
        print(f'{case:16s} {us:6.2f} us/step  {n:5d} bytecode instructions')
