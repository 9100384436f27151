# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Read an attitude_sim recording (bag directory or bare ``.mcap``), finished or not.

The MCAP is streamed record by record, so a file cut short by a crash is read up to its last
complete chunk; ``Recording.complete`` tells whether the footer was reached. Messages are
decoded with rclpy from the schema names.
"""

from dataclasses import dataclass, field
import glob
import importlib
import json
import os

from mcap import records
from mcap.exceptions import McapError
from mcap.stream_reader import StreamReader
import numpy as np
from rclpy.serialization import deserialize_message


def _msg_class(type_name):
    pkg, kind, name = type_name.split('/')
    return getattr(importlib.import_module(f'{pkg}.{kind}'), name)


def mcap_path(path):
    """Return the .mcap file of a bag directory (or the path itself)."""
    if os.path.isdir(path):
        files = sorted(glob.glob(os.path.join(path, '*.mcap')))
        if not files:
            raise FileNotFoundError(f'no .mcap file in {path}')
        return files[0]
    return path


@dataclass
class Recording:
    """Raw messages by topic plus the run's metadata."""

    path: str
    messages: dict = field(default_factory=dict)   # topic -> list of (log_time_ns, msg)
    types: dict = field(default_factory=dict)      # topic -> type name
    qos: dict = field(default_factory=dict)        # topic -> offered_qos_profiles (YAML text)
    metadata: dict = field(default_factory=dict)   # MCAP metadata records
    profile: str = ''
    complete: bool = False
    error: str = ''

    @property
    def parameters(self):
        """Parameter values recorded by the node (dict)."""
        meta = self.metadata.get('attitude_sim', {})
        return json.loads(meta['parameters']) if 'parameters' in meta else {}

    @property
    def scenario(self):
        """Scenario name recorded by the node."""
        return self.metadata.get('attitude_sim', {}).get('scenario', '')

    def topic(self, suffix):
        """
        Messages of the topic whose name ends with ``/suffix`` (namespace-agnostic).

        The shortest such name wins: ``imu`` is ``/ns/imu``, not ``/ns/sensors/imu``.
        """
        names = [n for n in self.messages if n == suffix or n.endswith('/' + suffix)]
        return self.messages[min(names, key=len)] if names else []

    def count(self):
        """Total number of messages."""
        return sum(len(v) for v in self.messages.values())


def read(path, topics=None):
    """Read a recording; unreadable tails (a crash) are tolerated and reported in ``error``."""
    rec = Recording(path=path)
    schemas, channels = {}, {}
    with open(mcap_path(path), 'rb') as f:
        try:
            for r in StreamReader(f, skip_magic=False).records:
                if isinstance(r, records.Header):
                    rec.profile = r.profile
                elif isinstance(r, records.Schema):
                    schemas[r.id] = r.name
                elif isinstance(r, records.Channel):
                    channels[r.id] = r.topic
                    rec.types[r.topic] = schemas.get(r.schema_id, '')
                    rec.qos[r.topic] = r.metadata.get('offered_qos_profiles', '')
                    rec.messages.setdefault(r.topic, [])
                elif isinstance(r, records.Message):
                    topic = channels[r.channel_id]
                    if topics is None or topic in topics:
                        rec.messages[topic].append((r.log_time, r.data))
                elif isinstance(r, records.Metadata):
                    rec.metadata[r.name] = dict(r.metadata)
                elif isinstance(r, records.Footer):
                    rec.complete = True
        except (McapError, EOFError, ValueError, KeyError, OSError) as e:
            rec.error = f'{type(e).__name__}: {e}'
    for topic, raw in rec.messages.items():
        cls = _msg_class(rec.types[topic])
        rec.messages[topic] = [(t, deserialize_message(d, cls)) for t, d in raw]
    return rec


def stamp_s(header):
    """Header stamp in seconds."""
    return header.stamp.sec + 1e-9 * header.stamp.nanosec


@dataclass
class Series:
    """The state topics as numpy arrays (time in s)."""

    t: np.ndarray
    q_AB: np.ndarray
    q_NB: np.ndarray
    rpy: np.ndarray
    omega: np.ndarray
    H_N: np.ndarray
    h: np.ndarray
    wheel_angle: np.ndarray
    wheel_speed: np.ndarray
    effort: np.ndarray
    log_t: dict


def series(rec):
    """Arrays of the state topics, aligned on the ``attitude`` samples (same stamps)."""
    def vec(msgs, get):
        return np.array([get(m) for _, m in msgs], dtype=float)

    att = rec.topic('attitude')
    ine = rec.topic('attitude_inertial')
    n = min(len(att), len(ine), len(rec.topic('body_rate')), len(rec.topic('angular_momentum')),
            len(rec.topic('attitude_rpy')), len(rec.topic('wheel_state')))
    att, ine = att[:n], ine[:n]

    def q(m):
        return (m.quaternion.x, m.quaternion.y, m.quaternion.z, m.quaternion.w)

    def v(m):
        return (m.vector.x, m.vector.y, m.vector.z)

    ws = rec.topic('wheel_state')[:n]
    # a lockstep heartbeat republishes a sample with the same stamp: keep the first of each
    t_all = [stamp_s(m.header) for _, m in att]
    keep = [i for i in range(n) if i == 0 or t_all[i] != t_all[i - 1]]
    att, ine, ws = [att[i] for i in keep], [ine[i] for i in keep], [ws[i] for i in keep]

    def pick(msgs):
        return [msgs[i] for i in keep]
    nw = len(ws[0][1].name) if ws else 0

    n = len(keep)

    def wheel(get):
        return np.array([list(get(m)) for _, m in ws], dtype=float).reshape(n, nw)

    return Series(
        t=np.array([stamp_s(m.header) for _, m in att]),
        q_AB=vec(att, q), q_NB=vec(ine, q),
        rpy=vec(pick(rec.topic('attitude_rpy')), v),
        omega=vec(pick(rec.topic('body_rate')), v),
        H_N=vec(pick(rec.topic('angular_momentum')), v),
        h=np.array([list(m.data) for _, m in pick(rec.topic('wheel_momentum'))],
                   dtype=float).reshape(n, nw),
        wheel_angle=wheel(lambda m: m.position), wheel_speed=wheel(lambda m: m.velocity),
        effort=wheel(lambda m: m.effort),
        log_t={name: np.array([t for t, _ in msgs]) * 1e-9
               for name, msgs in rec.messages.items()})
