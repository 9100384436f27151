# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The space environment's cost: one orbit at dt 0.1 s with every model on against every model off.

Side by side, alternating (A B A B, 3 pairs), on ``config/scenarios/leo_environment.yaml``
(IGRF-14, residual dipole, facet drag and SRP on six plates; field, Sun and density on 10 s
nodes) and the same file with every environment parameter removed:

- the engine alone (``Simulator.advance_period`` and, with the environment, the truth the node
  publishes, ``Simulator.environment()``), at 1 Hz and at 10 Hz publishing;
- the node as a whole process at 10 Hz, as fast as possible, recording (start-up included).

Writes its section of ``bench/RESULTS.md``. Usage: ``bench/environment.py [--no-write]``.
"""

import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
SCENARIO = ROOT / 'config' / 'scenarios' / 'leo_environment.yaml'
HEADER = '## (h) The space environment: one orbit with every model on'
KEYS = ('orbit.epoch', 'environment.', 'disturbances.', 'facets.')


def params(on, rate):
    """Return leo_environment's parameters, with or without the environment, at a rate (Hz)."""
    from attitude_sim import processes
    p = processes.load_params(SCENARIO)
    if not on:
        p = {k: v for k, v in p.items() if not k.startswith(KEYS)}
    p['publish_rate'] = rate
    return p


def engine_orbit(on, rate):
    """Return the wall seconds of one orbit of the engine."""
    from attitude_sim import config as cfg
    from attitude_sim.engine import Simulator
    c = cfg.build_config(params(on, rate))
    sim = Simulator(c)
    periods = int(round(c.orbit.period * rate))
    t0 = time.perf_counter()
    for _ in range(periods):
        sim.advance_period()
        if on:
            sim.environment()
    return time.perf_counter() - t0


def node_orbit(on, workdir):
    """Return the wall seconds of the node process recording one orbit at 10 Hz."""
    import yaml
    from attitude_sim import config as cfg
    p = params(on, 10.0)
    period = cfg.build_config(p).orbit.period
    p.update({'stop_after': round(period, 1), 'rate_factor': 0.0,
              'record.path': str(workdir / f'bag_{on}_{time.monotonic_ns()}')})
    f = workdir / f'p_{on}.yaml'
    f.write_text(yaml.safe_dump({'/**': {'ros__parameters': cfg.unflatten(p)}}))
    t0 = time.perf_counter()
    subprocess.run([sys.executable, '-m', 'attitude_sim.node.sim_node', '--ros-args',
                    '--params-file', str(f)], check=True, capture_output=True, timeout=900)
    return time.perf_counter() - t0


def pairs(fn, *args, repeats=3):
    """Return (off times, on times), alternating off and on."""
    off, on = [], []
    for _ in range(repeats):
        off.append(fn(False, *args))
        on.append(fn(True, *args))
    return off, on


def fmt(off, on):
    """Return 'off s, on s, ratio' with the medians."""
    a, b = statistics.median(off), statistics.median(on)
    return f'off {a:.2f} s, on {b:.2f} s: **{b / a:.2f} x**'


def main(argv=None):
    """Measure and print (and write the section of RESULTS.md)."""
    argv = sys.argv[1:] if argv is None else argv
    lines = [HEADER, '']
    e1 = pairs(engine_orbit, 1.0)
    e10 = pairs(engine_orbit, 10.0)
    with tempfile.TemporaryDirectory() as d:
        nd = pairs(node_orbit, pathlib.Path(d))
    lines += [
        'One orbit (5677 s) of `leo_environment` at dt 0.1 s, every environment model on '
        '(IGRF-14, residual dipole, drag and SRP on six plates, nodes every 10 s) against the '
        'same file with every environment parameter removed; medians of 3 alternating pairs. '
        'The target: on <= 1.5 x off.',
        '',
        '| run | time | |',
        '| --- | --- | --- |',
        f'| engine, published at 1 Hz (10 steps per period) | {fmt(*e1)} | '
        f'{"met" if statistics.median(e1[1]) <= 1.5 * statistics.median(e1[0]) else "missed"} |',
        f'| engine, published at 10 Hz (1 step per period) | {fmt(*e10)} | '
        f'{"met" if statistics.median(e10[1]) <= 1.5 * statistics.median(e10[0]) else "missed"} |',
        f'| node process at 10 Hz, recording | {fmt(*nd)} | '
        f'{"met" if statistics.median(nd[1]) <= 1.5 * statistics.median(nd[0]) else "missed"} |',
        '',
        'Per publish period the environment costs the surroundings (~8 us), the three torque '
        'terms (~12 us) and, every 10 s, a node (IGRF ~212 us); at 10 Hz the engine period is '
        'a single RK4 step, so the same cost weighs more (docs/environment.md#how-often).',
    ]
    print('\n'.join(lines))
    if '--no-write' not in argv:
        from campaign import write_section  # bench/campaign.py: replaces one section
        write_section(ROOT / 'bench' / 'RESULTS.md', lines, HEADER)


if __name__ == '__main__':
    main()
