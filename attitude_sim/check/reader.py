# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Read an attitude_sim recording (bag directory or bare ``.mcap``), finished or not.

The MCAP is streamed record by record, so a file cut short by a crash is read up to its last
complete chunk; ``Recording.complete`` tells whether the footer was reached.

Messages are decoded without ROS: by ``mcap_ros2``'s pure-Python CDR decoder, driven by the
``ros2msg`` schema text stored in the recording (so the checker runs on a machine without
rclpy). The decoded objects have the fields of the ROS messages as attributes
(``m.header.stamp.sec``, ``m.vector.x``; sequences and arrays as lists). ``read(path,
decoder=...)`` takes another decoder factory: :data:`RAW` keeps the CDR bytes,
:func:`attitude_sim.node.messages.rclpy_decoder` (node layer) gives rclpy message objects.
"""

from __future__ import annotations

from collections.abc import Callable, Container, Iterable, Sequence
from dataclasses import dataclass, field
import glob
import json
import os
from typing import Any

from attitude_sim import contract
from mcap import records
from mcap.exceptions import McapError
from mcap.stream_reader import StreamReader
from mcap_ros2.decoder import DecoderFactory
import numpy as np
from numpy.typing import NDArray

Decoder = Callable[[bytes], Any]
"""Serialized message -> decoded message (fields as attributes)."""
DecoderFor = Callable[[records.Schema], Decoder]
"""A decoder factory: the decoder of one recorded schema."""
Messages = list[tuple[int, Any]]
"""A topic's messages: ``[(log_time_ns, message)]``."""


def python_decoder() -> DecoderFor:
    """
    Return the default decoder factory: ``schema -> (bytes -> message)``, no ROS needed.

    ``mcap_ros2``'s decoder, parsing the recorded ``ros2msg`` definition (a ``Schema`` record
    with ``name``, ``encoding``, ``data``).
    """
    factory = DecoderFactory()

    def decoder_for(schema: records.Schema) -> Decoder:
        dec = factory.decoder_for('cdr', schema)
        if dec is None:
            raise ValueError(f'schema {schema.name!r} ({schema.encoding}) cannot be decoded')
        return dec
    return decoder_for


def RAW(schema: records.Schema) -> type[bytes]:  # noqa: N802 (a constant-like decoder factory)
    """Return ``bytes``: the decoder factory that keeps the serialized CDR (no decoding)."""
    return bytes


def mcap_path(path: str) -> str:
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
    messages: dict[str, Messages] = field(default_factory=dict)   # topic -> (log_time_ns, msg)
    types: dict[str, str] = field(default_factory=dict)     # topic -> type name
    qos: dict[str, str] = field(default_factory=dict)       # topic -> offered_qos_profiles
    metadata: dict[str, dict[str, str]] = field(default_factory=dict)   # MCAP metadata records
    profile: str = ''
    complete: bool = False
    error: str = ''

    @property
    def parameters(self) -> dict[str, Any]:
        """Parameter values recorded by the node (dict)."""
        meta = self.metadata.get('attitude_sim', {})
        return json.loads(meta['parameters']) if 'parameters' in meta else {}

    @property
    def scenario(self) -> str:
        """Scenario name recorded by the node."""
        return self.metadata.get('attitude_sim', {}).get('scenario', '')

    def topic(self, suffix: str) -> Messages:
        """
        Messages of the topic whose name ends with ``/suffix`` (namespace-agnostic).

        The shortest such name wins: ``imu`` is ``/ns/imu``, not ``/ns/sensors/imu``.
        """
        names = [n for n in self.messages if n == suffix or n.endswith('/' + suffix)]
        return self.messages[min(names, key=len)] if names else []

    def count(self) -> int:
        """Total number of messages."""
        return sum(len(v) for v in self.messages.values())


def read(path: str, topics: Container[str] | None = None,
         decoder: DecoderFor | None = None) -> Recording:
    """
    Read a recording; unreadable tails (a crash) are tolerated and reported in ``error``.

    ``topics``: only these topic names. ``decoder``: a factory ``schema -> (bytes -> message)``
    (default :func:`python_decoder`, no ROS).
    """
    decoder = decoder or python_decoder()
    rec = Recording(path=path)
    schemas: dict[int, records.Schema] = {}
    channels: dict[int, str] = {}
    channel_schema: dict[str, records.Schema | None] = {}
    with open(mcap_path(path), 'rb') as f:
        try:
            for r in StreamReader(f, skip_magic=False).records:
                if isinstance(r, records.Header):
                    rec.profile = r.profile
                elif isinstance(r, records.Schema):
                    schemas[r.id] = r
                elif isinstance(r, records.Channel):
                    channels[r.id] = r.topic
                    channel_schema[r.topic] = schemas.get(r.schema_id)
                    rec.types[r.topic] = getattr(channel_schema[r.topic], 'name', '')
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
    decoders: dict[int, Decoder] = {}
    for topic, raw in rec.messages.items():
        if not raw:
            continue
        schema = channel_schema[topic]
        if schema is None:
            raise ValueError(f'{path}: the messages of {topic} have no schema')
        dec = decoders.get(schema.id)
        if dec is None:
            dec = decoders[schema.id] = decoder(schema)
        rec.messages[topic] = [(t, dec(d)) for t, d in raw]
    return rec


def stamp_s(header: Any) -> float:
    """Header stamp in seconds."""
    return contract.stamp_s(header.stamp.sec, header.stamp.nanosec)


@dataclass
class Series:
    """The state topics as numpy arrays (time in s)."""

    t: NDArray[np.float64]
    q_AB: NDArray[np.float64]
    q_NB: NDArray[np.float64]
    rpy: NDArray[np.float64]
    omega: NDArray[np.float64]
    H_N: NDArray[np.float64]
    h: NDArray[np.float64]
    wheel_angle: NDArray[np.float64]
    wheel_speed: NDArray[np.float64]
    effort: NDArray[np.float64]
    log_t: dict[str, NDArray[np.float64]]


def series(rec: Recording) -> Series:
    """Arrays of the state topics, aligned on the ``attitude`` samples (same stamps)."""
    def vec(msgs: Sequence[tuple[int, Any]],
            get: Callable[[Any], Sequence[float]]) -> NDArray[np.float64]:
        return np.array([get(m) for _, m in msgs], dtype=float)

    att = rec.topic('attitude')
    ine = rec.topic('attitude_inertial')
    n = min(len(att), len(ine), len(rec.topic('body_rate')), len(rec.topic('angular_momentum')),
            len(rec.topic('attitude_rpy')), len(rec.topic('wheel_state')))
    att, ine = att[:n], ine[:n]

    def q(m: Any) -> tuple[float, float, float, float]:
        return (m.quaternion.x, m.quaternion.y, m.quaternion.z, m.quaternion.w)

    def v(m: Any) -> tuple[float, float, float]:
        return (m.vector.x, m.vector.y, m.vector.z)

    ws = rec.topic('wheel_state')[:n]
    # a lockstep heartbeat republishes a sample with the same stamp: keep the first of each
    t_all = [stamp_s(m.header) for _, m in att]
    keep = [i for i in range(n) if i == 0 or t_all[i] != t_all[i - 1]]
    att, ine, ws = [att[i] for i in keep], [ine[i] for i in keep], [ws[i] for i in keep]

    def pick(msgs: Messages) -> Messages:
        return [msgs[i] for i in keep]
    nw = len(ws[0][1].name) if ws else 0

    n = len(keep)

    def wheel(get: Callable[[Any], Iterable[float]]) -> NDArray[np.float64]:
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
