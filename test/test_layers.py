# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""The package layout is the architecture: no upward imports (README, Layout)."""

import ast
import pathlib

import pytest

PKG = pathlib.Path(__file__).resolve().parents[1] / 'attitude_sim'


def _ros(name):
    top = name.split('.')[0]
    return top.startswith(('rclpy', 'rosidl', 'rpyutils', 'rcl_', 'rmw')) or \
        top.endswith(('_msgs', '_srvs', '_interfaces'))


def _imports(path):
    """Every module a file imports, at the top or inside a function (absolute names)."""
    out = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:  # relative: resolve against the file's package
                base = path.relative_to(PKG.parent).with_suffix('').parts[:-node.level]
                mod = '.'.join(base + ((node.module,) if node.module else ()))
            else:
                mod = node.module
            out.add(mod)
            out.update(f'{mod}.{a.name}' for a in node.names)
    return out


# package -> attitude_sim subpackages it must not import; whether ROS Python packages are refused
RULES = {
    'contract.py': (('node', 'recording', 'check', 'cdr'), True),
    'cdr': (('node', 'recording', 'check'), False),
    'recording': (('node', 'check'), False),
    'check': (('node', 'recording', 'cdr'), True),
    'dynamics': (('node', 'recording', 'check', 'cdr'), True),
    'kinematics': (('node', 'recording', 'check', 'cdr'), True),
    'orbit': (('node', 'recording', 'check', 'cdr'), True),
}


@pytest.mark.parametrize('part', sorted(RULES))
def test_no_upward_imports(part):
    """Each layer imports only below itself; check/ and the core import no ROS package."""
    forbidden, ros_free = RULES[part]
    files = [PKG / part] if part.endswith('.py') else sorted((PKG / part).rglob('*.py'))
    assert files
    bad = []
    for f in files:
        for mod in _imports(f):
            parts = mod.split('.')
            if parts[0] == 'attitude_sim' and len(parts) > 1 and parts[1] in forbidden:
                bad.append(f'{f.relative_to(PKG)}: {mod}')
            if ros_free and _ros(mod):
                bad.append(f'{f.relative_to(PKG)}: {mod} (ROS)')
    assert not bad, bad
