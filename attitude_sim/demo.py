# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
``make demo``: the main job, a closed-loop session recorded and checked.

Default (``config/scenarios/cubesat_adcs.yaml``, and any scenario with ``lockstep: true``):
the simulator (``attitude_sim_node``) and the flight software run as two processes on a ROS
domain of their own, in lockstep (one period per command). With magnetorquers the flight
software is the reference ADCS (``attitude_sim_adcs``), which takes the 6U CubeSat from a
5 deg/s tumble through detumbling and Sun acquisition to fine pointing in LVLH, on its sensors
only, in the whole space environment; otherwise the example controller
(``attitude_sim_example_controller``: ``--scenario leo_slew`` slews a 4-wheel pyramid 30 deg
to LVLH). The recording is then checked (``attitude_sim_check --report``: universal and law
checks, DOP853 reference), the table printed, and the ADCS's modes over time added to the
report (``modes.png``). ``attitude_sim_demo --scenario NAME`` runs any book scenario open loop
instead, as fast as possible, and checks it against the book.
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

DEFAULT_SCENARIO = 'cubesat_adcs'
MODES = 'modes.jsonl'
"""The ADCS's mode transitions (JSON lines), in the output directory."""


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


def fsw_argv(config, out):
    """Return (name, command line) of the flight software for a configuration."""
    if config.magnetorquers:
        from attitude_sim.node import adcs_node
        return 'attitude_sim_adcs', adcs_node.argv_for(config, str(out / MODES))
    return 'attitude_sim_example_controller', controller_argv(config)


def run_closed_loop(params, bag, timeout, extra=()):
    """Run simulator and flight software as two processes on a reserved domain; exit code."""
    config = scenario_config(params)
    if not (config.wheels or config.magnetorquers):
        print(f'{params}: a closed loop needs wheels or magnetorquers', file=sys.stderr)
        return 2
    fsw_name, fsw_cmd = fsw_argv(config, pathlib.Path(bag).parent)
    lease = processes.reserve_domain()
    env = dict(os.environ, ROS_DOMAIN_ID=str(lease.domain_id),
               ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST')
    print(f'closed loop on ROS domain {lease.domain_id}: attitude_sim_node (lockstep) + '
          f'{fsw_name}, recording to {bag}', flush=True)
    sim_cmd = [sys.executable, '-m', 'attitude_sim.node.sim_node', '--ros-args',
               '--params-file', str(params), '-p', f'record.path:={bag}', '-p', 'lockstep:=true',
               *extra]
    try:
        ctl = subprocess.Popen(fsw_cmd, env=env)
        node = subprocess.Popen(sim_cmd, env=env)
        try:
            rc = node.wait(timeout)
        except subprocess.TimeoutExpired:
            print(f'attitude_sim_node did not finish within {timeout:g} s of wall time '
                  f'(is {fsw_name} answering?)', file=sys.stderr)
            processes.stop_process(node)
            rc = 1
        ctl_rc = processes.stop_process(ctl)
    finally:
        lease.release()
    if rc != 0:
        print(f'attitude_sim_node exited with {rc}', file=sys.stderr)
        return rc
    if ctl_rc not in (0, -signal.SIGINT):
        print(f'{fsw_name} exited with {ctl_rc}', file=sys.stderr)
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
    rc = checker.main([str(bag), '--report', str(out / 'report')])
    if (out / MODES).exists():
        add_modes_to_report(out / MODES, bag, out / 'report')
    return rc


def add_modes_to_report(log, bag, report):
    """Plot the ADCS's modes, body rate and LVLH error over time; add them to the report."""
    import json

    import matplotlib
    matplotlib.use('Agg')
    from matplotlib import pyplot as plt
    import numpy as np

    from attitude_sim.adcs.controller import MODES as NAMES
    from attitude_sim.check import reader
    from attitude_sim.kinematics import quaternion as quat

    entries = [json.loads(line) for line in pathlib.Path(log).read_text().splitlines()]
    s = reader.series(reader.read(str(bag)))
    t_end = float(s.t[-1])
    rate = np.degrees(np.linalg.norm(s.omega, axis=1))
    err = np.array([np.degrees(quat.angle_between(tuple(q), quat.IDENTITY)) for q in s.q_AB])
    fig, (a0, a1, a2) = plt.subplots(3, 1, sharex=True, figsize=(9, 7))
    times = [e['t'] for e in entries] + [t_end]
    for k, e in enumerate(entries):
        a0.hlines(NAMES.index(e['mode']), times[k], times[k + 1], lw=6)
    a0.set_yticks(range(len(NAMES)), NAMES)
    a0.set_ylim(-0.5, len(NAMES) - 0.5)
    a0.set_title('reference ADCS: mode, body rate, attitude error from LVLH')
    a1.semilogy(s.t, np.maximum(rate, 1e-6))
    a1.set_ylabel('|omega| (deg/s)')
    a2.semilogy(s.t, np.maximum(err, 1e-6))
    a2.set_ylabel('error (deg)')
    a2.set_xlabel('t (s)')
    fig.tight_layout()
    fig.savefig(pathlib.Path(report) / 'modes.png', dpi=90)
    plt.close(fig)
    rows = [f'| {e["t"]:g} | {e["mode"]} |' for e in entries]
    lines = ['', "## The ADCS's modes", '', '![modes](modes.png)', '', '| t (s) | mode entered |',
             '| --- | --- |', *rows,
             f'| {t_end:g} | (end: omega {rate[-1]:.3g} deg/s, LVLH error {err[-1]:.3g} deg) |',
             '']
    with open(pathlib.Path(report) / 'report.md', 'a') as f:
        f.write('\n'.join(lines))
    print('\n'.join(['ADCS modes:'] + [f'  t = {e["t"]:g} s: {e["mode"]}' for e in entries]))


if __name__ == '__main__':
    sys.exit(main())
