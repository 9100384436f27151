# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The checker's verdict record: one row of the table (:class:`Check`) and its constructors.

Imports nothing of :mod:`attitude_sim.check`: the checks of :mod:`.universal`, :mod:`.laws`,
:mod:`.book`, :mod:`.sensor_checks` and :mod:`.reference` and the report build their rows from
here.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import numpy as np


@dataclass
class Check:
    """
    One line of the checker's table: PASS, FAIL or NOT JUDGED.

    ``judged`` False: the session does not meet a precondition of the check (too short for
    its statistics, wheels driven where the check needs them idle, ...), ``reason`` says which;
    such a row has ``passed`` False but is no failure (:attr:`failed`, :func:`verdict`).
    """

    name: str
    equation: str
    expected: str
    measured: str
    error: float
    tolerance: float
    passed: bool
    family: str = 'book'
    judged: bool = True
    reason: str = ''

    @property
    def failed(self) -> bool:
        """Tell whether the check was judged and did not pass."""
        return self.judged and not self.passed

    @property
    def result(self) -> str:
        """Return 'PASS', 'FAIL' or 'NOT JUDGED'."""
        return 'PASS' if self.passed else 'FAIL' if self.judged else 'NOT JUDGED'


def not_judged(check: Check, reason: str) -> Check:
    """Return ``check`` as not judged: its precondition is not met, ``reason`` says why."""
    return replace(check, passed=False, judged=False, error=0.0, reason=reason)


def verdict(checks: Iterable[Check]) -> bool:
    """Tell whether no check failed (rows not judged do not count)."""
    return not any(c.failed for c in checks)


def close(name: str, eq: str, expected: float, measured: float, tol: float,
          relative: bool = True, family: str = 'book') -> Check:
    """Check ``|measured - expected|`` (relative to |expected| if ``relative``) <= tol."""
    err = abs(measured - expected)
    if relative:
        err = err / abs(expected) if expected != 0 else err
    return Check(name, eq, f'{expected:.9g}', f'{measured:.9g}', float(err), tol,
                 bool(err <= tol), family)


def at_most(name: str, eq: str, measured: float, tol: float, family: str = 'book',
            expected: str = '0') -> Check:
    """Check that a non-negative deviation is at most tol."""
    return Check(name, eq, expected, f'{measured:.3e}', float(measured), tol,
                 bool(measured <= tol), family)


def holds(name: str, eq: str, expected: object, measured: object, ok: bool | np.bool_,
          family: str = 'book') -> Check:
    """Return a yes/no check (error 0 or 1)."""
    return Check(name, eq, str(expected), str(measured), 0.0 if ok else 1.0, 0.0, bool(ok),
                 family)
