# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The speed work's before/after, side by side in one run: ``python bench/before_after.py OLD``.

``OLD`` is a checkout of the commit before the change (``git archive <commit> | tar -x -C
OLD``); its package is run from there (working directory and PYTHONPATH). Alternating A B A B,
every run a whole process: Basilisk's orbit, the node at 1 Hz and at 10 Hz publishing and
recording one orbit (old and new), and the lockstep closed loop (old and new node; the same
example controller). Reports wall time and the CPU time (user + system, the process and its
children: the writing process included) of each, since the machine may be shared: the CPU time
is the figure less sensitive to the load. Prints JSON.
"""

import json
import os
import pathlib
import resource
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / 'bench'))

import run as bench_run  # noqa: E402


def timed(cmd, env=None, cwd=None):
    """Return (wall s, CPU s of the children) of one whole-process run."""
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                   env=env, cwd=cwd)
    wall = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)


def main(old, repeats=3):
    """Measure; return the figures."""
    tmp = tempfile.mkdtemp(prefix='attitude_sim_ba_')
    try:
        import Basilisk  # noqa: F401 - the reference of the ratios, when installed
        case = os.path.join(tmp, 'bsk.json')
        bench_run.basilisk_case(case)
        bsk = [sys.executable, str(ROOT / 'bench' / 'basilisk_orbit.py'), case,
               os.path.join(tmp, 'bsk.npz')]
    except ImportError:   # outside the bench venv: the two trees side by side only
        bsk = None
    envs = {'old': dict(os.environ, PYTHONPATH=str(old)), 'new': dict(os.environ)}
    # ``python -m`` puts the working directory first on sys.path: run each in its own tree
    cwds = {'old': str(old), 'new': str(ROOT)}
    res = {}

    def add(key, value):
        res.setdefault(key, []).append(value)
    for k in range(repeats):
        if bsk:
            add('basilisk', timed(bsk))
        for rate in (1.0, 10.0):
            for which in ('old', 'new'):
                bag = os.path.join(tmp, f'{which}_{rate:g}_{k}')
                add(f'{which}_{rate:g}hz', timed(bench_run.node_cmd(
                    f'publish_rate:={rate}', f'record.path:={bag}'), env=envs[which],
                    cwd=cwds[which]))
    out = {}
    for key, vals in res.items():
        out[key] = {'wall': [w for w, _ in vals], 'cpu': [c for _, c in vals]}
    if bsk:
        b_wall = statistics.median(out['basilisk']['wall'])
        b_cpu = statistics.median(out['basilisk']['cpu'])
        for key in out:
            out[key]['ratio_wall'] = statistics.median(out[key]['wall']) / b_wall
            out[key]['ratio_cpu'] = statistics.median(out[key]['cpu']) / b_cpu
    stages = {}
    for _ in range(repeats):
        for which in ('old', 'new'):
            src = old if which == 'old' else ROOT
            # each tree's own per_sample.py, on its own package
            stages.setdefault(which, []).append(json.loads(subprocess.run(
                [sys.executable, str(src / 'bench' / 'per_sample.py'),
                 str(src / 'config' / 'scenarios' / 'leo_gyrostat.yaml'), '20000'],
                check=True, capture_output=True, text=True, env=envs[which],
                cwd=cwds[which]).stdout))
    out['stages'] = {which: {k: statistics.median(s[k] for s in runs) for k in runs[0]}
                     for which, runs in stages.items()}
    ls = {}
    for which in ('old', 'new', 'old', 'new'):
        os.environ['PYTHONPATH'] = envs[which].get('PYTHONPATH', '')
        os.chdir(cwds[which])
        ls.setdefault(which, []).append(bench_run.lockstep(tmp, 10000)['steps_per_s'])
    os.environ.pop('PYTHONPATH', None)
    os.chdir(ROOT)
    out['lockstep'] = ls
    return out


if __name__ == '__main__':
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    print(json.dumps(main(pathlib.Path(sys.argv[1]).resolve(),
                          int(sys.argv[2]) if len(sys.argv) > 2 else 3), indent=1))
