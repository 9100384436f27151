# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
ROS domain ids for concurrently running cases: one advisory file lock per id, per machine.

Every case takes the first free id of the campaign's range [first, last] by ``flock``-ing
``<lock dir>/<id>.lock`` (``$ATTITUDE_SIM_LOCK_DIR``, default ``<tmp>/attitude_sim_domains``)
and holds it until its processes have exited, so that no two cases on one machine (from any
worker, any campaign) share a domain. The files are those of ``attitude_sim.testing``'s
domain reservations (issue 9), so campaign cases and test simulations exclude each other too.
A lock dies with its process, so a killed worker frees its id.
"""

import errno
import fcntl
import os
import tempfile
import time


def lock_dir():
    """Directory of the domain locks on this machine."""
    default = os.path.join(tempfile.gettempdir(), 'attitude_sim_domains')
    return os.environ.get('ATTITUDE_SIM_LOCK_DIR') or default


class NoFreeDomain(RuntimeError):
    """Every id of the range stayed taken for the whole wait."""


class DomainLease:
    """A ROS domain id held for the life of the object (context manager)."""

    def __init__(self, first, last, wait=120.0, directory=None):
        self.first, self.last = int(first), int(last)
        self.directory = directory or lock_dir()
        self.wait = float(wait)
        self.domain_id = None
        self._fd = None

    def acquire(self):
        """Take the first free id (waiting up to ``wait`` s); return it."""
        os.makedirs(self.directory, exist_ok=True)
        ids = list(range(self.first, self.last + 1))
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
