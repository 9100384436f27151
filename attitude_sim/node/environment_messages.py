# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The environment topics: the truth of the spacecraft's surroundings at each sample, as CDR.

With an epoch (``orbit.epoch``) the node publishes, at every sample, what
:meth:`attitude_sim.engine.Simulator.environment` gives for the sample's time and state
(:data:`TOPICS` in order; docs/interfaces.md#topics):

- ``environment/magnetic_field`` (with a field model): the geomagnetic field B_B, tesla, body
  axes; covariance zero (truth);
- ``environment/sun_direction``: the unit vector from the spacecraft to the Sun, body axes;
- ``environment/eclipse``: the fraction of the Sun's disc the Earth hides, 0 (lit) .. 1
  (umbra), a ``std_msgs/Float64`` (common_interfaces has no stamped scalar of this meaning):
  no stamp, it belongs to the sample whose stamped topics were published with it;
- ``environment/position``, ``environment/position_ecef``: r_N (m, ``eci``) and r_E (m,
  ``earth``: ECEF = R3(GMST) ECI);
- ``environment/torques/<name>`` for each disturbance term that acts, then
  ``environment/torques/total``, their sum (N m, body axes): the torque held over the publish
  period that starts at the sample's time.

The node publishes these per sample, beside the state topics, so they are packed as the state
topics are, from the layouts of :mod:`attitude_sim.cdr.fastcdr` (constant byte runs and
``struct`` fields; here one ``struct`` call a message, all in one generated function), and
published as bytes. ``test/node/test_environment_topics.py`` holds the bytes of each to
rclpy's ``serialize_message`` of the same message.
"""

import struct
from typing import Any, Callable, Dict, Sequence, Tuple

from attitude_sim.cdr import fastcdr
from attitude_sim.contract import FRAMES, stamp_of
from geometry_msgs.msg import PointStamped, Vector3Stamped
from sensor_msgs.msg import MagneticField
from std_msgs.msg import Float64

FIELD = 'environment/magnetic_field'
SUN = 'environment/sun_direction'
ECLIPSE = 'environment/eclipse'
POSITION = 'environment/position'
POSITION_ECEF = 'environment/position_ecef'
TORQUES = 'environment/torques/'
TOTAL = TORQUES + 'total'

TOPICS = {
    FIELD: MagneticField,
    SUN: Vector3Stamped,
    ECLIPSE: Float64,
    POSITION: PointStamped,
    POSITION_ECEF: PointStamped,
}
"""The environment topics beside the torques, in publication order, with their types."""


def frame_of(topic: str) -> str:
    """Return the header frame_id of an environment topic (every torque topic: ``body``)."""
    return FRAMES[TORQUES if topic.startswith(TORQUES) else topic]


def topics(environment: Any, term_names: Sequence[str]) -> Dict[str, type]:
    """
    Return ``{topic: message type}`` of a configuration's environment, in publication order.

    ``environment``: an :class:`attitude_sim.environment.model.EnvironmentConfig`;
    ``term_names``: the names of the disturbance terms that act, in summation order. Empty
    without an epoch; no field topic without a field model; no torque topic without a term.
    """
    if not environment.enabled:
        return {}
    out = {k: v for k, v in TOPICS.items()
           if k != FIELD or environment.magnetic_field != 'none'}
    if term_names:
        for name in term_names:
            out[TORQUES + name] = Vector3Stamped
        out[TOTAL] = Vector3Stamped
    return out


def _layout(topic: str, msg_type: type) -> Any:
    """
    Return the fastcdr layout of one environment topic.

    Its variable values: ``data`` (Float64), else stamp (sec, nanosec) and the vector x, y, z.
    """
    b = fastcdr._Builder()
    if msg_type is Float64:
        b.var('d', 8)                  # data
        return b
    b.header(frame_of(topic))          # stamp (sec, nanosec), frame_id
    b.var('d', 8, 3)                   # vector, point or magnetic_field: x, y, z
    if msg_type is MagneticField:
        b.doubles_const([0.0] * 9)     # magnetic_field_covariance: truth, zero
    return b


def _expression(layout: Any, args: Sequence[str], prefix: str) -> Tuple[str, Dict[str, Any]]:
    """
    Return (source, namespace) of one ``struct`` call packing a layout from ``args``.

    The layout's parts (:class:`attitude_sim.cdr.fastcdr` builder: constant byte runs and
    variable fields, in order) become one little-endian format, each constant run a ``Ns``
    field given its bytes, behind the encapsulation header: the same bytes as the layout's own
    ``expression`` (a join of several packs), in half the time (0.33 us a message, measured).
    """
    fmt, items, i = ['<4s'], ['E'], 0
    ns: Dict[str, Any] = {}
    for k, part in enumerate(layout.parts):
        if part[0] == 'c':
            fmt.append(f'{len(part[1])}s')
            ns[f'{prefix}C{k}'] = part[1]
            items.append(f'{prefix}C{k}')
        else:
            _, code, count = part
            fmt.append(code)
            items += args[i:i + count]
            i += count
    if i != len(args):
        raise ValueError(f'layout takes {i} values, got {len(args)}')
    ns[f'{prefix}P'] = struct.Struct(''.join(fmt)).pack
    return f'{prefix}P({", ".join(items)})', ns


def _quantities(found: Sequence[str], term_names: Sequence[str]) -> Dict[str, str]:
    """
    Return ``{topic: expression}``: the quantity each topic carries, from ``e`` and ``s = e.s``.

    ``e`` is an :class:`attitude_sim.engine.surroundings.EnvironmentState`; its properties
    (``B_B``, ``sun_B``, ``r_E``) apply the laws, the packer only reads them.
    """
    out = {FIELD: 'e.B_B', SUN: 'e.sun_B', ECLIPSE: 's.shadow', POSITION: 's.r_N',
           POSITION_ECEF: 's.r_E', TOTAL: 'e.tau_B'}
    for i, name in enumerate(term_names):
        out[TORQUES + name] = f'e.terms[{i}]'
    return {topic: out[topic] for topic in found}


def source(environment: Any, term_names: Sequence[str]) -> Tuple[str, Dict[str, Any]]:
    """
    Return (source, namespace) of ``pack_environment(t, e) -> tuple of bytes``.

    ``e``: the :class:`attitude_sim.engine.surroundings.EnvironmentState` of the sample at t;
    the bytes are those of :func:`topics` in order.
    """
    ns: Dict[str, Any] = {'E': fastcdr.ENCAPSULATION, '_stamp_of': stamp_of}
    found = topics(environment, term_names)
    ind = '    '
    lines = ['def pack_environment(t, e):', f'{ind}sec, nsec = _stamp_of(t)', f'{ind}s = e.s']
    exprs = []
    for k, (topic, quantity) in enumerate(_quantities(found, term_names).items()):
        if topic == ECLIPSE:
            args = [quantity]
        else:   # a vector: its components, unpacked once
            args = ['sec', 'nsec'] + [f'v{k}{c}' for c in 'xyz']
            lines.append(f'{ind}{", ".join(args[2:])} = {quantity}')
        expr, names = _expression(_layout(topic, found[topic]), args, f'T{k}')
        ns.update(names)
        exprs.append(expr)
    lines.append(f'{ind}return (')
    lines += [f'{ind}    {e},' for e in exprs]
    lines.append(f'{ind})')
    return '\n'.join(lines) + '\n', ns


class EnvironmentMessages:
    """The environment topics of one node and their packer (empty without an epoch)."""

    def __init__(self, environment: Any, term_names: Sequence[str]) -> None:
        """``environment``: the EnvironmentConfig; ``term_names``: the acting terms, in order."""
        self.topics = topics(environment, term_names)
        self.pack: Callable[[float, Any], Tuple[bytes, ...]] = _nothing
        if self.topics:
            src, ns = source(environment, term_names)
            exec(compile(src, '<environment packer>', 'exec'), ns)  # noqa: S102
            self.pack = ns['pack_environment']
            self.pack.source = src  # type: ignore[attr-defined]


def _nothing(t: float, e: Any) -> Tuple[bytes, ...]:
    return ()
