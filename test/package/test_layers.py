# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""The layout is the architecture: no upward imports, no circles (docs/layout.md#import-layers)."""

import ast
import pathlib

import pytest

PKG = pathlib.Path(__file__).resolve().parents[2] / 'attitude_sim'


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


def _all_but(*allowed):
    """Every module and package of attitude_sim but ``allowed``: an allow-list as a RULES entry."""
    names = {f.stem for f in PKG.iterdir() if (f.suffix == '.py' and f.stem != '__init__')
             or (f.is_dir() and (f / '__init__.py').exists())}
    assert set(allowed) <= names, set(allowed) - names
    return tuple(sorted(names - set(allowed)))


# package -> attitude_sim subpackages it must not import; whether ROS Python packages are refused
RULES = {
    'contract.py': (('node', 'recording', 'check', 'cdr', 'environment'), True),
    'cdr': (('node', 'recording', 'check'), False),
    'recording': (('node', 'check'), False),
    'check': (('node', 'recording', 'cdr'), True),
    'engine': (('node', 'recording', 'check', 'cdr', 'campaign', 'testing', 'sweep', 'demo',
                'analysis', 'pytest_plugin'), True),
    'dynamics': (('node', 'recording', 'check', 'cdr'), True),
    'kinematics': (('node', 'recording', 'check', 'cdr', 'environment'), True),
    'orbit': (('node', 'recording', 'check', 'cdr', 'environment'), True),
    # the space environment's truth models: time and frames, field, Sun; below the engine
    'environment': (_all_but('environment', 'kinematics', 'orbit', 'contract'), True),
    # the reference ADCS's laws and modes: flight software, which knows no simulator
    'adcs': (_all_but('adcs', 'kinematics', 'orbit'), True),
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


# floor modules: file -> attitude_sim modules (prefixes) it must not import
FLOORS = {
    'check/verdict.py': ('attitude_sim.check',),
    'dynamics/dispatch.py': ('attitude_sim',),
    'campaign/results.py': ('attitude_sim.campaign.run', 'attitude_sim.campaign.report',
                            'attitude_sim.campaign.case'),
}


@pytest.mark.parametrize('path', sorted(FLOORS))
def test_floor_modules_import_nothing_above(path):
    """The verdict record, the numeric dispatch and the results schema stand below their users."""
    bad = [mod for mod in _imports(PKG / path)
           if any(mod == p or mod.startswith(p + '.') for p in FLOORS[path])]
    assert not bad, bad


def _module_graph():
    """Return ``{module: modules of attitude_sim it imports}``, imports in functions included."""
    files = {'.'.join(f.relative_to(PKG.parent).with_suffix('').parts): f
             for f in sorted(PKG.rglob('*.py')) if f.name != '__init__.py'}
    return {mod: {m for m in _imports(f) if m in files and m != mod}
            for mod, f in files.items()}


def _circles(graph):
    """Return the strongly connected components of more than one module (Tarjan)."""
    index, low, stack, on, out = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = set()
            while True:
                w = stack.pop()
                on.discard(w)
                comp.add(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))
    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def test_no_import_circles():
    """No modules import each other in a loop, also not through imports inside functions."""
    graph = _module_graph()
    assert 'attitude_sim.check.laws' in graph['attitude_sim.check.checker']
    assert not _circles(graph), _circles(graph)
