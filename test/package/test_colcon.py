# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
``colcon build`` of a clean copy, as on a ROS machine, and the installed node started from there.

colcon-core and colcon-ros come from PyPI (pinned in requirements.txt). The copy holds only the
files git knows (tracked or not ignored): no .venv, no build products, no editable-install
metadata. The installed scripts' interpreter is the one that ran colcon (here the venv's, on a
ROS machine /usr/bin/python3); ``install/setup.sh`` puts the installed package first.
"""

import ast
import os
import pathlib
import shutil
import subprocess
import sys

from attitude_sim.check import reader
import pytest

pytestmark = [pytest.mark.ros, pytest.mark.tools]

ROOT = pathlib.Path(__file__).resolve().parents[2]


def console_scripts():
    """Names of the console_scripts of setup.py (read from its source, not run)."""
    tree = ast.parse((ROOT / 'setup.py').read_text())
    for node in ast.walk(tree):
        if isinstance(node, ast.Dict):
            for k, v in zip(node.keys, node.values):
                if isinstance(k, ast.Constant) and k.value == 'console_scripts':
                    return [e.value.split('=')[0].strip() for e in v.elts]
    raise AssertionError('no console_scripts in setup.py')


def clean_copy(dst):
    """Copy the package's files that git knows (tracked, or untracked and not ignored)."""
    p = subprocess.run(['git', 'ls-files', '-z', '--cached', '--others', '--exclude-standard'],
                       cwd=ROOT, capture_output=True)
    if p.returncode != 0:   # not a git checkout (an unpacked archive): all but local products
        shutil.copytree(ROOT, dst, ignore=shutil.ignore_patterns(
            '.venv*', '.cache', 'build', 'install', 'log', '*.egg-info', '__pycache__', '.git'))
        return
    for rel in filter(None, (f.decode() for f in p.stdout.split(b'\0'))):
        src = ROOT / rel
        if src.is_file():
            (dst / rel).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dst / rel)


@pytest.fixture(scope='module')
def workspace(tmp_path_factory):
    """Build ws/src/attitude_sim with colcon; return the workspace."""
    ws = tmp_path_factory.mktemp('ws')
    clean_copy(ws / 'src' / 'attitude_sim')
    colcon = pathlib.Path(sys.executable).parent / 'colcon'
    p = subprocess.run([str(colcon), 'build', '--event-handlers', 'console_direct-'], cwd=ws,
                       capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stdout + p.stderr
    return ws


def installed_env(ws):
    """Environment after sourcing install/setup.sh (as a user of the workspace would)."""
    p = subprocess.run(['sh', '-c', '. ./install/setup.sh && env -0'], cwd=ws, check=True,
                       capture_output=True)
    return dict(line.split('=', 1) for line in p.stdout.decode().split('\0') if '=' in line)


def test_colcon_installs_executables_and_config(workspace):
    """Every console script in lib/attitude_sim (for ros2 run); config and index in share."""
    prefix = workspace / 'install' / 'attitude_sim'
    lib = prefix / 'lib' / 'attitude_sim'
    for name in console_scripts():
        assert (lib / name).is_file() and os.access(lib / name, os.X_OK), name
    share = prefix / 'share' / 'attitude_sim'
    assert (share / 'package.xml').read_text() == (ROOT / 'package.xml').read_text()
    assert (share / 'config' / 'attitude_sim.yaml').is_file()
    scenarios = sorted(p.name for p in (ROOT / 'config' / 'scenarios').glob('*.yaml'))
    assert scenarios and sorted(p.name for p in (share / 'config' / 'scenarios').glob('*.yaml')) \
        == scenarios
    assert (prefix / 'share' / 'ament_index' / 'resource_index' / 'packages' /
            'attitude_sim').is_file()


def test_installed_node_runs_from_the_install_space(workspace, tmp_path):
    """The installed attitude_sim_node runs a scenario of share/ to its end (exit 0)."""
    env = installed_env(workspace)
    prefix = workspace / 'install' / 'attitude_sim'
    exe = prefix / 'lib' / 'attitude_sim' / 'attitude_sim_node'
    interpreter = exe.read_text().splitlines()[0][2:].strip()
    # the script's interpreter imports the installed copy, not this checkout (run outside it:
    # `python -c` puts the working directory first on sys.path)
    p = subprocess.run([interpreter, '-c', 'import attitude_sim; print(attitude_sim.__file__)'],
                       env=env, cwd=tmp_path, capture_output=True, text=True, check=True)
    assert pathlib.Path(p.stdout.strip()).is_relative_to(prefix), p.stdout
    params = prefix / 'share' / 'attitude_sim' / 'config' / 'scenarios' / 'principal_axes.yaml'
    out = tmp_path / 'bag'
    p = subprocess.run([str(exe), '--ros-args', '--params-file', str(params),
                        '-p', 'stop_after:=2.0', '-p', 'rate_factor:=0.0',
                        '-p', f'record.path:={out}'],
                       env=env, cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stdout + p.stderr
    rec = reader.read(str(out))
    assert rec.complete and rec.scenario == 'principal_axes'
    assert len(rec.messages['/attitude']) == 21     # t = 0 .. 2 s at 10 Hz
