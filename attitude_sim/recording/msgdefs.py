# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
r"""
Complete ``ros2msg`` message definitions, byte for byte as rosbag2 (Jazzy) writes them into MCAP.

This follows ``rosbag2_cpp/src/rosbag2_cpp/message_definitions/
local_message_definition_source.cpp`` of the ros2/rosbag2 ``jazzy`` branch (what
``rosbag2_storage_mcap`` stores as the schema), and ``docs/message_definition_encoding.md``:

- the top-level ``.msg`` file comes first, unchanged (its final newline kept);
- the field types of a file are found with rosbag2's regular expression (the first word of a
  line, before an optional ``[...]`` and whitespace); primitives are skipped, a type without a
  package gets the package of the file it appears in; they are visited in sorted order (a
  ``std::set``), depth first, each type once;
- each dependency is appended as ``'\n'``, a line of 80 ``=``, a line ``MSG: pkg/Name`` (the
  name as the ``.msg`` files write it, *without* ``/msg/``) and its file, unchanged.

Foxglove's ``@foxglove/rosmsg`` looks ``Header`` up as ``std_msgs/Header`` exactly, so the
``MSG:`` line matters. The ``.msg`` files are found under ``share/<pkg>/msg`` of every prefix in
``AMENT_PREFIX_PATH`` (an apt install) and of the Python environment (the PyPI wheels).
"""

import functools
import os
import re
import sys

SEPARATOR = '=' * 80

# rosbag2's PRIMITIVE_TYPES (it has no 'wstring': a wstring field would make rosbag2 fall back to
# the IDL encoding, which no type recorded here needs)
PRIMITIVES = frozenset({
    'bool', 'byte', 'char', 'float32', 'float64', 'int8', 'uint8', 'int16', 'uint16', 'int32',
    'uint32', 'int64', 'uint64', 'string',
})

# rosbag2's MSG_FIELD_TYPE_REGEX (ECMAScript; the same matches in Python's re for this pattern)
_FIELD_TYPE = re.compile(r'(?:^|\n)\s*([a-zA-Z0-9_/]+)(?:\[[^\]]*\])?\s+')
# rosbag2's PACKAGE_TYPENAME_REGEX: pkg/Name or pkg/msg/Name
_TYPENAME = re.compile(r'^([a-zA-Z0-9_]+)/(?:msg/|srv/)?([a-zA-Z0-9_]+)$')


def _prefixes():
    out = [p for p in os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep) if p]
    out.append(sys.prefix)
    return out


@functools.lru_cache(maxsize=None)
def msg_text(pkg, name):
    """Text of ``pkg/msg/name.msg``; FileNotFoundError naming the searched prefixes."""
    for prefix in _prefixes():
        path = os.path.join(prefix, 'share', pkg, 'msg', name + '.msg')
        if os.path.isfile(path):
            with open(path, encoding='utf-8', newline='') as f:
                return f.read()
    raise FileNotFoundError(f'{pkg}/msg/{name}.msg not found under {_prefixes()}')


def dependencies(text, package):
    """Sorted field types of a ``.msg`` text that are not primitives, as ``pkg/Name``."""
    deps = set()
    for m in _FIELD_TYPE.finditer(text):
        ftype = m.group(1)
        if ftype in PRIMITIVES:
            continue
        deps.add(ftype if '/' in ftype else f'{package}/{ftype}')
    return sorted(deps)


def _split(type_name):
    m = _TYPENAME.match(type_name)
    if not m:
        raise ValueError(f'message type name {type_name!r} not understood')
    return m.group(1), m.group(2)


@functools.lru_cache(maxsize=None)
def full_definition(type_name):
    """Concatenated definition of ``pkg/msg/Name`` and all it depends on (rosbag2's text)."""
    seen = set()

    def append(name):
        pkg, short = _split(name)
        text = msg_text(pkg, short)
        out = text
        for dep in dependencies(text, pkg):
            if dep not in seen:
                seen.add(dep)
                out += f'\n{SEPARATOR}\nMSG: {dep}\n' + append(dep)
        return out

    return append(type_name)


def type_name(msg_class):
    """ROS type name ``pkg/msg/Name`` of a generated message class."""
    mod = msg_class.__module__.split('.')
    return f'{mod[0]}/msg/{msg_class.__name__}'
