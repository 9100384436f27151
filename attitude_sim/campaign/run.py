# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
``attitude_sim_campaign CAMPAIGN.yaml --out DIR``: a Monte Carlo campaign of closed-loop cases.

Engine: Dask distributed. By default a ``LocalCluster`` on this machine (worker processes,
one thread each, ``--workers N``, default: the number of CPUs); ``--scheduler ADDRESS``
submits to an existing cluster whose workers have this package installed. Each case is one
task (:func:`attitude_sim.campaign.case.run_case`). Output in DIR:

- ``campaign.json``: the resolved campaign and its fingerprint (a re-run must match it);
- ``cases/<i>/``: params files, logs, the recording ``bag/``, the checker's ``check.txt`` and
  ``result.json`` (the case's row; a case with one is finished and skipped on a re-run);
- ``results.parquet``, ``results.csv``: one row per case; ``report.md`` + ``report/*.png``.

Exit 0 if every case ran and passed (checker and metric criteria), 1 if some did not, 2 for an
invalid campaign or command line.
"""

from __future__ import annotations

import argparse
from collections.abc import Iterable, Sequence
import json
import logging
import os
import pathlib
import secrets
import sys
import time
from typing import TextIO, TYPE_CHECKING

from attitude_sim.campaign import case as case_mod
from attitude_sim.campaign import draws
from attitude_sim.campaign import results
from attitude_sim.campaign import spec as spec_mod

if TYPE_CHECKING:
    from distributed import Client, LocalCluster


class Progress:
    """A one-line text progress bar (rewritten in place on a terminal, a line per case else)."""

    def __init__(self, total: int, done: int, stream: TextIO | None = None) -> None:
        self.total, self.done = total, done
        self.stream = stream or sys.stdout
        self.tty = hasattr(self.stream, 'isatty') and self.stream.isatty()
        self.t0 = time.monotonic()
        self.new = 0
        self.counts = {'ok': 0, 'failed': 0}

    def update(self, row: results.Row) -> None:
        """Account one finished case and redraw."""
        self.done += 1
        self.new += 1
        self.counts[row['status']] = self.counts.get(row['status'], 0) + 1
        el = time.monotonic() - self.t0
        rate = self.new / el * 60.0 if el > 0 else float('nan')
        left = self.total - self.done
        eta = f'{left / rate:.1f} min' if rate > 0 and left else '-'
        width = 30
        fill = int(width * self.done / self.total) if self.total else width
        line = (f'[{"#" * fill}{"." * (width - fill)}] {self.done}/{self.total} cases | '
                f'ok {self.counts["ok"]} failed {self.counts["failed"]} | '
                f'{rate:.1f} cases/min | eta {eta} | last: case {row["case"]} {row["status"]}')
        if self.tty:
            self.stream.write('\r' + line[:200].ljust(200))
        else:
            self.stream.write(line + '\n')
        self.stream.flush()

    def close(self) -> None:
        """End the line."""
        if self.tty:
            self.stream.write('\n')
            self.stream.flush()


def _case_dir(out: str | os.PathLike[str], i: int) -> pathlib.Path:
    return pathlib.Path(out) / 'cases' / str(i)


def finished_rows(out: str | os.PathLike[str], n: int,
                  retry_failed: bool = False) -> dict[int, results.Row]:
    """Rows of the cases 0..n-1 that have a ``result.json`` (failed ones dropped if retried)."""
    rows: dict[int, results.Row] = {}
    for i in range(n):
        p = _case_dir(out, i) / 'result.json'
        if p.exists():
            try:
                row = json.loads(p.read_text())
            except ValueError:
                continue  # cut short while written: run it again
            if retry_failed and row.get('status') != 'ok':
                continue
            rows[i] = row
    return rows


def _prepare(spec: spec_mod.CampaignSpec, out: pathlib.Path) -> str:
    """Create DIR, refuse a different campaign in it, write campaign.json and the token."""
    out.mkdir(parents=True, exist_ok=True)
    fp = spec_mod.fingerprint(spec)
    meta = out / 'campaign.json'
    if meta.exists():
        old = json.loads(meta.read_text()).get('fingerprint')
        if old != fp:
            raise spec_mod.CampaignError(
                '--out', f'{out} holds the results of a different campaign (fingerprint {old}, '
                         f'this one {fp}): use another --out, or remove it')
    meta.write_text(json.dumps({'fingerprint': fp, 'spec': spec}, indent=1))
    token = secrets.token_hex(16)
    (out / case_mod.TOKEN_FILE).write_text(token)
    return token


def _write_row(out: pathlib.Path, row: results.Row) -> None:
    d = _case_dir(out, row['case'])
    if row.pop('_duplicate', False):
        return
    files = row.pop('_files', None)
    if files is not None:  # a worker without our disk: its files came with the row
        import shutil
        if d.exists():
            shutil.rmtree(d)
        for rel, data in files.items():
            p = d / rel
            p.parent.mkdir(parents=True, exist_ok=True)
            p.write_bytes(data)
    d.mkdir(parents=True, exist_ok=True)
    tmp = d / 'result.json.tmp'
    tmp.write_text(json.dumps(row, indent=1, default=str))
    os.replace(tmp, d / 'result.json')


def _client(scheduler: str | None, workers: int | None
            ) -> tuple[Client, LocalCluster | None]:
    from distributed import Client, LocalCluster
    if scheduler:
        return Client(scheduler, timeout='30s'), None
    n = workers or os.cpu_count() or 1
    cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                           dashboard_address=None, silence_logs=logging.WARNING)
    return Client(cluster), cluster


def run_cases(spec: spec_mod.CampaignSpec, out: str | os.PathLike[str], todo: Iterable[int],
              scheduler: str | None = None, workers: int | None = None,
              progress: Progress | None = None) -> None:
    """Run the cases ``todo`` on Dask; write each ``result.json`` as it arrives."""
    from distributed import as_completed
    out = pathlib.Path(out).resolve()
    token = (out / case_mod.TOKEN_FILE).read_text()
    for i in todo:  # a case run again (--retry-failed) is unfinished until it reports
        (_case_dir(out, i) / 'result.json').unlink(missing_ok=True)
    client, cluster = _client(scheduler, workers)
    try:
        futures = {client.submit(case_mod.run_case, spec, i, str(out), token, pure=False,
                                 key=f'attitude_sim-case-{i}-{secrets.token_hex(4)}'): i
                   for i in todo}
        for fut in as_completed(futures):
            i = futures.pop(fut)
            try:
                row = fut.result()
            except Exception as e:  # noqa: B902 (a lost worker: that case failed, go on)
                row = {'case': i, 'status': 'failed', 'error': f'task failed: '
                       f'{type(e).__name__}: {e}', 'wall_time': float('nan'),
                       'domain_id': -1, 'worker': ''}
                row.update(draws.draw_case(spec, i)[2])
            # forget the result on the cluster at once: a worker lost later must not make the
            # scheduler run a finished case again (it would rewrite the case's directory)
            fut.release()
            _write_row(out, row)
            if progress is not None:
                progress.update(row)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def run(spec: spec_mod.CampaignSpec, out: str | os.PathLike[str], scheduler: str | None = None,
        workers: int | None = None, retry_failed: bool = False, stream: TextIO | None = None,
        report: bool = True) -> results.Table:
    """Run (or resume) a campaign into ``out``; return the results as {column: list}."""
    out = pathlib.Path(out).resolve()
    _prepare(spec, out)
    n = spec['cases']
    done = finished_rows(out, n, retry_failed)
    todo = [i for i in range(n) if i not in done]
    stream = stream or sys.stdout
    stream.write(f'campaign {spec["name"]}: {n} cases, {len(done)} finished before, '
                 f'{len(todo)} to run on '
                 f'{scheduler or f"a LocalCluster of {workers or os.cpu_count()} workers"}\n')
    stream.flush()
    if todo:
        progress = Progress(n, len(done), stream)
        try:
            run_cases(spec, out, todo, scheduler, workers, progress)
        finally:
            progress.close()
    rows = finished_rows(out, n)
    cols = results.build_table(spec, rows)
    results.write_table(cols, out)
    if report:
        from attitude_sim.campaign import report as report_mod
        report_mod.write(spec, cols, out)
    return cols


def _domains(text: str) -> list[int]:
    try:
        a, b = (int(x) for x in text.split('-'))
    except ValueError:
        raise argparse.ArgumentTypeError(f'expected FIRST-LAST, e.g. 61-89, got {text!r}')
    if not 0 <= a <= b <= 232:
        raise argparse.ArgumentTypeError('domain ids must satisfy 0 <= FIRST <= LAST <= 232')
    return [a, b]


def main(argv: Sequence[str] | None = None) -> int:
    """Console script ``attitude_sim_campaign``."""
    ap = argparse.ArgumentParser(prog='attitude_sim_campaign',
                                 description='Monte Carlo campaign of closed-loop cases on Dask '
                                             '(see docs/campaigns.md#campaigns).')
    ap.add_argument('campaign', help='campaign file (YAML), e.g. '
                                     'config/campaigns/slew_dispersions.yaml')
    ap.add_argument('--out', required=True, metavar='DIR',
                    help='output directory; a re-run with the same DIR skips finished cases')
    ap.add_argument('--scheduler', metavar='ADDRESS',
                    help='submit to an existing Dask scheduler (tcp://host:8786) instead of a '
                         'LocalCluster')
    ap.add_argument('--workers', type=int, metavar='N',
                    help='LocalCluster worker processes (1 thread each); default: CPUs')
    ap.add_argument('--cases', type=int, metavar='N', help="override the file's number of cases")
    ap.add_argument('--domains', type=_domains, metavar='FIRST-LAST',
                    help="ROS domain ids for the cases on each machine (default: the file's "
                         "'domains', else 1-101)")
    ap.add_argument('--retry-failed', action='store_true',
                    help='run again the cases recorded as failed (default: keep them)')
    args = ap.parse_args(argv)
    if args.workers is not None and args.workers < 1:
        ap.error('--workers must be >= 1')
    try:
        spec = spec_mod.load(args.campaign, cases=args.cases)
        if args.domains:
            spec['domains'] = args.domains
        if spec['fsw']['mode'] == 'python' and not spec_mod.python_mode_available():
            raise spec_mod.CampaignError(
                'fsw.python', 'the in-process FSW mode needs attitude_sim.testing (the '
                              'launch-free FSW test API), which this installation does not '
                              'have; use fsw.executable')
        cols = run(spec, args.out, args.scheduler, args.workers, args.retry_failed)
    except spec_mod.CampaignError as e:
        print(f'attitude_sim_campaign: {e}', file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print('attitude_sim_campaign: interrupted; finished cases are kept, re-run with the '
              'same --out to continue', file=sys.stderr)
        return 130
    n = len(cols['case'])
    passed = sum(cols['passed'])
    failed = sum(1 for s in cols['status'] if s != 'ok')
    print(f'{n} cases: {passed} passed, {n - passed - failed} did not meet the criteria, '
          f'{failed} failed to run; results: {pathlib.Path(args.out) / "results.parquet"}, '
          f'report: {pathlib.Path(args.out) / "report.md"}')
    return 0 if passed == n else 1


if __name__ == '__main__':
    sys.exit(main())
