# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The campaign's results table: its columns in their order and types, ``results.parquet/.csv``.

One row per case (:func:`build_table`): :data:`FIRST_COLUMNS`, the drawn values, the metrics
and ``<metric>_ok``, :data:`LAST_COLUMNS`. Read by :mod:`.run` (which writes the table) and
:mod:`.report`.
"""

from __future__ import annotations

from collections.abc import Mapping
import os
import pathlib
from typing import Any, TYPE_CHECKING

from attitude_sim.campaign import draws
from attitude_sim.campaign.metrics import judge

if TYPE_CHECKING:
    from attitude_sim.campaign.spec import CampaignSpec
    import pyarrow

Row = dict[str, Any]
"""One case's results: {column: value} (``result.json``)."""
Table = dict[str, list[Any]]
"""The results table: {column: one value per case}."""

FIRST_COLUMNS = ('case', 'status', 'passed', 'error', 'checker_passed', 'checker_failures')
LAST_COLUMNS = ('samples', 'sim_time', 'wall_time', 'domain_id', 'worker')
NONDETERMINISTIC = ('wall_time', 'domain_id', 'worker')
"""Columns that depend on scheduling and the machine, not on the case."""


def _float(v: str | float | None) -> float:
    if isinstance(v, str):
        try:
            return float(v)
        except ValueError:
            return float('nan')
    return float('nan') if v is None else float(v)


def build_table(spec: CampaignSpec, rows: Mapping[int, Row]) -> Table:
    """Return the results as {column: list} in a fixed column order, pass columns judged."""
    rows = [rows[i] for i in sorted(rows)]
    metric_names = list(spec['metrics'])
    known = set(FIRST_COLUMNS) | set(LAST_COLUMNS) | set(metric_names)
    drawn = list(draws.draw_case(spec, 0)[2])
    for r in rows:
        drawn += [k for k in r if k not in known and k not in drawn]
    cols: Table = {k: [] for k in FIRST_COLUMNS}
    cols.update({k: [] for k in drawn})
    cols.update({k: [] for k in metric_names})
    cols.update({f'{k}_ok': [] for k in metric_names})
    cols.update({k: [] for k in LAST_COLUMNS})
    for r in rows:
        values = {m: _float(r.get(m)) for m in metric_names}
        oks = judge(values, spec['metrics']) if r['status'] == 'ok' else \
            dict.fromkeys(metric_names, False)
        checker_ok = bool(r.get('checker_passed', False))
        cols['case'].append(int(r['case']))
        cols['status'].append(r['status'])
        cols['passed'].append(r['status'] == 'ok' and checker_ok and all(oks.values()))
        cols['error'].append(r.get('error', ''))
        cols['checker_passed'].append(checker_ok)
        cols['checker_failures'].append(r.get('checker_failures', ''))
        for k in drawn:
            cols[k].append(_float(r.get(k)))
        for m in metric_names:
            cols[m].append(values[m])
            cols[f'{m}_ok'].append(oks[m])
        cols['samples'].append(int(r.get('samples', 0)))
        cols['sim_time'].append(_float(r.get('sim_time')))
        cols['wall_time'].append(_float(r.get('wall_time')))
        cols['domain_id'].append(int(r.get('domain_id', -1)))
        cols['worker'].append(str(r.get('worker', '')))
    return cols


def write_table(cols: Table, out: str | os.PathLike[str]) -> pyarrow.Table:
    """Write ``results.parquet`` and ``results.csv``."""
    import pyarrow as pa
    import pyarrow.csv as pacsv
    import pyarrow.parquet as pq
    table = pa.table(cols)
    pq.write_table(table, str(pathlib.Path(out) / 'results.parquet'))
    pacsv.write_csv(table, str(pathlib.Path(out) / 'results.csv'))
    return table
