# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Direct CDR encoding of the state messages, from an engine Sample to bytes.

rclpy's ``serialize_message`` costs about 13 us per message here (Python object to C struct to
CDR), more than the simulation step. The state messages have a layout fixed at start-up (the
frame ids, the wheel names and count are constant), so each is packed with precompiled
``struct`` formats around constant byte runs: XCDR1 little endian, the 4-byte encapsulation
header ``00 01 00 00``, alignment relative to the payload, zero padding, empty sequences not
aligned. The node publishes these bytes (``publish_raw``) and records the same bytes. Tests
check every topic against rclpy's own encoding of the same message.
"""

import struct

from attitude_sim.contract import FRAMES, stamp_of

ENCAPSULATION = b'\x00\x01\x00\x00'


class _Builder:
    """Accumulate a message layout as constant bytes and variable struct segments."""

    def __init__(self):
        self.pos = 0
        self.parts = []  # ('c', bytes) or ('v', fmt, count)

    def _const(self, b):
        if self.parts and self.parts[-1][0] == 'c':
            self.parts[-1] = ('c', self.parts[-1][1] + b)
        else:
            self.parts.append(('c', b))
        self.pos += len(b)

    def align(self, n):
        pad = (-self.pos) % n
        if pad:
            self._const(b'\x00' * pad)

    def var(self, code, size, count=1):
        self.align(size)
        if self.parts and self.parts[-1][0] == 'v':
            _, fmt, c = self.parts[-1]
            self.parts[-1] = ('v', fmt + code * count, c + count)
        else:
            self.parts.append(('v', code * count, count))
        self.pos += size * count

    def u32(self, value):
        self.align(4)
        self._const(struct.pack('<I', value))

    def string(self, s):
        b = s.encode('utf-8') + b'\x00'
        self.u32(len(b))
        self._const(b)

    def doubles_const(self, values):
        self.align(8)
        self._const(struct.pack(f'<{len(values)}d', *values))

    def header(self, frame_id):
        self.var('i', 4)
        self.var('I', 4)
        self.string(frame_id)

    def double_seq(self, n):
        self.u32(n)
        if n:
            self.var('d', 8, n)

    def expression(self, args, prefix):
        """
        Source of one expression packing this layout from ``args`` (source texts, in order).

        Returns ``(source, namespace)``: the namespace holds the constant byte runs and the
        ``struct`` pack functions the expression names (each prefixed with ``prefix``).
        """
        ns, items, i = {}, ['E'], 0
        for k, part in enumerate(self.parts):
            if part[0] == 'c':
                ns[f'{prefix}C{k}'] = part[1]
                items.append(f'{prefix}C{k}')
            else:
                _, fmt, count = part
                ns[f'{prefix}S{k}'] = struct.Struct('<' + fmt).pack
                items.append(f'{prefix}S{k}({", ".join(args[i:i + count])})')
                i += count
        if i != len(args):
            raise ValueError(f'layout takes {i} values, got {len(args)}')
        ns['E'] = ENCAPSULATION
        return 'b"".join((' + ', '.join(items) + '))', ns

    def build(self):
        """
        Return ``pack(values) -> bytes`` for the flat list of variable values.

        The compiled :meth:`expression` of ``v[0], v[1], ...``: one packing source for this
        function and the node's generated packer.
        """
        n = sum(part[2] for part in self.parts if part[0] == 'v')
        src, ns = self.expression([f'v[{i}]' for i in range(n)], '')
        code = compile(f'def pack(v):\n    return {src}\n', '<cdr packer>', 'exec')
        exec(code, ns)  # noqa: S102
        return ns['pack']


def _stamped(frame, n_doubles):
    b = _Builder()
    b.header(frame)
    b.var('d', 8, n_doubles)
    return b


def layouts(wheel_names):
    """
    Return ``{topic: layout}`` of every state topic and ``/clock``.

    The variable values of each layout, in order: header stamp (sec, nanosec) where the
    message has a header, then attitude, attitude_inertial: (x, y, z, w); attitude_rpy,
    body_rate, body_rate_lvlh, angular_momentum: (x, y, z); wheel_momentum: h; wheel_state:
    angles, speeds, applied torques; imu: orientation (x, y, z, w), angular velocity (x, y,
    z); /clock: (sec, nanosec).
    """
    n = len(wheel_names)
    out = {name: _stamped(FRAMES[name], k) for name, k in (
        ('attitude', 4), ('attitude_inertial', 4), ('attitude_rpy', 3), ('body_rate', 3),
        ('body_rate_lvlh', 3))}
    b = _Builder()
    b.u32(1)                       # layout.dim: one dimension
    b.string('wheels')
    b.u32(n)                       # size
    b.u32(n)                       # stride
    b.u32(0)                       # data_offset
    b.double_seq(n)
    out['wheel_momentum'] = b
    b = _Builder()
    b.header(FRAMES['wheel_state'])
    b.u32(n)
    for name in wheel_names:
        b.string(name)
    for _ in range(3):             # position, velocity, effort
        b.double_seq(n)
    out['wheel_state'] = b
    out['angular_momentum'] = _stamped(FRAMES['angular_momentum'], 3)
    b = _Builder()
    b.header(FRAMES['imu'])
    b.var('d', 8, 4)               # orientation
    b.doubles_const([0.0] * 9)     # orientation_covariance: exact
    b.var('d', 8, 3)               # angular_velocity
    b.doubles_const([0.0] * 9)
    b.doubles_const([0.0] * 3)     # linear_acceleration: free fall, zero
    b.doubles_const([0.0] * 9)
    out['imu'] = b
    b = _Builder()
    b.var('i', 4)
    b.var('I', 4)
    out['/clock'] = b
    return out


class StatePacker:
    """Pack every state topic (and /clock) of one node from a Sample."""

    def __init__(self, wheel_names):
        self.n = len(wheel_names)
        lay = {k: b.build() for k, b in layouts(wheel_names).items()}
        self.attitude = lay['attitude']
        self.attitude_inertial = lay['attitude_inertial']
        self.rpy = lay['attitude_rpy']
        self.body_rate = lay['body_rate']
        self.angular_momentum = lay['angular_momentum']
        self.wheel_momentum = lay['wheel_momentum']
        self.wheel_state = lay['wheel_state']
        self.imu = lay['imu']
        self.clock = lay['/clock']
        self._packers = {'attitude': self.attitude, 'attitude_inertial': self.attitude_inertial,
                         'attitude_rpy': self.rpy, 'body_rate': self.body_rate,
                         'body_rate_lvlh': self.body_rate,
                         'wheel_momentum': self.wheel_momentum,
                         'wheel_state': self.wheel_state,
                         'angular_momentum': self.angular_momentum, 'imu': self.imu}

    def pack(self, s, clock=False):
        """Return ``{topic: bytes}`` for the Sample ``s`` (the state topics' contents)."""
        stamp = stamp_of(s.t)
        values = topic_values(lambda name: getattr(s, name), tuple(s.u_applied), stamp)
        out = {topic: self._packers[topic](v) for topic, v in values.items()}
        if clock:
            out['/clock'] = self.clock(stamp)
        return out


def topic_values(published, u_applied, stamp):
    """
    Return ``{topic: values}``: every state topic's variable fields, from the quantities.

    The values are in the order of each topic's layout (:func:`layouts`).
    ``published(name)`` gives a quantity of :class:`attitude_sim.engine.Sample` by name
    (``q_AB``, ``q_NB``, ``rpy``, ``omega_BN_B``, ``omega_BA_B``, ``h``, ``wheel_angle``,
    ``wheel_speed``, ``H_N``), ``u_applied`` the applied wheel torques, ``stamp`` (sec,
    nanosec). The one mapping of the quantities onto the topics: used by :class:`StatePacker`
    and by the node's generated packer (:mod:`attitude_sim.node.fastpath`), on floats or on
    symbols.
    """
    def g(name):
        return tuple(published(name))
    stamp = tuple(stamp)
    u = tuple(u_applied)
    return {
        'attitude': stamp + g('q_AB'),
        'attitude_inertial': stamp + g('q_NB'),
        'attitude_rpy': stamp + g('rpy'),
        'body_rate': stamp + g('omega_BN_B'),
        'body_rate_lvlh': stamp + g('omega_BA_B'),
        'wheel_momentum': g('h'),
        'wheel_state': stamp + g('wheel_angle') + g('wheel_speed') + u,
        'angular_momentum': stamp + g('H_N'),
        'imu': stamp + g('q_NB') + g('omega_BN_B'),
    }
