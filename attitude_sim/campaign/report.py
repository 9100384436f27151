# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
``DIR/report.md`` of a campaign: pass rate, summary statistics, histograms, sensitivities.

For every metric: its statistics over the cases that ran (mean, standard deviation, min,
5/50/95th percentiles, max), a histogram with the pass criteria drawn in, and a scatter plot
against the most influential dispersed parameter: the drawn column with the largest
|Spearman rank correlation| with the metric (ranks, so monotonic non-linear effects count and
the units do not). The pass rate carries its exact (Clopper-Pearson) 95 % interval. PNGs in
``DIR/report/`` through matplotlib's Agg backend.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
import math
import os
import pathlib

from attitude_sim.campaign import results
from attitude_sim.campaign import spec as spec_mod
import numpy as np
from numpy.typing import ArrayLike, NDArray


def clopper_pearson(k: int, n: int, level: float = 0.95) -> tuple[float, float]:
    """Exact binomial confidence interval of k successes in n trials."""
    from scipy.stats import beta
    if n == 0:
        return float('nan'), float('nan')
    a = 1.0 - level
    lo = 0.0 if k == 0 else float(beta.ppf(a / 2, k, n - k + 1))
    hi = 1.0 if k == n else float(beta.ppf(1 - a / 2, k + 1, n - k))
    return lo, hi


def spearman(x: ArrayLike, y: ArrayLike) -> float:
    """Spearman rank correlation of the finite pairs (NaN if fewer than 3 or constant)."""
    from scipy.stats import spearmanr
    x, y = np.asarray(x, float), np.asarray(y, float)
    ok = ~np.isnan(x) & ~np.isnan(y)
    if ok.sum() < 3 or np.ptp(x[ok]) == 0 or np.ptp(y[ok][np.isfinite(y[ok])]) == 0:
        return float('nan')
    return float(spearmanr(x[ok], y[ok]).statistic)


def influences(cols: results.Table, drawn: Iterable[str], metric: str) -> list[tuple[str, float]]:
    """[(|rho| sorted descending) (parameter, rho)] of one metric over the cases that ran."""
    ran = np.array([s == 'ok' for s in cols['status']])
    y = np.array(cols[metric], float)[ran]
    out = [(p, spearman(np.array(cols[p], float)[ran], y)) for p in drawn]
    out = [(p, r) for p, r in out if r == r]
    return sorted(out, key=lambda pr: -abs(pr[1]))


def _fmt(v: float) -> str:
    if v != v:
        return 'nan'
    if math.isinf(v):
        return 'inf' if v > 0 else '-inf'
    return f'{v:.4g}'


def _criterion(crit: Mapping[str, float]) -> str:
    parts = []
    if 'min' in crit:
        parts.append(f'>= {crit["min"]:g}')
    if 'max' in crit:
        parts.append(f'<= {crit["max"]:g}')
    return ' and '.join(parts) or '(none)'


def _limits_in_view(values: NDArray[np.float64], crit: Mapping[str, float]
                    ) -> tuple[list[tuple[str, float]], str]:
    """Criteria within a data span of the data (drawn), and a note for those beyond."""
    if not values.size:
        return [], ''
    lo, hi = float(values.min()), float(values.max())
    span = max(hi - lo, 1e-12 * max(abs(lo), abs(hi), 1.0))
    shown: list[tuple[str, float]] = []
    beyond: list[tuple[str, float]] = []
    for k in ('min', 'max'):
        if k in crit:
            near = lo - span <= crit[k] <= hi + span
            (shown if near else beyond).append((k, crit[k]))
    note = ''.join(f'; {k} {x:g} off scale' for k, x in beyond)
    return shown, note


