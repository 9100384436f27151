# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Two recordings compared message by message, byte for byte (before/after a change, two runs).

Every MCAP message of the bag directories in file order: topic, log time, publish time and
payload bytes. ``/diagnostics`` is left out by default: it carries wall-clock figures (the
real-time factor) that differ between any two runs. ``attitude_sim_replay --compare`` is the
other comparison: decoded values, for a regression between two sessions that may differ.
"""

from __future__ import annotations

import glob
import os

EXCLUDED = ('/diagnostics',)
"""Topics left out of the comparison by default."""

Message = tuple[str, int, int, bytes]
"""(topic, log time ns, publish time ns, payload)."""


def messages(bag: str | os.PathLike[str], excluded: tuple[str, ...] = EXCLUDED) -> list[Message]:
    """Return the messages of a bag directory's .mcap files, in file order, less ``excluded``."""
    from mcap.reader import make_reader
    out = []
    for path in sorted(glob.glob(os.path.join(os.fspath(bag), '*.mcap'))):
        with open(path, 'rb') as f:
            for _, channel, m in make_reader(f).iter_messages(log_time_order=False):
                if channel.topic not in excluded:
                    out.append((channel.topic, m.log_time, m.publish_time, bytes(m.data)))
    return out


def first_difference(a: list[Message], b: list[Message]) -> int | None:
    """Return the index of the first message that differs (or that one list lacks), or None."""
    first = next((i for i, (x, y) in enumerate(zip(a, b)) if x != y), None)
    if first is None and len(a) != len(b):
        return min(len(a), len(b))
    return first
