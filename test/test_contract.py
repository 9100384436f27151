# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The contract's single sources: time conversion and frame ids.

As docs/conventions.md#time-and-stamps and docs/conventions.md#frames define them.
"""

from attitude_sim import contract
import pytest


@pytest.mark.parametrize('t, ns', [
    (0.0, 0),
    (1.5, 1_500_000_000),
    (0.1, 100_000_000),          # 0.1 is not exact in binary: rounded, not truncated
    (0.9999999999, 1_000_000_000),  # rounds up into the next second
    (5400.0000000004, 5_400_000_000_000),
])
def test_time_ns_rounds_to_the_nearest_ns(t, ns):
    """time_ns rounds t * 1e9; stamp_of splits the same integer; they invert stamp_ns."""
    assert contract.time_ns(t) == ns
    sec, nanosec = contract.stamp_of(t)
    assert 0 <= nanosec < 1_000_000_000
    assert contract.stamp_ns(sec, nanosec) == ns
    # seconds back from the stamp: within half a ns plus the double's own rounding
    assert abs(contract.stamp_s(sec, nanosec) - t) <= 0.5e-9 + 4e-16 * max(1.0, t)


def test_frames_are_the_topic_table_s():
    """The frame ids of docs/interfaces.md#topics (lvlh = A, eci = N, body = B, earth = ECEF)."""
    spec = {'attitude': 'lvlh', 'attitude_inertial': 'eci', 'attitude_rpy': 'lvlh',
            'body_rate': 'body', 'angular_momentum': 'eci'}
    assert {k: contract.FRAMES[k] for k in spec} == spec
    assert set(contract.FRAMES.values()) == {'lvlh', 'eci', 'body', 'earth'}
    assert contract.FRAMES['environment/position_ecef'] == 'earth'
