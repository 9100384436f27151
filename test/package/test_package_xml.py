# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
package.xml as rosdep sees it on a Jazzy machine: real keys, every import declared.

``test/fixtures/rosdistro_jazzy_keys.yaml`` holds the rosdep keys (resolvable on Ubuntu noble)
and the released Jazzy packages of ros/rosdistro at the commit it names, extracted by
``test/fixtures/make_rosdistro_keys.py``. ``rosdep install --from-paths`` fails on the first key
that is in neither, so each key of package.xml must be in one of them.
"""

import ast
import pathlib
import sys
import xml.etree.ElementTree as ET

import pytest
import yaml

pytestmark = pytest.mark.tools

ROOT = pathlib.Path(__file__).resolve().parents[2]
FIXTURE = ROOT / 'test' / 'fixtures' / 'rosdistro_jazzy_keys.yaml'

# the rosdep key that installs each third-party (non-ROS) Python module the code imports
PYTHON_KEYS = {
    'numpy': 'python3-numpy',
    'scipy': 'python3-scipy',
    'matplotlib': 'python3-matplotlib',
    'yaml': 'python3-yaml',
    'mcap': 'mcap-ros2-support',        # no key for `mcap` alone; this pip key pulls it in
    'mcap_ros2': 'mcap-ros2-support',
    'pytest': 'python3-pytest',
    'rosbags': 'python3-rosbags-pip',
    'astropy': 'python3-astropy',
    'erfa': 'python3-astropy',          # pyerfa, a dependency of astropy (no key of its own)
}
# imported modules that have no rosdep key for Jazzy at all (checked against the fixture), with
# the reason they may still be imported; rosdep cannot install them, so the docs must say how
NO_ROSDEP_KEY = {
    # no dask, distributed or pyarrow entry in base.yaml / python.yaml at the fixture's commit:
    # attitude_sim_campaign and attitude_sim_sweep --dask need them from
    # requirements-campaign.txt (pip)
    'dask': 'Monte Carlo campaigns on Dask (docs/campaigns.md#on-a-cluster, pip install)',
    'distributed': 'Monte Carlo campaigns on Dask (docs/campaigns.md#on-a-cluster, pip install)',
    'pyarrow': 'results.parquet of campaigns (docs/campaigns.md#on-a-cluster, pip install)',
    # no ppigrf entry either: the tests' reference IGRF and the generator of the shipped
    # coefficient table (the runtime does not import it), from requirements-test.txt (pip)
    'ppigrf': 'the reference IGRF of test/environment/test_magnetic.py (pip install .[test])',
    # nor Basilisk: test/fixtures/basilisk_facets.py runs in a venv of its own (bsk from PyPI)
    # for the tools test of test/environment/test_disturbances.py, which skips without it
    'Basilisk': 'the facet drag and SRP reference of test/environment/test_disturbances.py',
}


@pytest.fixture(scope='module')
def rosdistro():
    """Key lists of the fixture: (rosdep keys, Jazzy packages)."""
    doc = yaml.safe_load(FIXTURE.read_text())
    assert len(doc['commit']) == 40
    return set(doc['rosdep_keys_ubuntu_noble']), set(doc['jazzy_packages'])


def declared():
    """Kind of dependency -> set of keys in package.xml (depend counts as exec and test)."""
    root = ET.parse(ROOT / 'package.xml').getroot()
    out = {}
    for e in root:
        if isinstance(e.tag, str) and e.tag.endswith('depend'):
            out.setdefault(e.tag, set()).add(e.text.strip())
    both = out.get('depend', set())
    out['exec_depend'] = out.get('exec_depend', set()) | both
    out['test_depend'] = out.get('test_depend', set()) | both
    return out


def imported_modules(*dirs):
    """
    Top-level modules imported anywhere under the directories (absolute imports only).

    Modules of the directories themselves (e.g. ``test/tamper.py``) are local, not dependencies.
    """
    mods, local = set(), set()
    for d in dirs:
        # the helper modules and folders of the tree (test/tamper.py, test/fixtures/...)
        local |= {f.stem for f in (ROOT / d).rglob('*.py')}
        local |= {p.name for p in (ROOT / d).rglob('*') if p.is_dir()}
        for f in sorted((ROOT / d).rglob('*.py')):
            for node in ast.walk(ast.parse(f.read_text(), str(f))):
                if isinstance(node, ast.Import):
                    mods |= {a.name.split('.')[0] for a in node.names}
                elif isinstance(node, ast.ImportFrom) and node.level == 0:
                    mods.add(node.module.split('.')[0])
    return mods - set(sys.stdlib_module_names) - {'attitude_sim'} - local


def keys_for(mods, ros_packages):
    """Keys that provide the modules; modules with none known are returned apart."""
    keys, unknown = set(), set()
    for m in mods:
        if m in NO_ROSDEP_KEY:
            continue
        if m in ros_packages:
            keys.add(m)
        elif m in PYTHON_KEYS:
            keys.add(PYTHON_KEYS[m])
        else:
            unknown.add(m)
    return keys, unknown


def test_every_key_is_a_rosdep_key_or_a_jazzy_package(rosdistro):
    """No key rosdep would fail on (python3-mcap and python3-mcap-ros2-support were)."""
    rosdep_keys, packages = rosdistro
    keys = set().union(*declared().values())
    unknown = sorted(k for k in keys if k not in rosdep_keys and k not in packages)
    assert not unknown, f'not rosdep keys for Jazzy (noble): {unknown}'


def test_every_import_of_the_package_is_an_exec_depend(rosdistro):
    """Each ROS package and Python library that attitude_sim/ imports is declared to run."""
    _, packages = rosdistro
    keys, unknown = keys_for(imported_modules('attitude_sim'), packages)
    assert not unknown, f'imports without a known rosdep key (add to PYTHON_KEYS): {unknown}'
    missing = sorted(keys - declared()['exec_depend'])
    assert not missing, f'package.xml lacks exec_depend {missing}'


def test_test_only_imports_are_test_depends(rosdistro):
    """What only the tests import is a test_depend, not a run dependency."""
    _, packages = rosdistro
    run, _ = keys_for(imported_modules('attitude_sim'), packages)
    test, unknown = keys_for(imported_modules('test'), packages)
    assert not unknown, f'test imports without a known rosdep key: {unknown}'
    deps = declared()
    missing = sorted(test - run - deps['test_depend'])
    assert not missing, f'package.xml lacks test_depend {missing}'
    extra = sorted((test - run) & deps['exec_depend'])
    assert not extra, f'test-only dependencies declared as exec_depend: {extra}'


def test_modules_listed_without_key_really_have_none(rosdistro):
    """An entry of NO_ROSDEP_KEY is only allowed while rosdistro has no key for it."""
    rosdep_keys, packages = rosdistro
    for m in NO_ROSDEP_KEY:
        names = {m, f'python3-{m}', f'python3-{m}-pip', m.replace('_', '-')}
        assert not names & (rosdep_keys | packages), (m, names & (rosdep_keys | packages))
