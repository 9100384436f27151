# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The processes of a session: a ROS domain of its own, scenario files, stopping a child.

What ``attitude_sim.testing``, ``attitude_sim_demo`` and the campaign runner share to start a
simulator and an FSW side by side; ROS-free.
"""

from __future__ import annotations

import os
import pathlib
import signal
import subprocess
import sys
from typing import Any

from attitude_sim import domains
from attitude_sim.domains import DomainLease, DOMAINS_ENV


class DomainsTaken(RuntimeError):
    """Every ROS domain id of the range is leased, or the range is malformed."""


def reserve_domain() -> DomainLease:
    """
    Reserve a free ROS domain id of :func:`attitude_sim.domains.domain_range` (a lock file).

    Returns the :class:`attitude_sim.domains.DomainLease` (``domain_id``, ``release()``);
    lock files live in ``ATTITUDE_SIM_LOCK_DIR`` (default ``<tmp>/attitude_sim_domains``).
    Raises :class:`DomainsTaken` when every id is taken or the range is malformed.
    """
    try:
        lo, hi = domains.domain_range()
    except ValueError as e:
        raise DomainsTaken(str(e)) from None
    lease = domains.DomainLease(lo, hi, wait=0.0, spread=True)
    try:
        lease.acquire()
    except domains.NoFreeDomain:
        raise DomainsTaken(f'every ROS domain id {lo}-{hi} is taken by a running simulation '
                           f'(lock files in {lease.directory}); set {DOMAINS_ENV} to a wider '
                           'range') from None
    return lease


def scenario_path(scenario: str | os.PathLike[str]) -> pathlib.Path:
    """
    Return the params file of a scenario: a path, or a name in ``config/scenarios/``.

    Names are looked up in the source tree, then in the installed ``share/attitude_sim``.
    """
    p = pathlib.Path(scenario)
    if p.suffix in ('.yaml', '.yml') or os.sep in str(scenario):
        if not p.exists():
            raise FileNotFoundError(f'scenario file {scenario} does not exist')
        return p
    candidates = [pathlib.Path(__file__).resolve().parents[1] / 'config' / 'scenarios',
                  pathlib.Path(sys.prefix) / 'share' / 'attitude_sim' / 'config' / 'scenarios']
    for d in candidates:
        f = d / f'{scenario}.yaml'
        if f.exists():
            return f
    known = sorted({f.stem for d in candidates if d.is_dir() for f in d.glob('*.yaml')})
    raise FileNotFoundError(f'no scenario {scenario!r}; known: {", ".join(known)}')


def load_params(path: str | os.PathLike[str]) -> dict[str, object]:
    """Return a ROS params file's parameters, dotted names (:func:`config.read_params_file`)."""
    from attitude_sim import config as cfg
    return cfg.read_params_file(path)


def stop_process(proc: subprocess.Popen[Any], grace: float = 5.0) -> int:
    """SIGINT a child process, SIGKILL it after ``grace`` s; return its exit code."""
    if proc.poll() is None:
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(grace)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
    return proc.returncode
