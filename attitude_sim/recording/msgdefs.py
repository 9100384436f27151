# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Complete ``ros2msg`` message definitions, concatenated as rosbag2 writes them into MCAP.

The top-level ``.msg`` text comes first; every dependency (depth first, once) follows after a
line of 80 ``=`` and a line ``MSG: pkg/msg/Name`` (rosbag2 ``docs/message_definition_encoding``).
The ``.msg`` files are found under ``share/<pkg>/msg`` of every prefix in ``AMENT_PREFIX_PATH``
(an apt install) and of the Python environment (the PyPI wheels).
"""

import functools
import os
import re
import sys

SEPARATOR = '=' * 80

PRIMITIVES = {
    'bool', 'byte', 'char', 'float32', 'float64', 'int8', 'uint8', 'int16', 'uint16', 'int32',
    'uint32', 'int64', 'uint64', 'string', 'wstring',
}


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
            with open(path, encoding='utf-8') as f:
                return f.read()
    raise FileNotFoundError(f'{pkg}/msg/{name}.msg not found under {_prefixes()}')


def _dependencies(pkg, text):
    deps = []
    for line in text.splitlines():
        line = line.split('#', 1)[0].strip()
        if not line:
            continue
        tokens = line.split()
        ftype = tokens[0]
        if len(tokens) > 1 and '=' in tokens[1]:
            continue  # a constant
        base = re.sub(r'\[.*\]$', '', ftype)
        base = re.sub(r'<=\d+$', '', base)
        if base in PRIMITIVES:
            continue
        if '/' in base:
            parts = base.split('/')
            dep = (parts[0], parts[-1])
        else:
            dep = (pkg, base)
        deps.append(dep)
    return deps


@functools.lru_cache(maxsize=None)
def full_definition(type_name):
    """Concatenated definition of ``pkg/msg/Name`` and all it depends on."""
    pkg, _, name = type_name.split('/')
    root = msg_text(pkg, name)
    parts = [root.rstrip('\n')]
    seen = set()

    def visit(p, text):
        for dep in _dependencies(p, text):
            if dep in seen:
                continue
            seen.add(dep)
            dtext = msg_text(*dep)
            parts.append(f'{SEPARATOR}\nMSG: {dep[0]}/msg/{dep[1]}\n{dtext.rstrip(chr(10))}')
            visit(dep[0], dtext)

    visit(pkg, root)
    return '\n'.join(parts) + '\n'


def type_name(msg_class):
    """ROS type name ``pkg/msg/Name`` of a generated message class."""
    mod = msg_class.__module__.split('.')
    return f'{mod[0]}/msg/{msg_class.__name__}'
