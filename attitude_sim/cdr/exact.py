# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Exact CDR (XCDR1, little endian) payload length of a ROS message, from its introspection.

rclpy's ``serialize_message`` (rmw_fastrtps, Jazzy wheels) reports the *estimated* size, which
for empty sequences of 8-byte elements is larger than what Fast-CDR writes: the tail then holds
uninitialised bytes. Strict readers (``rosbags``) reject such records, so the recorder cuts each
payload to the length computed here. Alignment is relative to the start of the payload, after
the 4-byte encapsulation header; empty sequences are not aligned (Fast-CDR since 2016).
"""

import importlib

from rosidl_parser.definition import (AbstractNestedType, AbstractString, Array, BasicType,
                                      BoundedSequence, NamespacedType, UnboundedSequence)

_SIZES = {'boolean': 1, 'octet': 1, 'char': 1, 'wchar': 2, 'int8': 1, 'uint8': 1, 'int16': 2,
          'uint16': 2, 'int32': 4, 'uint32': 4, 'int64': 8, 'uint64': 8, 'float': 4,
          'double': 8, 'long double': 16}


def _align(pos, n):
    return (pos + n - 1) // n * n


def _class(t):
    mod = importlib.import_module('.'.join(t.namespaces))
    return getattr(mod, t.name)


def _walk(pos, t, v, gaps=None):
    """
    Return where field ``v`` of type ``t``, serialized from ``pos``, ends.

    With a list ``gaps``, the (start, end) of every alignment gap is appended to it (one walk
    gives the exact length and the padding).
    """
    def align(p, n):
        a = _align(p, n)
        if gaps is not None and a > p:
            gaps.append((p, a))
        return a
    if isinstance(t, BasicType):
        n = _SIZES[t.typename]
        return align(pos, n) + n
    if isinstance(t, AbstractString):
        pos = align(pos, 4) + 4
        if getattr(t, 'typename', '') == 'wstring' or type(t).__name__.endswith('WString'):
            return pos + 2 * len(v)
        return pos + len(v.encode('utf-8')) + 1
    if isinstance(t, NamespacedType):
        return _message(pos, v, gaps)
    if isinstance(t, AbstractNestedType):
        items = list(v)
        if isinstance(t, (UnboundedSequence, BoundedSequence)):
            pos = align(pos, 4) + 4
        vt = t.value_type
        if isinstance(vt, BasicType) and items:
            n = _SIZES[vt.typename]
            return align(pos, n) + n * len(items)
        for item in items:
            pos = _walk(pos, vt, item, gaps)
        return pos
    raise TypeError(f'unsupported field type {t!r}')


def _message(pos, msg, gaps=None):
    for name, t in zip(msg.__slots__, type(msg).SLOT_TYPES):
        pos = _walk(pos, t, getattr(msg, name), gaps)
    return pos


def payload_length(msg):
    """Return the serialized length in bytes, encapsulation header included."""
    return 4 + _message(0, msg)


def _has_wide_sequence(cls, seen=()):
    for t in cls.SLOT_TYPES:
        if isinstance(t, (UnboundedSequence, BoundedSequence, Array)):
            vt = t.value_type
            if isinstance(vt, BasicType) and _SIZES[vt.typename] > 4 and \
                    not isinstance(t, Array):
                return True
            if isinstance(vt, NamespacedType) and _has_wide_sequence(_class(vt), seen + (cls,)):
                return True
        elif isinstance(t, NamespacedType) and _class(t) not in seen:
            if _has_wide_sequence(_class(t), seen + (cls,)):
                return True
    return False


_TRIM = {}


def needs_trim(cls):
    """Tell whether a type can be over-reported: it has a sequence of 8-byte elements."""
    v = _TRIM.get(cls)
    if v is None:
        v = _TRIM[cls] = _has_wide_sequence(cls)
    return v


_TOP = {}


def _top_level_wide(cls):
    """Names of top-level 8-byte sequences, or None if a nested message has one too."""
    v = _TOP.get(cls, False)
    if v is False:
        names = []
        for name, t in zip(cls.__slots__, cls.SLOT_TYPES):
            if isinstance(t, (UnboundedSequence, BoundedSequence)) and \
                    isinstance(t.value_type, BasicType) and _SIZES[t.value_type.typename] > 4:
                names.append(name)
            elif isinstance(t, (NamespacedType, AbstractNestedType)) and \
                    isinstance(getattr(t, 'value_type', t), NamespacedType) and \
                    _has_wide_sequence(_class(getattr(t, 'value_type', t))):
                names = None
                break
        v = _TOP[cls] = names
    return v


def _zeroed(data, msg):
    """
    Return (``data`` with its alignment gaps zeroed, the exact payload length).

    rclpy's serializer leaves the padding bytes uninitialised (they differ between two runs
    with the same messages); zeroed, a payload is a function of the message alone.
    """
    gaps = []
    n = 4 + _message(0, msg, gaps)
    if not gaps:
        return data, n
    b = bytearray(data)
    for a, e in gaps:
        b[4 + a:4 + e] = bytes(e - a)
    return bytes(b), n


def exact(data, msg):
    """Cut ``serialize_message`` output to the payload's exact length, padding zeroed."""
    data, n = _zeroed(data, msg)
    cls = type(msg)
    if needs_trim(cls):
        top = _top_level_wide(cls)
        if not (top is not None and all(len(getattr(msg, name)) for name in top)):
            # empty 8-byte sequences are over-reported
            if n < len(data):
                data = data[:n]
    return data
