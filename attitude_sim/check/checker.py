# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
``attitude_sim_check PATH``: hold a recording to the closed forms of Wie Chapter 6.

Universal checks (every recording, :mod:`.universal`): unit quaternions with w >= 0, monotonic
stamps equal to the log times, ``attitude`` consistent with ``attitude_inertial`` and the orbit,
the active model's invariant. The law checks (every session, :mod:`.laws`). Book checks
(:mod:`.book`): selected by the recorded ``scenario`` (:data:`SCENARIOS`). The sensor checks
(:mod:`.sensor_checks`) and, for a commanded session or on request, the DOP853 re-integration
(:mod:`.reference`). Every expected value is computed from the recorded parameters and the
book's closed forms; every measured value from the recorded messages. A check whose
precondition the session does not meet (too short for its statistics, wheels driven where it
needs them idle) is reported as not judged, with the reason. Exit 0 only if no judged check
fails. :mod:`.table` formats the table that :func:`main` prints.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from dataclasses import asdict
import json
import os
import sys

from attitude_sim import config as cfg
from attitude_sim.check import laws, magnetic_checks, reader, sensor_checks, sun_checks
from attitude_sim.check.book import SCENARIOS
from attitude_sim.check.context import Context
from attitude_sim.check.reference import reference_checks
from attitude_sim.check.table import format_table, summary
from attitude_sim.check.universal import count_checks, universal
from attitude_sim.check.verdict import Check, verdict


def run_checks(rec: reader.Recording) -> tuple[Context, list[Check]]:
    """
    All checks for a recording: universal, the laws (every session), the scenario's book checks.

    A scenario without book checks is not a failure: ``ctx.notes`` says so in one line.
    """
    ctx = Context(rec)
    ctx.notes = []
    scenario = rec.scenario
    fn, tol = SCENARIOS.get(scenario, (None, 1e-9))
    ctx.invariant_tol = tol
    out = universal(ctx, tol)
    out.extend(laws.law_checks(ctx))
    if fn is None:
        ctx.notes.append(f'scenario {scenario!r} has no book checks: universal and law checks '
                         'only')
    else:
        out.extend(fn(ctx))
    out.extend(sensor_checks.checks(ctx))
    out.extend(magnetic_checks.magnetometer_checks(ctx))
    out.extend(sun_checks.checks(ctx))
    return ctx, out


def check_recording(path: str | os.PathLike[str], reference: bool | None = None
                    ) -> tuple[Context, list[Check]]:
    """
    Read and check a recording; return ``(ctx, checks)`` (the table ``main`` prints).

    ``reference``: re-integrate with DOP853; None = for every commanded session (the default).
    """
    rec = reader.read(str(path))
    ctx, checks = run_checks(rec)
    checks = count_checks(str(path), rec) + checks
    if reference is None:
        reference = laws.commanded(rec)
    if reference:
        checks += reference_checks(ctx)
    return ctx, checks


def main(argv: Sequence[str] | None = None) -> int:
    """Console script ``attitude_sim_check``."""
    ap = argparse.ArgumentParser(prog='attitude_sim_check', description=__doc__.split('\n')[1])
    ap.add_argument('path', help='bag directory or .mcap file')
    ap.add_argument('--report', metavar='DIR', help='write a Markdown report with PNG plots')
    ap.add_argument('--json', metavar='FILE', help='write the results as JSON')
    ap.add_argument('--reference', action='store_true', default=None,
                    help='re-integrate independently (DOP853) and report the deviation '
                    '(default for commanded sessions)')
    ap.add_argument('--no-reference', dest='reference', action='store_false',
                    help='skip the DOP853 re-integration also for a commanded session')
    args = ap.parse_args(argv)
    try:
        rec = reader.read(args.path)
    except (OSError, FileNotFoundError) as e:
        print(f'attitude_sim_check: {e}', file=sys.stderr)
        return 2
    if not rec.messages or not rec.topic('attitude'):
        print(f'attitude_sim_check: {args.path}: no attitude_sim messages '
              f'({rec.error or "empty"})', file=sys.stderr)
        return 1
    try:
        ctx, checks = run_checks(rec)
    except cfg.ConfigError as e:
        print(f'attitude_sim_check: recorded parameters are invalid: {e}', file=sys.stderr)
        return 1
    checks = count_checks(args.path, rec) + checks
    reference = laws.commanded(rec) if args.reference is None else args.reference
    if reference:
        checks += reference_checks(ctx)
    state = 'complete' if rec.complete else f'unfinished ({rec.error or "no footer"})'
    print(f'{args.path}: scenario {rec.scenario!r}, {rec.count()} messages, '
          f'{ctx.s.t[-1] - ctx.s.t[0]:.1f} s simulated, file {state}')
    for note in ctx.notes:
        print(note)
    print(format_table(checks))
    passed = verdict(checks)
    print(summary(checks))
    if args.json:
        with open(args.json, 'w') as f:
            json.dump({'path': args.path, 'scenario': rec.scenario, 'complete': rec.complete,
                       'passed': passed, 'not_judged': sum(not c.judged for c in checks),
                       'checks': [dict(asdict(c), result=c.result) for c in checks]}, f,
                      indent=2)
    if args.report:
        from attitude_sim.check import report
        where = report.write(args.report, ctx, checks)
        print(f'report: {where}')
    return 0 if passed else 1


if __name__ == '__main__':
    sys.exit(main())