def write(spec: spec_mod.CampaignSpec, cols: results.Table, out: str | os.PathLike[str]
          ) -> pathlib.Path:
    """Write report.md and its PNGs into ``out``; return the report's path."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    out = pathlib.Path(out)
    figdir = out / 'report'
    figdir.mkdir(parents=True, exist_ok=True)
    n = len(cols['case'])
    ran = np.array([s == 'ok' for s in cols['status']], dtype=bool)
    passed = int(sum(cols['passed']))
    lo, hi = clopper_pearson(passed, n)
    metric_names = list(spec['metrics'])
    known = set(metric_names) | {f'{m}_ok' for m in metric_names}
    known |= set(results.FIRST_COLUMNS) | set(results.LAST_COLUMNS)
    drawn = [k for k in cols if k not in known]
    lines = [f'# Campaign `{spec["name"]}`', '']
    if spec.get('description'):
        lines += [spec['description'], '']
    fsw = spec['fsw']
    what = (f'`{fsw["executable"]} {" ".join(fsw["args"])}`'.replace(' `', '`')
            if fsw['mode'] == 'executable' else f'`{fsw["python"]}` (in-process)')
    lines += [
        f'Base scenario `{spec["scenario"]}`, seed {spec["seed"]}, {n} cases, FSW {what}, '
        f'lockstep, {spec["stop_after"]:g} s simulated per case.',
        '',
        f'- **passed: {passed} / {n}** ({100.0 * passed / max(n, 1):.1f} %; exact 95 % '
        f'interval {100 * lo:.1f}-{100 * hi:.1f} %)',
        f'- ran: {int(ran.sum())}; failed to run: {n - int(ran.sum())}; checker verdict '
        f'pass: {int(sum(cols["checker_passed"]))}',
        f'- wall time per case: median '
        f'{_fmt(float(np.nanmedian(cols["wall_time"])) if n else float("nan"))} s',
        '',
        '## Metrics', '',
        '| metric | unit: meaning | criterion | pass | mean | std | min | p5 | median | p95 '
        '| max |',
        '| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |',
    ]
    for m in metric_names:
        v = np.array(cols[m], float)[ran]
        fin = v[np.isfinite(v)]
        stats = ([fin.mean(), fin.std(ddof=1) if fin.size > 1 else float('nan'), v.min(),
                  *np.percentile(v, [5, 50, 95]), v.max()] if v.size else [float('nan')] * 7)
        crit = {k: x for k, x in spec['metrics'][m].items() if k in ('min', 'max')}
        extra = (f' (threshold {spec["metrics"][m]["threshold"]:g} deg)'
                 if m == 'settling_time' else '')
        meaning = spec_mod.METRICS[m].replace('|', '\\|')
        lines.append(f'| `{m}` | {meaning}{extra} | {_criterion(crit)} | '
                     f'{sum(cols[m + "_ok"])} / {n} | ' + ' | '.join(_fmt(x) for x in stats)
                     + ' |')
    lines += ['', 'Mean and std over the finite values; an infinite settling time is a case '
                  'that never settled.', '']
    if drawn:
        lines += ['## Dispersed parameters (as drawn)', '',
                  '| parameter | mean | std | min | max |', '| --- | --- | --- | --- | --- |']
        for p in drawn:
            v = np.array(cols[p], float)
            v = v[~np.isnan(v)]
            lines.append(f'| `{p}` | {_fmt(v.mean())} | '
                         f'{_fmt(v.std(ddof=1) if v.size > 1 else float("nan"))} | '
                         f'{_fmt(v.min())} | {_fmt(v.max())} |')
        lines.append('')
    lines += ['## Distributions and sensitivities', '']
    for m in metric_names:
        v = np.array(cols[m], float)[ran]
        crit = spec['metrics'][m]
        fig, ax = plt.subplots(figsize=(5, 3.2))
        fin = v[np.isfinite(v)]
        if fin.size:
            ax.hist(fin, bins=min(30, max(5, int(math.sqrt(fin.size)) + 1)), color='tab:blue',
                    alpha=0.8)
        shown, off = _limits_in_view(fin, crit)
        for k, x in shown:
            ax.axvline(x, color='tab:red', linestyle='--', label=f'{k} {x:g}')
        if shown:
            ax.legend(loc='best', fontsize=8)
        ax.set_xlabel(m)
        ax.set_ylabel('cases')
        ax.set_title(f'{m} ({fin.size} finite of {v.size}){off}', fontsize=9)
        fig.savefig(figdir / f'hist_{m}.png', dpi=80, bbox_inches='tight')
        plt.close(fig)
        lines += [f'### `{m}`', '', f'![histogram of {m}](report/hist_{m}.png)']
        inf = influences(cols, drawn, m)
        if inf:
            p, rho = inf[0]
            x = np.array(cols[p], float)[ran]
            ok = np.array(cols[m + '_ok'], bool)[ran]
            fig, ax = plt.subplots(figsize=(5, 3.2))
            yv = np.where(np.isfinite(v), v, np.nan)
            ax.plot(x[ok], yv[ok], 'o', color='tab:green', markersize=4, label='meets criterion')
            ax.plot(x[~ok], yv[~ok], 'x', color='tab:red', markersize=5, label='misses it')
            shown, off = _limits_in_view(fin, crit)
            for _, y in shown:
                ax.axhline(y, color='tab:red', linestyle='--', linewidth=0.8)
            ax.set_xlabel(p)
            ax.set_ylabel(m)
            ax.set_title(f'{m} against {p} (Spearman rho {rho:+.2f}){off}', fontsize=9)
            ax.legend(loc='best', fontsize=8)
            fig.savefig(figdir / f'scatter_{m}.png', dpi=80, bbox_inches='tight')
            plt.close(fig)
            ranked = ', '.join(f'`{q}` {r:+.2f}' for q, r in inf[:3])
            lines += ['', f'Most influential: `{p}` (Spearman rho {rho:+.2f}); top: {ranked}.',
                      '', f'![{m} against {p}](report/scatter_{m}.png)']
        else:
            lines += ['', 'No dispersed parameter correlates (too few cases that ran, or the '
                          'metric is constant).']
        lines.append('')
    rows = zip(cols['case'], cols['status'], cols['error'], cols['checker_failures'])
    bad = [(c, s, e, f) for c, s, e, f in rows if s != 'ok' or f]
    if bad:
        lines += ['## Cases that failed to run or failed a check', '',
                  '| case | status | reason |', '| --- | --- | --- |']
        for c, s, e, f in bad:
            reason = (e or f'checker: {f}').replace('|', '\\|')
            lines.append(f'| {c} | {s} | {reason} |')
        lines.append('')
    missed = [c for c, p, s in zip(cols['case'], cols['passed'], cols['status'])
              if not p and s == 'ok']
    if missed:
        lines += [f'Cases that ran but missed a criterion: {", ".join(map(str, missed))}.', '']
    lines += ['Files: `results.parquet`, `results.csv` (one row per case), `cases/<i>/` '
              '(params, logs, recording `bag/`, `check.txt`, `result.json`).', '']
    path = out / 'report.md'
    path.write_text('\n'.join(lines))
    return path
