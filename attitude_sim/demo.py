# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
``make demo``: the main job, a closed-loop session recorded and checked.

Default (``config/scenarios/leo_slew.yaml``, and any scenario with ``lockstep: true``): the
simulator (``attitude_sim_node``) and the example flight software
(``attitude_sim_example_controller``) run as two processes on a ROS domain of their own, in
lockstep (one period per wheel command); the controller slews the 4-wheel pyramid 30 deg to
LVLH and holds it, gravity gradient on. The recording is then checked
(``attitude_sim_check --report``: universal and law checks, DOP853 reference) and the table
printed. ``attitude_sim_demo --scenario NAME`` runs any book scenario open loop instead, as
fast as possible, and checks it against the book.
"""

import argparse
import os
import pathlib
import shutil
import signal
import subprocess
import sys
import time

from attitude_sim import config as cfg
from attitude_sim import processes
from attitude_sim.check import checker

DEFAULT_SCENARIO = 'leo_slew'


def scenario_config(path):
    """Return the validated configuration of a params file (defaults for what it omits)."""
    values = cfg.defaults()
    values.update(processes.load_params(path))
    return cfg.build_config({k: v for k, v in values.items() if k in cfg.SPECS})


def controller_argv(config):
    """Return the example controller's command line, configured for a simulator config."""
    argv = [sys.executable, '-m', 'attitude_sim.node.example_controller', '--ros-args',
            '-p', f'inertia:={[float(x) for x in config.inertia]!r}',
            '-p', f'wheel_axes:={[float(a) for w in config.wheels for a in w.axis]!r}',
            '-p', f'orbit_rate:={float(config.orbit.rate)!r}']
    limits = [w.max_torque for w in config.wheels if w.max_torque > 0.0]
    if limits:
        argv += ['-p', f'max_torque:={min(limits)!r}']
    return argv


def run_closed_loop(params, bag, timeout, extra=()):
    """Run simulator and controller as two processes on a reserved domain; return exit code."""
    config = scenario_config(params)
    if not config.wheels:
        print(f'{params}: a closed loop needs wheels', file=sys.stderr)
        return 2
    lease = processes.reserve_domain()
    env = dict(os.environ, ROS_DOMAIN_ID=str(lease.domain_id),
               ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST')
    print(f'closed loop on ROS domain {lease.domain_id}: attitude_sim_node (lockstep) + '
          f'attitude_sim_example_controller, recording to {bag}', flush=True)
    sim_cmd = [sys.executable, '-m', 'attitude_sim.node.sim_node', '--ros-args',
               '--params-file', str(params), '-p', f'record.path:={bag}', '-p', 'lockstep:=true',
               *extra]
    try:
        ctl = subprocess.Popen(controller_argv(config), env=env)
        node = subprocess.Popen(sim_cmd, env=env)
        try:
            rc = node.wait(timeout)
        except subprocess.TimeoutExpired:
            print(f'attitude_sim_node did not finish within {timeout:g} s of wall time '
                  '(is the controller answering?)', file=sys.stderr)
            processes.stop_process(node)
            rc = 1
        ctl_rc = processes.stop_process(ctl)
    finally:
        lease.release()
    if rc != 0:
        print(f'attitude_sim_node exited with {rc}', file=sys.stderr)
        return rc
    if ctl_rc not in (0, -signal.SIGINT):
        print(f'attitude_sim_example_controller exited with {ctl_rc}', file=sys.stderr)
        return 1
    return 0


def run_open_loop(params, bag, extra=()):
    """Run the simulator alone as fast as possible; return its exit code."""
    cmd = [sys.executable, '-m', 'attitude_sim.node.sim_node', '--ros-args', '--params-file',
           str(params), '-p', f'record.path:={bag}', *extra]
    print(f'running {pathlib.Path(params).stem} as fast as possible, recording to {bag}',
          flush=True)
    env = dict(os.environ)
    env.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    rc = subprocess.call(cmd, env=env)
    if rc != 0:
        print(f'attitude_sim_node exited with {rc}', file=sys.stderr)
    return rc


def main(argv=None):
    """Run the demo; exit code is the checker's."""
    ap = argparse.ArgumentParser(prog='attitude_sim_demo', description=__doc__.split('\n')[1])
    ap.add_argument('--scenario', default=DEFAULT_SCENARIO,
                    help='scenario name or params file (default: %(default)s, closed loop); a '
                    'scenario with lockstep: true runs closed loop with the example controller, '
                    'any other open loop')
    ap.add_argument('--out', default='demo_output', help='output directory (replaced)')
    ap.add_argument('--timeout', type=float, default=600.0,
                    help='wall seconds the closed loop may take (default: %(default)s)')
    ap.add_argument('--stop-after', type=float, metavar='S',
                    help="simulated seconds (default: the scenario's stop_after)")
    args = ap.parse_args(argv)
    params = processes.scenario_path(args.scenario)
    name = pathlib.Path(params).stem
    out = pathlib.Path(args.out).resolve()
    bag = out / name
    if out.exists():
        shutil.rmtree(out)
    out.mkdir(parents=True)
    closed = bool(processes.load_params(params).get('lockstep', False))
    t0 = time.monotonic()
    extra = [] if args.stop_after is None else ['-p', f'stop_after:={args.stop_after!r}']
    rc = (run_closed_loop(params, bag, args.timeout, extra) if closed
          else run_open_loop(params, bag, extra))
    if rc != 0:
        return rc
    wall = time.monotonic() - t0
    what = 'closed loop' if closed else 'simulation'
    print(f'{what} finished in {wall:.1f} s of wall time; checking', flush=True)
    return checker.main([str(bag), '--report', str(out / 'report')])


if __name__ == '__main__':
    sys.exit(main())
