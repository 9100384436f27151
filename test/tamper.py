# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""Copies of recordings with messages or parameters changed: the checker's negative tests."""

import json

from attitude_sim.check import reader
from attitude_sim.node.messages import rclpy_decoder
from attitude_sim.recording import bag as bagmod


def rewrite(src, dst, transform=None, params=None, drop=None):
    """
    Copy the recording ``src`` to ``dst``, changed; return ``dst``.

    ``transform(topic, i, t, msg) -> (t, msg)`` changes the i-th message of a topic, ``drop(topic,
    i)`` true leaves it out, ``params`` overrides recorded parameters (a ``scenario`` among them
    also renames the recorded scenario).
    """
    rec = reader.read(str(src), decoder=rclpy_decoder)  # written back by BagRecorder.write
    meta = dict(rec.metadata.get('attitude_sim', {}))
    if params:
        p = json.loads(meta['parameters'])
        p.update(params)
        meta['parameters'] = json.dumps(p)
        meta.update({k: v for k, v in params.items() if k == 'scenario'})
    out = bagmod.BagRecorder(str(dst), metadata={'attitude_sim': meta})
    for topic, msgs in rec.messages.items():
        for i, (t, m) in enumerate(msgs):
            if drop and drop(topic, i):
                continue
            if transform:
                t, m = transform(topic, i, t, m)
            out.write(topic, m, t)
    out.close()
    return dst
