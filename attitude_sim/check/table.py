# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""The checker's table as text, and its count line."""

from __future__ import annotations

from collections.abc import Sequence

from attitude_sim.check.verdict import Check


def format_table(checks: Sequence[Check]) -> str:
    """Return the checker's table as text, then a line per row not judged with its reason."""
    head = ('check', 'equation', 'expected', 'measured', 'error', 'tolerance', 'result')
    rows = [head] + [(c.name, c.equation, c.expected, c.measured,
                      f'{c.error:.2e}' if c.judged else '-',
                      f'{c.tolerance:.1e}' if c.judged else '-', c.result) for c in checks]
    widths = [max(len(str(r[i])) for r in rows) for i in range(len(head))]
    lines = ['  '.join(str(v).ljust(w) for v, w in zip(r, widths)) for r in rows]
    lines.insert(1, '  '.join('-' * w for w in widths))
    lines += [f'not judged: {c.name}: {c.reason}' for c in checks if not c.judged]
    return '\n'.join(lines)


def summary(checks: Sequence[Check]) -> str:
    """Return the count line: passed, failed and (if any) not judged."""
    line = f'{sum(c.passed for c in checks)} passed, {sum(c.failed for c in checks)} failed'
    skipped = sum(not c.judged for c in checks)
    return line + (f', {skipped} not judged' if skipped else '')
