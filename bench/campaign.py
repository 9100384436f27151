# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Benchmark of the Monte Carlo campaigns; writes its own section of bench/RESULTS.md.

- one case alone, the way a user runs it by hand: ``attitude_sim_node`` with the case's params
  file and the example controller as two processes until the node stops, then the checker (a)
  as the ``attitude_sim_check`` process, (b) in process (the tightest baseline: no campaign
  machinery at all, no checker start-up);
- ``attitude_sim_campaign`` on ``config/campaigns/slew_dispersions.yaml`` with 1 and 2
  LocalCluster workers: cases per minute over the whole command (cluster start-up included)
  and between the first and the last finished case (steady state);
- the per-case overhead of the campaign machinery: (campaign wall time per case, 1 worker)
  / (one case alone, (b)) - 1, with and without the cluster start-up;
- ``attitude_sim_sweep gg-stability`` at M = 1e6 spacecraft: one process against ``--dask``
  with 2 workers, results compared for equality.

Only the section "## (g) Monte Carlo campaigns" of RESULTS.md is replaced (or appended).
"""

import argparse
import json
import os
import pathlib
import shutil
import signal
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from attitude_sim.campaign import case as case_mod  # noqa: E402
from attitude_sim.campaign import draws, spec  # noqa: E402
import numpy as np  # noqa: E402

CAMPAIGN = ROOT / 'config' / 'campaigns' / 'slew_dispersions.yaml'
HEADER = '## (g) Monte Carlo campaigns'
PY = sys.executable


def one_case_alone(s, workdir, i, in_process):
    """Wall time (s) of case i run by hand: node + controller processes, then the checker."""
    d = pathlib.Path(workdir) / f'alone{i}_{int(in_process)}'
    d.mkdir(parents=True)
    node_p, fsw_p, _ = draws.draw_case(s, i)
    node_p.update({'lockstep': True, 'stop_after': s['stop_after'],
                   'record.path': str(d / 'bag')})
    (d / 'params.yaml').write_text(spec.params_yaml(node_p))
    (d / 'fsw.yaml').write_text(spec.params_yaml(fsw_p))
    env = dict(os.environ)
    t0 = time.perf_counter()
    node = subprocess.Popen(case_mod.node_command(d / 'params.yaml'), env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    ctl = subprocess.Popen([PY, '-m', 'attitude_sim.node.example_controller', '--ros-args',
                            '--params-file', str(d / 'fsw.yaml')], env=env,
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    rc = node.wait(timeout=600)
    ctl.send_signal(signal.SIGINT)
    ctl.wait(timeout=30)
    if rc != 0:
        raise RuntimeError(f'node exited {rc}')
    if in_process:
        row = case_mod.check_and_measure(s, d / 'bag')
        ok = row['checker_passed']
    else:
        ok = subprocess.call([PY, '-m', 'attitude_sim.check.checker', str(d / 'bag')],
                             stdout=subprocess.DEVNULL, env=env) == 0
    wall = time.perf_counter() - t0
    if not ok:
        raise RuntimeError(f'case {i} alone: the checker failed')
    return wall


def campaign(workdir, name, cases, workers, domains):
    """Run attitude_sim_campaign; return (total wall s, steady-state cases/min, rows)."""
    out = pathlib.Path(workdir) / name
    t0 = time.perf_counter()
    subprocess.run([PY, '-m', 'attitude_sim.campaign.run', str(CAMPAIGN), '--out', str(out),
                    '--cases', str(cases), '--workers', str(workers), '--domains', domains],
                   check=False, stdout=subprocess.DEVNULL)
    total = time.perf_counter() - t0
    rows = [json.loads((out / 'cases' / str(i) / 'result.json').read_text())
            for i in range(cases)]
    ends = sorted(os.path.getmtime(out / 'cases' / str(i) / 'result.json')
                  for i in range(cases))
    steady = (cases - 1) / (ends[-1] - ends[0]) * 60.0 if ends[-1] > ends[0] else float('nan')
    return total, steady, rows


def sweep_million(workdir):
    """gg-stability at M = 1e6 (grid 1000, 1 orbit, dt 60 s): one process against Dask."""
    from attitude_sim import sweep
    k1, k3 = sweep._grid(1000)
    t0 = time.perf_counter()
    one = sweep.gg_chunk(k1, k3, 1.0, 60.0)
    t_one = time.perf_counter() - t0
    t0 = time.perf_counter()
    many = sweep.chunked(sweep.gg_chunk, (k1, k3), 100000, 1.0, 60.0, workers=2)
    t_dask = time.perf_counter() - t0
    equal = all(np.array_equal(a, b) for a, b in zip(one, many))
    return {'m': len(k1), 'one': t_one, 'dask': t_dask, 'equal': equal}


def fmt(values, digits=1):
    """Median (min-max)."""
    return (f'{statistics.median(values):.{digits}f} ({min(values):.{digits}f}-'
            f'{max(values):.{digits}f})')


def write_section(path, lines, header=HEADER):
    """Replace (or append) a benchmark's section of RESULTS.md, leaving the others alone."""
    text = pathlib.Path(path).read_text() if pathlib.Path(path).exists() else ''
    block = '\n'.join(lines).rstrip() + '\n'
    start = text.find(header)
    if start < 0:
        text = text.rstrip() + '\n\n' + block
    else:
        nxt = text.find('\n## ', start + len(header))
        text = text[:start] + block + ('' if nxt < 0 else '\n' + text[nxt + 1:])
    pathlib.Path(path).write_text(text)


