# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
``make demo``: the main job, a recorded and checked simulation.

Runs ``attitude_sim_node`` on ``config/scenarios/leo_gyrostat.yaml`` as fast as possible with
recording (one orbit of a 3-wheel gyrostat with gravity gradient), then ``attitude_sim_check``
with ``--report``, and prints the book table and where the report is.
"""

import argparse
import os
import pathlib
import shutil
import subprocess
import sys
import time

from attitude_sim.recording import checker


def scenario_file(name):
    """Path of a scenario file: the source tree's config/ or the installed share/."""
    here = pathlib.Path(__file__).resolve().parents[1] / 'config' / 'scenarios' / f'{name}.yaml'
    if here.exists():
        return here
    installed = pathlib.Path(sys.prefix) / 'share' / 'attitude_sim' / 'config' / 'scenarios'
    return installed / f'{name}.yaml'


def main(argv=None):
    """Run the demo; exit code is the checker's."""
    ap = argparse.ArgumentParser(prog='attitude_sim_demo', description=__doc__.split('\n')[1])
    ap.add_argument('--scenario', default='leo_gyrostat')
    ap.add_argument('--out', default='demo_output', help='output directory (replaced)')
    args = ap.parse_args(argv)
    out = pathlib.Path(args.out).resolve()
    bag = out / args.scenario
    if out.exists():
        shutil.rmtree(out)
    out.mkdir(parents=True)
    params = scenario_file(args.scenario)
    cmd = [sys.executable, '-m', 'attitude_sim.node.sim_node', '--ros-args', '--params-file',
           str(params), '-p', f'record.path:={bag}']
    print(f'running {args.scenario} as fast as possible, recording to {bag}', flush=True)
    env = dict(os.environ)
    env.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    t0 = time.monotonic()
    rc = subprocess.call(cmd, env=env)
    wall = time.monotonic() - t0
    if rc != 0:
        print(f'attitude_sim_node exited with {rc}', file=sys.stderr)
        return rc
    print(f'simulation finished in {wall:.1f} s of wall time; checking against the book',
          flush=True)
    return checker.main([str(bag), '--report', str(out / 'report')])


if __name__ == '__main__':
    sys.exit(main())
