# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""check/identical.py: two recordings compared message by message, byte for byte."""

from attitude_sim.check import identical
from mcap.writer import Writer
import pytest


def _bag(path, payloads, topic='/attitude'):
    """Write a one-channel MCAP bag directory holding ``payloads`` at t = 0, 1, 2 ... ns."""
    path.mkdir()
    with open(path / 'x_0.mcap', 'wb') as f:
        writer = Writer(f)
        writer.start()
        schema = writer.register_schema('geometry_msgs/msg/QuaternionStamped', 'ros2msg', b'')
        channel = writer.register_channel(topic, 'cdr', schema)
        for t, data in enumerate(payloads):
            writer.add_message(channel, log_time=t, data=data, publish_time=t)
        writer.finish()
    return path


@pytest.mark.parametrize('a,b,first', [
    ([b'x', b'y'], [b'x', b'y'], None),      # equal
    ([b'x', b'y'], [b'x', b'z'], 1),         # one payload byte
    ([b'x', b'y'], [b'x'], 1),               # one lacks the last message
    ([b'x'], [b'x', b'y'], 1),               # ... or the other
])
def test_first_difference(tmp_path, a, b, first):
    """The first index at which the two lists differ, None for equal lists."""
    ma = identical.messages(_bag(tmp_path / 'a', a))
    mb = identical.messages(_bag(tmp_path / 'b', b))
    assert identical.first_difference(ma, mb) == first
