# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Lockstep periods per second for each FSW shape of test/fsw_shapes.py (``make bench``).

``python bench/lockstep_shapes.py [--periods N] [--json FILE]``: for each shape, the simulator
node and the FSW as two processes on test/fixtures/lockstep_sensors.yaml (10 Hz, every sensor
at the publish rate) for N periods; periods per wall second from the node's own ``finished:
simulated S s in W s`` line (the run, without the processes' start), and the FSW's stale
ticks. The sensor-only FSW runs without the lockstep's Fast DDS profile (a user's process);
the others with it.
"""

import argparse
import json
import os
import pathlib
import re
import signal
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parents[1]
SCENARIO = ROOT / 'test' / 'fixtures' / 'lockstep_sensors.yaml'
SHAPES = ROOT / 'test' / 'fsw_shapes.py'
CASES = (('callback', 'callback', True), ('timer', 'timer', True),
         ('rate_groups', 'timer', True), ('multithreaded', 'timer', True),
         ('sensor_only', 'timer', False))
FINISHED = re.compile(r'finished: simulated ([0-9.]+) s in ([0-9.]+) s of wall time')


def run(tmp, shape, mode, profile, periods):
    """One session; return a dict of the shape's figures."""
    summary = tmp / f'{shape}.json'
    ros = ['--ros-args', '--params-file', str(SCENARIO)]
    env = dict(os.environ)
    if not profile:
        env.pop('FASTRTPS_DEFAULT_PROFILES_FILE', None)
    fsw = subprocess.Popen([sys.executable, str(SHAPES), shape, '--summary', str(summary)]
                           + (['--lockstep-profile'] if profile else []) + ros, env=env,
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        node = subprocess.run([sys.executable, '-m', 'attitude_sim.node.sim_node'] + ros
                              + ['-p', f'stop_after:={periods / 10.0}',
                                 '-p', f'lockstep_fsw:={mode}'],
                              capture_output=True, text=True, timeout=3600)
    finally:
        fsw.send_signal(signal.SIGINT)
        fsw.wait(30)
    m = FINISHED.search(node.stderr + node.stdout)
    if node.returncode != 0 or m is None:
        raise RuntimeError(f'{shape}: node exit {node.returncode}: {node.stderr[-500:]}')
    sim, wall = float(m.group(1)), float(m.group(2))
    s = json.loads(summary.read_text())
    return {'shape': shape, 'lockstep_fsw': mode, 'profile': profile, 'periods': periods,
            'wall_s': wall, 'periods_per_s': sim * 10.0 / wall, 'ticks': s['ticks'],
            'stale_ticks': s['stale_ticks']}


def main():
    """Run every shape once; print a table (and write --json)."""
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--periods', type=int, default=1000)
    ap.add_argument('--json', metavar='FILE')
    args = ap.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for shape, mode, profile in CASES:
            rows.append(run(pathlib.Path(tmp), shape, mode, profile, args.periods))
            r = rows[-1]
            print(f"| {shape} | {mode} | {'yes' if profile else 'no'} | "
                  f"{r['periods_per_s']:.0f} | {r['ticks']} | {r['stale_ticks']} |", flush=True)
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps(rows, indent=1))


if __name__ == '__main__':
    main()
