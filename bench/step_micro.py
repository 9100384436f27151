# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Micro-benchmark of the generated RK4 step (the hot path): microseconds per step.

``python bench/step_micro.py [ROOT]`` times ``Simulator._fast_step`` of three scenarios
(rigid body, leo_gyrostat: 3 wheels + gravity gradient, leo_sensors: + friction), best of 7
runs of 20000 steps each. ``ROOT`` (default: this checkout) is put first on ``sys.path``, so the
same script times another checkout side by side (before/after comparisons, issue 14).
"""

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


def time_step(name, repeats=7):
    """Best microseconds per generated step of one scenario."""
    sim = Simulator(cfg.build_config(state_hashes.scenario_values(name)))
    step, dt = sim._fast_step, sim.config.dt
    u, tau = (0.0,) * sim.n_wheels, (0.0, 0.0, 0.0)
    best = float('inf')
    for _ in range(repeats):
        y = list(sim.y)
        t0 = time.perf_counter()
        for k in range(STEPS):
            y = step(k * dt, y, dt, u, tau)
        best = min(best, (time.perf_counter() - t0) / STEPS * 1e6)
    return best


if __name__ == '__main__':
    import attitude_sim
    print(f'# {attitude_sim.__file__}')
    for case in CASES:
        print(f'{case:16s} {time_step(case):6.2f} us/step')
