# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
ROS domain ids for simulations and test runs side by side: one advisory file lock per id.

Whoever needs a domain to itself (a :class:`attitude_sim.testing.Simulation`, a campaign case,
a test session of this package) takes the first free id of its range by ``flock``-ing
``<lock dir>/<id>.lock`` (``$ATTITUDE_SIM_LOCK_DIR``, default ``<tmp>/attitude_sim_domains``)
and holds it while its processes run, so that no two of them on one machine share a domain.
A lock dies with its process, so a killed worker frees its id; ``flock`` locks are per open
file, so two leases of one process get two ids. ROS-free (no rclpy import).
"""

import errno
import fcntl
import os
import random
import tempfile
import time

DOMAINS_ENV = 'ATTITUDE_SIM_DOMAINS'
"""Environment variable: the ROS domain ids simulations may take, ``LO-HI`` (inclusive)."""
DEFAULT_DOMAINS = (102, 166)
"""
Default domain range. Above the ids people pick by hand (0-101, the range ROS documents as
safe with any ephemeral-port setting) and below 167: Fast DDS uses ports 7400 + 250 id + ..,
and Linux's default ephemeral range starts at 32768, which id 102 already reaches (32900);
the machine's ``net.ipv4.ip_local_port_range`` decides whether a collision is possible. Set
``ATTITUDE_SIM_DOMAINS`` (e.g. ``60-99``) where this matters.
"""
LOCK_DIR_ENV = 'ATTITUDE_SIM_LOCK_DIR'
"""Environment variable: directory of the domain lock files (default: tmp/attitude_sim_domains)."""


def lock_dir():
    """Directory of the domain locks on this machine."""
    default = os.path.join(tempfile.gettempdir(), 'attitude_sim_domains')
    return os.environ.get(LOCK_DIR_ENV) or default


def domain_range():
    """Return the (lo, hi) domain ids from ``ATTITUDE_SIM_DOMAINS`` or the default."""
    text = os.environ.get(DOMAINS_ENV, '').strip()
    if not text:
        return DEFAULT_DOMAINS
    try:
        lo, _, hi = text.partition('-')
        lo, hi = int(lo), int(hi or lo)
    except ValueError:
        raise ValueError(f'{DOMAINS_ENV}={text!r}: expected LO-HI, e.g. 102-166') from None
    if not 0 <= lo <= hi <= 232:
        raise ValueError(f'{DOMAINS_ENV}={text!r}: ids must satisfy 0 <= LO <= HI <= 232')
    return lo, hi


class NoFreeDomain(RuntimeError):
    """Every id of the range stayed taken for the whole wait."""


class DomainLease:
    """A ROS domain id held for the life of the object (context manager)."""

    def __init__(self, first, last, wait=120.0, directory=None, spread=False):
        """Ids ``first``..``last``; ``wait`` s at most; ``spread``: start at a random id."""
        self.first, self.last = int(first), int(last)
        self.directory = directory or lock_dir()
        self.wait = float(wait)
        self.spread = spread
        self.domain_id = None
        self.path = None
        self._fd = None

    def acquire(self):
        """Take the first free id (waiting up to ``wait`` s); return it."""
        os.makedirs(self.directory, exist_ok=True)
        ids = list(range(self.first, self.last + 1))
        if self.spread:  # concurrent starters take different ids at once
            k = random.SystemRandom().randrange(len(ids))
            ids = ids[k:] + ids[:k]
        deadline = time.monotonic() + self.wait
        while True:
            for d in ids:
                fd = os.open(os.path.join(self.directory, f'{d}.lock'),
                             os.O_RDWR | os.O_CREAT, 0o666)
                try:
                    fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
                except OSError as e:
                    os.close(fd)
                    if e.errno in (errno.EAGAIN, errno.EACCES):
                        continue
                    raise
                self._fd, self.domain_id = fd, d
                self.path = os.path.join(self.directory, f'{d}.lock')
                return d
            if time.monotonic() > deadline:
                raise NoFreeDomain(f'no free ROS domain id in {self.first}..{self.last} after '
                                   f'{self.wait:g} s (locks in {self.directory}): more cases '
                                   'run at once on this machine than the range has ids')
            time.sleep(0.2)

    def release(self):
        """Give the id back (idempotent)."""
        if self._fd is not None:
            fcntl.flock(self._fd, fcntl.LOCK_UN)
            os.close(self._fd)
            self._fd = None

    def __enter__(self):
        self.acquire()
        return self

    def __exit__(self, *exc):
        self.release()
        return False
