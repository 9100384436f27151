# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Recordings before/after a change of the node's hot path, compared message by message.

``python bench/compare_recordings.py record OUT [--source DIR] [--all]`` records the scenarios
below (``--all``: every one that runs by itself; as fast as possible, ``stop_after`` each)
with the attitude_sim package found in ``DIR`` (a checkout of another commit; default: this
one). ``python bench/compare_recordings.py compare A B`` compares every MCAP message of
each scenario's two recordings (:mod:`attitude_sim.check.identical`: topic, log time,
publish time and payload bytes, in order; ``/diagnostics`` left out). Prints one line per
scenario; exit 1 if any differs.
"""

import argparse
import os
import pathlib
import subprocess
import sys

from attitude_sim.check import identical

ROOT = pathlib.Path(__file__).resolve().parents[1]
SCENARIOS = {
    'leo_gyrostat': 600.0,
    'leo_sensors': 120.0,
    'gravity_gradient_pitch': 600.0,
    'gyrostat_bias_momentum': 300.0,
    'spin_major_axis': 100.0,
    'fuel_slug_6_8e': 100.0,
}
# ``--all``: every scenario of config/scenarios/ that runs by itself (leo_slew waits in lockstep
# for an FSW), the ones above for their time, the others for 120 s
ALL = {f.stem: SCENARIOS.get(f.stem, 120.0)
       for f in sorted((ROOT / 'config' / 'scenarios').glob('*.yaml')) if f.stem != 'leo_slew'}


def record(out, source, scenarios=None):
    """Record every scenario into ``out/<name>`` with the package under ``source``."""
    env = dict(os.environ, PYTHONPATH=str(source))
    os.makedirs(out, exist_ok=True)
    for name, stop in (scenarios or SCENARIOS).items():
        bag = os.path.join(out, name)
        cmd = [sys.executable, '-m', 'attitude_sim.node.sim_node', '--ros-args',
               '--params-file', str(ROOT / 'config' / 'scenarios' / f'{name}.yaml'),
               '-p', 'rate_factor:=0.0', '-p', f'stop_after:={stop}',
               '-p', f'record.path:={bag}']
        subprocess.run(cmd, check=True, env=env, cwd=str(source),
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def compare(a, b):
    """Print the comparison of each scenario recorded in ``a``; return the number that differ."""
    bad = 0
    for name in sorted(n for n in ALL if os.path.isdir(os.path.join(a, n))):
        ma = identical.messages(os.path.join(a, name))
        mb = identical.messages(os.path.join(b, name))
        where = identical.first_difference(ma, mb)
        if where is None:
            print(f'{name}: {len(ma)} messages, bit-identical')
        else:
            bad += 1
            print(f'{name}: DIFFERENT ({len(ma)} vs {len(mb)} messages, first at {where}: '
                  f'{ma[where][0] if where < len(ma) else "-"})')
    return bad


def main(argv=None):
    """Command line (see the module doc)."""
    ap = argparse.ArgumentParser()
    sub = ap.add_subparsers(dest='cmd', required=True)
    r = sub.add_parser('record')
    r.add_argument('out')
    r.add_argument('--source', default=str(ROOT))
    r.add_argument('--all', action='store_true', help='every scenario that runs by itself')
    c = sub.add_parser('compare')
    c.add_argument('a')
    c.add_argument('b')
    args = ap.parse_args(argv)
    if args.cmd == 'record':
        record(args.out, pathlib.Path(args.source).resolve(), ALL if args.all else None)
        return 0
    return 1 if compare(args.a, args.b) else 0


if __name__ == '__main__':
    sys.exit(main())