def main(argv=None):
    """Run the campaign benchmark and write its section."""
    ap = argparse.ArgumentParser()
    ap.add_argument('--cases', type=int, default=12)
    ap.add_argument('--repeats', type=int, default=2)
    ap.add_argument('--domains', default='61-89')
    ap.add_argument('--no-sweep', action='store_true')
    ap.add_argument('--out', default=str(ROOT / 'bench' / 'RESULTS.md'))
    args = ap.parse_args(argv)
    first = int(args.domains.split('-')[0])
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    os.environ['ROS_DOMAIN_ID'] = str(first)  # the alone runs; the campaigns take first+1..
    camp_domains = f'{first + 1}-{args.domains.split("-")[1]}'
    s = spec.load(CAMPAIGN)
    work = tempfile.mkdtemp(prefix='attitude_sim_bench_campaign_')
    load0 = os.getloadavg()
    alone_cli, alone_in, c1, c2 = [], [], [], []
    try:
        for r in range(args.repeats):
            print(f'repeat {r + 1}: one case alone ...', flush=True)
            for i in range(3):
                alone_in.append(one_case_alone(s, work, 10 * r + i, True))
                alone_cli.append(one_case_alone(s, work, 10 * r + i, False))
            print(f'repeat {r + 1}: campaign, 1 worker ...', flush=True)
            c1.append(campaign(work, f'w1_{r}', args.cases, 1, camp_domains))
            print(f'repeat {r + 1}: campaign, 2 workers ...', flush=True)
            c2.append(campaign(work, f'w2_{r}', args.cases, 2, camp_domains))
        sw = None if args.no_sweep else sweep_million(work)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    load1 = os.getloadavg()
    n = args.cases
    base = statistics.median(alone_in)
    per_case_1 = [t / n for t, _, _ in c1]
    steady_1 = [60.0 / st for _, st, _ in c1]  # s per case between first and last finish
    over_total = [100 * (x / base - 1) for x in per_case_1]
    over_steady = [100 * (x / base - 1) for x in steady_1]
    in_case = [statistics.median([row['wall_time'] for row in rows]) for _, _, rows in c1]
    passed = [sum(1 for row in rows if row['status'] == 'ok' and row.get('checker_passed'))
              for _, _, rows in c1 + c2]
    lines = [
        HEADER, '',
        f'Generated by `bench/campaign.py` (`make bench`) on '
        f'{time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())}: '
        f'`config/campaigns/slew_dispersions.yaml` ({s["stop_after"]:g} s simulated at '
        f'{s["base"]["publish_rate"]:g} Hz lockstep, example controller, recorded and checked), '
        f'{n} cases per campaign, {args.repeats} repeats; medians (min-max). Load average '
        f'{load0[0]:.1f} before, {load1[0]:.1f} after (the machine is shared: {os.cpu_count()} '
        f'cores). Cases that ran and passed the checker: {min(passed)}..{max(passed)} of {n}.'
        + (' Other work kept more than every core busy during the run: the times are upper '
           'bounds, and a second worker (or Dask task) finds no idle core to run on.'
           if max(load0[0], load1[0]) > (os.cpu_count() or 1) else ''),
        '',
        '| run | wall time | cases per minute |', '| --- | --- | --- |',
        f'| one case alone, checker as the `attitude_sim_check` process | '
        f'{fmt(alone_cli, 2)} s | {60 / statistics.median(alone_cli):.1f} |',
        f'| one case alone, checker in process (baseline) | {fmt(alone_in, 2)} s | '
        f'{60 / base:.1f} |',
        f'| campaign, 1 worker, whole command (LocalCluster start included) | '
        f'{fmt([t for t, _, _ in c1])} s | {fmt([60 * n / t for t, _, _ in c1])} |',
        f'| campaign, 1 worker, steady state (first to last finished case) | | '
        f'{fmt([st for _, st, _ in c1])} |',
        f'| campaign, 2 workers, whole command | {fmt([t for t, _, _ in c2])} s | '
        f'{fmt([60 * n / t for t, _, _ in c2])} |',
        f'| campaign, 2 workers, steady state | | {fmt([st for _, st, _ in c2])} |',
        '',
        f'Per-case overhead of the campaign machinery (1 worker) against the baseline: '
        f'{fmt(over_steady)} % in the steady state, {fmt(over_total)} % with the LocalCluster '
        f'start-up spread over {n} cases (target <= 20 %: '
        f'{"met" if statistics.median(over_steady) <= 20 else "**missed**"} in the steady state, '
        f'{"met" if statistics.median(over_total) <= 20 else "**missed**"} with start-up). '
        f'Inside a worker a case takes {fmt(in_case, 2)} s (its own `wall_time`).'
        + (' A negative overhead is within the noise of this shared machine (the worker also '
           "keeps the checker's imports warm from case to case)."
           if statistics.median(over_steady) < 0 else ''),
        '',
    ]
    if sw:
        lines += [f'`attitude_sim_sweep gg-stability` batch with its analysis at M = {sw["m"]:,} '
                  f'spacecraft (1 orbit, dt 60 s): one process {sw["one"]:.1f} s, `--dask` with '
                  f'2 workers (chunks of 100,000) {sw["dask"]:.1f} s; results '
                  f'{"identical" if sw["equal"] else "**different**"}.', '']
    write_section(args.out, lines)
    print('\n'.join(lines))
    return 0


if __name__ == '__main__':
    sys.exit(main())
