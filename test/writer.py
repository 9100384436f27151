# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""The recording's writing process of a node process, for the tests that kill it."""

import pathlib
import time


def writer_pid(proc, timeout=30.0):
    """Return the pid of the node's writing process (its child interpreter), or None."""
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout and proc.poll() is None:
        children = pathlib.Path(f'/proc/{proc.pid}/task/{proc.pid}/children')
        try:
            pids = children.read_text().split()
        except OSError:
            pids = []
        for pid in pids:
            try:
                cmdline = pathlib.Path(f'/proc/{pid}/cmdline').read_bytes()
            except OSError:
                continue
            if b'attitude_sim.recording.writer_process' in cmdline:
                return int(pid)
        time.sleep(0.01)
    return None
