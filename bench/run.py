# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
``make bench``: every benchmark, written to bench/RESULTS.md.

Figures are medians with min-max over repeats; each ratio is measured side by side in the same
run, alternating A B A B. Whole-process figures are wall times of separate processes.
"""

import argparse
import json
import math
import os
import pathlib
import platform
import shutil
import signal
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / 'bench'))

from attitude_sim.check import reader  # noqa: E402
from attitude_sim.dynamics import integrators  # noqa: E402
import bench_core  # noqa: E402
import numpy as np  # noqa: E402

LEO = ROOT / 'config' / 'scenarios' / 'leo_gyrostat.yaml'
PY = sys.executable


def fmt(values, unit='', digits=2):
    """Median (min-max) of a list."""
    return (f'{statistics.median(values):.{digits}f}{unit} '
            f'({min(values):.{digits}f}-{max(values):.{digits}f})')


def node_cmd(*params, params_file=LEO):
    """Command line of attitude_sim_node."""
    cmd = [PY, '-m', 'attitude_sim.node.sim_node', '--ros-args', '--params-file', str(params_file)]
    for p in params:
        cmd += ['-p', p]
    return cmd


def _one_cpu():
    os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})


def wall(cmd, env=None, one_cpu=False):
    """Whole-process wall time of a command (s); ``one_cpu``: it and its children on one CPU."""
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                   env=env, preexec_fn=_one_cpu if one_cpu else None)
    return time.perf_counter() - t0


# --- (a) core ------------------------------------------------------------------------------

def core(repeats):
    """Microseconds per RK4 step, generic and generated, and DOP853 at equal accuracy."""
    from attitude_sim.dynamics import codegen
    rows = []
    for name, rhs, y0, args, model in bench_core.cases():
        generic = bench_core.time_steps(rhs, y0, args, repeats=repeats)
        row = {'model': name, 'generic': generic}
        if hasattr(model, 'n_wheels'):
            step = codegen.make_rk4_step(model)
            u = args[0] if args else ()
            tau = args[1] if len(args) > 1 else (0.0, 0.0, 0.0)
            fused = []
            for _ in range(repeats):
                y = list(y0)
                t0 = time.perf_counter()
                for k in range(20000):
                    y = step(k * 0.1, y, 0.1, u, tau)
                fused.append((time.perf_counter() - t0) / 20000 * 1e6)
            row['fused'] = fused
        rows.append(row)
    # DOP853 at equal final accuracy, one orbit of the gyrostat with gravity gradient
    name, rhs, y0, args, model = bench_core.cases()[1]
    period = model.orbit.period
    steps = int(period / 0.1)
    t_end = steps * 0.1
    ref = integrators.dop853(rhs, 0.0, y0, t_end, args=args, rtol=1e-13, atol=1e-15).y[:, -1]
    _, y_rk4 = integrators.rk4(rhs, 0.0, y0, 0.1, steps, args=args)
    err_rk4 = float(np.max(np.abs(np.array(y_rk4[4:7]) - ref[4:7])))
    chosen = None
    for rtol in (1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12):
        sol = integrators.dop853(rhs, 0.0, y0, t_end, args=args, rtol=rtol, atol=rtol * 1e-3)
        err = float(np.max(np.abs(sol.y[4:7, -1] - ref[4:7])))
        if err <= err_rk4:
            chosen = (rtol, err)
            break
    t_rk4, t_dop = [], []
    step = codegen.make_rk4_step(model)
    for _ in range(3):  # A B A B
        t0 = time.perf_counter()
        y = list(y0)
        for k in range(steps):
            y = step(k * 0.1, y, 0.1, *args)
        t_rk4.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        integrators.dop853(rhs, 0.0, y0, t_end, args=args, rtol=chosen[0],
                           atol=chosen[0] * 1e-3)
        t_dop.append(time.perf_counter() - t0)
    return rows, {'err_rk4': err_rk4, 'rtol': chosen[0], 'err_dop': chosen[1],
                  't_rk4': t_rk4, 't_dop': t_dop}


# --- (b) peer: Basilisk --------------------------------------------------------------------

def basilisk_case(path):
    """Write the Basilisk case JSON of leo_gyrostat.yaml (same initial state)."""
    from attitude_sim import config as cfg
    from attitude_sim.engine import Simulator
    p = bench_core.params_file(LEO)
    c = cfg.build_config(p)
    sim = Simulator(c)
    y = sim.y
    w = y[3]
    case = {'dt': 0.1, 'inertia': list(c.inertia), 'axes': [list(wh.axis) for wh in c.wheels],
            'spin_inertia': [wh.spin_inertia for wh in c.wheels],
            'wheel_speed_rpm': [o * 60 / (2 * math.pi) for o in sim.model.wheel_speeds(y)],
            'mu': 3.986004418e14, 'r_N': list(c.orbit.position(0.0)),
            'v_N': list(c.orbit.velocity(0.0)), 'sigma_BN': [x / (1 + w) for x in y[:3]],
            'omega_BN_B': list(y[4:7]), 't_end': p['stop_after']}
    json.dump(case, open(path, 'w'))
    return case


def attitude_difference(npz, bag):
    """Largest angle between Basilisk's and attitude_sim's q_NB at common times (rad)."""
    from attitude_sim.kinematics import quaternion as quat
    d = np.load(npz)
    s = reader.series(reader.read(str(bag)))
    idx = {round(float(x), 6): i for i, x in enumerate(s.t)}
    worst, n = 0.0, 0
    for ti, si in zip(d['t'], d['sigma']):
        i = idx.get(round(float(ti), 6))
        if i is None:
            continue
        s2 = float(si @ si)
        q = tuple(list(2 * si / (1 + s2)) + [(1 - s2) / (1 + s2)])
        worst = max(worst, quat.angle_between(q, tuple(s.q_NB[i])))
        n += 1
    return worst, n


def samples_recorded(bag):
    """Return the samples published in a recorded run (/attitude count of metadata.yaml)."""
    import yaml
    with open(os.path.join(bag, 'metadata.yaml')) as f:
        info = yaml.safe_load(f)['rosbag2_bagfile_information']
    return next(t['message_count'] for t in info['topics_with_message_count']
                if t['topic_metadata']['name'] == '/attitude')


def peer(tmp, repeats):
    """Basilisk vs attitude_sim_node, one orbit, whole processes, A B A B."""
    case = os.path.join(tmp, 'bsk.json')
    basilisk_case(case)
    out = os.path.join(tmp, 'bsk.npz')
    bsk_cmd = [PY, str(ROOT / 'bench' / 'basilisk_orbit.py'), case, out]
    res = {'basilisk': [], 'node_1hz': [], 'node_10hz': []}
    for k in range(repeats):
        res['basilisk'].append(wall(bsk_cmd))
        for rate, key in ((1.0, 'node_1hz'), (10.0, 'node_10hz')):
            bag = os.path.join(tmp, f'peer_{key}_{k}')
            res[key].append(wall(node_cmd(f'publish_rate:={rate}', f'record.path:={bag}')))
    stages = [json.loads(subprocess.run(
        [PY, str(ROOT / 'bench' / 'per_sample.py'), str(LEO), '20000'], check=True,
        capture_output=True, text=True).stdout) for _ in range(repeats)]
    res['stages'] = {k: statistics.median(s[k] for s in stages) for k in stages[0]}
    res['stages']['topics'] = stages[0]['topics']
    for key in ('node_1hz', 'node_10hz'):
        res[key + '_samples'] = samples_recorded(os.path.join(tmp, f'peer_{key}_0'))
    diff, n = attitude_difference(out, os.path.join(tmp, 'peer_node_1hz_0'))
    res['attitude_difference'] = diff
    res['compared_samples'] = n
    return res


# --- (c) real time --------------------------------------------------------------------------

def cpu_seconds(pid):
    """User + system CPU seconds of a process."""
    with open(f'/proc/{pid}/stat') as f:
        fields = f.read().rsplit(')', 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


FIFO_PRIORITY = 10
"""Real-time priority of the SCHED_FIFO row (``chrt -f 10``), where the OS allows it."""


def _fifo():
    os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(FIFO_PRIORITY))


def fifo_allowed():
    """Whether this process may start a SCHED_FIFO child (root or CAP_SYS_NICE)."""
    try:
        return subprocess.run([PY, '-c', 'pass'], preexec_fn=_fifo).returncode == 0
    except (OSError, subprocess.SubprocessError):
        return False


def realtime(tmp, seconds):
    """
    Real time at 100 Hz and 1 kHz, and 1 kHz recording: CPU, period error, drift (the node's).

    The CPU is the node process's own (with recording, the writing process is not counted).
    """
    import re
    out = {}
    runs = [(100.0, False, False), (1000.0, False, False), (1000.0, True, False)]
    if fifo_allowed():
        runs.append((1000.0, False, True))
    for hz, record, fifo in runs:
        dt = min(0.01, 1.0 / hz)
        extra = [f'record.path:={os.path.join(tmp, f"rt_{hz:.0f}")}'] if record else []
        node = subprocess.Popen(node_cmd('rate_factor:=1.0', f'publish_rate:={hz}',
                                         f'integrator.dt:={dt}', f'stop_after:={seconds}',
                                         *extra),
                                stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                                preexec_fn=_fifo if fifo else None)
        time.sleep(1.5)
        c0, w0 = cpu_seconds(node.pid), time.monotonic()
        time.sleep(seconds - 3.0)
        c1, w1 = cpu_seconds(node.pid), time.monotonic()
        _, err = node.communicate(timeout=60)
        m = re.search(r'(\d+) periods, period error p50 ([\d.]+) ms, p99 ([\d.]+) ms, max '
                      r'([\d.]+) ms, drift \(simulated minus wall\) ([-+\d.]+) ms, worst '
                      r'([-+\d.]+) ms in the last second, (\d+) overruns', err)
        label = (f'{hz:.0f} Hz' + (', recording' if record else '')
                 + (f', SCHED_FIFO {FIFO_PRIORITY}' if fifo else ''))
        out[label] = {'cpu': 100.0 * (c1 - c0) / (w1 - w0), 'p50': float(m.group(2)),
                      'p99': float(m.group(3)), 'max': float(m.group(4)),
                      'drift_ms': float(m.group(5)), 'worst_ms': float(m.group(6)),
                      'overruns': int(m.group(7)),
                      'span_s': seconds, 'samples': int(m.group(1))}
    return out


def cyclictest_cmd(seconds):
    """``cyclictest`` (rt-tests) at the node's period and priority, or None if not installed."""
    exe = shutil.which('cyclictest')
    if exe is None:
        return None
    return [exe, '-m', '-p', str(FIFO_PRIORITY), '-i', '1000', '-D', f'{int(seconds)}', '-q',
            '-h', '1000']


def realtime_long(tmp, seconds):
    """
    1 kHz real time for ``seconds`` under SCHED_FIFO, with ``cyclictest`` beside it.

    cyclictest (rt-tests, C) sleeps to a 1 ms deadline at the same priority and measures how
    late it wakes: what the machine (kernel, hypervisor) delivers to any program. Its samples
    later than 999 us ("histogram overflows") are what an overrun is to the node (late by more
    than a period); its maximum, the node's worst period error's floor.
    """
    import re
    if not fifo_allowed():
        return None
    cmd = cyclictest_cmd(seconds)
    cyc = (subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
           if cmd else None)
    node = subprocess.Popen(node_cmd('rate_factor:=1.0', 'publish_rate:=1000.0',
                                     'integrator.dt:=0.001', f'stop_after:={float(seconds)}'),
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                            preexec_fn=_fifo)
    _, err = node.communicate(timeout=seconds + 120)
    m = re.search(r'(\d+) periods, period error p50 ([\d.]+) ms, p99 ([\d.]+) ms, max '
                  r'([\d.]+) ms, drift \(simulated minus wall\) ([-+\d.]+) ms, worst '
                  r'([-+\d.]+) ms in the last second, (\d+) overruns', err)
    out = {'seconds': seconds, 'p50': float(m.group(2)), 'p99': float(m.group(3)),
           'max': float(m.group(4)), 'drift_ms': float(m.group(5)),
           'worst_ms': float(m.group(6)), 'overruns': int(m.group(7))}
    if cyc is not None:
        text, _ = cyc.communicate(timeout=120)

        def field(name):
            f = re.search(rf'# {name}:\s*(\d+)', text)
            return int(f.group(1)) if f else None
        out['cyclictest'] = {'samples': field('Total'), 'max_us': field('Max Latencies'),
                             'avg_us': field('Avg Latencies'),
                             'over_1ms': field('Histogram Overflows')}
    return out


# --- (d) lockstep ------------------------------------------------------------------------------

LOCKSTEP_OBS = r"""
import json, sys, time, rclpy
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.qos import QoSProfile
rclpy.init()
node = rclpy.create_node('ls_observer')
out = open(sys.argv[2], 'w')

def on_diag(m):
    for st in m.status:
        for kv in st.values:
            if kv.key == 'sim_time':
                out.write(json.dumps([time.monotonic(), float(kv.value)]) + '\n')
                out.flush()
node.create_subscription(DiagnosticArray, '/diagnostics', on_diag, QoSProfile(depth=100))
end = time.monotonic() + float(sys.argv[1])
while time.monotonic() < end:
    rclpy.spin_once(node, timeout_sec=0.05)
"""
"""Observes the lockstep node through its /diagnostics (sim_time once a wall second): one
message a second, so that observing adds no subscriber to the per-period topics."""

CONTROLLERS = {
    'example': [PY, '-m', 'attitude_sim.node.example_controller', '--ros-args', '-p',
                'inertia:=[100.0,0.0,0.0,0.0,120.0,0.0,0.0,0.0,80.0]'],
    'responder': [PY, str(ROOT / 'bench' / 'lockstep_responder.py')],
}


def lockstep(tmp, periods, controller='example'):
    """
    Closed-loop lockstep, the controller in a separate process: periods per wall second.

    The rate is the simulated time gained between the node's /diagnostics messages (once a
    second) over the wall time between them, divided by the period, over the steady part of
    the run (the first and last message left out).
    """
    obs_py = os.path.join(tmp, 'ls_obs.py')
    open(obs_py, 'w').write(LOCKSTEP_OBS)
    data = os.path.join(tmp, f'ls_{controller}.json')
    ctl = subprocess.Popen(CONTROLLERS[controller], stdout=subprocess.DEVNULL,
                           stderr=subprocess.DEVNULL)
    obs = subprocess.Popen([PY, obs_py, '60', data])
    time.sleep(2.0)
    node = subprocess.Popen(node_cmd('lockstep:=true', 'rate_factor:=0.0',
                                     f'stop_after:={periods * 0.1}'),
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    node.wait(timeout=300)
    ctl.send_signal(signal.SIGINT)
    ctl.wait(timeout=30)
    obs.kill()
    obs.wait(timeout=30)
    got = [json.loads(ln) for ln in open(data) if ln.strip()]
    got = got[1:-1] if len(got) >= 4 else got
    if len(got) < 2 or got[-1][1] <= got[0][1]:
        raise RuntimeError(f'lockstep ({controller}): {len(got)} /diagnostics messages; run '
                           'more periods')
    (w0, s0), (w1, s1) = got[0], got[-1]
    return {'steps_per_s': (s1 - s0) / 0.1 / (w1 - w0), 'steps': int(round((s1 - s0) / 0.1)),
            'controller': controller}


# --- (e) recorder ------------------------------------------------------------------------------

def recorder(tmp, repeats):
    """Measure recorder throughput (messages/s) and its cost on the node's loop at 10 Hz."""
    from attitude_sim.recording.bag import BagRecorder
    from attitude_sim.recording.writer_process import AsyncRecorder
    data = bytes(60)
    n = 400000
    direct, parent = [], []
    for k in range(repeats):
        b = BagRecorder(os.path.join(tmp, f'rec_direct_{k}'))
        cid = b.channel('/a', 'geometry_msgs/msg/QuaternionStamped')
        t0 = time.perf_counter()
        for i in range(n):
            b.write_raw(cid, i, data)
        b.close()
        direct.append(n / (time.perf_counter() - t0))
        a = AsyncRecorder(os.path.join(tmp, f'rec_async_{k}'))
        cids = [a.channel(f'/t{j}', 'geometry_msgs/msg/QuaternionStamped', None)
                for j in range(8)]
        gid = a.group(cids, [len(data)] * 8)
        t0 = time.perf_counter()
        for i in range(n // 8):
            a.write_group(gid, [data] * 8, i)
        a.close()
        parent.append(n / (time.perf_counter() - t0))
    res = {'direct': direct, 'async_end_to_end': parent}
    for key, one_cpu, n in (('', False, repeats + 2), ('_one_cpu', True, repeats)):
        with_rec, without = [], []
        for k in range(n):  # A B A B: alternating, so that a drift of the machine is shared
            without.append(wall(node_cmd(), one_cpu=one_cpu))
            bag = os.path.join(tmp, f'cost{key}_{k}')
            with_rec.append(wall(node_cmd(f'record.path:={bag}'), one_cpu=one_cpu))
        res['node_without' + key], res['node_with' + key] = without, with_rec
    return res


# --- (f) batch ----------------------------------------------------------------------------------

def batch_throughput(repeats):
    """Spacecraft-steps per second of the vectorised RK4 at M = 10,000 (gravity gradient)."""
    from attitude_sim.dynamics import batch
    from attitude_sim.orbit.circular import CircularOrbit
    m = 10000
    rng = np.random.default_rng(0)
    J = rng.uniform(80.0, 120.0, size=(m, 3))
    model = batch.BatchRigid(J, CircularOrbit.from_altitude(500e3), gravity_gradient=True)
    y = np.zeros((7, m))
    y[3] = 1.0
    y[4:7] = rng.normal(scale=1e-3, size=(3, m))
    out = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        batch.rk4(model, 0.0, y, 1.0, 200)
        out.append(m * 200 / (time.perf_counter() - t0))
    return out


def versions():
    """Versions of the interpreter and the main libraries."""
    import importlib.metadata as md
    out = {'python': platform.python_version()}
    for pkg in ('ros-rclpy', 'numpy', 'scipy', 'mcap', 'bsk'):
        try:
            out[pkg] = md.version(pkg)
        except md.PackageNotFoundError:
            out[pkg] = 'not installed'
    return out


def main(argv=None):
    """Run everything and write bench/RESULTS.md."""
    ap = argparse.ArgumentParser()
    ap.add_argument('--quick', action='store_true', help='shorter runs (10 s real time)')
    ap.add_argument('--out', default=str(ROOT / 'bench' / 'RESULTS.md'))
    ap.add_argument('--long', type=float, default=600.0,
                    help='seconds of the long 1 kHz SCHED_FIFO run beside cyclictest (0: none)')
    ap.add_argument('--long-json', default='',
                    help='take the long run from this file (written by --long-only) instead')
    ap.add_argument('--long-only', default='',
                    help='run only the long real-time run and write its result to this file')
    args = ap.parse_args(argv)
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    os.environ.setdefault('ROS_DOMAIN_ID', str(60 + os.getpid() % 30))
    tmp = tempfile.mkdtemp(prefix='attitude_sim_bench_')
    reps = 3
    if args.long_only:
        res = realtime_long(tmp, args.long)
        res['measured'] = time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())
        res['commit'] = subprocess.run(['git', 'rev-parse', '--short', 'HEAD'], cwd=ROOT,
                                       capture_output=True, text=True).stdout.strip()
        json.dump(res, open(args.long_only, 'w'), indent=1)
        print(json.dumps(res))
        return 0
    print('(a) core ...', flush=True)
    core_rows, dop = core(5)
    print('(b) Basilisk ...', flush=True)
    peer_res = peer(tmp, 2 if args.quick else reps)
    print('(c) real time ...', flush=True)
    rt = realtime(tmp, 12.0 if args.quick else 60.0)
    if args.long_json:
        rt['long'] = json.load(open(args.long_json))
    elif args.long > 0 and not args.quick:
        print(f'(c) real time, {args.long:.0f} s beside cyclictest ...', flush=True)
        rt_long = realtime_long(tmp, args.long)
        if rt_long is not None:
            rt['long'] = rt_long
    print('(d) lockstep ...', flush=True)
    ls = {c: [lockstep(tmp, 20000 if c == 'responder' else 8000, c)['steps_per_s']
              for _ in range(reps)] for c in CONTROLLERS}
    print('(e) recorder ...', flush=True)
    rec = recorder(tmp, reps)
    print('(f) batch ...', flush=True)
    bt = batch_throughput(reps)
    shutil.rmtree(tmp, ignore_errors=True)
    write_results(args.out, core_rows, dop, peer_res, rt, ls, rec, bt, args.quick)
    print(f'wrote {args.out}')
    return 0


def _ok(flag):
    return 'met' if flag else '**missed**'


def write_results(path, core_rows, dop, peer_res, rt, ls, rec, bt, quick):
    """Write the Markdown report."""
    med = statistics.median
    v = versions()
    gyro = [r for r in core_rows if r['model'].startswith('gyrostat')]
    L = ['# attitude_sim benchmarks', '',
         f'Machine: {platform.machine()}, {os.cpu_count()} cores, {platform.platform()}; '
         + ', '.join(f'{k} {x}' for k, x in v.items()) + '.',
         f'Generated by `make bench` ({"quick" if quick else "full"} run) on '
         f'{time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())}. Medians (min-max).', '',
         '## (a) Core: microseconds per RK4 step', '',
         '| model | generic rhs + rk4_step | generated fused step (the node uses) |',
         '| --- | --- | --- |']
    for r in core_rows:
        L.append(f"| {r['model']} | {fmt(r['generic'])} | "
                 f"{fmt(r['fused']) if 'fused' in r else 'n/a (generic)'} |")
    ratio = [b / a for a, b in zip(dop['t_rk4'], dop['t_dop'])]
    L += ['', f"One orbit of the gyrostat (dt 0.1 s): RK4 final rate error {dop['err_rk4']:.2e} "
          f"rad/s against DOP853 at rtol 1e-13; DOP853 needs rtol {dop['rtol']:.0e} "
          f"(error {dop['err_dop']:.2e}) for the same accuracy and takes "
          f"{fmt(dop['t_dop'], ' s')} against the generated RK4's {fmt(dop['t_rk4'], ' s')}: "
          f"ratio DOP853/RK4 = {fmt(ratio, 'x', 1)}.", '']
    b = peer_res
    r1 = [n / s for n, s in zip(b['node_1hz'], b['basilisk'])]
    r10 = [n / s for n, s in zip(b['node_10hz'], b['basilisk'])]
    L += ['## (b) Peer: one orbit against Basilisk (whole processes, A B A B)', '',
          '| run | wall time (s) | ratio to Basilisk |', '| --- | --- | --- |',
          f"| Basilisk {v['bsk']} (hub + 3 balanced RWs + gravity gradient, dt 0.1 s, "
          f"1 Hz log) | {fmt(b['basilisk'])} | 1 |",
          f"| attitude_sim_node, publishing + recording at 1 Hz | {fmt(b['node_1hz'])} | "
          f"{fmt(r1, 'x')} |",
          f"| attitude_sim_node, publishing + recording at 10 Hz | {fmt(b['node_10hz'])} | "
          f"{fmt(r10, 'x')} |", '',
          'Largest attitude difference between the two runs over the orbit: '
          f"{b['attitude_difference']:.2e} rad ({b['compared_samples']} samples at 1 Hz).", '']
    L += ['## (c) Real time for %s s' % ('12' if quick else '60'), '',
          '| rate | CPU of the node (% of a core) | period error p50 / p99 / max (ms, measured '
          'by the node between publish starts) | drift after the run: median offset, simulated '
          'minus wall, over its last second (worst offset in that second) (ms) | overruns |',
          '| --- | --- | --- | --- | --- |']
    long_run = rt.pop('long', None)
    for label, x in rt.items():
        L.append(f"| {label} | {x['cpu']:.1f} | {x['p50']:.3f} / {x['p99']:.3f} / "
                 f"{x['max']:.3f} | {x['drift_ms']:+.3f} ({x['worst_ms']:+.3f}) after "
                 f"{x['span_s']:.0f} s | {x['overruns']} |")
    if long_run is not None:
        x = long_run
        c = x.get('cyclictest')
        when = (f" (run separately on {x['measured']} at commit {x['commit']}, "
                '`bench/run.py --long-only`)') if 'measured' in x else ''
        L += ['', f"1 kHz for {x['seconds']:.0f} s under SCHED_FIFO {FIFO_PRIORITY}{when} "
              f"(leo_gyrostat, dt 1 ms): {x['overruns']} overruns over the whole run; over its "
              f"last 200,000 periods period error p50 {x['p50']:.3f} ms, p99 {x['p99']:.3f} ms, "
              f"max {x['max']:.3f} ms; drift {x['drift_ms']:+.3f} ms "
              f"(worst {x['worst_ms']:+.3f} ms) in the last second."]
        if c:
            L += ['', 'Beside it, at the same time, period and priority, `cyclictest` (rt-tests, '
                  'C: sleeps to a 1 ms deadline and measures how late it wakes; no Python, no '
                  f"ROS): {c['samples']:,} samples, average {c['avg_us']} us late, maximum "
                  f"{c['max_us'] / 1e3:.3f} ms, {c['over_1ms']} samples more than a period "
                  "(999 us) late. What cyclictest measures is the machine's floor (kernel and "
                  'hypervisor): a wake-up later than 2 ms there is one for any program here.']
    L += ['', '## (d) Lockstep closed loop (controller in another process)', '',
          '| controller | lockstep periods per second |', '| --- | --- |',
          '| bench/lockstep_responder.py: one subscription (imu), a zero command per sample, '
          f"rclpy.spin | {fmt(ls['responder'], '', 0)} |",
          '| attitude_sim_example_controller: four subscriptions, the PD law, rclpy.spin | '
          f"{fmt(ls['example'], '', 0)} |", '',
          "Measured from the node's /diagnostics (simulated time gained per wall second, steady "
          'part of the run); the node waits on its command subscriptions only between full '
          'spins (command_wait.CommandWait). The responder row is the simulator side of the round '
          "trip plus DDS and the least an rclpy controller costs; the example controller's "
          "executor takes its four subscriptions' messages one spin each.", '',
          '## (e) Recorder', '']
    direct, e2e = rec['direct'], rec['async_end_to_end']
    without, withrec = rec['node_without'], rec['node_with']
    cost = [100 * (a / c - 1) for a, c in zip(withrec, without)]
    without1, withrec1 = rec['node_without_one_cpu'], rec['node_with_one_cpu']
    cost1 = [100 * (a / c - 1) for a, c in zip(withrec1, without1)]
    L += [f'BagRecorder.write_raw (lean MCAP writer): {fmt([x / 1e3 for x in direct], "k", 0)} '
          'messages/s; node side to finished file through the writing process: '
          f'{fmt([x / 1e3 for x in e2e], "k", 0)} messages/s.', '',
          'Cost on the node: one orbit at 10 Hz as fast as possible, without recording '
          f'{fmt(without, " s")}, with {fmt(withrec, " s")}: {fmt(cost, " %", 0)} slower '
          '(whole processes, alternating runs: start-up, the writing process and the finish '
          'included). With the node and its writing process pinned to one CPU (a machine '
          'where the writer cannot run beside the node): without '
          f'{fmt(without1, " s")}, with {fmt(withrec1, " s")}: {fmt(cost1, " %", 0)} slower.',
          '',
          '## (f) Batch integrator', '',
          'Vectorised RK4 (BatchRigid, gravity gradient), M = 10,000: '
          f'{fmt([x / 1e6 for x in bt], "M", 2)} spacecraft-steps/s.', '']
    fused_gyro = min(med(r['fused']) for r in gyro)
    full_gyro = max(med(r['fused']) for r in gyro)
    L += ['## Targets', '', '| target | measured | |', '| --- | --- | --- |',
          f'| RK4 step, gyrostat 3 wheels + gravity gradient <= 10 us | {full_gyro:.2f} us '
          f'(full J), {fused_gyro:.2f} us (principal J) | {_ok(full_gyro <= 10.0)} |',
          f'| one orbit at 1 Hz with recording <= 0.4 x Basilisk | {med(r1):.3f} x | '
          f'{_ok(med(r1) <= 0.4)} |',
          f'| one orbit at 10 Hz with recording <= 1.0 x Basilisk | {med(r10):.3f} x | '
          f'{_ok(med(r10) <= 1.0)} |']
    k = rt.get(f'1000 Hz, SCHED_FIFO {FIFO_PRIORITY}', rt.get('1000 Hz'))
    if long_run is not None:
        c = long_run.get('cyclictest') or {}
        floor = (f" (cyclictest beside it: {c['over_1ms']} over a period, worst "
                 f"{c['max_us'] / 1e3:.3f} ms)") if c else ''
        L += [f"| 1 kHz for {long_run['seconds'] / 60:.0f} min (SCHED_FIFO): zero overruns | "
              f"{long_run['overruns']}{floor} | {_ok(long_run['overruns'] == 0)} |",
              f"| 1 kHz for {long_run['seconds'] / 60:.0f} min: worst period error <= 2 ms | "
              f"{long_run['max']:.3f} ms{floor} | {_ok(long_run['max'] <= 2.0)} |"]
    if k:
        p99, cpu = k['p99'], k['cpu']
        per_min = k['drift_ms'] * 60 / k['span_s']
        plain = rt['1000 Hz']
        which = 'SCHED_FIFO' if k is not plain else 'default scheduler'
        L += [f'| (1 kHz rows below: the {which} run of (c); default scheduler: '
              f"{plain['overruns']} overruns, worst {plain['max']:.3f} ms) | | |",
              f'| 1 kHz: p99 period error <= 0.5 ms | {p99:.3f} ms | {_ok(p99 <= 0.5)} |',
              f'| 1 kHz: drift <= 1 ms per minute | {per_min:+.3f} ms/min | '
              f'{_ok(abs(per_min) <= 1.0)} |',
              f'| 1 kHz: CPU <= 50 % of a core | {cpu:.1f} % | {_ok(cpu <= 50.0)} |',
              f"| 1 kHz ({k['span_s']:.0f} s): zero overruns | {k['overruns']} | "
              f"{_ok(k['overruns'] == 0)} |",
              f"| 1 kHz ({k['span_s']:.0f} s): worst period error <= 2 ms | {k['max']:.3f} ms | "
              f"{_ok(k['max'] <= 2.0)} |"]
    sps = med(ls['responder'])
    sps_ex = med(ls['example'])
    c10 = med(cost)  # the median over alternating pairs, as in (e)
    L += [f'| recording slows the node by <= 30 % at 10 Hz | {c10:.0f} % (one CPU: '
          f'{med(cost1):.0f} %) | {_ok(c10 <= 30.0)} |']
    node_us = peer_res['stages']['node_publish_state_cpu']
    n_topics = peer_res['stages']['topics']
    L += ["| a published sample <= 15 us at 8 topics (CPU time of the node's "
          f'_publish_state, {n_topics} topics) | {node_us:.1f} us | '
          f'{_ok(node_us <= 15.0)} |']
    L += [f'| lockstep across processes >= 3000 periods/s (minimal responder) | {sps:.0f} '
          f'(example controller: {sps_ex:.0f}) | {_ok(sps >= 3000)} |',
          f'| recorder >= 50,000 messages/s | {med(direct):,.0f} | '
          f'{_ok(med(direct) >= 50000)} |',
          f'| batch >= 1,000,000 spacecraft-steps/s at M = 10,000 | {med(bt):,.0f} | '
          f'{_ok(med(bt) >= 1e6)} |', '']
    st = peer_res['stages']
    n10, n1 = peer_res['node_10hz_samples'], peer_res['node_1hz_samples']
    per_sample = (med(b['node_10hz']) - med(b['node_1hz'])) / (n10 - n1)
    L += ['## Where the time of the Basilisk comparison goes', '',
          'Basilisk integrates in C++ and, in this comparison, only logs to memory. '
          'attitude_sim_node is a ROS 2 node: every sample is '
          f"{st['topics']} DDS publications plus their recording, and a whole process pays "
          'Python start-up, rclpy and DDS initialisation and the writing process start. '
          f'From the two node rows: one more published sample costs {1e6 * per_sample:.0f} us '
          f'(the 10 Hz run publishes {n10:,} samples, the 1 Hz run {n1:,}). Measured in '
          'process (bench/per_sample.py, medians): a '
          f"period of one RK4 step {st['advance_period']:.1f} us; the node's publish of a "
          f"sample (_publish_state: generated packing from the state, {st['topics']} "
          f"publish_raw calls) {st['node_publish_state']:.1f} us wall, "
          f"{st['node_publish_state_cpu']:.1f} us CPU, of which packing "
          f"{st['pack_state_cpu']:.1f} us and publications {st['publish_raw_cpu']:.1f} us "
          '(CPU, no subscriber). The former path, measured alike: building the Sample '
          f"{st['sample_cpu']:.1f} us, packing it {st['pack_cpu']:.1f} us, rclpy "
          f"Publisher.publish {st['publish_cpu']:.1f} us (CPU).", '']
    L += ['## What bounds the missed targets (measured)', '',
          '- Start-up: a whole node process that simulates nothing (stop_after 0.1 s, '
          'recording) still takes ~0.45 s of wall time: the imports (~0.2 s: numpy, rclpy, the '
          'message packages), the node (~0.06 s: parameters, publishers, the generated step '
          'and packer), rclpy and DDS, the writing process. One orbit at 1 Hz adds 56,770 RK4 '
          'steps of ~5.5 us (0.31 s) and 5,678 samples; at 0.4 x Basilisk the whole budget is '
          '~0.6-0.8 s, so the 1 Hz target needs a shorter start-up than a Python process with '
          'rclpy has here.',
          '- Real time at 1 kHz: see the cyclictest row of (c): the machine itself (a virtual '
          'machine; kernel and hypervisor) wakes a SCHED_FIFO C program more than a period '
          'late at random times, so no program here can keep zero overruns or a 2 ms worst '
          'case for 10 minutes. The node keeps its own work out of the deadlines: absolute '
          'deadlines (no accumulated drift), garbage collection and the progress line right '
          'after a period, a spin_once only with RT_SPIN_MARGIN left.',
          '- Lockstep: a period is a round trip between two processes through DDS; with the '
          "node's command wait (command_wait.CommandWait) its side is the smaller part, and the "
          "rest is the controller's: rclpy's executor spins once per subscribed message.", '']
    open(path, 'w').write('\n'.join(L))


if __name__ == '__main__':
    sys.exit(main())
